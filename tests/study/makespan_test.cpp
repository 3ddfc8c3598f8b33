// The planner's makespan model (issue 13): jobs on nodes of C cores, each started with the
// cores free then split among the jobs that can start with it, the running jobs sharing a
// node's cores once no job waits.
#include <gtest/gtest.h>

#include <string>

#include "study/makespan.h"
#include "study/study_spec.h"

namespace study {
namespace {

TEST(Makespan, ThreadEfficiencyFollowsTheTwoThreadMeasurement) {
  const ThreadModel model{0.8};
  EXPECT_DOUBLE_EQ(model.efficiency(1), 1.0);
  EXPECT_DOUBLE_EQ(model.efficiency(2), 0.8);
  EXPECT_NEAR(model.efficiency(3), 1.0 / 1.5, 1e-12);  // s = 0.25 per extra thread
}

TEST(Makespan, MoreJobsThanCoresRunOneThreadEach) {
  // Four 1-core-hour jobs on 2 cores: two rounds of 1 h.
  const Makespan m = projected_makespan({1, 1, 1, 1}, 2, 1, ThreadModel{0.8});
  EXPECT_DOUBLE_EQ(m.hours, 2.0);
  EXPECT_EQ(m.largest_job_threads, 1);
}

TEST(Makespan, ALoneJobTakesEveryCore) {
  const Makespan m = projected_makespan({1.0}, 2, 1, ThreadModel{0.8});
  EXPECT_EQ(m.largest_job_threads, 2);
  EXPECT_DOUBLE_EQ(m.hours, 1.0 / (2 * 0.8));
}

TEST(Makespan, TheTailGrowsOntoTheCoresOfEndedJobs) {
  // 3 h and 1 h on 2 cores: one thread each for 1 h, then the 2 h left of the first on both
  // cores at 2 x 0.8: 1 + 2 / 1.6 = 2.25 h (3 h if it kept its one thread).
  const Makespan m = projected_makespan({1, 3}, 2, 1, ThreadModel{0.8});
  EXPECT_DOUBLE_EQ(m.hours, 2.25);
  EXPECT_EQ(m.largest_job_threads, 2);
}

TEST(Makespan, EachNodeSharesItsOwnCores) {
  // Two 2-core nodes; largest first, each on the node with the most free cores: 4 h and 2 h on
  // node 1, 2 h and 1 h on node 2, one core each. At 1 h the 1 h job ends and node 2's 2 h job
  // grows onto both its cores (1 h left at 1.6: done at 1.625 h); node 1 is not touched. At 2 h
  // node 1's 2 h job ends and the 4 h job grows (2 h left at 1.6): the study ends at 3.25 h.
  const Makespan m = projected_makespan({4, 2, 2, 1}, 2, 2, ThreadModel{0.8});
  EXPECT_DOUBLE_EQ(m.hours, 2.0 + 2.0 / 1.6);
  EXPECT_EQ(m.largest_job_threads, 2);
}

TEST(Makespan, NodesShareTheJobsLargestFirst) {
  // 3 h, 2 h, 1 h on two 1-core nodes: 3 h on one, 2 h + 1 h on the other.
  const Makespan m = projected_makespan({1, 3, 2}, 1, 2, ThreadModel{0.8});
  EXPECT_DOUBLE_EQ(m.hours, 3.0);
}

// The target: the full-scale study on one 64-core node within an hour, with the
// measured inputs (per-core rate and two-thread efficiency).
TEST(Makespan, ThePaperStudyOnOne64CoreNodeTakesAtMostAnHour) {
  const Study s = load_study(std::string(DRUMIX_SOURCE_DIR) + "/jobs/paper.json");
  std::vector<double> costs;
  double largest = 0.0;
  for (const auto& j : s.jobs) {
    costs.push_back(j.estimated_core_hours);
    largest = std::max(largest, j.estimated_core_hours);
  }
  const Makespan one_thread = projected_makespan(costs, 64, 1, ThreadModel{1.0});
  const Makespan m = projected_makespan(costs, 64, 1, ThreadModel{kMeasuredTwoThreadEfficiency});
  EXPECT_GT(m.largest_job_threads, 1);
  EXPECT_LT(m.hours, largest);  // faster than its longest job on one core
  EXPECT_LE(m.hours, 1.0) << "largest job " << largest << " core-hours on " << m.largest_job_threads
                          << " threads";
  EXPECT_LE(one_thread.hours, m.hours);  // perfect scaling bounds the model from below
}

}  // namespace
TEST(ThreadsForBeads, TheModelPassesThroughItsTwoMeasuredSpeedUps) {
  EXPECT_NEAR(2.0 * thread_model_for_beads(1400).efficiency(2), 0.94, 1e-12);
  EXPECT_NEAR(2.0 * thread_model_for_beads(29000).efficiency(2), 1.75, 1e-12);
  // Larger beds gain more, never past the large-bed limit 2 / (1 + a) = 1.83.
  EXPECT_GT(thread_model_for_beads(100000).efficiency(2),
            thread_model_for_beads(29000).efficiency(2));
  EXPECT_LT(2.0 * thread_model_for_beads(1e9).efficiency(2), 1.84);
}

TEST(ThreadsForBeads, SmallJobsRunOnOneThreadAndTheStudysBedsOnEveryCore) {
  EXPECT_EQ(default_thread_count(1400, 2), 1) << "the demo job: 2 threads are slower";
  EXPECT_EQ(default_thread_count(6652, 2), 2) << "the full-size mono bed: 1.53x";
  EXPECT_EQ(default_thread_count(29000, 2), 2);
  EXPECT_EQ(default_thread_count(29000, 1), 1);
  // On 16 cores a 29 000-bead bed stops where a thread adds less than 10 %.
  const int threads = default_thread_count(29000, 16);
  EXPECT_GT(threads, 2);
  EXPECT_LT(threads, 16);
}

}  // namespace study
