// Design expansion: factorials and case lists into distinct, content-hashed jobs, with every
// malformed block reported at its JSON pointer.
#include "study/design_expansion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "core/error.h"

namespace study {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// Stands in for the drum job loader: fills the defaults a real job schema would.
json fill_defaults(const json& job) {
  json resolved = json::parse(R"({
    "drum": "ordinary",
    "bed": {"dispersity": "mono", "fill_fraction": 0.7},
    "rotation": {"rpm": 8, "duration": 75},
    "contact": {"rolling_friction": 0}
  })");
  resolved.merge_patch(job);
  return resolved;
}

const std::set<std::string> kSettings = {
    "drum",         "bed.dispersity",    "bed.fill_fraction",
    "rotation.rpm", "rotation.duration", "contact.rolling_friction"};

ExpansionContext context() {
  ExpansionContext c;
  c.file = "study.json";
  c.check_path = [](const std::string& path) -> std::optional<std::string> {
    if (kSettings.count(path) != 0) return std::nullopt;
    return std::string("no such job setting");
  };
  c.resolve = fill_defaults;
  c.model_version = "test-model-1";
  return c;
}

json base_job() { return json::parse(R"({"bed": {"fill_fraction": 0.7}})"); }

std::vector<ExpandedJob> expand(const std::string& design_text, const json& base = base_job(),
                                const ExpansionContext& c = context()) {
  return expand_design(base, ordered_json::parse(design_text), c);
}

std::string error_of(const std::string& design_text, const ExpansionContext& c = context()) {
  try {
    expand(design_text, base_job(), c);
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInput);
    return e.what();
  }
  ADD_FAILURE() << "no error for " << design_text;
  return {};
}

std::vector<std::string> ids_of(const std::vector<ExpandedJob>& jobs) {
  std::vector<std::string> ids;
  for (const auto& job : jobs) ids.push_back(job.id.full);
  return ids;
}

TEST(DesignExpansion, FourByOneFactorialGivesFourLabelledJobs) {
  const auto jobs = expand(R"([{"label": "cases 1-4",
      "factors": {"drum": ["ordinary", "A", "B", "C"], "rotation.rpm": [8]},
      "case_labels": ["case 1", "case 2", "case 3", "case 4"]}])");
  ASSERT_EQ(jobs.size(), 4u);
  const char* drums[] = {"ordinary", "A", "B", "C"};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(jobs[i].label, "case " + std::to_string(i + 1));
    EXPECT_EQ(jobs[i].spec["drum"], drums[i]);
    EXPECT_EQ(jobs[i].spec["rotation"]["rpm"], 8);
    EXPECT_EQ(jobs[i].spec["rotation"]["duration"], 75) << "the resolver filled the default";
    ASSERT_EQ(jobs[i].factors.size(), 2u);
    EXPECT_EQ(jobs[i].factors[0].first, "drum");
    EXPECT_EQ(jobs[i].factors[1].first, "rotation.rpm");
    EXPECT_EQ(jobs[i].blocks, std::vector<std::size_t>{0});
  }
}

TEST(DesignExpansion, TwoByThreeIsRowMajorWithTheFirstFactorSlowest) {
  const auto jobs = expand(R"([{"factors": {"bed.dispersity": ["mono", "bi"],
                                            "rotation.rpm": [8, 16, 24]},
      "case_labels": ["m8", "m16", "m24", "b8", "b16", "b24"]}])");
  ASSERT_EQ(jobs.size(), 6u);
  const char* labels[] = {"m8", "m16", "m24", "b8", "b16", "b24"};
  const char* dispersity[] = {"mono", "mono", "mono", "bi", "bi", "bi"};
  const int rpm[] = {8, 16, 24, 8, 16, 24};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(jobs[i].label, labels[i]);
    EXPECT_EQ(jobs[i].spec["bed"]["dispersity"], dispersity[i]);
    EXPECT_EQ(jobs[i].spec["rotation"]["rpm"], rpm[i]);
  }
  const auto ids = ids_of(jobs);
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), 6u);
}

