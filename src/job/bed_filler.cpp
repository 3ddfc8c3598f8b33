#include "job/bed_filler.h"

#include "job/lattice_filler.h"
#include "job/poured_filler.h"

namespace job {

std::unique_ptr<BedFiller> make_bed_filler(const study::DrumJob& job,
                                           const std::vector<dem::Wall>& walls) {
  if (job.protocol.fill == study::FillMethod::kLattice) {
    return std::make_unique<LatticeFiller>(job, walls);
  }
  return std::make_unique<PouredFiller>(job, walls);
}

}  // namespace job
