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
  //   repose_angle                [deg] of the free surface in the mid cross-section, when there
  //                               is one
  //   wall_corotation             share of the beads within near_wall of the wall turning with it
  //   flow_regime                 code as kFlowRegimeCodes, from the Froude number and the above
  //   froude                      omega^2 R / g at the drum's current speed
  std::vector<Sample> sample(double rotation_time, const dem::Engine& engine) const;

  const std::vector<mixing::Region>& regions() const { return regions_; }

 private:
  const study::DrumJob& job_;
  std::vector<mixing::Region> regions_;
};

}  // namespace job