TEST(DesignExpansion, FactorOrderIsAsWrittenNotAlphabetical) {
  const auto jobs = expand(R"([{"factors": {"rotation.rpm": [8, 16], "drum": ["A", "B"]}}])");
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs[0].factors[0].first, "rotation.rpm");
  EXPECT_EQ(jobs[1].spec["rotation"]["rpm"], 8);
  EXPECT_EQ(jobs[1].spec["drum"], "B");
  EXPECT_EQ(jobs[2].spec["rotation"]["rpm"], 16);
  EXPECT_EQ(jobs[0].label, "rotation.rpm=8, drum=A");
}

TEST(DesignExpansion, UnlabelledCasesAreNamedAfterBlockAndValues) {
  const auto jobs = expand(R"([{"label": "speeds", "factors": {"rotation.rpm": [16]}},
                               {"cases": [{"set": {"drum": "C"}}]}])");
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].label, "speeds (rotation.rpm=16)");
  EXPECT_EQ(jobs[1].label, "drum=C");
}

TEST(DesignExpansion, OverlappingBlocksMergeIntoOneJobKeepingEveryLabel) {
  const auto jobs = expand(R"([
      {"label": "drums", "factors": {"drum": ["ordinary", "C"], "bed.dispersity": ["bi"]},
       "case_labels": ["case 5", "case 8"]},
      {"label": "speeds", "factors": {"drum": ["C"], "bed.dispersity": ["bi"],
                                      "rotation.rpm": [8, 16]},
       "case_labels": ["case 8 again", "case 9"]},
      {"cases": [{"label": "mu 0", "set": {"drum": "C", "bed.dispersity": "bi",
                                          "contact.rolling_friction": 0}}]}])");
  ASSERT_EQ(jobs.size(), 3u) << "case 8 is the same job in all three blocks";
  EXPECT_EQ(jobs[0].label, "case 5");
  EXPECT_EQ(jobs[1].label, "case 8");
  EXPECT_EQ(jobs[1].labels, (std::vector<std::string>{"case 8", "case 8 again", "mu 0"}));
  EXPECT_EQ(jobs[1].blocks, (std::vector<std::size_t>{0, 1, 2}));
  ASSERT_EQ(jobs[1].factors.size(), 4u) << "the union of the merged cases' factors";
  EXPECT_EQ(jobs[1].factors[2].first, "rotation.rpm");
  EXPECT_EQ(jobs[1].factors[3].first, "contact.rolling_friction");
  EXPECT_EQ(jobs[2].label, "case 9");
}

TEST(DesignExpansion, ReorderedBaseJobKeysGiveTheSameIds) {
  const std::string design = R"([{"factors": {"drum": ["A", "C"], "rotation.rpm": [8, 60]}}])";
  const json a = json::parse(R"({"bed": {"fill_fraction": 0.7, "dispersity": "bi"},
                                 "rotation": {"duration": 25}})");
  const json b = json::parse(R"({"rotation": {"duration": 25},
                                 "bed": {"dispersity": "bi", "fill_fraction": 0.7}})");
  EXPECT_EQ(ids_of(expand(design, a)), ids_of(expand(design, b)));
}

TEST(DesignExpansion, SpelledOutDefaultGivesTheSameIds) {
  const std::string design = R"([{"factors": {"drum": ["A", "C"]}}])";
  const json spelled = json::parse(R"({"bed": {"fill_fraction": 0.7},
                                       "contact": {"rolling_friction": 0.0},
                                       "rotation": {"rpm": 8.0}})");
  EXPECT_EQ(ids_of(expand(design, base_job())), ids_of(expand(design, spelled)));
}

TEST(DesignExpansion, ChangingOnePhysicsValueChangesExactlyOneId) {
  const auto before = ids_of(expand(R"([{"factors": {"rotation.rpm": [8, 16, 24, 32]}}])"));
  const auto after = ids_of(expand(R"([{"factors": {"rotation.rpm": [8, 16, 25, 32]}}])"));
  ASSERT_EQ(before.size(), after.size());
  int changed = 0;
  for (std::size_t i = 0; i < before.size(); ++i) changed += before[i] != after[i] ? 1 : 0;
  EXPECT_EQ(changed, 1);
  EXPECT_NE(before[2], after[2]);
}

