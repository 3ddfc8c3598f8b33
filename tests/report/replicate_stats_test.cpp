// Replicate statistics against hand-worked numbers: Student t quantiles from tables, a mean's
// interval, and a % change's interval by the delta method with Welch's degrees of freedom.
#include "report/replicate_stats.h"

#include <gtest/gtest.h>

#include <cmath>

namespace report {
namespace {

TEST(ReplicateStats, StudentQuantilesMatchTheTables) {
  // t(0.975, df) from any statistics table, to the 3 decimals tables print.
  EXPECT_NEAR(t975(1), 12.706, 5e-4);
  EXPECT_NEAR(t975(2), 4.303, 5e-4);
  EXPECT_NEAR(t975(4), 2.776, 5e-4);
  EXPECT_NEAR(t975(10), 2.228, 5e-4);
  EXPECT_NEAR(t975(30), 2.042, 5e-4);
  EXPECT_NEAR(t975(1e7), 1.960, 5e-4);
  EXPECT_GT(t975(3.5), t975(4));  // non-integer df lies between its neighbours
  EXPECT_LT(t975(3.5), t975(3));
}

TEST(ReplicateStats, MeanIntervalOfThreeRuns) {
  // 0.9, 1.0, 1.1: mean 1, s = 0.1, half width t(0.975, 2) 0.1 / sqrt(3) = 0.24841.
  const Estimate e = estimate({0.9, 1.0, 1.1});
  EXPECT_EQ(e.n, 3u);
  EXPECT_NEAR(e.mean, 1.0, 1e-15);
  EXPECT_NEAR(e.sd, 0.1, 1e-15);
  ASSERT_TRUE(e.half_width);
  EXPECT_NEAR(*e.half_width, 4.302653 * 0.1 / std::sqrt(3.0), 1e-6);
  EXPECT_FALSE(estimate({0.5}).half_width) << "one run: no interval";
  EXPECT_EQ(estimate({}).n, 0u);
}

TEST(ReplicateStats, PercentChangeIntervalByDeltaMethodAndWelch) {
  // Reference runs 0.9, 1.0, 1.1 (m 1, s 0.1); level runs 1.1, 1.2, 1.3 (m 1.2, s 0.1):
  // change +20 %. Var = (100/1)^2 0.01/3 + (120/1)^2 0.01/3 = 33.333 + 48 = 81.333 (se 9.0185);
  // Welch df = 81.333^2 / (33.333^2/2 + 48^2/2) = 3.8740; t(0.975, 3.8740) = 2.8124 (between
  // t(3) = 3.182 and t(4) = 2.776; by integrating the t density numerically); half width
  // 2.8124 x 9.0185 = 25.364.
  const Change c = percent_change(estimate({1.1, 1.2, 1.3}), estimate({0.9, 1.0, 1.1}));
  EXPECT_NEAR(c.percent, 20.0, 1e-9);
  ASSERT_TRUE(c.half_width);
  EXPECT_NEAR(*c.half_width, t975(3.8740) * 9.0185, 0.01);
  EXPECT_NEAR(*c.half_width, 25.364, 0.002);
  EXPECT_FALSE(c.distinguishable());
  // Ten times less spread: the same change stands out of the noise.
  const Change sharp = percent_change(estimate({1.19, 1.2, 1.21}), estimate({0.99, 1.0, 1.01}));
  EXPECT_TRUE(sharp.distinguishable());
  EXPECT_FALSE(percent_change(estimate({1.2}), estimate({1.0, 1.1})).half_width);
}

TEST(ReplicateStats, OneNewRunIsPredictedWithTheRunsSpreadNotTheMeans) {
  // As above, but each case's variance is that of one new run, s² (1 + 1/3) = 4 s²/3: four times
  // the mean's, so the standard error doubles (18.037) with the same Welch df (3.8740, both
  // cases scaled alike); half width 2.8124 x 18.037 = 50.73.
  const Change c = single_run_change(estimate({1.1, 1.2, 1.3}), estimate({0.9, 1.0, 1.1}));
  EXPECT_NEAR(c.percent, 20.0, 1e-9);
  ASSERT_TRUE(c.half_width);
  EXPECT_NEAR(
      *c.half_width,
      2.0 * *percent_change(estimate({1.1, 1.2, 1.3}), estimate({0.9, 1.0, 1.1})).half_width, 1e-9);
  EXPECT_NEAR(*c.half_width, 50.73, 0.01);
  EXPECT_FALSE(single_run_change(estimate({1.2}), estimate({1.0, 1.1})).half_width);
}

}  // namespace
}  // namespace report
