#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "report/replicate_stats.h"

namespace report {

// The spread of a factor's level means, (max - min) / mean of the means (a fraction), with a
// 95 % interval by a parametric bootstrap: each draw takes every level's mean from its Student-t
// sampling distribution, m + t(n - 1) s / √n, computes the spread of the drawn means, and the
// interval is the 2.5 and 97.5 percentiles of the spread over the draws. The draws come from a
// fixed seed, so the same levels always give the same interval. No interval unless every level
// has two runs or more. docs/replicates.md describes the method and its reading.
struct Spread {
  double value = 0.0;
  std::optional<double> low;
  std::optional<double> high;
};

inline constexpr std::size_t kSpreadDraws = 10000;
inline constexpr std::uint64_t kSpreadSeed = 20240514;

Spread spread_of_means(const std::vector<Estimate>& levels, std::size_t draws = kSpreadDraws,
                       std::uint64_t seed = kSpreadSeed);

}  // namespace report
