#pragma once

#include <optional>
#include <vector>

#include "dem/particles.h"
#include "dem/scene.h"
#include "study/drum_job.h"

namespace job {

// The fill a settled bed actually got (docs/fill.md), measured on a grid of points a third of the
// small bead's diameter apart:
// - interior_solid_fraction: the share of the points inside beads, over the bed's interior: two
//   large diameters from the mantle and the end walls, one from every internal (shaft, paddle),
//   and two below the free surface (the lowest of the bed's median top and the top beads of the
//   point's column and the two beside it, columns one large diameter wide);
// - the free surface, column by column across the drum (columns a grid step wide, averaged over
//   the width two large diameters from the end walls), as a Gibbs dividing surface: the height
//   at which a bed of the interior's solid fraction up to a sharp top would hold the solid the
//   column holds above a base four large diameters below its top bead;
// - surface_height [m]: that surface's mean height over the central 60 % of the surface chord;
// - bulk_volume [m3]: the drum's free volume below that surface (shaft and paddles excluded),
//   less the voids inside the bed: the union of the empty balls of the small beads' radius whose
//   centres lie at least a large diameter below their column's top bead (holes that could take a
//   small bead: the space beneath beads resting on a paddle), which the interior leaves out too;
// - fill_fraction: bulk_volume over the drum's free volume, and bulk_packing: the beads' solid
//   volume over bulk_volume.
struct FillMeasurement {
  double interior_solid_fraction = 0.0;
  double surface_height = 0.0;
  double bulk_volume = 0.0;
  double fill_fraction = 0.0;
  double bulk_packing = 0.0;
};

// nullopt when the bed is too small for an interior (no point two large diameters inside it).
// `internals` are the walls other than the drum's mantle and end disks (shaft, paddles, STL
// internals), at rest.
std::optional<FillMeasurement> measure_fill(const study::DrumJob& job,
                                            const dem::Particles& particles,
                                            const std::vector<dem::Wall>& internals);

}  // namespace job
