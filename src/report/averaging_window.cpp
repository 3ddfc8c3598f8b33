#include "report/averaging_window.h"

#include <algorithm>
#include <cmath>

namespace report {

std::optional<double> mean_every(const std::vector<std::pair<double, double>>& series,
                                 double every) {
  if (series.empty() || !(every > 0.0)) return std::nullopt;
  const auto tolerance = [](double t) { return 1e-9 * std::max(1.0, std::abs(t)); };
  const double last = series.back().first;
  // The study schema keeps T >= 1 ms; a database written otherwise must not stall the report.
  if (last / every > 1e7) return std::nullopt;
  double sum = 0.0;
  std::size_t count = 0;
  std::size_t next = 0;  // the first sample after the multiple in hand
  for (std::size_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * every;
    if (t > last + tolerance(last)) break;
    while (next < series.size() && series[next].first <= t + tolerance(t)) ++next;
    if (next == 0) continue;
    sum += series[next - 1].second;
    ++count;
  }
  if (count == 0) return std::nullopt;
  return sum / static_cast<double>(count);
}

}  // namespace report
