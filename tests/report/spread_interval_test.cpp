// The spread of level means with its 95 % interval by a parametric bootstrap, against cases whose
// answer is known: equal means (the interval of |Δ| / m for two normal means), well separated
// means, the scaling with the standard error, and a fixed seed.
#include "report/spread_interval.h"

#include <gtest/gtest.h>

#include <cmath>

namespace report {
namespace {

Estimate level(double mean, double sd, std::size_t n) {
  Estimate e;
  e.n = n;
  e.mean = mean;
  e.sd = sd;
  return e;
}

TEST(SpreadInterval, EqualMeansGiveAnIntervalFromNearZeroThatScalesWithTheError) {
  const Spread narrow = spread_of_means({level(1.0, 0.01, 3), level(1.0, 0.01, 3)});
  EXPECT_EQ(narrow.value, 0.0);
  ASSERT_TRUE(narrow.low && narrow.high);
  EXPECT_GE(*narrow.low, 0.0);
  EXPECT_LT(*narrow.low, 0.02 * *narrow.high) << "the lower end is 0-ish";
  // Twice the standard error: the same draws, so about twice the interval (the drawn mean of
  // the means in the denominator moves a little too).
  const Spread wide = spread_of_means({level(1.0, 0.02, 3), level(1.0, 0.02, 3)});
  EXPECT_NEAR(*wide.high / *narrow.high, 2.0, 0.02);
  EXPECT_NEAR(*wide.low / *narrow.low, 2.0, 0.05);
}

TEST(SpreadInterval, ManyRunsMatchTheNormalAnswer) {
  // n = 1000: each mean is normal with se = s / √n; for two equal means the spread is
  // se |Z1 - Z2| / m, and |Z1 - Z2| / √2 is half-normal: its 2.5 and 97.5 percentiles are
  // z(0.5125) = 0.031337 and z(0.9875) = 2.241403, so the interval is √2 se (0.0443, 3.1698).
  const double sd = 0.1;
  const double se = sd / std::sqrt(1000.0);
  const Spread s = spread_of_means({level(1.0, sd, 1000), level(1.0, sd, 1000)});
  EXPECT_NEAR(*s.high, std::sqrt(2.0) * 2.241403 * se, 0.05 * std::sqrt(2.0) * 2.241403 * se);
  EXPECT_NEAR(*s.low, std::sqrt(2.0) * 0.031337 * se, 0.25 * std::sqrt(2.0) * 0.031337 * se);
}

TEST(SpreadInterval, SeparatedMeansGiveATightIntervalAroundTheSpread) {
  // Means 1.0, 1.1 and 1.05: spread 0.1 / 1.05 = 0.095238; a standard error of 1e-4 moves it
  // by about 2e-4.
  const Spread s =
      spread_of_means({level(1.0, 1.7e-4, 3), level(1.1, 1.7e-4, 3), level(1.05, 1.7e-4, 3)});
  EXPECT_NEAR(s.value, 0.1 / 1.05, 1e-12);
  EXPECT_LT(*s.low, s.value);
  EXPECT_GT(*s.high, s.value);
  EXPECT_NEAR(*s.low, s.value, 1e-3);
  EXPECT_NEAR(*s.high, s.value, 1e-3);
}

TEST(SpreadInterval, FixedSeedRepeatsExactlyAndOneRunHasNoInterval) {
  const std::vector<Estimate> levels = {level(0.5, 0.02, 3), level(0.52, 0.01, 4),
                                        level(0.49, 0.03, 3)};
  const Spread a = spread_of_means(levels);
  const Spread b = spread_of_means(levels);
  EXPECT_EQ(*a.low, *b.low);
  EXPECT_EQ(*a.high, *b.high);
  const Spread other = spread_of_means(levels, kSpreadDraws, kSpreadSeed + 1);
  EXPECT_NE(*other.high, *a.high);
  EXPECT_NEAR(*other.high, *a.high, 0.05 * *a.high) << "10 000 draws: the seed barely matters";
  const Spread one = spread_of_means({level(0.5, 0.0, 1), level(0.52, 0.01, 3)});
  EXPECT_NEAR(one.value, 0.02 / 0.51, 1e-12);
  EXPECT_FALSE(one.low);
  EXPECT_FALSE(spread_of_means({level(0.5, 0.01, 3)}).high) << "one level: no spread";
}

}  // namespace
}  // namespace report
