#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "contact/contact_model.h"
#include "contact/kinematics.h"
#include "core/error.h"
#include "core/lanes.h"
#include "core/parallel.h"
#include "dem/block_schedule.h"
#include "dem/cell_grid.h"
#include "dem/contact_tables.h"
#include "dem/engine.h"
#include "dem/pair_contacts.h"
#include "dem/verlet_integrator.h"
#include "dem/wall_contacts.h"

namespace dem {

// The engine for one contact model: velocity Verlet over the beads, with the forces of the pair
// contacts (PairContacts), the wall contacts (WallContacts) and gravity, on one thread or on
// several, each with a block of beads (BlockSchedule), with the same bits on any count.
template <class Model>
class Simulation final : public Engine {
 public:
  using Params = typename Model::Params;

  Simulation(const Scene& scene, const Params& params) : scene_(scene), params_(params) {
    load_particles_from_scene();
    setup();
    rebuild();
    compute_forces(/*update_history=*/false);
    initial_energy_ = energy().total();
  }

  Simulation(const Scene& scene, const Params& params, const EngineState& state)
      : scene_(scene), params_(params) {
    load_particles_from_state(state);
    setup();
    restore_from_state(state);
  }

  void add_particles(const std::vector<ParticleInit>& beads) override {
    if (beads.empty()) return;
    const double before = energy().total();
    auto next_id = static_cast<std::uint32_t>(p_.size());
    for (const auto& init : beads) {
      check_finite(init, p_.size());
      p_.id.push_back(next_id++);
      p_.species.push_back(init.species);
      p_.radius.push_back(init.radius);
      p_.position.push_back(init.position);
      p_.velocity.push_back(init.velocity);
      p_.angular_velocity.push_back(init.angular_velocity);
      p_.force.push_back(drumix::Vec3::Zero());
      p_.torque.push_back(drumix::Vec3::Zero());
      p_.position_at_build.push_back(init.position);
    }
    // Classes, masses and wall elements again for the longer arrays; the histories of the
    // existing contacts move to the new lists by particle id.
    warnings_.clear();
    setup();
    rebuild();
    pairs_.sync_spheres();
    initial_energy_ += energy().total() - before;
  }

  void run(std::uint64_t steps) override {
    for (std::uint64_t s = 0; s < steps; ++s) step();
  }

  void set_threads(int threads) override {
    if (threads < 1) throw drumix::Error("engine", "the thread count must be at least 1");
    // Without OpenMP the parallel regions run on one thread: the results are the same.
    threads_ = drumix::kHaveThreads ? threads : 1;
  }
  int threads() const override { return threads_; }
  bool uses_lanes() const override { return pairs_.uses_lanes(); }

  double time() const override { return time_; }
  double time_step() const override { return dt_; }
  std::uint64_t step_count() const override { return step_; }
  const Particles& particles() const override { return p_; }
  std::size_t index_of(std::uint32_t id) const override { return index_of_id_.at(id); }
  std::uint64_t neighbour_builds() const override { return builds_; }
  std::size_t neighbour_pairs() const override { return pairs_.list().size(); }
  const std::vector<std::string>& warnings() const override { return warnings_; }
  double shortest_contact_time() const override { return tables_.shortest_contact_time(); }

  std::size_t memory_bytes() const override {
    const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return p_.memory_bytes() + bytes(index_of_id_) + bytes(scratch_order_) + bytes(scratch_keys_) +
           pairs_.memory_bytes() + walls_.memory_bytes() + schedule_.memory_bytes();
  }

  EngineState state() const override {
    EngineState s;
    s.step = step_;
    s.time = time_;
    static_cast<ParticleArrays&>(s) = p_;
    pairs_.save_histories(s.pair_histories);
    walls_.save_histories(s.wall_histories);
    s.time_at_build = time_at_build_;
    s.neighbour_builds = builds_;
    s.work_by_walls = work_by_walls_;
    s.initial_energy = initial_energy_;
    return s;
  }

