#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "run_drumix.h"
#include "store/results_database.h"

namespace cli::testing {
namespace {

using nlohmann::json;

json valid_study() {
  return json::parse(R"({
    "kind": "study", "name": "bad-study",
    "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.04},
                 "bed": {"diameters": [0.008, 0.008]}, "rotation": {"rpm": 10, "duration": 1}},
    "design": [{"factors": {"rotation.rpm": [10, 20]}}]
  })");
}

struct Malformed {
  const char* what;
  const char* pointer;  // must appear in the message
  std::function<void(json&)> edit;
};

// Every malformed study is refused by `drumix run` with exit 2, a message naming the file and the
// JSON pointer, and no results folder (so no half-made database).
TEST(StudyCommands, MalformedStudiesAreRefusedWithTheirPathAndLeaveNoDatabase) {
  const std::vector<Malformed> cases = {
      {"no name", "/", [](json& s) { s.erase("name"); }},
      {"unknown top-level key", "/", [](json& s) { s["desing"] = json::array(); }},
      {"wrong kind", "/kind", [](json& s) { s["kind"] = "job"; }},
      {"empty design", "/design", [](json& s) { s["design"] = json::array(); }},
      {"design not an array", "/design", [](json& s) { s["design"] = json::object(); }},
      {"empty levels", "/design/0/factors/rotation.rpm",
       [](json& s) { s["design"][0]["factors"]["rotation.rpm"] = json::array(); }},
      {"levels not an array", "/design/0/factors/rotation.rpm",
       [](json& s) { s["design"][0]["factors"]["rotation.rpm"] = 10; }},
      {"unknown factor path", "/design/0/factors/rotation.rpmm",
       [](json& s) {
         s["design"][0]["factors"] = {{"rotation.rpmm", {1, 2}}};
       }},
      {"label as factor", "/design/0/factors/name",
       [](json& s) {
         s["design"][0]["factors"] = {{"name", {"a", "b"}}};
       }},
      {"case label count", "/design/0",
       [](json& s) { s["design"][0]["case_labels"] = {"only one"}; }},
      {"unknown block key", "/design/0", [](json& s) { s["design"][0]["factor"] = 1; }},
      {"negative rpm level", "/design/0",
       [](json& s) {
         s["design"][0]["factors"]["rotation.rpm"] = {10, -5};
       }},
      {"unknown drum", "/base_job/drum", [](json& s) { s["base_job"]["drum"] = "Z"; }},
      {"unknown material", "/base_job/bed/material",
       [](json& s) { s["base_job"]["bed"]["material"] = "steel"; }},
      {"fill fraction above 1", "/base_job/bed/fill_fraction",
       [](json& s) { s["base_job"]["bed"]["fill_fraction"] = 1.2; }},
      {"zero duration", "/base_job/rotation/duration",
       [](json& s) { s["base_job"]["rotation"]["duration"] = 0; }},
      {"typo in the base job", "/base_job",
       [](json& s) { s["base_job"]["rotaton"] = json::object(); }},
      {"time step above the stability limit", "/base_job/time_step/value",
       [](json& s) {
         s["base_job"]["time_step"] = {{"value", 0.01}};
       }},
      {"paddle reaching the wall", "/base_job/drum/paddles/0/length",
       [](json& s) {
         s["base_job"]["drum"]["shaft_radius"] = 0.005;
         s["base_job"]["drum"]["paddles"] = {
             {{"angle_deg", 0}, {"length", 0.06}, {"thickness", 0.002}}};
       }},
      {"bad name", "/name", [](json& s) { s["name"] = "a b/c"; }},
      {"reference level of no factor", "/reference_levels/drum",
       [](json& s) {
         s["reference_levels"] = {{"drum", "C"}};
       }},
      {"sampling longer than the rotation", "/base_job/sampling/every",
       [](json& s) {
         s["base_job"]["sampling"] = {{"every", 5}};
       }},
  };
  ASSERT_GE(cases.size(), 20u);
  const auto dir = scratch_dir() / "malformed";
  std::filesystem::create_directories(dir);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    json study = valid_study();
    cases[k].edit(study);
    const auto file = (dir / ("bad" + std::to_string(k) + ".json")).string();
    std::ofstream(file) << study.dump(2);
    const auto r = run_drumix("run " + file + " --db " + (dir / "x.sqlite").string());
    EXPECT_EQ(r.exit_code, 2) << cases[k].what << ": " << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << cases[k].what << ": " << r.err;
    EXPECT_NE(r.err.find(cases[k].pointer), std::string::npos)
        << cases[k].what << ": expected " << cases[k].pointer << " in: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.sqlite")) << cases[k].what;
  }
  // The unedited study is valid: the test itself is not what fails.
  const auto good = (dir / "good.json").string();
  std::ofstream(good) << valid_study().dump(2);
  EXPECT_EQ(run_drumix("validate " + good).exit_code, 0);
}

TEST(StudyCommands, QueryCannotModifyTheDatabase) {
  const auto db = (scratch_dir() / "query.sqlite").string();
  std::filesystem::remove(db);
  {
    store::ResultsDatabase database(db);
    database.register_study("s", "s.json", "{}", {"rotation.rpm"});
  }
  for (const char* sql : {"DELETE FROM studies", "DROP TABLE samples",
                          "INSERT INTO studies(name, file, spec_json) VALUES ('x', 'y', '{}')",
                          "UPDATE studies SET name = 'z'", "CREATE TABLE t(x)"}) {
    const auto r = run_drumix(std::string("query --db ") + db + " \"" + sql + "\"");
    EXPECT_EQ(r.exit_code, 2) << sql << ": " << r.err;
    EXPECT_NE(r.err.find("readonly"), std::string::npos) << sql << ": " << r.err;
  }
  const auto r = run_drumix("query --db " + db + " --csv \"SELECT name FROM studies\"");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "name\ns\n");
}

}  // namespace
}  // namespace cli::testing
