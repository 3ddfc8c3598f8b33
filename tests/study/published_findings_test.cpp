// A study file's "published" section: findings checked against the design (block by label,
// factor, levels, the other factors' "given" levels), each error at its JSON pointer.
#include "study/published_findings.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "study/study_spec.h"

namespace study {
namespace {

using nlohmann::json;

// Three blocks: rpm x drum.width (two factors that vary), speeds, drums given as objects.
json base_study() {
  return json::parse(R"json({"kind": "study", "name": "published",
    "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
                 "bed": {"diameters": [0.006, 0.006]}, "rotation": {"rpm": 10, "duration": 1}},
    "design": [
      {"label": "set-ups", "factors": {"rotation.rpm": [10, 20], "drum.width": [0.03, 0.04]}},
      {"label": "speeds", "factors": {"rotation.rpm": [10, 20, 30]}},
      {"label": "drums", "factors": {"drum": [{"diameter": 0.1, "width": 0.03},
                                              {"diameter": 0.12, "width": 0.03}]}}],
    "reference_levels": {"rotation.rpm": 20},
    "published": {"source": "A. Author, A drum study (2020)", "findings": []}})json");
}

std::string write(const json& study) {
  // Its own file per process: CTest runs the tests of this file side by side.
  const std::string file =
      ::testing::TempDir() + "published-study-" + std::to_string(::getpid()) + ".json";
  std::ofstream(file) << study.dump(2);
  return file;
}

// The error's location (what follows the file name) for a study with these findings.
std::string error_at(const std::vector<json>& findings) {
  json study = base_study();
  study["published"]["findings"] = json(findings);
  const std::string file = write(study);
  try {
    load_study(file);
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInput) << e.what();
    EXPECT_EQ(e.where().rfind(file + ": ", 0), 0u) << e.where();
    return e.where().substr(file.size() + 2) + " | " + e.message();
  }
  return "no error";
}

json finding(const std::string& text) { return json::parse(text); }

TEST(PublishedFindings, ValidSectionIsReadWithItsDefaults) {
  json study = base_study();
  study["published"] = json::parse(R"json({
    "source": "A. Author, A drum study (2020)", "note": "one run per case",
    "scope": "signs_and_rankings",
    "findings": [
      {"block": "speeds", "factor": "rotation.rpm", "kind": "percent_change", "level": 30.0,
       "value": 12.5, "quote": "30 rpm mixes best", "where": "abstract"},
      {"block": "set-ups", "factor": "rotation.rpm", "kind": "percent_change", "level": 10,
       "reference": 20, "given": {"drum.width": 0.04}, "value": -3, "index": "lacey_5x5x5"},
      {"block": "speeds", "factor": "rotation.rpm", "kind": "optimum", "level": 30},
      {"block": "drums", "factor": "drum", "kind": "optimum",
       "level": {"width": 0.03, "diameter": 0.12}},
      {"block": "speeds", "factor": "rotation.rpm", "kind": "spread_bound", "max_percent": 0.85}
    ]})json");
  const Study loaded = load_study(write(study));
  ASSERT_TRUE(loaded.published);
  const Published& p = *loaded.published;
  EXPECT_EQ(p.source, "A. Author, A drum study (2020)");
  EXPECT_EQ(p.note, "one run per case");
  EXPECT_EQ(p.scope, Published::Scope::kSignsAndRankings);
  ASSERT_EQ(p.findings.size(), 5u);
  const PublishedFinding& change = p.findings[0];
  EXPECT_EQ(change.kind, PublishedFinding::Kind::kPercentChange);
  EXPECT_EQ(change.block, 1u);
  EXPECT_EQ(change.index, "nn") << "the report's index by default";
  EXPECT_EQ(change.level.dump(), "30") << "spelled as the block spells it";
  EXPECT_EQ(change.reference, 20) << "the study's reference level";
  EXPECT_TRUE(change.given.empty());
  EXPECT_EQ(change.value, 12.5);
  EXPECT_EQ(change.quote, "30 rpm mixes best");
  EXPECT_EQ(change.where, "abstract");
  const PublishedFinding& held = p.findings[1];
  EXPECT_EQ(held.block, 0u);
  EXPECT_EQ(held.index, "lacey_5x5x5");
  ASSERT_EQ(held.given.size(), 1u);
  EXPECT_EQ(held.given[0].first, "drum.width");
  EXPECT_EQ(held.given[0].second, 0.04);
  EXPECT_EQ(p.findings[2].kind, PublishedFinding::Kind::kOptimum);
  EXPECT_EQ(p.findings[3].level, json::parse(R"({"diameter": 0.12, "width": 0.03})"));
  EXPECT_EQ(p.findings[4].kind, PublishedFinding::Kind::kSpreadBound);
  EXPECT_EQ(p.findings[4].value, 0.85);
  EXPECT_EQ(to_string(p.scope), "signs_and_rankings");
  EXPECT_EQ(to_string(p.findings[4].kind), "spread_bound");
}

