// Estimates from the rates this machine recorded: only jobs like the planned one count.
#include "study/rate_estimate.h"

#include <gtest/gtest.h>

namespace study {
namespace {

TEST(RateEstimate, OnlyJobsOfTheSameKindAndSizeCount) {
  const std::string c = drum_kind(0.28, 8, false);
  EXPECT_EQ(c, "280 mm, 8 paddles, mono");
  const std::vector<RecordedRate> recorded = {
      {c, 6500, 1.0e7},
      {c, 6400, 1.2e7},
      {c, 6600, 0.9e7},                        // like it
      {c, 30000, 5e6},                         // too large
      {drum_kind(0.28, 0, false), 6500, 2e7},  // another drum
      {drum_kind(0.28, 8, true), 6500, 3e7},   // another bed
  };
  const auto e = similar_rate(recorded, c, 6342);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->jobs, 3u);
  EXPECT_DOUBLE_EQ(e->median, 1.0e7);
  EXPECT_DOUBLE_EQ(e->low, 0.9e7);
  EXPECT_DOUBLE_EQ(e->high, 1.2e7);
  EXPECT_FALSE(similar_rate(recorded, drum_kind(0.14, 8, false), 6342)) << "none like it";
  // Two rates: their mean is the median.
  const auto two = similar_rate({{c, 100, 1.0}, {c, 100, 3.0}}, c, 100);
  ASSERT_TRUE(two);
  EXPECT_DOUBLE_EQ(two->median, 2.0);
}

}  // namespace
}  // namespace study
