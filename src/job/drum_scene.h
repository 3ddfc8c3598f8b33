#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "dem/drum.h"
#include "dem/engine.h"
#include "dem/scene.h"
#include "job/bed_filler.h"
#include "study/drum_job.h"

namespace job {

// The drum of a job as the engine sees it: its radius, width, internals and spin (rotation from
// the end of settling, with the job's ramp).
dem::DrumShape drum_shape(const study::DrumJob& job);

// The names the scene gives the job's two species: "large" and "small" for a bi-disperse bed,
// "first" and "second" for a mono-disperse one.
std::array<std::string, 2> species_names(const study::DrumJob& job);

// The drum's walls at rest, the splitter excepted: "drum" (mantle and end disks), "paddles" (the
// shaft and paddles) when there are any, then one wall per STL file in the drum file's order.
std::vector<dem::Wall> drum_job_walls(const study::DrumJob& job);

// The drum's internals (shaft, paddles, STL files), at rest: every wall but the mantle, the end
// disks and the splitter.
std::vector<dem::Wall> drum_internals(const study::DrumJob& job);

// The engine's scene of a drum job at the start of filling, with the first wave of its bed from
// the job's filler (protocol.fill: poured or lattice): species 0 on the −x side of the splitter (or
// below y = width/2 for the axial one, or first without splitter), species 1 on the other; the
// drum with its internals (paddles or STL files) and the splitter, removed at the end of the fill.
// No bead overlaps anything. Later waves come from the filler (run_drum_job inserts them).
dem::Scene build_drum_scene(const study::DrumJob& job);

// The scene and the filler that inserts the later waves.
struct DrumSetup {
  dem::Scene scene;
  std::unique_ptr<BedFiller> filler;
};
DrumSetup prepare_drum(const study::DrumJob& job);

}  // namespace job