TEST(PublishedFindings, ReferenceDefaultsToTheBlocksFirstLevelWithoutAStudyReference) {
  json study = base_study();
  study.erase("reference_levels");
  study["published"]["findings"] = json::array({finding(
      R"({"block": "speeds", "factor": "rotation.rpm", "kind": "percent_change",
          "level": 30, "value": 1})")});
  const Study loaded = load_study(write(study));
  EXPECT_EQ(loaded.published->findings[0].reference, 10);
  EXPECT_FALSE(load_study(write(base_study())).published->findings.size());
}

// What a report or finding is about must be sampled by the jobs, and a reference level must be
// in the design: otherwise the report says "not run" of finished jobs and exits 0.
TEST(PublishedFindings, ReportSettingsAndReferencesTheStudyCannotMeetAreErrors) {
  const auto error_of = [](const json& study) {
    const std::string file = write(study);
    try {
      load_study(file);
    } catch (const drumix::Error& e) {
      return e.where().substr(file.size() + 2) + " | " + e.message();
    }
    return std::string("no error");
  };
  json study = base_study();
  study["report"] = {{"index", "lacey_9x9x9"}};
  EXPECT_EQ(error_of(study),
            "/report/index | no job of the study samples 'lacey_9x9x9' (they sample "
            "lacey_10x10x10, lacey_5x5x5, lacey_cyl_3x8x4, nn, nn_normalised)");
  study["report"] = {{"region", "top"}};
  EXPECT_EQ(error_of(study),
            "/report/region | 'top' is not a region jobs sample (all, near_wall, middle)");
  study = base_study();
  study["reference_levels"] = {{"rotation.rpm", 25}};
  EXPECT_EQ(error_of(study),
            "/reference_levels/rotation.rpm | 25 is not a level of rotation.rpm in any block of "
            "the design");
  study = base_study();
  study["published"]["findings"] = {finding(
      R"({"block": "speeds", "factor": "rotation.rpm", "kind": "optimum", "level": 10, "index": "nm"})")};
  EXPECT_THAT(
      error_of(study),
      ::testing::StartsWith("/published/findings/0/index | no job of the study samples 'nm'"));
  EXPECT_EQ(error_of(base_study()), "no error");
}

// A study file's name is no study's or job's name: a space or a non-ASCII letter in it is fine
// (it was refused at /base_job/name, the base job's stand-in name).
TEST(PublishedFindings, AStudyFileMayHaveAnyFileName) {
  for (const std::string name : {"my study.json", "\u00e9tude.json"}) {
    const std::string file = ::testing::TempDir() + std::to_string(::getpid()) + " " + name;
    std::ofstream(file) << base_study().dump(2);
    EXPECT_EQ(load_study(file).name, "published") << name;
    std::remove(file.c_str());
  }
}

// The JSON parser stops at a NUL byte: a study followed by one and garbage passed unread.
TEST(PublishedFindings, AStudyFileWithANulByteIsRefused) {
  const std::string file = write(base_study());
  std::ofstream(file, std::ios::app | std::ios::binary) << std::string(1, '\0') << "garbage";
  try {
    load_study(file);
    ADD_FAILURE() << "a NUL byte passed";
  } catch (const drumix::Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("invalid JSON: a NUL byte")) << e.what();
  }
}

