#include "job/drum_scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>
#include <utility>

#include "core/error.h"
#include "core/random.h"
#include "dem/insertion.h"
#include "geometry/stl.h"
#include "geometry/triangle_mesh.h"

namespace job {

namespace {

using drumix::Vec3;

// Thickness of the filling's splitter plate [m]: thin against a bead, thick against a step.
constexpr double kSplitterThickness = 0.002;
// Spacing of the fill lattice over touching (1.05: packing 0.64, beads 5 % of a diameter apart)
// and the clearance to walls, as fractions of the bead's radius.
constexpr double kLatticeSpacing = 1.05;
constexpr double kWallClearance = 0.02;

// Beads already placed, hashed on a grid of cells at least as large as two radii plus a gap,
// so that a clearance test looks at the 27 cells around a point only.
class Occupancy {
 public:
  explicit Occupancy(double cell) : cell_(cell) {}

  void add(const Vec3& centre, double radius) {
    cells_[key(cell_of(centre))].push_back({centre, radius});
  }

  // True when a sphere of `radius` at `centre` keeps `gap` from every bead added.
  bool clear(const Vec3& centre, double radius, double gap) const {
    const auto c = cell_of(centre);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (const auto& [x, r] : it->second) {
            const double reach = r + radius + gap;
            if ((x - centre).squaredNorm() < reach * reach) return false;
          }
        }
    return true;
  }

 private:
  std::array<std::int64_t, 3> cell_of(const Vec3& x) const {
    return {static_cast<std::int64_t>(std::floor(x.x() / cell_)),
            static_cast<std::int64_t>(std::floor(x.y() / cell_)),
            static_cast<std::int64_t>(std::floor(x.z() / cell_))};
  }
  static std::int64_t key(const std::array<std::int64_t, 3>& c) {
    // Drums are far smaller than 2^20 cells across.
    return ((c[0] + (1 << 20)) << 42) | ((c[1] + (1 << 20)) << 21) | (c[2] + (1 << 20));
  }

  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::pair<Vec3, double>>> cells_;
};

dem::Wall stl_wall(const std::string& file, const dem::DrumShape& drum) {
  dem::Wall wall;
  wall.name = "internals";
  wall.material = drum.material;
  wall.motion.origin = Vec3::Zero();
  wall.motion.axis = Vec3::UnitY();
  wall.motion.spin = drum.spin;
  const auto triangles = geometry::build_mesh(geometry::read_stl(file).triangles);
  if (triangles.empty()) throw drumix::Error(file, "the mesh has no triangle of non-zero area");
  wall.history_groups = geometry::flat_face_groups(triangles);
  wall.elements.assign(triangles.begin(), triangles.end());
  return wall;
}

}  // namespace

dem::DrumShape drum_shape(const study::DrumJob& job) {
  dem::DrumShape drum;
  drum.radius = job.drum.radius();
  drum.width = job.drum.width;
  drum.material = 0;
  drum.spin.start_time = job.rotation_start();
  drum.spin.ramp_time = job.rotation.ramp_time;
  drum.spin.omega = job.rotation.rpm * 2.0 * std::numbers::pi / 60.0;
  drum.shaft_radius = job.drum.shaft_radius;
  for (const auto& p : job.drum.paddles)
    drum.paddles.push_back({p.angle_deg, p.length, p.thickness});
  return drum;
}

DrumFiller::DrumFiller(const study::DrumJob& job, std::vector<dem::Wall> walls)
    : job_(&job), walls_(std::move(walls)) {}

bool DrumFiller::complete() const {
  return placed_[0] == job_->bed.counts[0] && placed_[1] == job_->bed.counts[1];
}

