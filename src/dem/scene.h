#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "contact/materials.h"
#include "contact/model_names.h"
#include "contact/pair_material.h"
#include "core/vec3.h"
#include "geometry/element.h"
#include "geometry/motion.h"

namespace dem {

// Everything the engine needs to start a run, in SI units. Built by the job layer from a JSON
// scene or a drum job; the engine itself knows no file format.

struct Species {
  std::string name;
  contact::Material material;  // density [kg/m3], Young's modulus [Pa], Poisson ratio [-]
};

// A rigid wall: elements in its body frame, moved as one body by `motion` (the pose at time t is
// motion.to_world(body point, t)).
struct Wall {
  std::string name;
  std::vector<geometry::WallElement> elements;
  // Contact-history key of each element; elements of one flat surface share a key so that a bead
  // sliding from one triangle to the next keeps its tangential history. Empty: one key each.
  std::vector<std::uint32_t> history_groups;
  geometry::WallMotion motion;
  std::size_t material = 0;  // index into Scene::wall_materials
  // The wall acts for t < removal_time (the splitter of the filling is removed at the end of it).
  double removal_time = std::numeric_limits<double>::infinity();
};

struct ParticleInit {
  drumix::Vec3 position = drumix::Vec3::Zero();          // [m]
  drumix::Vec3 velocity = drumix::Vec3::Zero();          // [m/s]
  drumix::Vec3 angular_velocity = drumix::Vec3::Zero();  // [rad/s]
  double radius = 0.0;                                   // [m]
  std::uint8_t species = 0;
};

// What happens to a pair's tangential (and rolling) history when the beads separate.
enum class SeparatedHistory {
  // Cleared at once: a new contact always starts from zero. The physical choice, the default.
  kClear,
  // Kept until the next neighbour rebuild, as LIGGGHTS 3.8.0 does with contact_distance_factor 1
  // (spec §6): a pair that touches again before the rebuild reuses the stale history.
  kKeepUntilRebuild,
};

struct NeighbourSettings {
  double skin = 0.001;  // Verlet skin [m]; LIGGGHTS' SI default
  bool reorder = true;  // sort particles along the cell grid at rebuilds (memory locality)
  // Oracles instead of the searches (tests only): every pair checked, O(N^2), instead of the cell
  // grid, and every wall element queried exactly for every bead at every step.
  bool reference_search = false;
  SeparatedHistory separated_history = SeparatedHistory::kClear;
};

// Every model's parameters at their defaults, and hooke's characteristic velocity 2 m/s as the
// anchors.
inline contact::ModelParams default_model_params() {
  contact::ModelParams params;
  params.of<contact::NormalHooke>().characteristic_velocity = 2.0;
  return params;
}

struct ContactSettings {
  contact::ModelSelection models;
  // The engine takes the Params of the models it runs (`models`).
  contact::ModelParams params = default_model_params();
  contact::MaterialCheckOptions material_checks;
};

struct Scene {
  std::vector<Species> species;
  std::vector<contact::Material> wall_materials;
  // Pair coefficients (restitution, friction, rolling friction, rolling damping):
  // particle_pairs[s][t] for species s, t (symmetric), wall_pairs[s][w] for species s and wall
  // material w.
  std::vector<std::vector<contact::PairCoefficients>> particle_pairs;
  std::vector<std::vector<contact::PairCoefficients>> wall_pairs;
  ContactSettings contact;
  drumix::Vec3 gravity = drumix::Vec3(0.0, 0.0, -9.81);  // [m/s2]
  // Time step [s]; 0 means rayleigh_fraction of the Rayleigh time of the smallest bead.
  double time_step = 0.0;
  double rayleigh_fraction = 0.2;
  NeighbourSettings neighbours;
  std::vector<ParticleInit> particles;
  std::vector<Wall> walls;
  // The seed the scene's beads were placed with: the job layer's insertion (a drum job's filler,
  // a scene file's lattices) draws from generators seeded by it, so one seed gives one run. The
  // engine's force loop and integrator draw nothing.
  std::uint64_t seed = 0;
  // Pair forces four contacts at a time, and the integration four beads at a time, on CPUs with
  // AVX2, with the same bits as one at a time; false runs both one at a time (tests and
  // benchmarks compare the two).
  bool lane_forces = true;
};

}  // namespace dem
