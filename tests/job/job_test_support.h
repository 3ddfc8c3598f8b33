#pragma once

// Shared pieces of the drum-job tests: inline jobs, an in-memory sink, and independent geometry
// of the drum's walls (written here from the job's numbers, not taken from the engine, so that a
// wrong wall in the code under test shows up as an overlap).

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/vec3.h"
#include "dem/engine.h"
#include "dem/scene.h"
#include "job/drum_run.h"
#include "study/drum_job.h"

namespace jobtest {

using drumix::Vec3;
using nlohmann::json;

constexpr double kPi = std::numbers::pi;

// Inline jobs are resolved as if read from this (non-existent) file: named drums and materials
// are then found in the source tree's jobs/ (DRUMIX_LIBRARY_PATH, which CTest sets for every
// test), and messages name it.
inline std::string inline_path() {
  return std::string(DRUMIX_SOURCE_DIR) + "/tests/job/inline.json";
}

inline study::DrumJob resolve(const json& j) {
  return study::resolve_drum_job(study::JsonDocument{inline_path(), j}, j);
}

// A tiny job: a 100 x 30 mm ordinary drum with 60 + 60 beads of 6 mm (one wave), short fill and
// settle, 0.5 s at 16 rpm; samples every 0.125 s and snapshots every 0.25 s. ~0.4 s of stepping
// (~10 s under AddressSanitizer).
inline json tiny_drum_job() {
  return {{"kind", "drum"},
          {"name", "tiny"},
          {"drum", {{"diameter", 0.1}, {"width", 0.03}}},
          {"bed", {{"diameters", {0.006, 0.006}}, {"counts", {60, 60}}}},
          {"protocol", {{"fill_time", 0.3}, {"settle_time", 0.3}}},
          {"rotation", {{"rpm", 16}, {"duration", 0.5}}},
          {"sampling", {{"every", 0.125}, {"lacey_grids", {{{"cartesian", {3, 2, 3}}}}}}},
          {"snapshots", {{"every", 0.25}, {"pictures", true}}}};
}

// A folder of its own under the system's temporary folder, emptied first.
inline std::filesystem::path fresh_folder(const std::string& name) {
  const auto folder = std::filesystem::temp_directory_path() /
                      ("drumix-job-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

inline double sphere_volume(double d) { return kPi / 6.0 * d * d * d; }

// The bed at one snapshot, by particle id order as the engine holds it.
struct Frame {
  double rotation_time = 0.0;
  double engine_time = 0.0;
  std::vector<std::uint32_t> ids;
  std::vector<std::uint8_t> species;
  std::vector<Vec3> positions;
  std::vector<Vec3> velocities;
  std::vector<double> radii;
  double total_mass = 0.0;
};

inline Frame frame_of(double rotation_time, const dem::Engine& engine) {
  const dem::Particles& p = engine.particles();
  Frame f;
  f.rotation_time = rotation_time;
  f.engine_time = engine.time();
  f.ids = p.id;
  f.species = p.species;
  f.positions = p.position;
  f.velocities = p.velocity;
  f.radii = p.radius;
  for (double m : p.mass) f.total_mass += m;
  return f;
}

// Keeps everything in memory; stops when `stop_after_samples` sample batches have come in.
class MemorySink : public job::DrumJobSink {
 public:
  void samples(double, const std::vector<job::Sample>& s) override {
    all.insert(all.end(), s.begin(), s.end());
    ++batches;
  }
  void snapshot(double rotation_time, const dem::Engine& engine) override {
    frames.push_back(frame_of(rotation_time, engine));
  }
  bool stop_requested() override {
    ++polls;
    return stop_after_samples >= 0 && batches >= stop_after_samples;
  }

  // The values of one index and region in time order, as (t, value).
  std::vector<std::pair<double, double>> series(const std::string& index,
                                                const std::string& region = "all") const {
    std::vector<std::pair<double, double>> out;
    for (const auto& s : all) {
      if (s.index == index && s.region == region) out.emplace_back(s.t, s.value);
    }
    return out;
  }

  std::vector<job::Sample> all;
  std::vector<Frame> frames;
  int batches = 0;
  int polls = 0;
  int stop_after_samples = -1;  // < 0: never stop
};

// Distance from p to an oriented box's surface, negative inside (depth of the deepest face).
inline double box_signed_distance(const geometry::OrientedBox& box, const Vec3& p) {
  const Vec3 local = box.axes.transpose() * (p - box.center);
  const Vec3 q = local.cwiseAbs() - box.half_extents;
  const Vec3 outside = q.cwiseMax(0.0);
  return outside.norm() + std::min(q.maxCoeff(), 0.0);
}

// The largest overlap of bead `i` with the drum of `job` in its rest pose (mantle, end disks,
// shaft, paddles), from the job's own numbers, and with every box of `extra_boxes` (the
// splitter), as a length [m]; <= 0 when clear.
inline double wall_overlap(const study::DrumJob& job, const Vec3& x, double r,
                           const std::vector<geometry::OrientedBox>& extra_boxes = {}) {
  const double R = job.drum.radius();
  const double W = job.drum.width;
  const double rho = std::hypot(x.x(), x.z());
  double worst = rho + r - R;              // mantle
  worst = std::max(worst, r - x.y());      // end disk y = 0
  worst = std::max(worst, x.y() + r - W);  // end disk y = W
  if (job.drum.shaft_radius > 0.0) worst = std::max(worst, job.drum.shaft_radius + r - rho);
  for (const auto& p : job.drum.paddles) {
    // A radial plate from the axis (it is sunk into the shaft) to shaft + length, through the
    // whole width: checking from the axis outwards is at least as strict as from its root.
    const double a = p.angle_deg * kPi / 180.0;
    const Vec3 radial(std::cos(a), 0.0, std::sin(a));
    geometry::OrientedBox box;
    const double tip = job.drum.shaft_radius + p.length;
    box.center = 0.5 * tip * radial + Vec3(0.0, 0.5 * W, 0.0);
    box.half_extents = Vec3(0.5 * tip, 0.5 * W, 0.5 * p.thickness);
    box.axes.col(0) = radial;
    box.axes.col(1) = Vec3::UnitY();
    box.axes.col(2) = radial.cross(Vec3::UnitY());
    worst = std::max(worst, r - box_signed_distance(box, x));
  }
  for (const auto& box : extra_boxes) worst = std::max(worst, r - box_signed_distance(box, x));
  return worst;
}

// The splitter's boxes of a scene (the wall named "splitter").
inline std::vector<geometry::OrientedBox> splitter_boxes(const dem::Scene& scene) {
  std::vector<geometry::OrientedBox> out;
  for (const auto& wall : scene.walls) {
    if (wall.name != "splitter") continue;
    for (const auto& e : wall.elements) {
      if (const auto* box = std::get_if<geometry::OrientedBox>(&e)) out.push_back(*box);
    }
  }
  return out;
}

// The largest bead-bead overlap as a fraction of the smaller radius, over all pairs (a cell
// hash of the centres; pairs farther apart than the two largest radii cannot touch).
inline double largest_pair_overlap(const std::vector<Vec3>& x, const std::vector<double>& r) {
  double rmax = 0.0;
  for (double v : r) rmax = std::max(rmax, v);
  const double cell = 2.0 * rmax;
  std::map<std::array<long, 3>, std::vector<std::size_t>> cells;
  const auto key = [&](const Vec3& p) {
    return std::array<long, 3>{std::lround(std::floor(p.x() / cell)),
                               std::lround(std::floor(p.y() / cell)),
                               std::lround(std::floor(p.z() / cell))};
  };
  for (std::size_t i = 0; i < x.size(); ++i) cells[key(x[i])].push_back(i);
  double worst = -1.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto c = key(x[i]);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells.end()) continue;
          for (std::size_t j : it->second) {
            if (j <= i) continue;
            const double overlap = r[i] + r[j] - (x[i] - x[j]).norm();
            worst = std::max(worst, overlap / std::min(r[i], r[j]));
          }
        }
  }
  return worst;
}

}  // namespace jobtest
