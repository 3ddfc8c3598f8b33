#include "report/replicate_stats.h"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>

namespace report {

double t975(double df) {
  const boost::math::students_t distribution(df);
  return boost::math::quantile(distribution, 0.975);
}

Estimate estimate(const std::vector<double>& values) {
  Estimate e;
  e.n = values.size();
  if (e.n == 0) return e;
  for (const double v : values) e.mean += v / static_cast<double>(e.n);
  if (e.n < 2) return e;
  double squares = 0.0;
  for (const double v : values) squares += (v - e.mean) * (v - e.mean);
  e.sd = std::sqrt(squares / static_cast<double>(e.n - 1));
  e.half_width = t975(static_cast<double>(e.n - 1)) * e.sd / std::sqrt(static_cast<double>(e.n));
  return e;
}

namespace {

// The delta method's % change with Welch-Satterthwaite's degrees of freedom. Each case's variance
// is its mean's, s²/n, or with `single_run` that of one new run about the mean, s² (1 + 1/n).
Change delta_change(const Estimate& level, const Estimate& reference, bool single_run) {
  Change c;
  if (reference.mean == 0.0) return c;
  c.percent = 100.0 * (level.mean - reference.mean) / reference.mean;
  if (level.n < 2 || reference.n < 2) return c;
  const auto scale = [single_run](const Estimate& e) {
    const double n = static_cast<double>(e.n);
    return single_run ? 1.0 + 1.0 / n : 1.0 / n;
  };
  // d(change)/d(m_L) = 100 / m_R, d(change)/d(m_R) = -100 m_L / m_R^2.
  const double var_l = level.sd * level.sd * scale(level);
  const double var_r = reference.sd * reference.sd * scale(reference);
  const double a = 100.0 / reference.mean;
  const double b = 100.0 * level.mean / (reference.mean * reference.mean);
  const double term_l = a * a * var_l;
  const double term_r = b * b * var_r;
  const double variance = term_l + term_r;
  if (variance == 0.0) {
    c.half_width = 0.0;
    return c;
  }
  const double df = variance * variance /
                    (term_l * term_l / static_cast<double>(level.n - 1) +
                     term_r * term_r / static_cast<double>(reference.n - 1));
  c.half_width = t975(df) * std::sqrt(variance);
  return c;
}

}  // namespace

Change percent_change(const Estimate& level, const Estimate& reference) {
  return delta_change(level, reference, false);
}

Change single_run_change(const Estimate& level, const Estimate& reference) {
  return delta_change(level, reference, true);
}

}  // namespace report
