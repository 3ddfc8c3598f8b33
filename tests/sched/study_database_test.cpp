// Registering a study writes its published findings with its blocks, levels spelled as the
// blocks spell them; registering it again (a resume, an edited file) leaves exactly the file's.
#include "sched/study_database.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace sched {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json study_file() {
  return json::parse(R"json({
    "kind": "study", "name": "findings",
    "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
                 "bed": {"diameters": [0.006, 0.006]}, "rotation": {"rpm": 10, "duration": 1}},
    "design": [{"label": "set-ups", "factors": {"rotation.rpm": [10, 20],
                                                "drum.width": [0.03, 0.04]}}],
    "published": {"source": "A. Author (2020)", "note": "one run per case",
      "findings": [
        {"block": "set-ups", "factor": "rotation.rpm", "kind": "percent_change", "level": 20.0,
         "given": {"drum.width": 0.04}, "value": 12.5, "where": "abstract"},
        {"block": "set-ups", "factor": "drum.width", "kind": "optimum", "level": 0.03,
         "given": {"rotation.rpm": 10}}]}})json");
}

TEST(StudyDatabase, PublishedFindingsAreRegisteredWithTheBlocksAndReplacedOnEveryRegistration) {
  const fs::path dir =
      fs::temp_directory_path() / ("drumix-study-db-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = (dir / "study.json").string();
  const auto load = [&](const json& spec) {
    std::ofstream(file) << spec.dump(2);
    return study::load_study(file);
  };
  store::ResultsDatabase db((dir / "study.sqlite").string());
  register_study(db, load(study_file()));
  const auto check = [&] {
    const auto published = db.published("findings");
    ASSERT_TRUE(published);
    EXPECT_EQ(published->source, "A. Author (2020)");
    EXPECT_EQ(published->scope, "numbers");
    ASSERT_EQ(published->findings.size(), 2u);
    const auto& change = published->findings[0];
    EXPECT_EQ(change.block_label, "set-ups");
    EXPECT_EQ(change.level, "20") << "the block's spelling of 20.0";
    EXPECT_EQ(change.reference, "10") << "the block's first level";
    EXPECT_EQ(change.given_json, R"({"drum.width":"0.04"})");
    EXPECT_EQ(change.value, 12.5);
    EXPECT_EQ(change.index_name, "nn");
    EXPECT_EQ(published->findings[1].level, "0.03");
    EXPECT_FALSE(published->findings[1].value);
  };
  check();
  // A resume registers the same file again: the same rows, once.
  register_study(db, load(study_file()));
  check();
  EXPECT_EQ(db.query("SELECT COUNT(*) FROM published_findings").rows[0][0].text, "2");
  // An edited file: its findings, and none when it has no section.
  json edited = study_file();
  edited["published"]["findings"].erase(0);
  edited["published"]["scope"] = "signs_and_rankings";
  register_study(db, load(edited));
  ASSERT_EQ(db.published("findings")->findings.size(), 1u);
  EXPECT_EQ(db.published("findings")->findings[0].kind, "optimum");
  EXPECT_EQ(db.published("findings")->scope, "signs_and_rankings");
  edited.erase("published");
  register_study(db, load(edited));
  EXPECT_FALSE(db.published("findings"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sched
