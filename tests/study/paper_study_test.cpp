#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <set>

#include "study/study_spec.h"

namespace study {
namespace {

const std::string kPaper = std::string(DRUMIX_SOURCE_DIR) + "/jobs/paper.json";

std::string factor(const StudyJob& job, const std::string& path) {
  for (const auto& [p, v] : job.expanded.factors) {
    if (p == path) return v.is_string() ? v.get<std::string>() : v.dump();
  }
  return "";
}

// The design's blocks as the study compares within them: labels, kinds and the levels of each
// factor, and every job's block memberships (case 8 = C bi at 8 rpm belongs to block 0 only; 60 rpm
// case 14 and "mu_r 0.005"... are distinct jobs because their durations differ).
TEST(PaperStudy, KeepsItsThreeBlocksWithTheirFactorsAndLevels) {
  const Study study = load_study(kPaper);
  ASSERT_EQ(study.blocks.size(), 3u);
  EXPECT_EQ(study.blocks[0].label, "Table 2, cases 1-8");
  EXPECT_EQ(study.blocks[1].label, "Table 2, cases 9-15");
  EXPECT_EQ(study.blocks[2].label, "rolling friction");
  for (const auto& b : study.blocks) EXPECT_EQ(b.kind, DesignBlock::Kind::kFactorial);
  ASSERT_EQ(study.blocks[0].factors.size(), 2u);
  EXPECT_EQ(study.blocks[0].factors[0].first, "bed.dispersity");
  EXPECT_EQ(study.blocks[0].factors[1].first, "drum");
  EXPECT_EQ(study.blocks[0].factors[1].second.size(), 4u);
  const auto& speeds = study.blocks[1].factors.at(2);
  EXPECT_EQ(speeds.first, "rotation.rpm");
  ASSERT_EQ(speeds.second.size(), 7u);
  EXPECT_EQ(speeds.second.front(), 16);
  EXPECT_EQ(speeds.second.back(), 80);
  std::vector<std::size_t> per_block(3, 0);
  for (const auto& job : study.jobs) {
    ASSERT_EQ(job.expanded.blocks.size(), job.expanded.labels.size());
    for (const auto b : job.expanded.blocks) ++per_block.at(b);
  }
  // Runs per block: 8 cases, 6 of them three times; 7 cases, 2 of them three times; 5 cases.
  EXPECT_EQ(per_block, (std::vector<std::size_t>{20, 11, 5}));
}

TEST(PaperStudy, UnlabelledBlocksAndCaseListsGetTheirLevels) {
  // Its own file per process: CTest runs the tests of this file side by side.
  const std::string file =
      ::testing::TempDir() + "blocks-study-" + std::to_string(::getpid()) + ".json";
  std::ofstream(file) << R"({"kind": "study", "name": "blocks",
    "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
                 "bed": {"diameters": [0.006, 0.006]}, "rotation": {"rpm": 10, "duration": 1}},
    "design": [{"factors": {"rotation.rpm": [10, 20]}},
               {"cases": [{"label": "fast", "set": {"rotation.rpm": 30}},
                          {"label": "again", "set": {"rotation.rpm": 10}},
                          {"label": "C", "set": {"drum": "C", "rotation.rpm": 30}}]}]})";
  const Study study = load_study(file);
  ASSERT_EQ(study.blocks.size(), 2u);
  EXPECT_EQ(study.blocks[0].label, "block 1");
  EXPECT_EQ(study.blocks[1].label, "block 2");
  EXPECT_EQ(study.blocks[1].kind, DesignBlock::Kind::kCases);
  ASSERT_EQ(study.blocks[1].factors.size(), 2u);
  EXPECT_EQ(study.blocks[1].factors[0].second, (std::vector<nlohmann::json>{30, 10}));
  EXPECT_EQ(study.blocks[1].factors[1].second, (std::vector<nlohmann::json>{"C"}));
  // rpm 10 is one job in both blocks.
  EXPECT_EQ(study.jobs.size(), 4u);
  EXPECT_EQ(study.jobs[0].expanded.blocks, (std::vector<std::size_t>{0, 1}));
}

