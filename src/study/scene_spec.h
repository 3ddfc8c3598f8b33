#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "contact/materials.h"
#include "contact/model_names.h"
#include "contact/pair_material.h"
#include "core/vec3.h"

namespace study {

// A scene file (schemas/scene.schema.json), read and checked: every name resolved to an index,
// every direction normalised, every default filled in. Plain data in SI units; job/scene_job.h
// builds the engine's scene from it (meshes read, lattices filled). Each part that can still fail
// there keeps its JSON pointer, so those errors are located as the reader's are.

// What `drumix simulate` records of a scene job.
struct SceneRecording {
  std::vector<std::uint32_t> trajectory_ids;  // particles whose trajectories are written
  double trajectory_every = 0.0;              // [s]; 0: every 1/100 of the duration
  double energy_every = 0.0;                  // [s]; 0: every 1/100 of the duration
  bool energy = true;
  bool final_state = true;
};

struct SceneSpecies {
  std::string name;
  contact::Material material;
};

struct PlaneShape {
  drumix::Vec3 point;
  drumix::Vec3 normal;  // unit
};

struct DiskShape {
  drumix::Vec3 center;
  drumix::Vec3 normal;  // unit
  double radius = 0.0;
};

// The inside of a cylinder from `origin` along `axis` for `length`.
struct CylinderShape {
  drumix::Vec3 origin;
  drumix::Vec3 axis;  // unit
  double radius = 0.0;
  double length = 0.0;
};

// A box rotated about z, then y, then x of the scene's frame, by the angles in degrees.
struct BoxShape {
  drumix::Vec3 center;
  drumix::Vec3 half_extents;  // all positive
  drumix::Vec3 rotation_deg;
};

struct StlShape {
  std::string file;  // as the scene names it, or relative to the scene's folder
  double scale = 1.0;
};

using WallShape = std::variant<PlaneShape, DiskShape, CylinderShape, BoxShape, StlShape>;

// A wall turning about the line through `origin` along `axis`, as a wall rotation of the scene
// file gives it.
struct WallRotation {
  drumix::Vec3 origin;
  drumix::Vec3 axis;  // unit
  double rpm = 0.0;
  double start_time = 0.0;  // [s]
  double ramp_time = 0.0;   // [s]
};

struct SceneWall {
  std::string name;
  std::size_t material = 0;  // index into SceneSpec::wall_materials
  WallShape shape;
  std::string shape_pointer;  // "/walls/0/stl": where the shape is given (messages)
  std::optional<WallRotation> rotation;
  double removal_time = std::numeric_limits<double>::infinity();  // [s]
};

struct SceneParticle {
  std::uint8_t species = 0;
  double radius = 0.0;  // [m]
  drumix::Vec3 position = drumix::Vec3::Zero();
  drumix::Vec3 velocity = drumix::Vec3::Zero();
  drumix::Vec3 angular_velocity = drumix::Vec3::Zero();
};

// `count` beads on a jittered lattice inside the box (dem/insertion.h), each then given a normal
// random velocity of `velocity_spread` [m/s] per component beside `velocity`.
struct SceneLattice {
  std::size_t count = 0;
  double radius = 0.0;  // [m]
  std::uint8_t species = 0;
  drumix::Vec3 lower;
  drumix::Vec3 upper;
  double spacing_factor = 1.05;
  double jitter = 0.9;
  drumix::Vec3 velocity = drumix::Vec3::Zero();
  double velocity_spread = 0.0;
  std::string pointer;  // "/particles/1/lattice" (messages)
};

// The file's particle blocks in order: the lattices draw from one random sequence, so their order
// is part of the scene.
using ParticleBlock = std::variant<std::vector<SceneParticle>, SceneLattice>;

struct SceneContact {
  contact::ModelSelection models;
  // The model settings the file gives, by their keys (each model's kParamKeys); absent keys keep
  // the engine's defaults.
  std::map<std::string, std::variant<bool, double>> params;
  contact::MaterialCheckOptions material_checks;
  // A separated pair keeps its history until the next neighbour rebuild (LIGGGHTS' way) instead
  // of losing it at once.
  bool keep_separated_history = false;
};

struct SceneSpec {
  std::string file;  // where it was read from (messages, relative STL files)
  std::string name;
  double duration = 0.0;  // [s]
  std::uint64_t seed = 0;
  std::vector<SceneSpecies> species;
  std::vector<contact::Material> wall_materials;
  // particle_pairs[s][t] for species s, t (symmetric), wall_pairs[s][w] for species s and wall
  // material w: every coefficient given or defaulted.
  std::vector<std::vector<contact::PairCoefficients>> particle_pairs;
  std::vector<std::vector<contact::PairCoefficients>> wall_pairs;
  SceneContact contact;
  std::optional<drumix::Vec3> gravity;  // [m/s2]; absent: the engine's
  double time_step = 0.0;               // [s]; 0: rayleigh_fraction of the Rayleigh time
  double rayleigh_fraction = 0.2;
  std::optional<double> skin;  // [m]; absent: the engine's
  bool reorder = true;
  std::vector<SceneWall> walls;
  std::vector<ParticleBlock> particles;
  SceneRecording recording;
};

// Reads, validates (schema, then meaning: names that exist, non-zero axes, one shape per wall,
// boxes with lower < upper, trajectory ids that exist, ...) and resolves a scene file. Throws
// drumix::Error as "FILE: /json/pointer: what is wrong".
SceneSpec load_scene_spec(const std::string& path);

}  // namespace study
