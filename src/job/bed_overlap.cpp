#include "job/bed_overlap.h"

#include <algorithm>

namespace job {

double largest_overlap(const dem::Engine& engine) {
  const auto& p = engine.particles();
  double worst = 0.0;
  for (const auto& [a, b] : engine.contacts()) {
    const std::size_t i = engine.index_of(a);
    const std::size_t j = engine.index_of(b);
    const double gap = (p.position[i] - p.position[j]).norm();
    const double overlap = p.radius[i] + p.radius[j] - gap;
    worst = std::max(worst, overlap / std::min(p.radius[i], p.radius[j]));
  }
  return worst;
}

}  // namespace job