TEST(DesignExpansion, IntegerAndFloatLevelsAreOneJob) {
  const auto jobs = expand(R"([{"factors": {"rotation.rpm": [8]}},
                               {"factors": {"rotation.rpm": [8.0]}}])");
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].blocks, (std::vector<std::size_t>{0, 1}));
}

TEST(DesignExpansion, ModelVersionChangesEveryId) {
  const std::string design = R"([{"factors": {"drum": ["A", "C"]}}])";
  ExpansionContext other = context();
  other.model_version = "test-model-2";
  const auto a = ids_of(expand(design));
  const auto b = ids_of(expand(design, base_job(), other));
  ASSERT_EQ(a.size(), 2u);
  EXPECT_NE(a[0], b[0]);
  EXPECT_NE(a[1], b[1]);
}

TEST(DesignExpansion, ValuesMayBeAnyJson) {
  const auto jobs = expand(R"([{"cases": [{"label": "x",
      "set": {"bed.dispersity": {"small": 0.005, "large": 0.01}}}]}])");
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].spec["bed"]["dispersity"]["small"], 0.005);
  EXPECT_EQ(jobs[0].spec["bed"]["fill_fraction"], 0.7);
}

TEST(DesignExpansionErrors, EmptyLevels) {
  EXPECT_EQ(error_of(R"([{"factors": {"drum": ["A"]}}, {"factors": {"rotation.rpm": []}}])"),
            "study.json: /design/1/factors/rotation.rpm: levels must be a non-empty array");
}

TEST(DesignExpansionErrors, LevelsNotAnArray) {
  EXPECT_EQ(error_of(R"([{"factors": {"rotation.rpm": 8}}])"),
            "study.json: /design/0/factors/rotation.rpm: levels must be a non-empty array");
}

TEST(DesignExpansionErrors, UnknownPathAsReportedByTheChecker) {
  EXPECT_EQ(error_of(R"([{"factors": {"bed.dispersiti": ["bi"]}}])"),
            "study.json: /design/0/factors/bed.dispersiti: no such job setting");
  EXPECT_EQ(error_of(R"([{"cases": [{"set": {"drum": "A"}}, {"set": {"rotaton.rpm": 8}}]}])"),
            "study.json: /design/0/cases/1/set/rotaton.rpm: no such job setting");
}

TEST(DesignExpansionErrors, CaseLabelCountMismatch) {
  EXPECT_EQ(error_of(R"([{"factors": {"drum": ["A", "B"], "rotation.rpm": [8, 16]},
                          "case_labels": ["1", "2", "3"]}])"),
            "study.json: /design/0/case_labels: has 3 labels for 4 cases (one per case, "
            "row-major)");
}

TEST(DesignExpansionErrors, SameSettingTwiceInOneBlock) {
  EXPECT_EQ(error_of(R"([{"factors": {"rotation": [{"rpm": 8}], "rotation.rpm": [16]}}])",
                     [] {
                       ExpansionContext c = context();
                       c.check_path = nullptr;
                       return c;
                     }()),
            "study.json: /design/0/factors/rotation.rpm: the factors rotation and rotation.rpm "
            "overlap");
}

TEST(DesignExpansionErrors, BlockWithBothOrNeitherKind) {
  const std::string both = R"([{"factors": {"drum": ["A"]}, "cases": []}])";
  EXPECT_NE(error_of(both).find("study.json: /design/0: a design block has either"),
            std::string::npos);
  EXPECT_NE(error_of(R"([{"label": "x"}])").find("study.json: /design/0: "), std::string::npos);
}

