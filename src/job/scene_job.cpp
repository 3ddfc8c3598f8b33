#include "job/scene_job.h"

#include <Eigen/Geometry>
#include <filesystem>
#include <numbers>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "core/error.h"
#include "core/random.h"
#include "dem/insertion.h"
#include "geometry/stl.h"
#include "geometry/triangle_mesh.h"
#include "job/rotation_speed.h"

namespace job {

namespace {

using drumix::Vec3;

// An error of the scene file at `pointer`, as the reader reports its own.
[[noreturn]] void fail(const study::SceneSpec& spec, const std::string& pointer,
                       const std::string& message) {
  throw drumix::Error(spec.file + ": " + pointer, message);
}

void add_stl_elements(const study::SceneSpec& spec, const study::StlShape& stl,
                      const std::string& pointer, dem::Wall& wall) {
  std::filesystem::path file = stl.file;
  if (file.is_relative()) file = std::filesystem::path(spec.file).parent_path() / file;
  geometry::StlMesh mesh;
  try {
    mesh = geometry::read_stl(file.string(), stl.scale);
  } catch (const drumix::Error& e) {
    fail(spec, pointer + "/file", e.what());
  }
  const auto triangles = geometry::build_mesh(mesh.triangles);
  if (triangles.empty()) fail(spec, pointer + "/file", "the mesh has no triangle of non-zero area");
  // Triangles of one flat face share a contact history, so a bead sliding across a flat
  // triangulated wall keeps its tangential spring (LIGGGHTS copies it between coplanar faces).
  wall.history_groups = geometry::flat_face_groups(triangles);
  wall.elements.assign(triangles.begin(), triangles.end());
}

dem::Wall wall_of(const study::SceneSpec& spec, const study::SceneWall& given) {
  dem::Wall wall;
  wall.name = given.name;
  wall.material = given.material;
  if (const auto* plane = std::get_if<study::PlaneShape>(&given.shape)) {
    wall.elements = {geometry::Plane{plane->point, plane->normal}};
  } else if (const auto* disk = std::get_if<study::DiskShape>(&given.shape)) {
    wall.elements = {geometry::Disk{disk->center, disk->normal, disk->radius}};
  } else if (const auto* cylinder = std::get_if<study::CylinderShape>(&given.shape)) {
    wall.elements = {geometry::InnerCylinder{cylinder->origin, cylinder->axis, cylinder->radius,
                                             0.0, cylinder->length}};
  } else if (const auto* box = std::get_if<study::BoxShape>(&given.shape)) {
    const Vec3 rad = box->rotation_deg * std::numbers::pi / 180.0;
    const Eigen::Matrix3d axes =
        (Eigen::AngleAxisd(rad.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rad.y(), Vec3::UnitY()) *
         Eigen::AngleAxisd(rad.x(), Vec3::UnitX()))
            .toRotationMatrix();
    wall.elements = {geometry::OrientedBox{box->center, box->half_extents, axes}};
  } else {
    add_stl_elements(spec, std::get<study::StlShape>(given.shape), given.shape_pointer, wall);
  }
  if (given.rotation) {
    wall.motion.origin = given.rotation->origin;
    wall.motion.axis = given.rotation->axis;
    wall.motion.spin.omega = angular_speed_of_rpm(given.rotation->rpm);
    wall.motion.spin.start_time = given.rotation->start_time;
    wall.motion.spin.ramp_time = given.rotation->ramp_time;
  }
  wall.removal_time = given.removal_time;
  return wall;
}

dem::ParticleInit particle_of(const study::SceneParticle& given) {
  dem::ParticleInit init;
  init.species = given.species;
  init.radius = given.radius;
  init.position = given.position;
  init.velocity = given.velocity;
  init.angular_velocity = given.angular_velocity;
  return init;
}

void add_lattice(const study::SceneSpec& spec, const study::SceneLattice& l, drumix::Random& random,
                 std::vector<dem::ParticleInit>& particles) {
  const double radius = l.radius;
  const Vec3& lower = l.lower;
  const Vec3& upper = l.upper;
  const auto inside = [&](const Vec3& x) {
    return (x.array() >= (lower.array() + radius)).all() &&
           (x.array() <= (upper.array() - radius)).all();
  };
  std::vector<dem::ParticleInit> beads;
  try {
    beads = dem::lattice_fill(l.count, radius, l.species, lower, upper, inside, random,
                              l.spacing_factor, l.jitter, l.velocity);
  } catch (const drumix::Error& e) {
    fail(spec, l.pointer, e.message());
  }
  const double spread = l.velocity_spread;
  for (auto& bead : beads) {
    if (spread > 0.0) {
      bead.velocity += spread * Vec3(random.normal(), random.normal(), random.normal());
    }
    particles.push_back(bead);
  }
}

}  // namespace

dem::Scene build_scene(const study::SceneSpec& spec) {
  dem::Scene scene;
  scene.seed = spec.seed;
  for (const auto& species : spec.species)
    scene.species.push_back({species.name, species.material});
  scene.wall_materials = spec.wall_materials;
  scene.particle_pairs = spec.particle_pairs;
  scene.wall_pairs = spec.wall_pairs;

  auto& contact = scene.contact;
  contact.models = spec.contact.models;
  contact.params.for_each_key([&](std::string_view key, auto& value) {
    const auto given = spec.contact.params.find(std::string(key));
    if (given != spec.contact.params.end()) {
      value = std::get<std::remove_reference_t<decltype(value)>>(given->second);
    }
  });
  contact.material_checks = spec.contact.material_checks;
  scene.neighbours.separated_history = spec.contact.keep_separated_history
                                           ? dem::SeparatedHistory::kKeepUntilRebuild
                                           : dem::SeparatedHistory::kClear;
  if (spec.gravity) scene.gravity = *spec.gravity;
  scene.time_step = spec.time_step;
  scene.rayleigh_fraction = spec.rayleigh_fraction;
  if (spec.skin) scene.neighbours.skin = *spec.skin;
  scene.neighbours.reorder = spec.reorder;

  for (const auto& wall : spec.walls) scene.walls.push_back(wall_of(spec, wall));

  drumix::Random random(spec.seed);
  for (const auto& block : spec.particles) {
    if (const auto* list = std::get_if<std::vector<study::SceneParticle>>(&block)) {
      for (const auto& bead : *list) scene.particles.push_back(particle_of(bead));
    } else {
      add_lattice(spec, std::get<study::SceneLattice>(block), random, scene.particles);
    }
  }
  return scene;
}

SceneJob load_scene_job(const std::string& path) {
  const study::SceneSpec spec = study::load_scene_spec(path);
  SceneJob job;
  job.file = spec.file;
  job.name = spec.name;
  job.scene = build_scene(spec);
  job.duration = spec.duration;
  job.recording = spec.recording;
  return job;
}

}  // namespace job
