#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

namespace report {

// The uncertainty of a case measured by replicate runs, and of a factor's effect between two
// cases: 95 % intervals from Student's t (two-sided).

// The mean of replicate values with the half width of its 95 % interval, t(0.975, n - 1) s / √n;
// no interval with one value.
struct Estimate {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (n - 1); 0 for one value
  std::optional<double> half_width;
};
Estimate estimate(const std::vector<double>& values);

// The % change of `level` against `reference`, 100 (m_L - m_R) / m_R, with its 95 % interval:
// the standard error by the delta method from both cases' standard errors (s / √n), the degrees
// of freedom by Welch-Satterthwaite. No interval unless both have two values or more, or when the
// reference mean is 0.
struct Change {
  double percent = 0.0;
  std::optional<double> half_width;
  // Whether the interval excludes 0: the effect stands out of the run-to-run noise.
  bool distinguishable() const { return half_width && std::abs(percent) > *half_width; }
};
Change percent_change(const Estimate& level, const Estimate& reference);

// The % change that one new run of `level` against one new run of `reference` would show, with
// the half width of its 95 % prediction interval: as percent_change, but each case's variance is
// that of a single run about our mean, s² (1 + 1/n), not of the mean. A published case that is one
// run is compared with this. No interval unless both have two values or more.
Change single_run_change(const Estimate& level, const Estimate& reference);

// Student's t quantile t(0.975, df) for df > 0 (df need not be whole: Welch's is not).
double t975(double df);

}  // namespace report