std::vector<dem::ParticleInit> DrumFiller::next_wave(const dem::Particles* existing) {
  const double R = job_->drum.radius();
  const double W = job_->drum.width;
  const bool vertical = job_->protocol.splitter == study::Splitter::kSideBySide;
  const bool axial = job_->protocol.splitter == study::Splitter::kAxial;
  const bool stacked = !vertical && !axial;
  // Each wave has its own generator, so a wave does not depend on how many draws came before.
  drumix::Random random(job_->seed * 1000003ULL + static_cast<std::uint64_t>(wave_));
  ++wave_;
  std::vector<dem::ParticleInit> wave;
  for (std::uint8_t s = 0; s < 2; ++s) {
    const std::size_t wanted = job_->bed.counts[s] - placed_[s];
    if (wanted == 0) continue;
    // Without a splitter species 1 goes on top of species 0, once all of it is in.
    if (stacked && s == 1 && placed_[0] < job_->bed.counts[0]) break;
    const double side = s == 0 ? -1.0 : 1.0;
    const auto on_side = [&](const Vec3& x) {
      if (vertical) return side * x.x() >= 0.0;
      if (axial) return side * (x.y() - 0.5 * W) >= 0.0;
      return true;
    };
    const double r = 0.5 * job_->bed.diameters[s];
    const double margin = (1.0 + kWallClearance) * r;
    // Beads already in (earlier waves, and species 0 of this one) are kept clear of by the same
    // gap as the lattice keeps between its own sites.
    Occupancy occupied(2.0 * std::max(job_->bed.diameters[0], job_->bed.diameters[1]));
    if (existing) {
      for (std::size_t i = 0; i < existing->size(); ++i) {
        occupied.add(existing->position[i], existing->radius[i]);
      }
    }
    for (const auto& b : wave) occupied.add(b.position, b.radius);
    // Without a splitter, species 1 lies on top of species 0: above its highest bead.
    double floor_z = -R;
    if (stacked && s == 1) {
      if (existing) {
        for (std::size_t i = 0; i < existing->size(); ++i) {
          floor_z = std::max(floor_z, existing->position[i].z() + existing->radius[i] + margin);
        }
      }
      for (const auto& b : wave) floor_z = std::max(floor_z, b.position.z() + b.radius + margin);
    }
    const auto inside = [&](const Vec3& x) {
      if (std::hypot(x.x(), x.z()) > R - margin) return false;
      if (x.y() < margin || x.y() > W - margin) return false;
      if (!on_side(x) || x.z() < floor_z) return false;
      if (!occupied.clear(x, r, (kLatticeSpacing - 1.0) * r)) return false;
      return dem::clear_of_walls(walls_, x, r, kWallClearance * r);
    };
    // Each wave shifts its lattice by a different fraction of the site spacing, so the gaps the
    // fallen beads leave (against curved walls and paddles) are tried at new positions.
    const int index = wave_ - 1;
    const double pitch = kLatticeSpacing * 2.0 * r;
    const Vec3 shift =
        pitch * Vec3(0.25 * (index % 4), 0.5 * ((index / 2) % 2), 0.25 * ((index + 2) % 4));
    const auto beads = dem::lattice_fill_up_to(wanted, r, s, Vec3(-R, 0.0, -R) - shift,
                                               Vec3(R, W, R), inside, random, kLatticeSpacing);
    placed_[s] += beads.size();
    wave.insert(wave.end(), beads.begin(), beads.end());
  }
  return wave;
}

DrumSetup prepare_drum(const study::DrumJob& job) {
  DrumSetup setup{{}, DrumFiller(job, {})};
  dem::Scene& scene = setup.scene;
  const bool bi = job.bed.dispersity == study::Dispersity::kBi;
  scene.species = {{bi ? "large" : "first", job.bed.material},
                   {bi ? "small" : "second", job.bed.material}};
  scene.wall_materials = {job.drum.wall_material};
  const auto& c = job.contact;
  const contact::PairCoefficients bead_bead{c.restitution, c.friction_bead_bead, c.rolling_friction,
                                            c.rolling_viscous_damping};
  const contact::PairCoefficients bead_wall{c.restitution, c.friction_bead_wall, c.rolling_friction,
                                            c.rolling_viscous_damping};
  scene.particle_pairs = {{bead_bead, bead_bead}, {bead_bead, bead_bead}};
  scene.wall_pairs = {{bead_wall}, {bead_wall}};
  scene.contact.models =
      contact::parse_model_selection(c.normal, c.tangential, c.rolling, job.file + ": /contact");
  scene.contact.hooke.characteristic_velocity = c.characteristic_velocity;
  scene.time_step = job.time_step;
  scene.neighbours.skin = job.skin;
  scene.seed = job.seed;

  const dem::DrumShape drum = drum_shape(job);
  scene.walls = dem::drum_walls(drum);
  for (const auto& file : job.drum.stl_files) scene.walls.push_back(stl_wall(file, drum));
  const bool vertical = job.protocol.splitter == study::Splitter::kSideBySide;
  const bool axial = job.protocol.splitter == study::Splitter::kAxial;
  if (vertical || axial) {
    scene.walls.push_back(dem::splitter_wall(
        drum, vertical ? dem::SplitterPlane::kVertical : dem::SplitterPlane::kAxial,
        kSplitterThickness, job.protocol.fill_time));
  }

  setup.filler = DrumFiller(job, scene.walls);
  scene.particles = setup.filler.next_wave(nullptr);
  return setup;
}

dem::Scene build_drum_scene(const study::DrumJob& job) { return prepare_drum(job).scene; }

}  // namespace job
