#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/vec3.h"

namespace store {

// One moment of the bed, SI units. All arrays have one entry per bead, in the same order.
struct SnapshotFrame {
  double time = 0.0;                     // [s]
  std::vector<drumix::Vec3> positions;   // [m]
  std::vector<drumix::Vec3> velocities;  // [m/s]
  std::vector<double> radii;             // [m]
  std::vector<std::uint8_t> species;     // species index
  std::vector<std::uint32_t> ids;        // bead id, stable over the run
  // The walls at this moment, as a triangle mesh to look at (empty: none drawn): points [m],
  // triangles as indices into them, and for each triangle the index of the wall it belongs to.
  std::vector<drumix::Vec3> wall_points;
  std::vector<std::array<std::uint32_t, 3>> wall_triangles;
  std::vector<std::uint32_t> wall_parts;
};

// The particle snapshots of one job: <folder>/snapshots.h5 and <folder>/snapshots.xdmf, the XDMF 3
// temporal collection through which ParaView (XDMFReader or Xdmf3Reader*) opens the series; and,
// when the frames carry walls, <folder>/walls.xdmf, the walls' triangle mesh over the same times
// (a file of its own, so that a Glyph filter on the beads' file glyphs beads only).
//
// snapshots.h5 (format version kSnapshotFormatVersion, root attributes `format` =
// "drumix-snapshots" and `format_version`): one group per frame, /step_000000, /step_000001, ...
// with the attribute `time` [s] and the datasets
//   positions (N,3) f64 [m], velocities (N,3) f64 [m/s], radius (N) f64 [m],
//   species (N) i32, id (N) u32, connectivity (N) i32 = 0..N-1 (the Polyvertex cells);
// and, from format version 2, in a frame with walls:
//   wall_points (M,3) f64 [m], wall_triangles (K,3) i32, wall_part (K) i32.
//
// The HDF5 file is open only inside append(), so ParaView can read the series while the job runs
// (HDF5 1.10 locks an open file) and a job killed between frames leaves a closed, valid file. A
// frame is complete once its `time` attribute is written (last) and the file is closed; the XDMF
// file is then rewritten under a temporary name and renamed, and lists complete frames only.
//
// Failures throw drumix::Error naming the file.
class SnapshotSeries {
 public:
  // Starts a fresh series in `folder` (created if missing). An existing series there is
  // truncated: a job restarted from the beginning replays its run, so its old frames are stale.
  explicit SnapshotSeries(std::filesystem::path folder);

  // Continues the series of a job resumed from a checkpoint taken at `checkpoint_time` [s]: keeps
  // the complete frames with time <= checkpoint_time and drops the later ones and any incomplete
  // one, since the resumed run writes them again. Without a snapshots.h5 in `folder`, starts a
  // fresh series. A snapshots.h5 that cannot be read is an error (the caller may start afresh).
  static SnapshotSeries resume(std::filesystem::path folder, double checkpoint_time);

  // Writes the frame as the next group, closes the file, then rewrites snapshots.xdmf. Arrays of
  // unequal length, a time not after the previous frame's, or a closed series are
  // drumix::Error::Kind::kInternal errors.
  void append(const SnapshotFrame& frame);

  std::size_t frames() const { return times_.size(); }

  // Ends the series; append() afterwards is an error. The files are already complete.
  void close() { closed_ = true; }

  const std::filesystem::path& h5_path() const { return h5_path_; }
  const std::filesystem::path& xdmf_path() const { return xdmf_path_; }
  const std::filesystem::path& walls_xdmf_path() const { return walls_xdmf_path_; }

 private:
  struct ResumeTag {};
  SnapshotSeries(std::filesystem::path folder, ResumeTag);
  void write_xdmf() const;
  void write_walls_xdmf() const;

  std::filesystem::path folder_;
  std::filesystem::path h5_path_;
  std::filesystem::path xdmf_path_;
  std::filesystem::path walls_xdmf_path_;
  std::vector<double> times_;        // of the complete frames, in order
  std::vector<std::size_t> counts_;  // beads per complete frame
  struct WallCounts {
    std::size_t points = 0;
    std::size_t triangles = 0;
  };
  std::vector<WallCounts> wall_counts_;  // per complete frame
  bool closed_ = false;
};

// 2: frames may carry the walls' mesh. Version 1 files (no walls) are read too.
inline constexpr int kSnapshotFormatVersion = 2;

// Reads frame `frame` (0-based) of a snapshots.h5. Throws drumix::Error naming the file when it
// cannot be read, is not a drumix snapshot file, has a newer format version, or has no such frame.
SnapshotFrame read_snapshot(const std::filesystem::path& h5_file, std::size_t frame);

}  // namespace store