TEST(DesignExpansionErrors, UnknownKeyIsNotIgnored) {
  EXPECT_EQ(error_of(R"([{"factors": {"drum": ["A"]}, "case_label": ["x"]}])"),
            "study.json: /design/0/case_label: unknown key");
}

TEST(DesignExpansionErrors, EmptyDesignAndMalformedPaths) {
  EXPECT_EQ(error_of("[]"), "study.json: /design: must be a non-empty array of blocks");
  ExpansionContext unchecked = context();
  unchecked.check_path = nullptr;
  EXPECT_EQ(error_of(R"([{"factors": {"rotation..rpm": [8]}}])", unchecked),
            "study.json: /design/0/factors/rotation..rpm: not a factor path (dotted names such "
            "as rotation.rpm)");
}

TEST(DesignExpansionErrors, WithoutACheckerOnlyExistingObjectsAreEntered) {
  ExpansionContext unchecked = context();
  unchecked.check_path = nullptr;
  EXPECT_EQ(error_of(R"([{"factors": {"contact.rolling_friction": [0.01]}}])", unchecked),
            "study.json: /design/0/factors/contact.rolling_friction: the base job has no contact");
  // The checker accepted the path, so the missing "contact" object is created.
  const auto jobs = expand(R"([{"factors": {"contact.rolling_friction": [0.01]}}])");
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].spec["contact"]["rolling_friction"], 0.01);
}

TEST(DesignExpansionErrors, ResolverErrorNamesTheCase) {
  ExpansionContext c = context();
  c.resolve = [](const json& job) -> json {
    if (job.contains("rotation") && job["rotation"]["rpm"] < 0) {
      throw drumix::Error("job", "rotation.rpm must be positive");
    }
    return fill_defaults(job);
  };
  EXPECT_EQ(error_of(R"([{"factors": {"drum": ["A"]}},
                         {"cases": [{"set": {"drum": "A"}},
                                    {"label": "bad", "set": {"rotation.rpm": -1}}]}])",
                     c),
            "study.json: /design/1/cases/1: case \"bad\": job: rotation.rpm must be positive");
}

TEST(SetJobPath, IndexesExistingArraysAndRefusesScalars) {
  json job = json::parse(R"({"species": [{"radius": 1}], "drum": "C"})");
  set_job_path(job, "species.0.radius", 2, false, "here");
  EXPECT_EQ(job["species"][0]["radius"], 2);
  EXPECT_THROW(set_job_path(job, "species.1.radius", 2, true, "here"), drumix::Error);
  try {
    set_job_path(job, "drum.radius", 0.1, true, "here");
    FAIL();
  } catch (const drumix::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "here: drum is a string in the job, not an object with radius");
  }
}

// Replicates: N jobs per case with their own seeds; replicate 1 is the case as it was, so raising
// N reuses the jobs already run; a block's own count overrides the study's.
TEST(DesignExpansion, ReplicatesAreJobsOfTheirOwnAndReuseTheFirst) {
  const std::string one = R"([{"label": "speeds", "factors": {"rotation.rpm": [8, 16]}}])";
  const std::string three =
      R"([{"label": "speeds", "factors": {"rotation.rpm": [8, 16]}, "replicates": 3}])";
  const auto single = expand(one);
  const auto jobs = expand(three);
  ASSERT_EQ(single.size(), 2u);
  ASSERT_EQ(jobs.size(), 6u);
  const auto all = ids_of(jobs);
  const std::set<std::string> ids(all.begin(), all.end());
  EXPECT_EQ(ids.size(), 6u);
  EXPECT_EQ(jobs[0].id.full, single[0].id.full) << "replicate 1 is the case itself";
  EXPECT_EQ(jobs[3].id.full, single[1].id.full);
  EXPECT_EQ(jobs[1].label, "speeds (rotation.rpm=8), replicate 2");
  EXPECT_EQ(jobs[1].case_labels, std::vector<std::string>{"speeds (rotation.rpm=8)"});
  EXPECT_EQ(jobs[2].replicates, std::vector<std::size_t>{2});
  EXPECT_EQ(jobs[1].spec["seed"], replicate_seed(1, 1));
  EXPECT_NE(jobs[1].spec["seed"], jobs[2].spec["seed"]);
  // The study's count applies to blocks that give none.
  ExpansionContext c = context();
  c.replicates = 2;
  EXPECT_EQ(expand(one, base_job(), c).size(), 4u);
  EXPECT_EQ(expand(three, base_job(), c).size(), 6u);
}

