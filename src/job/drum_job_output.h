#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <vector>

#include "geometry/surface_mesh.h"
#include "job/drum_run.h"
#include "store/snapshot_series.h"

namespace job {

// The mid cross-section of the bed as a picture: beads whose centres lie within one large-bead
// radius of y = width / 2, the drum and its internals in their pose at the engine's time.
void write_section_picture(const study::DrumJob& job, const dem::Engine& engine,
                           double rotation_time, const std::filesystem::path& png);

// Writes a drum job into a folder:
//   samples.csv       t,index,region,value        (long form, t in seconds of rotation)
//   snapshots.h5/.xdmf  the bed every snapshots.every seconds (store::SnapshotSeries), and
//   walls.xdmf          the drum's walls (mantle, end plates, shaft, paddles, STL parts) as they
//                       turn, a triangle mesh in each frame
//   sections/section_<t>.png   the mid cross-section at each snapshot, when pictures are on
// samples.csv is written under a temporary name and renamed by commit(), so an interrupted run
// never leaves a series that looks complete.
class DrumJobOutput : public DrumJobSink {
 public:
  // With `resume`, continues the files of a run stopped at that state: samples from its first new
  // sample time on and snapshot frames from its next snapshot on are dropped (written again).
  DrumJobOutput(const study::DrumJob& job, std::filesystem::path folder,
                const JobResumeState* resume = nullptr);

  void samples(double rotation_time, const std::vector<Sample>& samples) override;
  void snapshot(double rotation_time, const dem::Engine& engine) override;
  void settling_prolonged(const study::DrumJob& as_run, const std::string& remark) override;

  // Flushes and renames samples.csv into place; returns the files written.
  std::vector<std::filesystem::path> commit();

  const std::vector<Sample>& all_samples() const { return all_; }

 private:
  study::DrumJob job_;  // as it runs: the drawn walls turn when its drum does (settled_longer)
  std::filesystem::path folder_;
  std::ofstream csv_;
  std::optional<store::SnapshotSeries> series_;
  // The walls to draw in the snapshots: each wall's motion and its mesh at rest.
  std::vector<geometry::WallMotion> wall_motions_;
  std::vector<geometry::SurfaceMesh> wall_meshes_;
  std::vector<std::filesystem::path> pictures_;
  std::vector<Sample> all_;
};

}  // namespace job
