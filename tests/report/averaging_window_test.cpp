// The mean index at multiples of report.average_every: hit samples, the sample before a multiple
// the sampling misses, and sample times that are sums of rounded steps.
#include "report/averaging_window.h"

#include <gtest/gtest.h>

namespace report {
namespace {

TEST(AveragingWindow, MeanOfTheSamplesAtTheMultiples) {
  // Samples every 0.5 s; every 1 s takes t = 0, 1, 2: (0 + 0 + 0) / 3, where all five give 0.4.
  const std::vector<std::pair<double, double>> series = {
      {0.0, 0.0}, {0.5, 1.0}, {1.0, 0.0}, {1.5, 1.0}, {2.0, 0.0}};
  EXPECT_EQ(mean_every(series, 1.0), 0.0);
  EXPECT_NEAR(*mean_every(series, 0.5), 0.4, 1e-15);
  // Beyond the last sample no multiple counts: every 1.5 s takes t = 0 and 1.5.
  EXPECT_EQ(mean_every(series, 1.5), 0.5);
  EXPECT_FALSE(mean_every({}, 1.0));
}

TEST(AveragingWindow, AMultipleTheSamplingMissesTakesTheSampleBeforeIt) {
  // Sampled every 2 s to 16 s (value = t), averaged every 5 s: t = 0, 5, 10, 15 take the
  // samples at 0, 4, 10, 14.
  std::vector<std::pair<double, double>> series;
  for (int k = 0; k <= 8; ++k) series.emplace_back(2.0 * k, 2.0 * k);
  EXPECT_EQ(mean_every(series, 5.0), (0.0 + 4.0 + 10.0 + 14.0) / 4.0);
  // A series that starts late leaves out the multiples before its first sample.
  EXPECT_EQ(mean_every({{1.0, 3.0}, {2.0, 5.0}}, 1.0), 4.0);
}

TEST(AveragingWindow, SumsOfRoundedStepsHitTheirMultiples) {
  // t accumulated in steps of 0.1 (0.30000000000000004, ...) still hits the multiples of 0.3.
  std::vector<std::pair<double, double>> series;
  double t = 0.0;
  for (int k = 0; k <= 9; ++k) {
    series.emplace_back(t, k % 3 == 0 ? 1.0 : 0.0);
    t += 0.1;
  }
  EXPECT_EQ(mean_every(series, 0.3), 1.0);
}

}  // namespace
}  // namespace report