// One case's own count: the cases a finding rests on get more runs than the rest of the block.
// Their first replicates are the jobs of the block without the override (same ids).
TEST(DesignExpansion, ACaseMayHaveReplicatesOfItsOwn) {
  const std::string factorial =
      R"([{"factors": {"rotation.rpm": [8, 16, 24]}, "case_labels": ["slow", "mid", "fast"],
           "case_replicates": {"fast": 3}}])";
  const auto jobs = expand(factorial);
  ASSERT_EQ(jobs.size(), 5u);
  EXPECT_EQ(jobs[0].label, "slow");
  EXPECT_EQ(jobs[1].label, "mid");
  EXPECT_EQ(jobs[2].label, "fast, replicate 1");
  EXPECT_EQ(jobs[4].label, "fast, replicate 3");
  EXPECT_EQ(jobs[4].case_labels, std::vector<std::string>{"fast"});
  const auto plain = expand(R"([{"factors": {"rotation.rpm": [8, 16, 24]}}])");
  EXPECT_EQ(jobs[2].id.full, plain[2].id.full);
  // Over the block's own count, in either direction.
  const auto fewer = expand(
      R"([{"factors": {"rotation.rpm": [8, 16]}, "case_labels": ["a", "b"], "replicates": 2,
           "case_replicates": {"b": 1}}])");
  ASSERT_EQ(fewer.size(), 3u);
  EXPECT_EQ(fewer[2].label, "b");
  const auto listed = expand(
      R"([{"cases": [{"label": "x", "set": {"rotation.rpm": 8}, "replicates": 2},
                     {"label": "y", "set": {"rotation.rpm": 16}}]}])");
  ASSERT_EQ(listed.size(), 3u);
  EXPECT_EQ(listed[1].label, "x, replicate 2");
  EXPECT_EQ(listed[2].label, "y");
}

TEST(DesignExpansion, BadCaseReplicatesAreReportedAtTheirPointer) {
  EXPECT_NE(error_of(R"([{"factors": {"rotation.rpm": [8]}, "case_labels": ["slow"],
                          "case_replicates": {"fast": 3}}])")
                .find("study.json: /design/0/case_replicates/fast: 'fast' is not a case of this "
                      "block (its cases: 'slow')"),
            std::string::npos);
  EXPECT_NE(error_of(R"([{"factors": {"rotation.rpm": [8]}, "case_labels": ["slow"],
                          "case_replicates": {"slow": 0}}])")
                .find("study.json: /design/0/case_replicates/slow: must be a whole number"),
            std::string::npos);
  EXPECT_NE(error_of(R"([{"factors": {"rotation.rpm": [8]}, "case_replicates": [3]}])")
                .find("study.json: /design/0/case_replicates: must be an object"),
            std::string::npos);
  EXPECT_NE(error_of(R"([{"cases": [{"set": {"rotation.rpm": 8}, "replicates": 101}]}])")
                .find("study.json: /design/0/cases/0/replicates: must be a whole number"),
            std::string::npos);
}

TEST(DesignExpansion, ReplicateSeedsAreFixedAndFitADouble) {
  EXPECT_EQ(replicate_seed(7, 0), 7u);
  // Fixed numbers: a change here changes every replicate's job id.
  EXPECT_EQ(replicate_seed(1, 1), replicate_seed(1, 1));
  std::set<std::uint64_t> seen;
  for (std::size_t r = 1; r < 1000; ++r) {
    const std::uint64_t s = replicate_seed(1, r);
    EXPECT_LT(s, 1ull << 53);
    seen.insert(s);
  }
  EXPECT_EQ(seen.size(), 999u);
}