  EnergyBudget energy() const override {
    EnergyBudget e;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      e.translational += 0.5 * p_.mass[i] * p_.velocity[i].squaredNorm();
      e.rotational += 0.5 / p_.inverse_inertia[i] * p_.angular_velocity[i].squaredNorm();
      e.gravitational -= p_.mass[i] * scene_.gravity.dot(p_.position[i]);
    }
    pairs_.for_each_contact(
        [&](std::uint32_t i, std::uint32_t j, std::uint32_t q, const contact::PairKinematics& k) {
          e.elastic += pairs_.elastic_energy(i, j, q, k);
        });
    walls_.for_each_contact([&](std::uint32_t i, std::uint32_t slot, const WallElementRef& element,
                                const contact::PairKinematics& k) {
      e.elastic += walls_.elastic_energy(i, slot, element, k);
    });
    e.work_by_walls = work_by_walls_;
    e.dissipated = initial_energy_ + work_by_walls_ - e.total();
    return e;
  }

  std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts() const override {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    pairs_.for_each_contact(
        [&](std::uint32_t i, std::uint32_t j, std::uint32_t, const contact::PairKinematics&) {
          out.emplace_back(std::min(p_.id[i], p_.id[j]), std::max(p_.id[i], p_.id[j]));
        });
    std::sort(out.begin(), out.end());
    return out;
  }

  std::size_t wall_contact_count() const override {
    std::size_t n = 0;
    walls_.for_each_contact([&](std::uint32_t, std::uint32_t, const WallElementRef&,
                                const contact::PairKinematics&) { ++n; });
    return n;
  }

 private:
  // One velocity Verlet step: half kick and drift, the new wall poses, a neighbour build when
  // something may have moved half the skin, the forces, the closing half kick (of the beads in
  // lanes inside the force loop).
  void step() {
    const double moved_sq = integrator_.kick_drift(pairs_.spheres(), schedule_, threads_, dt_);
    ++step_;
    time_ = static_cast<double>(step_) * dt_;
    walls_.update_poses(time_);
    if (needs_rebuild(moved_sq)) rebuild();
    compute_forces(/*update_history=*/true, /*cleared=*/true, integrator_.beads_in_lanes());
    integrator_.kick_rest(dt_);
  }

  // `max_sq`: the largest squared particle displacement since the last build [m2].
  bool needs_rebuild(double max_sq) const {
    if (!std::isfinite(max_sq)) {
      throw drumix::Error("simulation", "a particle position became non-finite at step " +
                                            std::to_string(step_) +
                                            " (t = " + std::to_string(time_) +
                                            " s): the time step is too large for the contacts");
    }
    return std::sqrt(max_sq) + walls_.max_shift(time_at_build_, time_) > 0.5 * skin_;
  }

