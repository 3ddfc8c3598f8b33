// The one core-sharing policy of drumix run's launchers and of plan --cores.
#include "study/core_sharing.h"

#include <gtest/gtest.h>

#include <vector>

namespace study {
namespace {

TEST(CoreSharing, AStartingJobGetsTheFreeCoresSplitAmongThoseStartingWithIt) {
  EXPECT_EQ(threads_for_starting_job(8, 1), 8) << "alone: every free core";
  EXPECT_EQ(threads_for_starting_job(8, 3), 3) << "8 among 3: the first, the largest, gets 3";
  EXPECT_EQ(threads_for_starting_job(2, 5), 1) << "more jobs than cores: one each";
  EXPECT_EQ(threads_for_starting_job(0, 1), 1) << "never none";
  EXPECT_EQ(threads_for_starting_job(4, 0), 4) << "none counted: it starts alone";
}

TEST(CoreSharing, RunningJobsShareEveryCoreTheMostWorkLeftGettingTheRemainder) {
  // 7 cores among 3 jobs: 2 each, and the one with the most work left the seventh.
  const std::vector<int> threads = shared_threads(7, {{1.0, 1}, {5.0, 1}, {2.0, 4}});
  EXPECT_EQ(threads, (std::vector<int>{2, 3, 2}));
}

TEST(CoreSharing, OfJobsWithAsMuchLeftTheOneOnMoreThreadsKeepsThem) {
  // 3 cores, 2 jobs with equal work left: the one on 2 threads keeps 2, the other gets 1, not a
  // swap for nothing.
  EXPECT_EQ(shared_threads(3, {{1.0, 1}, {1.0, 2}}), (std::vector<int>{1, 2}));
  EXPECT_EQ(shared_threads(3, {{1.0, 2}, {1.0, 1}}), (std::vector<int>{2, 1}));
}

TEST(CoreSharing, AsManyJobsAsCoresOrMoreKeepWhatTheyHave) {
  EXPECT_EQ(shared_threads(2, {{1.0, 1}, {9.0, 1}}), (std::vector<int>{1, 1}));
  EXPECT_EQ(shared_threads(2, {{1.0, 1}, {9.0, 1}, {3.0, 1}}), (std::vector<int>{1, 1, 1}));
  EXPECT_TRUE(shared_threads(4, {}).empty());
}

TEST(CoreSharing, TheSharesNeverExceedTheCores) {
  for (int cores = 1; cores <= 9; ++cores) {
    for (std::size_t jobs = 1; jobs <= 5; ++jobs) {
      std::vector<RunningJob> running(jobs, RunningJob{1.0, 1});
      for (std::size_t k = 0; k < jobs; ++k) running[k].work_left = static_cast<double>(k);
      int total = 0;
      for (const int t : shared_threads(cores, running)) total += t;
      EXPECT_EQ(total, std::max(cores, static_cast<int>(jobs))) << cores << " cores, " << jobs;
    }
  }
}

}  // namespace
}  // namespace study
