#include "report/spread_interval.h"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>

#include "core/random.h"

namespace report {

namespace {

double spread(const std::vector<double>& means) {
  double sum = 0.0;
  for (const double m : means) sum += m;
  const double mean = sum / static_cast<double>(means.size());
  const auto [lo, hi] = std::minmax_element(means.begin(), means.end());
  return mean != 0.0 ? (*hi - *lo) / mean : 0.0;
}

// The p-quantile of sorted values, interpolating between neighbours (Hyndman and Fan's type 7,
// the default of R and NumPy).
double quantile(const std::vector<double>& sorted, double p) {
  const double at = p * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (at - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

}  // namespace

Spread spread_of_means(const std::vector<Estimate>& levels, std::size_t draws, std::uint64_t seed) {
  Spread out;
  if (levels.size() < 2) return out;
  std::vector<double> means;
  for (const auto& level : levels) means.push_back(level.mean);
  out.value = spread(means);
  for (const auto& level : levels) {
    if (level.n < 2) return out;
  }
  if (draws == 0) return out;
  // Student t by inversion of its distribution function: the draws depend on the generator
  // alone (xoshiro256**, core/random.h), not on a standard library's distribution classes, whose
  // algorithms differ between implementations.
  std::vector<boost::math::students_t> distributions;
  std::vector<double> standard_errors;
  for (const auto& level : levels) {
    distributions.emplace_back(static_cast<double>(level.n - 1));
    standard_errors.push_back(level.sd / std::sqrt(static_cast<double>(level.n)));
  }
  drumix::Random random(seed);
  std::vector<double> spreads;
  spreads.reserve(draws);
  std::vector<double> drawn(levels.size());
  for (std::size_t d = 0; d < draws; ++d) {
    for (std::size_t k = 0; k < levels.size(); ++k) {
      // In (0, 1): the midpoint of one of 2^53 equal cells, never 0 or 1 (infinite quantiles).
      const double u = (static_cast<double>(random.next() >> 11) + 0.5) * 0x1.0p-53;
      const double t = standard_errors[k] > 0.0 ? boost::math::quantile(distributions[k], u) : 0.0;
      drawn[k] = means[k] + standard_errors[k] * t;
    }
    spreads.push_back(spread(drawn));
  }
  std::sort(spreads.begin(), spreads.end());
  out.low = quantile(spreads, 0.025);
  out.high = quantile(spreads, 0.975);
  return out;
}

}  // namespace report