  // The forces and torques of all beads from their contacts, walls and gravity. `cleared`: the
  // step's opening pass has already set them to zero. Beads 0 .. kick_end - 1 (the beads in
  // lanes) then get the step's closing half kick.
  void compute_forces(bool update_history, bool cleared = false, std::size_t kick_end = 0) {
    const std::size_t n = p_.size();
    if (!cleared) {
      DRUMIX_OMP(omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1))
      for (std::size_t i = 0; i < n; ++i) {
        p_.force[i] = drumix::Vec3::Zero();
        p_.torque[i] = drumix::Vec3::Zero();
      }
    }
    walls_.begin_forces(n);
    if (threads_ > 1) {
      threaded_forces(update_history, kick_end);
    } else {
      pairs_.forces(update_history);
      // Gravity, then the walls, chunk by chunk.
      for (std::size_t c = 0; c * kBeadChunk < n; ++c) {
        add_gravity(static_cast<std::uint32_t>(c * kBeadChunk),
                    static_cast<std::uint32_t>(std::min(n, (c + 1) * kBeadChunk)));
        walls_.chunk_forces(c, update_history);
      }
      integrator_.kick_in_lanes(pairs_.spheres(), 0, kick_end, dt_);
    }
    if (update_history) work_by_walls_ += walls_.power() * dt_;
  }

  // compute_forces on several threads, with the same result bit for bit, in one parallel region.
  // The serial pair forces add contact (i, j) (i < j, rows by i) to bead j at once (force[j] -=
  // F) and to bead i with the rest of i's row; so bead b gets -F of its contacts as a partner in
  // row order, then the sum of its own row, then gravity and its walls. Here each thread takes a
  // block of consecutive beads and runs that same order over it, except for the few contacts
  // whose partner lies in a later block (near a block boundary, as the beads are sorted along
  // the cell grid): (A) each thread computes those first and keeps them; (B) once every earlier
  // block has done (A), each thread adds the ones aimed at its block, from earlier blocks in row
  // order, then runs its rows, taking the kept forces where its own contacts cross out. Its
  // beads' forces are then complete: the same thread adds gravity and their walls and kicks
  // them, with no barrier in between (a thread reads no bead of an earlier block, and the later
  // blocks' beads it reads in (A) are kicked only after (A); in (B) it reads none of them, not
  // even in the dropped lanes of its crossing contacts). Every bead thus sums in the serial
  // order, and every contact is computed once.
  void threaded_forces(bool update_history, std::size_t kick_end) {
    const auto n = static_cast<std::uint32_t>(p_.size());
    pairs_.reserve_contacts();
    walls_.prepare_blocks();
    const std::uint32_t* partner = pairs_.list().partner.data();
    drumix::Vec3* force = p_.force.data();
    drumix::Vec3* torque = p_.torque.data();
    const std::uint64_t generation = schedule_.next_generation();
    DRUMIX_OMP(omp parallel num_threads(threads_)) {
      const auto t = static_cast<std::size_t>(drumix::thread_index());
      schedule_.split_if_needed(drumix::team_size(), t, n, pairs_.list(), pairs_.touching(),
                                walls_.candidates());
      const auto started = std::chrono::steady_clock::now();  // (about 30 ns)
      const std::uint32_t first_bead = schedule_.block_start(t);
      const std::uint32_t end_bead = schedule_.block_start(t + 1);
      // The block's touching pairs, in its own part of the contact arrays: first those of its
      // tail, which the later blocks wait for; then those of the rows before.
      const std::uint32_t tail_bead = schedule_.block_tail(t);
      std::uint32_t* tail_q = pairs_.contact_entries_from(tail_bead);
      std::uint32_t* tail_bead_of = pairs_.contact_beads_from(tail_bead);
      const std::uint32_t tail_contacts = pairs_.detect(tail_bead, end_bead, tail_q, tail_bead_of);
      // (A) The contacts reaching into a later block.
      BlockCrossing& crossing = schedule_.crossing(t);
      crossing.q.clear();
      crossing.bead.clear();
      for (std::uint32_t k = 0; k < tail_contacts; ++k) {
        if (partner[tail_q[k]] < end_bead) continue;
        crossing.q.push_back(tail_q[k]);
        crossing.bead.push_back(tail_bead_of[k]);
      }
      pairs_.crossing_forces(crossing, update_history);
      schedule_.crossing_done(t).set(generation);
      std::uint32_t* head_q = pairs_.contact_entries_from(first_bead);
      std::uint32_t* head_bead_of = pairs_.contact_beads_from(first_bead);
      const std::uint32_t head_contacts =
          pairs_.detect(first_bead, tail_bead, head_q, head_bead_of);
      // (B) First what earlier blocks' rows gave this block's beads, in row order...
      for (std::size_t s = 0; s < t; ++s) {
        schedule_.crossing_done(s).wait_for(generation);
        for (const CrossingForce& c : schedule_.crossing(s).forces) {
          if (c.j < first_bead || c.j >= end_bead) continue;
          force[c.j] -= c.force_i;
          torque[c.j] += c.torque_j;
        }
      }
      // ... then this block's rows, as the serial loop runs them (none before the tail crosses
      // out),
      pairs_.run(head_q, head_bead_of, head_contacts, update_history, end_bead, nullptr);
      pairs_.run(tail_q, tail_bead_of, tail_contacts, update_history, end_bead,
                 crossing.forces.data());
      // ... then gravity and the walls, as compute_forces adds them, and the kick.
      add_gravity(first_bead, end_bead);
      walls_.block_forces(first_bead, end_bead, update_history);
      integrator_.kick_in_lanes(pairs_.spheres(), first_bead,
                                std::min<std::size_t>(end_bead, kick_end), dt_);
      schedule_.add_busy(
          t, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    }
    walls_.sum_shared_chunks(schedule_.block_starts());
  }

  void add_gravity(std::uint32_t first, std::uint32_t end) {
    for (std::uint32_t i = first; i < end; ++i) p_.force[i] += p_.mass[i] * scene_.gravity;
  }

  void rebuild() { build_lists(scene_.neighbours.reorder, /*keep_history=*/true); }

  // Neighbour list and wall candidates from the current positions and wall poses; with
  // keep_history the histories of the old lists move to the new ones (keyed by particle ids).
  void build_lists(bool reorder, bool keep_history) {
    const std::size_t n = p_.size();
    const double cell_size = 2.0 * min_radius_ + skin_;
    const CellGrid grid(p_.position, std::max(cell_size, 1e-9), 8 * n + 64);
    // New slot i takes old slot order[i].
    std::vector<std::uint32_t>& order = scratch_order_;
    order.resize(n);
    std::iota(order.begin(), order.end(), 0u);
    if (reorder) {
      std::vector<std::uint64_t>& keys = scratch_keys_;
      keys.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        keys[i] = (static_cast<std::uint64_t>(grid.cell_of(p_.position[i])) << 32) | p_.id[i];
      }
      std::sort(order.begin(), order.end(),
                [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
      p_.permute(order);
      for (std::size_t i = 0; i < n; ++i) index_of_id_[p_.id[i]] = i;
    }
    pairs_.sync_spheres();  // the pair search reads them
    pairs_.build(grid, order, keep_history, skin_, threads_);
    walls_.build(grid, order, keep_history, time_, max_radius_, skin_, threads_);
    p_.position_at_build = p_.position;
    time_at_build_ = time_;
    ++builds_;
    schedule_.invalidate();
    pairs_.sync_spheres();
  }

  // ---- setup ----

  static void check_finite(const ParticleInit& init, std::size_t index) {
    // 1e6 m bounds every drum; beyond it the cell grid's integer coordinates could overflow.
    if (!init.position.allFinite() || !init.velocity.allFinite() ||
        !init.angular_velocity.allFinite() || init.position.cwiseAbs().maxCoeff() > 1e6) {
      throw drumix::Error("particle " + std::to_string(index),
                          "position (within 1e6 m) and velocities must be finite");
    }
  }

  void load_particles_from_scene() {
    const auto n = scene_.particles.size();
    p_.id.resize(n);
    std::iota(p_.id.begin(), p_.id.end(), 0u);
    for (const auto& init : scene_.particles) {
      check_finite(init, p_.species.size());
      p_.species.push_back(init.species);
      p_.radius.push_back(init.radius);
      p_.position.push_back(init.position);
      p_.velocity.push_back(init.velocity);
      p_.angular_velocity.push_back(init.angular_velocity);
    }
    p_.force.assign(n, drumix::Vec3::Zero());
    p_.torque.assign(n, drumix::Vec3::Zero());
    p_.position_at_build = p_.position;
  }

  void load_particles_from_state(const EngineState& s) {
    if (!s.consistent())
      throw drumix::Error("engine state", "particle arrays of different lengths");
    static_cast<ParticleArrays&>(p_) = s;
  }

  // Classes, masses, the time step, the contact coefficients and the walls, for the beads there
  // are now.
  void setup() {
    const std::size_t n = p_.size();
    tables_ = ContactTables(scene_, p_);
    p_.mass.resize(n);
    p_.inverse_mass.resize(n);
    p_.inverse_inertia.resize(n);
    max_radius_ = 0.0;
    min_radius_ = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const double r = p_.radius[i];
      const double m = contact::sphere_mass(scene_.species[p_.species[i]].material.density, r);
      p_.mass[i] = m;
      p_.inverse_mass[i] = 1.0 / m;
      p_.inverse_inertia[i] = 1.0 / (0.4 * m * r * r);
      max_radius_ = std::max(max_radius_, r);
      min_radius_ = std::min(min_radius_, r);
    }
    if (n == 0) min_radius_ = max_radius_ = 0.0;
    index_of_id_.assign(n, n);
    for (std::size_t i = 0; i < n; ++i) {
      if (p_.id[i] >= n || index_of_id_[p_.id[i]] != n) {
        throw drumix::Error("engine state", "particle ids must be 0..N-1, each once");
      }
      index_of_id_[p_.id[i]] = i;
    }

    skin_ = scene_.neighbours.skin;
    if (!(skin_ > 0.0)) throw drumix::Error("scene", "the neighbour skin must be positive");
    dt_ = scene_time_step(scene_);
    if (!(dt_ > 0.0) || !std::isfinite(dt_)) {
      throw drumix::Error("scene", "the time step must be positive");
    }
    const double tc = tables_.shortest_contact_time();
    if (std::isfinite(tc) && dt_ > tc / 20.0) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "time step %.3g s exceeds 1/20 of the shortest contact duration (%.3g s): "
                    "%.1f steps per contact",
                    dt_, tc, tc / dt_);
      warnings_.push_back(text);
    }

    // Forces four at a time where the model has lanes, the CPU AVX2 and the scene allows it;
    // the integration passes need only the CPU and the scene.
    bool force_lanes = false;
    bool integration_lanes = false;
