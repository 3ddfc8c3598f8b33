#include "job/drum_scene.h"

#include "core/error.h"
#include "geometry/stl.h"
#include "geometry/triangle_mesh.h"
#include "job/rotation_speed.h"

namespace job {

namespace {

using drumix::Vec3;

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
  drum.spin.omega = angular_speed_of_rpm(job.rotation.rpm);
  drum.shaft_radius = job.drum.shaft_radius;
  for (const auto& p : job.drum.paddles)
    drum.paddles.push_back({p.angle_deg, p.length, p.thickness, p.span});
  return drum;
}

std::array<std::string, 2> species_names(const study::DrumJob& job) {
  if (job.bed.dispersity == study::Dispersity::kBi) return {"large", "small"};
  return {"first", "second"};
}

std::vector<dem::Wall> drum_job_walls(const study::DrumJob& job) {
  const dem::DrumShape drum = drum_shape(job);
  std::vector<dem::Wall> walls = dem::drum_walls(drum);
  for (const auto& file : job.drum.stl_files) walls.push_back(stl_wall(file, drum));
  return walls;
}

std::vector<dem::Wall> drum_internals(const study::DrumJob& job) {
  std::vector<dem::Wall> walls;
  for (auto& wall : drum_job_walls(job)) {
    if (wall.name != "drum") walls.push_back(std::move(wall));
  }
  return walls;
}

DrumSetup prepare_drum(const study::DrumJob& job) {
  DrumSetup setup;
  dem::Scene& scene = setup.scene;
  const auto names = species_names(job);
  scene.species = {{names[0], job.bed.material}, {names[1], job.bed.material}};
  scene.wall_materials = {job.drum.wall_material};
  const auto& c = job.contact;
  const contact::PairCoefficients bead_bead{c.restitution, c.friction_bead_bead, c.rolling_friction,
                                            c.rolling_viscous_damping, c.cohesion_bead_bead};
  const contact::PairCoefficients bead_wall{c.restitution, c.friction_bead_wall, c.rolling_friction,
                                            c.rolling_viscous_damping, c.cohesion_bead_wall};
  scene.particle_pairs = {{bead_bead, bead_bead}, {bead_bead, bead_bead}};
  scene.wall_pairs = {{bead_wall}, {bead_wall}};
  scene.contact.models =
      contact::parse_model_selection(c.normal, c.tangential, c.rolling, job.file + ": /contact");
  scene.contact.models.cohesion =
      contact::parse_cohesion_model(c.cohesion, job.file + ": /contact/cohesion");
  scene.contact.params.of<contact::NormalHooke>().characteristic_velocity =
      c.characteristic_velocity;
  scene.time_step = job.time_step;
  scene.neighbours.skin = job.skin;
  scene.seed = job.seed;

  const dem::DrumShape drum = drum_shape(job);
  scene.walls = drum_job_walls(job);
  const bool vertical = job.protocol.splitter == study::Splitter::kSideBySide;
  const bool axial = job.protocol.splitter == study::Splitter::kAxial;
  if (vertical || axial) {
    scene.walls.push_back(dem::splitter_wall(
        drum, vertical ? dem::SplitterPlane::kVertical : dem::SplitterPlane::kAxial,
        kSplitterThickness, job.protocol.fill_time));
  }

  setup.filler = make_bed_filler(job, scene.walls);
  scene.particles = setup.filler->next_wave(nullptr);
  return setup;
}

dem::Scene build_drum_scene(const study::DrumJob& job) { return prepare_drum(job).scene; }

}  // namespace job
