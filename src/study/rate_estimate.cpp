#include "study/rate_estimate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace study {

std::string drum_kind(double diameter, std::size_t paddles, bool bidisperse) {
  return fmt::format("{:g} mm, {} paddles, {}", std::round(diameter * 1e4) / 10.0, paddles,
                     bidisperse ? "bi" : "mono");
}

std::optional<RateEstimate> similar_rate(const std::vector<RecordedRate>& recorded,
                                         const std::string& kind, double beads) {
  // Within a factor of 1.5 in beads: the rate per particle-step hardly moves over that span
  // (the neighbour lists and contacts per bead are the bed's, not its size's).
  constexpr double kBeadRatio = 1.5;
  std::vector<double> rates;
  for (const auto& r : recorded) {
    if (r.kind != kind || r.particle_steps_per_second <= 0.0 || r.beads <= 0.0) continue;
    const double ratio = r.beads / beads;
    if (ratio > kBeadRatio || ratio < 1.0 / kBeadRatio) continue;
    rates.push_back(r.particle_steps_per_second);
  }
  if (rates.empty()) return std::nullopt;
  std::sort(rates.begin(), rates.end());
  RateEstimate e;
  e.jobs = rates.size();
  const std::size_t n = rates.size();
  e.median = n % 2 ? rates[n / 2] : 0.5 * (rates[n / 2 - 1] + rates[n / 2]);
  e.low = rates.front();
  e.high = rates.back();
  return e;
}

}  // namespace study