#if DRUMIX_HAVE_LANES
    if constexpr (Model::kHasLanes)
      force_lanes = scene_.lane_forces && drumix::lanes::cpu_has_lanes();
    integration_lanes = scene_.lane_forces && drumix::lanes::cpu_has_lanes();
#endif
    integrator_.set_lanes(integration_lanes);
    pairs_.setup(params_, tables_, dt_, force_lanes, scene_.neighbours);
    walls_.setup(scene_.walls, params_, tables_, dt_, force_lanes,
                 scene_.neighbours.reference_search, time_);
  }

  void restore_from_state(const EngineState& s) {
    step_ = s.step;
    time_ = s.time;
    work_by_walls_ = s.work_by_walls;
    initial_energy_ = s.initial_energy;
    // Rebuild exactly as at the last build: same positions, same wall poses, no reordering
    // (the arrays are already in the order that build produced).
    const double now = time_;
    const std::vector<drumix::Vec3> current = p_.position;
    p_.position = p_.position_at_build;
    time_ = s.time_at_build;
    walls_.update_poses(time_);
    build_lists(/*reorder=*/false, /*keep_history=*/false);
    p_.position = current;
    time_ = now;
    time_at_build_ = s.time_at_build;
    builds_ = s.neighbour_builds;
    walls_.update_poses(time_);
    pairs_.sync_spheres();

    const auto index = [&](std::uint32_t id) {
      if (id >= index_of_id_.size()) {
        throw drumix::Error("engine state", "a contact history names particle " +
                                                std::to_string(id) + ", which does not exist");
      }
      return static_cast<std::uint32_t>(index_of_id_[id]);
    };
    for (const auto& h : s.pair_histories)
      pairs_.restore_history(index(h.id_a), index(h.id_b), h.values);
    for (const auto& h : s.wall_histories)
      walls_.restore_history(index(h.id), h.wall, h.group, h.values);
  }

  Scene scene_;
  Params params_;
  Particles p_;
  ContactTables tables_;
  double dt_ = 0.0;
  double time_ = 0.0;
  std::uint64_t step_ = 0;
  double skin_ = 0.001;
  double max_radius_ = 0.0;
  double min_radius_ = 0.0;
  std::vector<std::size_t> index_of_id_;
  std::vector<std::string> warnings_;
  int threads_ = 1;

  VerletIntegrator integrator_{p_};
  PairContacts<Model> pairs_{p_};
  WallContacts<Model> walls_{p_};
  BlockSchedule schedule_;
  // A build's new order of the beads and its sort keys, reused so a build allocates nothing.
  std::vector<std::uint32_t> scratch_order_;
  std::vector<std::uint64_t> scratch_keys_;

  double time_at_build_ = 0.0;
  std::uint64_t builds_ = 0;
  double work_by_walls_ = 0.0;
  double initial_energy_ = 0.0;
};

}  // namespace dem