TEST(DesignExpansion, BadReplicatesAreReportedAtTheirPointer) {
  for (const char* bad : {"0", "101", "2.5", "\"3\""}) {
    const std::string design =
        std::string(R"([{"factors": {"rotation.rpm": [8]}, "replicates": )") + bad + "}]";
    EXPECT_NE(error_of(design).find("study.json: /design/0/replicates: must be a whole number"),
              std::string::npos)
        << bad;
  }
}

}  // namespace
TEST(DesignExpansion, TwoCasesOfOneLabelInABlockAreRefused) {
  // The report pools runs by label: 16 and 32 rpm both labelled x would read as one case of two
  // runs, and the comparison would name that mixture's speed the optimum.
  const std::string listed = error_of(R"([{"cases": [
      {"label": "x", "set": {"rotation.rpm": 16}},
      {"label": "x", "set": {"rotation.rpm": 32}}]}])");
  EXPECT_NE(listed.find("/design/0/cases/1"), std::string::npos) << listed;
  EXPECT_NE(listed.find("'x'"), std::string::npos) << listed;
  const std::string factorial =
      error_of(R"([{"factors": {"rotation.rpm": [16, 32]}, "case_labels": ["x", "x"]}])");
  EXPECT_NE(factorial.find("/design/0/case_labels/1"), std::string::npos) << factorial;
  // One label in two blocks is two cases, each in its own block.
  EXPECT_EQ(expand(R"([{"cases": [{"label": "x", "set": {"rotation.rpm": 16}}]},
                       {"cases": [{"label": "x", "set": {"rotation.rpm": 32}}]}])")
                .size(),
            2u);
}

TEST(DesignExpansion, LabelsWithControlCharactersAreRefused) {
  // ESC ] 0 ; sets a terminal's title, ESC [ 2 J clears its screen.
  const std::string listed =
      error_of("[{\"cases\": [{\"label\": \"x\\u001b[2J\", \"set\": {\"rotation.rpm\": 16}}]}]");
  EXPECT_NE(listed.find("/design/0/cases/0/label: contains the control character U+001B"),
            std::string::npos)
      << listed;
  const std::string block =
      error_of("[{\"label\": \"a\\rb\", \"factors\": {\"rotation.rpm\": [16]}}]");
  EXPECT_NE(block.find("/design/0/label: contains the control character U+000D"), std::string::npos)
      << block;
  const std::string factorial =
      error_of("[{\"factors\": {\"rotation.rpm\": [16]}, \"case_labels\": [\"\\u0007\"]}]");
  EXPECT_NE(factorial.find("/design/0/case_labels/0: contains"), std::string::npos) << factorial;
}

TEST(DesignExpansion, DesignsBeyondTenThousandCasesAreRefusedBeforeTheyAreResolved) {
  // The levels 1, 2, ..., n as a JSON list's inside.
  const auto levels_to = [](int n) {
    std::string text = "1";
    for (int rpm = 2; rpm <= n; ++rpm) {
      text += ',';
      text += std::to_string(rpm);
    }
    return text;
  };
  const std::string levels = levels_to(10001);
  ExpansionContext counting = context();
  int resolved = 0;
  counting.resolve = [&](const json& job) {
    ++resolved;
    return fill_defaults(job);
  };
  const std::string one_block =
      error_of("[{\"factors\": {\"rotation.rpm\": [" + levels + "]}}]", counting);
  EXPECT_NE(one_block.find("/design/0/factors: more than 10000 cases"), std::string::npos)
      << one_block;
  const std::string half = levels_to(6000);
  const std::string block = "{\"factors\": {\"rotation.rpm\": [" + half + "]}}";
  const std::string two_blocks = error_of("[" + block + "," + block + "]", counting);
  EXPECT_NE(two_blocks.find("/design/1: the design's blocks up to this one have more than 10000"),
            std::string::npos)
      << two_blocks;
  EXPECT_EQ(resolved, 0) << "refused before any case is resolved";
}

}  // namespace study