// A bad level is reported where it is written, not at the base job it was set into.
TEST(PublishedFindings, ABadLevelIsReportedAtTheLevel) {
  json study = base_study();
  study["design"][1]["factors"]["rotation.rpm"] = {10, "32", 30};
  const std::string file = write(study);
  try {
    load_study(file);
    ADD_FAILURE() << "a string rpm passed";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), file + ": /design/1/factors/rotation.rpm/1") << e.what();
    EXPECT_THAT(e.message(), ::testing::HasSubstr("(the level of rotation.rpm)"));
  }
}

// A named drum as a level replaces a half-scale base drum with the full-size one: valid, but said.
TEST(PublishedFindings, ANamedDrumReplacingAScaledBaseDrumIsWarnedOf) {
  json study = base_study();
  study["base_job"]["drum"] = {{"like", "C"}, {"scale", 0.5}};
  study["base_job"]["bed"] = {{"dispersity", "mono"}, {"diameter_scale", 0.8}};
  study["design"] = json::parse(R"([{"label": "drums", "factors": {"drum": ["ordinary",
      {"like": "C", "scale": 0.5}]}}])");
  study["reference_levels"] = json::object();
  const Study loaded = load_study(write(study));
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_THAT(loaded.warnings[0], ::testing::HasSubstr("the drum level \"ordinary\" is the "
                                                       "full-size drum"));
  EXPECT_THAT(loaded.warnings[0], ::testing::HasSubstr("{\"like\": \"ordinary\", \"scale\": 0.5}"));
  EXPECT_TRUE(load_study(write(base_study())).warnings.empty());
}

// Schema errors say what is allowed: the pattern a name must match, the near key of a misspelt one.
TEST(PublishedFindings, SchemaErrorsShowThePatternAndTheNearKey) {
  const auto message_of = [](const json& study) {
    try {
      load_study(write(study));
    } catch (const drumix::Error& e) {
      return e.message();
    }
    return std::string("no error");
  };
  json study = base_study();
  study["name"] = "bad name!";
  EXPECT_EQ(message_of(study), "does not match the pattern ^[A-Za-z0-9_.-]+$");
  study = base_study();
  study["base_job"]["bed"]["diameter"] = {0.006, 0.006};
  EXPECT_THAT(message_of(study),
              ::testing::StartsWith("unknown key 'diameter'; did you mean 'diameters'? (the keys "
                                    "here: counts, diameter_scale, diameters,"));
}