// jobs/paper.json is the reference study: cases 1-15 of its Table 2 and five rolling-friction
// cases, one run each, and three runs of each case a published finding rests on (1-4, 5 and 8,
// 13 and 14): 36 distinct jobs, the first replicate of each case in design order.
TEST(PaperStudy, ExpandsIntoTable2AndTheRollingFrictionBlock) {
  const Study study = load_study(kPaper);
  ASSERT_EQ(study.jobs.size(), 36u);
  std::set<std::string> ids;
  for (const auto& j : study.jobs) ids.insert(j.id());
  EXPECT_EQ(ids.size(), 36u);
  std::vector<const StudyJob*> first;  // replicate 1 of each case, in design order
  std::map<std::string, int> runs;
  for (const auto& j : study.jobs) {
    ++runs[j.expanded.case_labels.at(0)];
    if (j.expanded.replicates.at(0) == 0) first.push_back(&j);
  }
  ASSERT_EQ(first.size(), 20u);
  for (const char* c :
       {"case 1", "case 2", "case 3", "case 4", "case 5", "case 8", "case 13", "case 14"}) {
    EXPECT_EQ(runs[c], 3) << c;
  }
  EXPECT_EQ(runs["case 6"], 1);
  EXPECT_EQ(runs["case 15"], 1);
  const char* drums[] = {"ordinary", "A", "B", "C"};
  for (int k = 0; k < 8; ++k) {
    const auto& j = *first[k];
    EXPECT_EQ(j.expanded.case_labels.at(0), "case " + std::to_string(k + 1));
    EXPECT_EQ(factor(j, "drum"), drums[k % 4]);
    EXPECT_EQ(factor(j, "bed.dispersity"), k < 4 ? "mono" : "bi");
    EXPECT_EQ(j.job.rotation.rpm, 8.0);
    EXPECT_EQ(j.job.rotation.duration, 75.0);
    EXPECT_EQ(j.job.drum.paddles.size(), std::vector<std::size_t>({0, 2, 4, 8})[k % 4]);
  }
  const double speeds[] = {16, 24, 32, 40, 48, 60, 80};
  for (int k = 0; k < 7; ++k) {
    const auto& j = *first[8 + k];
    EXPECT_EQ(j.expanded.case_labels.at(0), "case " + std::to_string(9 + k));
    EXPECT_EQ(j.job.rotation.rpm, speeds[k]);
    EXPECT_EQ(j.job.drum.paddles.size(), 8u);
    EXPECT_EQ(j.job.bed.dispersity, Dispersity::kBi);
  }
  const double mu[] = {0, 0.001, 0.005, 0.01, 0.025};
  for (int k = 0; k < 5; ++k) {
    const auto& j = *first[15 + k];
    EXPECT_EQ(j.job.contact.rolling_friction, mu[k]);
    EXPECT_EQ(j.job.contact.rolling, k == 0 ? "none" : "cdt");
    EXPECT_EQ(j.job.rotation.rpm, 60.0);
    EXPECT_EQ(j.job.rotation.duration, 25.0);
  }
  // The full-size beds: 70 % fill, both species the same solid volume.
  EXPECT_EQ(first[0]->job.bed.counts[0], first[0]->job.bed.counts[1]);
  EXPECT_EQ(first[4]->job.bed.counts[1], 8 * first[4]->job.bed.counts[0] + 1);
  EXPECT_EQ(study.factors,
            std::vector<std::string>({"bed.dispersity", "drum", "rotation.rpm", "rotation.duration",
                                      "contact.rolling_friction"}));
}

TEST(PaperStudy, FactorPathsAreCheckedAgainstTheJobSchema) {
  EXPECT_TRUE(is_job_setting("rotation.rpm"));
  EXPECT_TRUE(is_job_setting("contact.rolling_friction"));
  EXPECT_TRUE(is_job_setting("drum"));
  EXPECT_TRUE(is_job_setting("drum.width"));
  EXPECT_FALSE(is_job_setting("rotation.rpmm"));
  EXPECT_FALSE(is_job_setting("bed..dispersity"));
  EXPECT_FALSE(is_job_setting("colour"));
}

// jobs/paper-full-mono.json is Table 2's cases 1-4 at full scale on their own, three replicates
// each: the very jobs of paper.json's cases 1-4 (same ids), so that block can be run alone.
TEST(PaperStudy, TheFullSizeMonoBlockStudyIsThePapersMonoJobs) {
  const Study paper = load_study(kPaper);
  const Study mono = load_study(std::string(DRUMIX_SOURCE_DIR) + "/jobs/paper-full-mono.json");
  ASSERT_EQ(mono.jobs.size(), 12u);
  std::set<std::string> paper_ids;
  for (const auto& j : paper.jobs) {
    if (factor(j, "bed.dispersity") == "mono") paper_ids.insert(j.id());
  }
  std::set<std::string> mono_ids;
  for (const auto& j : mono.jobs) mono_ids.insert(j.id());
  EXPECT_EQ(mono_ids, paper_ids);
}

}  // namespace
}  // namespace study
