#pragma once

#include "dem/engine.h"

namespace job {

// The largest overlap between two beads of the engine's state, as a fraction of the smaller
// bead's radius (0 when no two touch). Every pair in contact is listed by the engine, so this is
// exact, not sampled.
double largest_overlap(const dem::Engine& engine);

}  // namespace job