TEST(PublishedFindings, UnknownBlockIsAnErrorAtItsPointer) {
  EXPECT_EQ(error_at({finding(R"({"block": "Speeds", "factor": "rotation.rpm",
                                  "kind": "optimum", "level": 10})")}),
            "/published/findings/0/block | no design block is labelled \"Speeds\" (the blocks: "
            "\"set-ups\", \"speeds\", \"drums\")");
}

TEST(PublishedFindings, FactorNotInTheBlockIsAnError) {
  EXPECT_EQ(error_at({finding(R"({"block": "speeds", "factor": "rotation.rpm", "kind": "optimum",
                                  "level": 10})"),
                      finding(R"({"block": "speeds", "factor": "drum.width",
                                  "kind": "optimum", "level": 0.03})")}),
            "/published/findings/1/factor | not a factor of the block \"speeds\" (its factors: "
            "rotation.rpm)");
}

TEST(PublishedFindings, LevelNotAmongTheBlocksLevelsIsAnError) {
  EXPECT_EQ(error_at({finding(R"({"block": "speeds", "factor": "rotation.rpm",
                                  "kind": "percent_change", "level": 40, "value": 5})")}),
            "/published/findings/0/level | 40 is not a level of rotation.rpm in the block "
            "\"speeds\" (its levels: 10, 20, 30)");
  EXPECT_EQ(error_at({finding(R"({"block": "speeds", "factor": "rotation.rpm",
                                  "kind": "percent_change", "level": 30, "reference": 15,
                                  "value": 5})")})
                .substr(0, 42),
            "/published/findings/0/reference | 15 is no");
  // A drum object is one level only with the same keys and values.
  EXPECT_EQ(error_at({finding(R"({"block": "drums", "factor": "drum", "kind": "optimum",
                                  "level": {"diameter": 0.12}})")})
                .substr(0, 38),
            "/published/findings/0/level | {\"diamet");
}

TEST(PublishedFindings, OtherFactorsMustBeGivenAtLevelsOfTheBlock) {
  const std::string change =
      R"({"block": "set-ups", "factor": "rotation.rpm", "kind": "percent_change",
          "level": 10, "value": 5)";
  EXPECT_EQ(error_at({finding(change + "}")}),
            "/published/findings/0 | the block \"set-ups\" also varies drum.width: say at which "
            "of its levels the finding holds, e.g. \"given\": {\"drum.width\": 0.03}");
  EXPECT_EQ(error_at({finding(change + R"(, "given": {"drum.width": 0.05}})")}),
            "/published/findings/0/given/drum.width | 0.05 is not a level of drum.width in the "
            "block \"set-ups\" (its levels: 0.03, 0.04)");
  EXPECT_EQ(error_at({finding(change + R"(, "given": {"drum.width": 0.03, "drum": "C"}})")}),
            "/published/findings/0/given/drum | not a factor of the block \"set-ups\"");
  EXPECT_EQ(error_at({finding(change + R"(, "given": {"rotation.rpm": 10}})")}),
            "/published/findings/0/given/rotation.rpm | the finding's own factor cannot be held "
            "fixed");
}

TEST(PublishedFindings, FieldsOfTheWrongKindAndMissingOnesAreErrors) {
  EXPECT_EQ(error_at({finding(R"({"block": "speeds", "factor": "rotation.rpm",
                                  "kind": "optimum", "level": 10, "max_percent": 1})")}),
            "/published/findings/0/max_percent | not a field of a optimum finding");
  EXPECT_EQ(error_at({finding(R"({"block": "speeds", "factor": "rotation.rpm",
                                  "kind": "percent_change", "level": 20, "value": 1})")}),
            "/published/findings/0/level | the level is its own reference (20): a change needs "
            "two levels");
  // The schema: a percent change needs its value, and unknown keys are errors.
  EXPECT_EQ(error_at({finding(R"({"block": "speeds", "factor": "rotation.rpm",
                                  "kind": "percent_change", "level": 30})")})
                .substr(0, 22),
            "/published/findings/0 ");
  EXPECT_EQ(error_at({finding(R"({"block": "speeds", "factor": "rotation.rpm",
                                  "kind": "optimum", "levle": 30})")})
                .substr(0, 23),
            "/published/findings/0 |");
  EXPECT_EQ(error_at({finding(R"({"block": "speeds", "factor": "rotation.rpm",
                                  "kind": "best", "level": 30})")})
                .substr(0, 27),
            "/published/findings/0/kind ");
}

TEST(PublishedFindings, ShippedStudiesCarryTheReferenceStudysFindings) {
  for (const char* name : {"paper.json", "paper-scaled.json"}) {
    const Study study = load_study(std::string(DRUMIX_SOURCE_DIR) + "/jobs/" + name);
    ASSERT_TRUE(study.published) << name;
    const auto& findings = study.published->findings;
    ASSERT_EQ(findings.size(), 10u) << name;
    EXPECT_EQ(findings[0].given.at(0).second, "mono");
    EXPECT_EQ(findings[0].value, 15.36);
    // The scaled study's drums are objects, matched to its design's levels.
    EXPECT_EQ(findings[0].level.is_object(), std::string(name) == "paper-scaled.json");
    EXPECT_EQ(findings[2].reference, 16);
    EXPECT_EQ(findings[7].where, "conclusions");
    EXPECT_EQ(findings[8].level, 48);
    EXPECT_EQ(findings[9].kind, PublishedFinding::Kind::kSpreadBound);
    EXPECT_EQ(study.published->scope, std::string(name) == "paper.json"
                                          ? Published::Scope::kNumbers
                                          : Published::Scope::kSignsAndRankings);
  }
}

}  // namespace
}  // namespace study
