#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dem/engine_state.h"
#include "dem/particles.h"
#include "dem/scene.h"

namespace dem {

// Energies of the bed [J]. Elastic: normal and tangential springs of every contact (hooke
// ½knδ² + ½kt|ξ|², hertz (2/5)kn(δ)δ² + ½kt(δ)|ξ|²). Gravitational: −Σ m g·x. Dissipated:
// initial total + work of moving walls − current total, i.e. what damping and friction took.
struct EnergyBudget {
  double translational = 0.0;
  double rotational = 0.0;
  double elastic = 0.0;
  double gravitational = 0.0;
  double work_by_walls = 0.0;
  double dissipated = 0.0;
  double total() const { return translational + rotational + elastic + gravitational; }
};

// A running DEM simulation. The contact model is chosen once, at construction (make_engine);
// behind this interface the loop is a template over it, so everything inlines.
//
// Each step is LIGGGHTS' nve/sphere (spec §5): half kick v += dt/2 F/m, drift x += dt v, half
// kick ω += dt/2 T/I; neighbour check; forces at x(t+dt) (pairs, then gravity, then walls at their
// pose at t+dt); half kicks of v and ω. Deterministic: the same scene gives bit-identical results,
// on any number of threads (set_threads): every contact's force is computed alone, and every
// bead sums its contacts in the same fixed order whichever thread does it.
class Engine {
 public:
  virtual ~Engine() = default;

  // Adds beads (an insertion wave): they get the next ids, N, N+1, ..., in the order given, and
  // join the neighbour lists at once; the energy budget counts their energy as brought in. The
  // caller keeps them clear of other beads and walls. Throws drumix::Error for a non-finite bead
  // or one the contact tables cannot take (more than 256 bead classes).
  virtual void add_particles(const std::vector<ParticleInit>& beads) = 0;

  // Advances `steps` time steps. Throws drumix::Error when a position becomes non-finite (the
  // time step is then far too large for the contact stiffness).
  virtual void run(std::uint64_t steps) = 0;

  // Threads for the stepping from now on (>= 1; default 1). Results do not depend on it.
  virtual void set_threads(int threads) = 0;
  virtual int threads() const = 0;
  // Whether the pair forces run four contacts at a time (Scene::lane_forces, an AVX2 CPU and a
  // contact model with a lane form); the results are the same either way.
  virtual bool uses_lanes() const = 0;

  virtual double time() const = 0;       // [s]
  virtual double time_step() const = 0;  // [s]
  virtual std::uint64_t step_count() const = 0;

  // Arrays in internal order; index_of(id) finds a particle.
  virtual const Particles& particles() const = 0;
  virtual std::size_t index_of(std::uint32_t id) const = 0;

  // The complete state, to be restored with restore_engine().
  virtual EngineState state() const = 0;

  virtual EnergyBudget energy() const = 0;

  // Particle pairs in contact now (overlap > 0), as (smaller id, larger id), sorted.
  virtual std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts() const = 0;
  virtual std::size_t wall_contact_count() const = 0;
  virtual std::uint64_t neighbour_builds() const = 0;
  // Current number of entries of the pair neighbour list and of wall candidates.
  virtual std::size_t neighbour_pairs() const = 0;

  // Bytes held by the engine's arrays: particles, neighbour list, contact histories, wall
  // candidates (capacities, so what is really allocated).
  virtual std::size_t memory_bytes() const = 0;

  // Setup remarks (e.g. a time step above 1/20 of the shortest contact time).
  virtual const std::vector<std::string>& warnings() const = 0;

  // The shortest duration of a binary impact among the scene's bead classes and wall materials
  // [s] (infinite without contact stiffness): what the time step must resolve.
  virtual double shortest_contact_time() const = 0;
};

// A fresh engine: particles from scene.particles with ids 0..N-1 in that order, a setup force
// pass without history update (as LIGGGHTS does at the start of a run). Throws drumix::Error for
// an invalid scene.
std::unique_ptr<Engine> make_engine(const Scene& scene);

// An engine continuing from `state`, which must come from an engine of the same scene.
std::unique_ptr<Engine> restore_engine(const Scene& scene, const EngineState& state);

// The time step the scene asks for [s]: its own, or rayleigh_fraction x the Rayleigh time of the
// smallest bead of any species present.
double scene_time_step(const Scene& scene);

}  // namespace dem
