#pragma once

#include <cmath>
#include <numbers>

#include "dem/engine.h"
#include "dem/scene.h"

namespace verification {

using drumix::Vec3;

// The study's glass beads (docs/architecture.md): ρ 2700, Y 1e7, ν 0.22.
inline contact::Material glass() { return {2700.0, 1e7, 0.22}; }

// A scene with one species of glass and one wall material (the same glass unless given),
// restitution e, friction mu and rolling friction mu_r everywhere, no gravity, no walls.
inline dem::Scene basic_scene(double e, double mu, double mu_r = 0.0,
                              contact::Material wall_material = glass()) {
  dem::Scene scene;
  scene.species = {{"glass", glass()}};
  scene.wall_materials = {wall_material};
  const contact::PairCoefficients c{e, mu, mu_r, 0.0};
  scene.particle_pairs = {{c}};
  scene.wall_pairs = {{c}};
  scene.gravity = Vec3::Zero();
  return scene;
}

inline dem::ParticleInit bead(const Vec3& x, double radius, const Vec3& v = Vec3::Zero(),
                              const Vec3& omega = Vec3::Zero(), std::uint8_t species = 0) {
  return {x, v, omega, radius, species};
}

inline dem::Wall plane_wall(const Vec3& point, const Vec3& normal, std::size_t material = 0) {
  dem::Wall wall;
  wall.name = "plane";
  wall.elements = {geometry::Plane{point, normal.normalized()}};
  wall.material = material;
  return wall;
}

// Plane walls of the cube [0, size]^3 facing inwards; without the lid when `open_top`.
inline void add_box_walls(dem::Scene& scene, double size, bool open_top = false) {
  for (int d = 0; d < 3; ++d) {
    scene.walls.push_back(plane_wall(Vec3::Zero(), Vec3::Unit(d)));
    if (d < 2 || !open_top) scene.walls.push_back(plane_wall(Vec3::Constant(size), -Vec3::Unit(d)));
  }
}

inline double bead_mass(double radius) {
  return 2700.0 * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

}  // namespace verification
