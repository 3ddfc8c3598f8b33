#pragma once

#include <string>
#include <vector>

#include "dem/engine.h"
#include "mixing/particle_bed.h"
#include "mixing/region.h"
#include "study/drum_job.h"

namespace job {

// One measured value of a job's time series, in long form as the results database keeps it.
struct Sample {
  double t = 0.0;      // [s] of rotation
  std::string index;   // "nn", "nn_normalised", "lacey_5x5x5", "kinetic_energy", ...
  std::string region;  // "all", "near_wall", "middle"
  double value = 0.0;
};

// The flow regime's code in the "flow_regime" samples (the order of mixing::FlowRegime):
// 0 slipping, 1 slumping, 2 rolling, 3 cascading, 4 cataracting, 5 centrifuging.
inline constexpr const char* kFlowRegimeCodes =
    "0 slipping, 1 slumping, 2 rolling, 3 cascading, 4 cataracting, 5 centrifuging";

// The engine's beads as the mixing indices see them, in the engine's internal order.
mixing::ParticleBed bed_of(const dem::Particles& particles);

// Measures a drum job's bed: every index the job asks for, over the whole bed and its regions.
class BedSampler {
 public:
  explicit BedSampler(const study::DrumJob& job);

  // The samples of the bed now, stamped with `rotation_time`:
  //   nn, nn_normalised           per region (all, near_wall, middle); k as the sampling asks,
  //                               scaled with the count ratio for bi-disperse beds (the study)
  //   lacey_<grid>                per grid and region, volume concentration; a grid or region
  //                               without usable cells gives no sample rather than a made-up one
  //   kinetic_energy              [J] translational + rotational, region all
  //   repose_angle                [deg] dynamic angle of repose as the field measures it
  //                               (mixing::conventional_repose_angle: highest centres in bead-wide
  //                               bins across the central 60 % of the mid slab), when the bed has
  //                               a surface
  //   repose_angle_robust         [deg] the outlier-resistant surface fit
  //                               (mixing::fit_free_surface), when valid
  //   corotation                  near_wall: share of the beads within near_wall of the shell
  //                               whose tangential speed is within 20 % of the wall speed
  //   corotation_angular          near_wall: share whose angular velocity is within 10 % of omega
  //   flow_regime                 code as kFlowRegimeCodes, from the Froude number and the above
  //                               (not at rotation time 0)
  //   froude                      omega^2 R / g at the drum's current speed
  //   fill_fraction, fill_solid_fraction, fill_surface_height [m], fill_bulk_packing
  //                               at rotation time 0 only: the fill the bed got (measure_fill)
  //   fill_max_overlap            at rotation time 0 only: the largest bead-bead overlap over the
  //                               smaller bead's radius (largest_overlap)
  std::vector<Sample> sample(double rotation_time, const dem::Engine& engine) const;

  const std::vector<mixing::Region>& regions() const { return regions_; }

 private:
  const study::DrumJob& job_;
  std::vector<dem::Wall> internals_;
  std::vector<mixing::Region> regions_;
};

}  // namespace job
