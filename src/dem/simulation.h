#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>
#include <type_traits>

#include "contact/contact_model.h"
#include "contact/kinematics.h"
#include "contact/normal_hertz.h"
#include "contact/normal_hooke.h"
#include "contact/rolling_none.h"
#include "contact/tangential_history.h"
#include "core/error.h"
#include "core/inline.h"
#include "core/lanes.h"
#include "core/parallel.h"
#include "core/random.h"
#include "core/ready_flag.h"
#include "dem/cell_grid.h"
#include "dem/contact_tables.h"
#include "dem/engine.h"
#include "dem/history_carry.h"
#include "dem/history_packing.h"
#include "dem/integration_lanes.h"
#include "dem/pair_list.h"
#include "dem/sphere.h"
#include "dem/wall_candidates.h"
#include "dem/wall_elements.h"
#include "geometry/element.h"

namespace dem {

template <class Model>
class Simulation final : public Engine {
 public:
  using History = typename Model::History;
  using Params = typename Model::Params;

  Simulation(const Scene& scene, const Params& params)
      : scene_(scene), params_(params), random_(scene.seed) {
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
    sync_spheres();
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
  bool uses_lanes() const override { return lanes_; }

  double time() const override { return time_; }
  double time_step() const override { return dt_; }
  std::uint64_t step_count() const override { return step_; }
  const Particles& particles() const override { return p_; }
  std::size_t index_of(std::uint32_t id) const override { return index_of_id_.at(id); }
  std::uint64_t neighbour_builds() const override { return builds_; }
  std::size_t neighbour_pairs() const override { return pairs_.size(); }
  const std::vector<std::string>& warnings() const override { return warnings_; }
  double shortest_contact_time() const override { return tables_.shortest_contact_time(); }

  std::size_t memory_bytes() const override {
    const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    std::size_t total = bytes(p_.id) + bytes(p_.species) + bytes(p_.particle_class) +
                        bytes(p_.radius) + bytes(p_.mass) + bytes(p_.inverse_mass) +
                        bytes(p_.inverse_inertia) + bytes(p_.position) + bytes(p_.velocity) +
                        bytes(p_.angular_velocity) + bytes(p_.force) + bytes(p_.torque) +
                        bytes(p_.position_at_build) + bytes(index_of_id_);
    total += bytes(pairs_.row_start) + bytes(pairs_.partner) + bytes(history_) + bytes(touching_);
    total += bytes(wall_candidates_.candidate_start) + bytes(wall_candidates_.candidate_element) +
             bytes(wall_candidates_.candidate_slot) + bytes(wall_candidates_.slot_start) +
             bytes(wall_candidates_.slot_group) + bytes(wall_history_) + bytes(slot_touching_) +
             bytes(slot_now_) + bytes(wall_near_) + bytes(wall_beads_) +
             bytes(chunk_wall_bead_start_);
    total += bytes(spheres_) + bytes(contact_q_) + bytes(contact_bead_) + bytes(pair_owner_);
    total += bytes(previous_pairs_.row_start) + bytes(previous_pairs_.partner) +
             bytes(previous_touching_);
    total += pair_list_builder_.memory_bytes() + bytes(scratch_order_) + bytes(scratch_keys_) +
             wall_candidate_builder_.memory_bytes();
    total += bytes(chunk_power_) + bytes(block_start_) + bytes(block_tail_) + bytes(chunk_work_) +
             bytes(block_share_) + bytes(block_work_) + bytes(block_busy_) + bytes(crossing_done_) +
             bytes(wall_bead_power_);
    for (const auto& c : crossing_) total += bytes(c.q) + bytes(c.bead) + bytes(c.forces);
    return total;
  }

  EngineState state() const override {
    EngineState s;
    s.step = step_;
    s.time = time_;
    static_cast<ParticleArrays&>(s) = p_;
    for (std::uint32_t i = 0; i < p_.size(); ++i) {
      for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q) {
        if (detail::is_zero(history_[q])) continue;
        const std::uint32_t a = p_.id[i];
        const std::uint32_t b = p_.id[pairs_.partner[q]];
        s.pair_histories.push_back(
            {std::min(a, b), std::max(a, b), detail::pack_history(history_[q])});
      }
      for (std::uint32_t q = wall_candidates_.slot_start[i]; q < wall_candidates_.slot_start[i + 1];
           ++q) {
        if (detail::is_zero(wall_history_[q])) continue;
        const auto& g = wall_elements_.groups[wall_candidates_.slot_group[q]];
        s.wall_histories.push_back(
            {p_.id[i], g.first, g.second, detail::pack_history(wall_history_[q])});
      }
    }
    s.time_at_build = time_at_build_;
    s.neighbour_builds = builds_;
    s.work_by_walls = work_by_walls_;
    s.initial_energy = initial_energy_;
    s.random = random_.state();
    return s;
  }

  EnergyBudget energy() const override {
    EnergyBudget e;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      e.translational += 0.5 * p_.mass[i] * p_.velocity[i].squaredNorm();
      e.rotational += 0.5 / p_.inverse_inertia[i] * p_.angular_velocity[i].squaredNorm();
      e.gravitational -= p_.mass[i] * scene_.gravity.dot(p_.position[i]);
    }
    for_each_pair_contact(
        [&](std::uint32_t i, std::uint32_t j, std::uint32_t q, const contact::PairKinematics& k) {
          e.elastic += Model::elastic_energy(
              pair_coefficients(p_.particle_class[i], p_.particle_class[j]), k, history_[q]);
        });
    for_each_wall_contact([&](std::uint32_t i, std::uint32_t slot, const WallElementRef& element,
                              const contact::PairKinematics& k, const drumix::Vec3&) {
      e.elastic += Model::elastic_energy(
          wall_coefficients(p_.particle_class[i], scene_.walls[element.wall].material), k,
          wall_history_[slot]);
    });
    e.work_by_walls = work_by_walls_;
    e.dissipated = initial_energy_ + work_by_walls_ - e.total();
    return e;
  }

  std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts() const override {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for_each_pair_contact(
        [&](std::uint32_t i, std::uint32_t j, std::uint32_t, const contact::PairKinematics&) {
          out.emplace_back(std::min(p_.id[i], p_.id[j]), std::max(p_.id[i], p_.id[j]));
        });
    std::sort(out.begin(), out.end());
    return out;
  }

  std::size_t wall_contact_count() const override {
    std::size_t n = 0;
    for_each_wall_contact([&](std::uint32_t, std::uint32_t, const WallElementRef&,
                              const contact::PairKinematics&, const drumix::Vec3&) { ++n; });
    return n;
  }

 private:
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

  void setup() {
    const std::size_t n = p_.size();
    tables_ = ContactTables(scene_, p_);
    // The model's coefficients of every pair of classes and every class and wall material.
    const std::size_t classes = tables_.class_count();
    const std::size_t wall_materials = tables_.wall_material_count();
    pair_coefficients_.clear();
    wall_coefficients_.clear();
    for (std::size_t a = 0; a < classes; ++a) {
      for (std::size_t b = 0; b < classes; ++b) {
        const auto& t = tables_.pair(static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b));
        pair_coefficients_.push_back(Model::coefficients(params_, t.material, t.quantities));
      }
      for (std::size_t w = 0; w < wall_materials; ++w) {
        const auto& t = tables_.wall(static_cast<std::uint16_t>(a), w);
        wall_coefficients_.push_back(Model::coefficients(params_, t.material, t.quantities));
      }
    }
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

    lanes_ = false;
    integration_lanes_ = false;
#if DRUMIX_HAVE_LANES
    if constexpr (Model::kHasLanes) lanes_ = scene_.lane_forces && drumix::lanes::cpu_has_lanes();
    integration_lanes_ = scene_.lane_forces && drumix::lanes::cpu_has_lanes();
#endif

    wall_elements_ = collect_wall_elements(scene_.walls);
    // Without a mesh (the analytic drum), or for the oracle, every candidate goes to its exact
    // query: no first pass.
    mark_walls_ =
        !scene_.neighbours.reference_search &&
        std::any_of(wall_elements_.distance_bounds.begin(), wall_elements_.distance_bounds.end(),
                    [](const geometry::DistanceBound& b) { return !b.none(); });
    poses_.assign(scene_.walls.size(), WallPose{});
    update_wall_poses();
  }

  void restore_from_state(const EngineState& s) {
    step_ = s.step;
    time_ = s.time;
    random_.set_state(s.random);
    work_by_walls_ = s.work_by_walls;
    initial_energy_ = s.initial_energy;
    // Rebuild exactly as at the last build: same positions, same wall poses, no reordering
    // (the arrays are already in the order that build produced).
    const double now = time_;
    const std::vector<drumix::Vec3> current = p_.position;
    p_.position = p_.position_at_build;
    time_ = s.time_at_build;
    update_wall_poses();
    build_lists(/*reorder=*/false, /*keep_history=*/false);
    p_.position = current;
    time_ = now;
    time_at_build_ = s.time_at_build;
    builds_ = s.neighbour_builds;
    update_wall_poses();
    sync_spheres();

    const auto index = [&](std::uint32_t id) {
      if (id >= index_of_id_.size()) {
        throw drumix::Error("engine state", "a contact history names particle " +
                                                std::to_string(id) + ", which does not exist");
      }
      return static_cast<std::uint32_t>(index_of_id_[id]);
    };
    for (const auto& h : s.pair_histories) {
      const std::uint32_t i = index(h.id_a);
      const std::uint32_t j = index(h.id_b);
      const std::uint32_t a = std::min(i, j);
      const std::uint32_t b = std::max(i, j);
      const auto first = pairs_.partner.begin() + pairs_.row_start[a];
      const auto last = pairs_.partner.begin() + pairs_.row_start[a + 1];
      const auto it = std::lower_bound(first, last, b);
      if (it == last || *it != b) {
        throw drumix::Error("engine state", "a pair history has no neighbour-list entry");
      }
      const auto q = static_cast<std::size_t>(it - pairs_.partner.begin());
      history_[q] = detail::unpack_history<History>(h.values);
      touching_[q] = 1;
    }
    for (const auto& h : s.wall_histories) {
      const std::size_t i = index(h.id);
      bool found = false;
      for (std::uint32_t q = wall_candidates_.slot_start[i]; q < wall_candidates_.slot_start[i + 1];
           ++q) {
        if (wall_elements_.groups[wall_candidates_.slot_group[q]] ==
            std::make_pair(h.wall, h.group)) {
          wall_history_[q] = detail::unpack_history<History>(h.values);
          slot_touching_[q] = 1;
          found = true;
        }
      }
      if (!found) throw drumix::Error("engine state", "a wall history has no candidate entry");
    }
  }

  // ---- stepping ----

  void step() {
    const double half = 0.5 * dt_;
    const std::size_t n = p_.size();
    // The largest squared displacement since the last build is taken in the same pass, which
    // reads the positions anyway.
    double max_sq = 0.0;
    double sum_sq = 0.0;  // std::max drops a NaN; a sum keeps it for needs_rebuild to see
    // (max is exact in any order; of the sum only whether it is finite is used)
    // With lanes, the beads up to a multiple of four four at a time (the same bits), the rest
    // one at a time.
    const std::size_t in_lanes = integration_lanes_ ? n - n % 4 : 0;
#if DRUMIX_HAVE_LANES
    if (in_lanes > 0) {
      const IntegrationArrays arrays = integration_arrays();
      // On several threads each takes the block of beads it had in the last step's forces
      // (parallel_forces), whose arrays its core's caches still hold; before the first, equal
      // shares.
      DRUMIX_OMP(omp parallel num_threads(threads_) if (threads_ > 1)
                     reduction(max : max_sq) reduction(+ : sum_sq)) {
        const auto t = static_cast<std::size_t>(drumix::thread_index());
        const auto team = static_cast<std::size_t>(drumix::team_size());
        const bool split = team > 1 && team == static_cast<std::size_t>(bead_split_team_);
        const std::size_t first = split ? block_start_[t] : in_lanes / 4 * t / team * 4;
        const std::size_t end = split ? block_start_[t + 1] : in_lanes / 4 * (t + 1) / team * 4;
        if (first < std::min(end, in_lanes)) {
          const Displacement d =
              kick_drift_lanes(arrays, first, std::min(end, in_lanes), half, dt_);
          max_sq = std::max(max_sq, d.max_sq);
          sum_sq += d.sum_sq;
        }
      }
    }
#endif
    for (std::size_t i = in_lanes; i < n; ++i) {
      p_.velocity[i] += half * p_.inverse_mass[i] * p_.force[i];
      p_.position[i] += dt_ * p_.velocity[i];
      p_.angular_velocity[i] += half * p_.inverse_inertia[i] * p_.torque[i];
      p_.force[i] = drumix::Vec3::Zero();
      p_.torque[i] = drumix::Vec3::Zero();
      const drumix::Vec3& x = p_.position[i];
      spheres_[i].x = x.x();
      spheres_[i].y = x.y();
      spheres_[i].z = x.z();
      const double moved_sq = (x - p_.position_at_build[i]).squaredNorm();
      max_sq = std::max(max_sq, moved_sq);
      sum_sq += moved_sq;
    }
    if (!std::isfinite(sum_sq)) max_sq = sum_sq;
    ++step_;
    time_ = static_cast<double>(step_) * dt_;
    update_wall_poses();
    if (needs_rebuild(max_sq)) rebuild();
    // The closing half kick of the beads in lanes runs as their forces are done.
    compute_forces(/*update_history=*/true, /*cleared=*/true, /*kick_end=*/in_lanes);
    for (std::size_t i = in_lanes; i < n; ++i) {
      p_.velocity[i] += half * p_.inverse_mass[i] * p_.force[i];
      p_.angular_velocity[i] += half * p_.inverse_inertia[i] * p_.torque[i];
    }
  }

  void update_wall_poses() { dem::update_wall_poses(scene_.walls, time_, poses_); }

#if DRUMIX_HAVE_LANES
  IntegrationArrays integration_arrays() {
    static_assert(sizeof(drumix::Vec3) == 3 * sizeof(double), "Vec3 arrays read as 3n doubles");
    return {p_.inverse_mass.data(),
            p_.inverse_inertia.data(),
            p_.radius.data(),
            p_.force.data()->data(),
            p_.torque.data()->data(),
            p_.position_at_build.data()->data(),
            p_.velocity.data()->data(),
            p_.position.data()->data(),
            p_.angular_velocity.data()->data(),
            spheres_.data()};
  }
#endif

  // `max_sq`: the largest squared particle displacement since the last build [m2].
  bool needs_rebuild(double max_sq) const {
    if (!std::isfinite(max_sq)) {
      throw drumix::Error("simulation", "a particle position became non-finite at step " +
                                            std::to_string(step_) +
                                            " (t = " + std::to_string(time_) +
                                            " s): the time step is too large for the contacts");
    }
    double wall_shift = 0.0;
    for (std::size_t w = 0; w < scene_.walls.size(); ++w) {
      if (wall_elements_.moving_bounds[w].is_empty() || !poses_[w].active) continue;
      wall_shift =
          std::max(wall_shift, scene_.walls[w].motion.max_displacement(
                                   wall_elements_.moving_bounds[w], time_at_build_, time_));
    }
    return std::sqrt(max_sq) + wall_shift > 0.5 * skin_;
  }

  void rebuild() { build_lists(scene_.neighbours.reorder, /*keep_history=*/true); }

  // Neighbour list and wall candidates from the current positions and wall poses; with
  // keep_history the histories of the old lists move to the new ones (keyed by particle ids).
  void build_lists(bool reorder, bool keep_history) {
    const std::size_t n = p_.size();
    const double cell_size = 2.0 * min_radius_ + skin_;
    const CellGrid grid(p_.position, std::max(cell_size, 1e-9), 8 * n + 64);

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
    sync_spheres();  // the pair search reads them

    // Old lists, indexed by the old slots: new slot i was old slot order[i].
    // The pair lists swap with the previous build's: the old ones are read for the histories,
    // and their buffers (with the capacity the last build gave them) take the new ones, so a
    // build does not allocate and page-fault megabytes afresh. The histories (24 bytes a list
    // entry) are moved instead, to keep the engine's memory per bead low.
    std::swap(pairs_, previous_pairs_);
    std::swap(touching_, previous_touching_);
    const std::vector<History> old_history = std::move(history_);
    std::vector<std::uint32_t> old_slot_start = std::move(wall_candidates_.slot_start);
    std::vector<std::uint32_t> old_slot_group = std::move(wall_candidates_.slot_group);
    std::vector<History> old_wall_history = std::move(wall_history_);
    std::vector<std::uint8_t> old_slot_touching = std::move(slot_touching_);

    if (scene_.neighbours.reference_search) {
      build_pair_list_by_brute_force(spheres_, skin_, pairs_);
    } else {
      pair_list_builder_.build(grid, spheres_, skin_, threads_, pairs_);
    }
    if (lanes_) {
      pair_owner_.resize(pairs_.size());
      for (std::uint32_t i = 0; i < n; ++i) {
        std::fill(pair_owner_.begin() + pairs_.row_start[i],
                  pair_owner_.begin() + pairs_.row_start[i + 1], i);
      }
    }
    // Without keep_history (a restore) the histories start from zero: nothing to carry over.
    const PairList no_old_pairs;
    const std::vector<std::uint32_t> no_old_slots;
    const bool keep_only_overlapping =
        scene_.neighbours.separated_history == SeparatedHistory::kKeepUntilRebuild;
    const auto keep = [&](std::uint32_t i, std::uint32_t j) {
      const double sum = p_.radius[i] + p_.radius[j];
      return !(keep_only_overlapping &&
               (p_.position[i] - p_.position[j]).squaredNorm() >= sum * sum);
    };
    carry_pair_histories(pairs_, order, keep_history ? previous_pairs_ : no_old_pairs, old_history,
                         previous_touching_, keep, threads_, history_, touching_);

    // Until the next build a bead moves, and the walls move, by at most half the skin in all
    // (needs_rebuild): an element farther than R + skin / 2 cannot reach the bead before then.
    // (A pair needs the whole skin, as both of its beads move.) The slack covers the roundings
    // of the two distance computations.
    const double wall_margin = 0.5 * skin_ * (1.0 + 1e-6);
    if (scene_.neighbours.reference_search) {
      list_every_wall_element(wall_elements_, poses_, n, wall_candidates_);
    } else {
      wall_candidate_builder_.build(grid, scene_.walls, wall_elements_, poses_, time_, p_.position,
                                    p_.radius, max_radius_, wall_margin, wall_candidates_,
                                    threads_);
    }
    carry_wall_histories(wall_candidates_, order, keep_history ? old_slot_start : no_old_slots,
                         old_slot_group, old_wall_history, old_slot_touching, wall_history_,
                         slot_touching_);
    slot_now_.assign(wall_candidates_.slot_group.size(), 0);
    wall_near_.assign(wall_candidates_.candidate_element.size(), 0);
    // The beads with wall candidates, in order, and where each chunk of kChunk beads starts
    // among them (compute_forces).
    wall_beads_.clear();
    chunk_wall_bead_start_.assign(1, 0);
    for (std::uint32_t i = 0; i < n; ++i) {
      if (wall_candidates_.candidate_start[i] != wall_candidates_.candidate_start[i + 1]) {
        wall_beads_.push_back(i);
      }
      if ((i + 1) % kChunk == 0 || i + 1 == n) {
        chunk_wall_bead_start_.push_back(static_cast<std::uint32_t>(wall_beads_.size()));
      }
    }

    p_.position_at_build = p_.position;
    time_at_build_ = time_;
    ++builds_;
    bead_split_team_ = 0;
    sync_spheres();
  }

  // ---- forces ----

  // The forces and torques of all beads from their contacts, walls and gravity. `cleared`: the
  // step's opening pass has already set them to zero (in the same pass that read them last),
  // which spares a pass over both arrays. Beads 0 .. kick_end - 1 (a multiple of four, beads in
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
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    chunk_power_.assign(chunks, 0.0);
    if (threads_ > 1) {
      parallel_forces(update_history, kick_end);
    } else {
      detect_pair_contacts();
      pair_forces(update_history);
      // Gravity, then the walls, bead by bead. The walls' power is summed per fixed chunk of
      // beads and the chunks in order, so the work done by the walls is the same on any thread
      // count.
      for (std::size_t c = 0; c < chunks; ++c) {
        const std::uint32_t first = static_cast<std::uint32_t>(c * kChunk);
        const std::uint32_t last = static_cast<std::uint32_t>(std::min(n, (c + 1) * kChunk));
        add_gravity(first, last);
        chunk_power_[c] = wall_forces_of(chunk_wall_bead_start_[c], chunk_wall_bead_start_[c + 1],
                                         update_history, nullptr);
      }
      kick_beads(0, kick_end);
    }
    if (update_history) {
      double power = 0.0;
      for (const double p : chunk_power_) power += p;
      work_by_walls_ += power * dt_;
    }
  }

  // compute_forces on several threads, with the same result bit for bit, in one parallel region.
  // The serial pair forces (detect_pair_contacts + pair_forces) add contact (i, j) (i < j, rows
  // by i) to bead j at once (force[j] -= F) and to bead i with the rest of i's row; so bead b
  // gets -F of its contacts as a partner in row order, then the sum of its own row, then gravity
  // and its walls. Here each thread takes a block of consecutive beads (about equal shares of
  // the whole step's work, split_beads) and runs that same order over it, except for the few
  // contacts whose partner lies in a later block (near a block boundary, as the beads are sorted
  // along the cell grid): (A) each thread computes those first and keeps them; (B) once every
  // earlier block has done (A), each thread adds the ones aimed at its block, from earlier
  // blocks in row order, then runs its rows, taking the kept forces where its own contacts cross
  // out. Its beads' forces are then complete: the same thread adds gravity and their walls and
  // kicks them, with no barrier in between (a thread reads no bead of an earlier block, and the
  // later blocks' beads it reads in (A) are kicked only after (A); in (B) it reads none of
  // them, not even in the dropped lanes of its crossing contacts, lane_forces_with). Every bead
  // thus sums in the serial order, and every contact is computed once.
  void parallel_forces(bool update_history, std::size_t kick_end) {
    const std::uint32_t n = static_cast<std::uint32_t>(p_.size());
    const std::size_t entries = pairs_.size();
    if (contact_q_.size() < entries) contact_q_.resize(entries);
    if (contact_bead_.size() < entries) contact_bead_.resize(entries);
    if (wall_bead_power_.size() < wall_beads_.size()) wall_bead_power_.resize(wall_beads_.size());
    const std::uint32_t* row_start = pairs_.row_start.data();
    const std::uint32_t* partner = pairs_.partner.data();
    drumix::Vec3* force = p_.force.data();
    drumix::Vec3* torque = p_.torque.data();
    const std::uint64_t generation = ++forces_generation_;

    chunk_work_.resize((p_.size() + kChunk - 1) / kChunk);
    DRUMIX_OMP(omp parallel num_threads(threads_)) {
      const int team = drumix::team_size();
      const auto t = static_cast<std::size_t>(drumix::thread_index());
      // (Every thread reads bead_split_team_ before the single below can change it.)
      if (bead_split_team_ != team) {
        chunk_works();                                 // (an implicit barrier)
        DRUMIX_OMP(omp single) { split_beads(team); }  // (an implicit barrier)
        // Each thread finds its new block's tail.
        block_tail_[t] = first_crossing_row(block_start_[t], block_start_[t + 1]);
      }
      const auto started = std::chrono::steady_clock::now();  // (about 30 ns)
      const std::uint32_t first_bead = block_start_[t];
      const std::uint32_t end_bead = block_start_[t + 1];
      // The block's touching pairs, in its own parts of contact_q_ and contact_bead_: first those
      // of its tail, the rows from the first one with a partner in a later block, which the
      // later blocks wait for; then those of the rows before.
      const std::uint32_t tail_bead = block_tail_[t];
      std::uint32_t* tail_q = contact_q_.data() + row_start[tail_bead];
      std::uint32_t* tail_bead_of = contact_bead_.data() + row_start[tail_bead];
      const std::uint32_t tail_contacts =
          detect_contacts_any(tail_bead, end_bead, tail_q, tail_bead_of);
      // (A) The contacts reaching into a later block.
      BlockCrossing& crossing = crossing_[t];
      crossing.q.clear();
      crossing.bead.clear();
      for (std::uint32_t k = 0; k < tail_contacts; ++k) {
        if (partner[tail_q[k]] < end_bead) continue;
        crossing.q.push_back(tail_q[k]);
        crossing.bead.push_back(tail_bead_of[k]);
      }
      crossing_forces_any(crossing, update_history);
      crossing_done_[t].set(generation);
      std::uint32_t* head_q = contact_q_.data() + row_start[first_bead];
      std::uint32_t* head_bead_of = contact_bead_.data() + row_start[first_bead];
      const std::uint32_t head_contacts =
          detect_contacts_any(first_bead, tail_bead, head_q, head_bead_of);
      // (B) First what earlier blocks' rows gave this block's beads, in row order...
      for (std::size_t s = 0; s < t; ++s) {
        crossing_done_[s].wait_for(generation);
        for (const CrossingForce& c : crossing_[s].forces) {
          if (c.j < first_bead || c.j >= end_bead) continue;
          force[c.j] -= c.force_i;
          torque[c.j] += c.torque_j;
        }
      }
      // ... then this block's rows, as pair_forces runs them (none before the tail crosses out),
      run_contacts_any(head_q, head_bead_of, head_contacts, update_history, end_bead, nullptr);
      run_contacts_any(tail_q, tail_bead_of, tail_contacts, update_history, end_bead,
                       crossing.forces.data());
      // ... then gravity and the walls, as compute_forces adds them, and the kick.
      add_gravity(first_bead, end_bead);
      block_wall_forces(first_bead, end_bead, update_history);
      kick_beads(first_bead, std::min<std::size_t>(end_bead, kick_end));
      block_busy_[t] +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    }
    // The chunks that two threads shared: their beads' powers summed in order, as one thread
    // sums a whole chunk.
    for (std::size_t k = 1; k + 1 < block_start_.size(); ++k) {
      const std::uint32_t b = block_start_[k];
      if (b % kChunk == 0 || b >= n) continue;
      const std::size_t c = b / kChunk;
      double power = 0.0;
      for (std::uint32_t w = chunk_wall_bead_start_[c]; w < chunk_wall_bead_start_[c + 1]; ++w) {
        power += wall_bead_power_[w];
      }
      chunk_power_[c] = power;
    }
  }

  // Gravity and the walls of beads first .. end - 1 (a thread's block): a chunk wholly inside
  // gets its walls' power into chunk_power_, the beads of a chunk the block shares with another
  // theirs into wall_bead_power_ (parallel_forces sums them).
  void block_wall_forces(std::uint32_t first, std::uint32_t end, bool update_history) {
    if (first >= end) return;
    const std::uint32_t* wall_bead = wall_beads_.data();
    for (std::size_t c = first / kChunk; c <= (end - 1) / kChunk; ++c) {
      const std::uint32_t chunk_first = static_cast<std::uint32_t>(c * kChunk);
      const std::uint32_t chunk_end =
          static_cast<std::uint32_t>(std::min(p_.size(), (c + 1) * kChunk));
      std::uint32_t w_first = chunk_wall_bead_start_[c];
      std::uint32_t w_end = chunk_wall_bead_start_[c + 1];
      if (first <= chunk_first && chunk_end <= end) {
        chunk_power_[c] = wall_forces_of(w_first, w_end, update_history, nullptr);
        continue;
      }
      w_first = static_cast<std::uint32_t>(
          std::lower_bound(wall_bead + w_first, wall_bead + w_end, first) - wall_bead);
      w_end = static_cast<std::uint32_t>(
          std::lower_bound(wall_bead + w_first, wall_bead + w_end, end) - wall_bead);
      wall_forces_of(w_first, w_end, update_history, wall_bead_power_.data());
    }
  }

  // Thread k's block for a team of `team`, from block_start_[k] to block_start_[k + 1] (n for
  // the last): runs of consecutive beads (multiples of kBlockAlign, so that two threads share
  // hardly a cache line of the bead arrays, and no group of four in lanes) with about equal shares
  // of parallel_forces' work, from bead_work() and chunk_work_ (its sums per chunk, which
  // chunk_works() fills).
  void split_beads(int team) {
    const auto threads = static_cast<std::size_t>(team);
    // Each thread's share of the estimated work: equal at first, then corrected by how long each
    // took since the last split for the work it had. The estimate's costs vary from one region
    // of a bed to another (the walls cost more where they are meshes, say), and the blocks,
    // whatever they are, give the same bits.
    if (block_share_.size() != threads) {
      block_share_.assign(threads, 1.0 / team);
      block_work_.assign(threads, 0.0);
    } else {
      std::vector<double> rate(threads, 0.0);
      double rate_sum = 0.0;
      bool measured = true;
      for (std::size_t k = 0; k < threads; ++k) {
        measured = measured && block_busy_[k] > 0.0 && block_work_[k] > 0.0;
        if (measured) rate[k] = block_work_[k] / block_busy_[k];
        rate_sum += rate[k];
      }
      for (std::size_t k = 0; k < threads; ++k) {
        // Halfway to the shares that would have taken equal times; equal again when a block
        // was empty (too few beads for the team), which gives nothing to correct from.
        block_share_[k] = measured ? 0.5 * block_share_[k] + 0.5 * rate[k] / rate_sum : 1.0 / team;
      }
    }
    block_busy_.assign(threads, 0.0);
    const std::uint32_t n = static_cast<std::uint32_t>(p_.size());
    double total = 0.0;
    for (const double w : chunk_work_) total += w;
    block_start_.assign(threads + 1, n);
    block_start_[0] = 0;
    std::vector<double> work_before(threads + 1, total);  // at each block's start
    work_before[0] = 0.0;
    double before = 0.0;  // the work of beads 0 .. i - 1
    double target = 0.0;
    std::uint32_t i = 0;
    for (std::size_t k = 1; k < threads; ++k) {
      target += total * block_share_[k - 1];
      while (i < n) {
        const std::size_t c = i / kChunk;
        if (i % kChunk == 0 && before + chunk_work_[c] <= target) {  // a whole chunk
          before += chunk_work_[c];
          i = static_cast<std::uint32_t>(std::min<std::size_t>(n, (c + 1) * kChunk));
        } else if (before + bead_work(i) <= target) {
          before += bead_work(i++);
        } else {
          break;
        }
      }
      block_start_[k] = std::max(block_start_[k - 1], i - i % kBlockAlign);
      work_before[k] = before;
    }
    for (std::size_t k = 0; k < threads; ++k) block_work_[k] = work_before[k + 1] - work_before[k];
    // What each thread of parallel_forces keeps.
    crossing_.resize(threads);
    block_tail_.resize(threads);
    if (crossing_done_.size() < threads) crossing_done_ = std::vector<drumix::ReadyFlag>(threads);
    bead_split_team_ = team;
  }

  // The estimated work of bead i in parallel_forces, from what the last build left: its list
  // entries (each tested for overlap), the touching ones among them (each a force), its wall
  // candidates and the bead itself (gravity and the kick), weighed by what each cost on one core
  // of the bi-disperse configuration C bed (docs/benchmarks.md).
  double bead_work(std::uint32_t i) const {
    const std::uint32_t* row_start = pairs_.row_start.data();
    const std::uint32_t* candidate_start = wall_candidates_.candidate_start.data();
    std::uint32_t touching_entries = 0;
    for (std::uint32_t q = row_start[i]; q < row_start[i + 1]; ++q)
      touching_entries += touching_[q];
    return kEntryCost * (row_start[i + 1] - row_start[i]) + kContactCost * touching_entries +
           kCandidateCost * (candidate_start[i + 1] - candidate_start[i]) + kBeadCost;
  }

  // chunk_work_: each chunk's bead_work summed, shared out among the team of the parallel
  // region that calls it.
  void chunk_works() {
    const std::size_t n = p_.size();
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    DRUMIX_OMP(omp for schedule(static))
    for (std::size_t c = 0; c < chunks; ++c) {
      double w = 0.0;
      for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
        w += bead_work(static_cast<std::uint32_t>(i));
      }
      chunk_work_[c] = w;
    }
  }

  // The first row of beads first .. end - 1 whose last (largest) partner lies at or beyond end:
  // the block's tail in parallel_forces (end if none).
  std::uint32_t first_crossing_row(std::uint32_t first, std::uint32_t end) const {
    const std::uint32_t* row_start = pairs_.row_start.data();
    for (std::uint32_t b = first; b < end; ++b) {
      if (row_start[b + 1] > row_start[b] && pairs_.partner[row_start[b + 1] - 1] >= end) return b;
    }
    return end;
  }

  void add_gravity(std::uint32_t first, std::uint32_t end) {
    for (std::uint32_t i = first; i < end; ++i) p_.force[i] += p_.mass[i] * scene_.gravity;
  }

  // The closing half kick of beads first .. end - 1 (in lanes; a multiple of four apart).
  void kick_beads([[maybe_unused]] std::size_t first, [[maybe_unused]] std::size_t end) {
#if DRUMIX_HAVE_LANES
    if (first < end) kick_lanes(integration_arrays(), first, end, 0.5 * dt_);
#endif
  }

  // The wall forces of wall_beads_[w_first .. w_end - 1]: pass 1, then pass 2; returns their
  // power [W], the sum bead after bead, and with `bead_power` keeps each bead's there too.
  double wall_forces_of(std::uint32_t w_first, std::uint32_t w_end, bool update_history,
                        double* bead_power) {
#if DRUMIX_HAVE_LANES
    if (lanes_) return wall_forces_of_avx2(w_first, w_end, update_history, bead_power);
#endif
    return wall_forces_of_any(w_first, w_end, update_history, bead_power);
  }
  DRUMIX_ALWAYS_INLINE double wall_forces_of_any(std::uint32_t w_first, std::uint32_t w_end,
                                                 bool update_history, double* bead_power) {
    double power = 0.0;
    const std::uint32_t* wall_bead = wall_beads_.data();
    if (mark_walls_) {
      for (std::uint32_t b = w_first; b < w_end; ++b) mark_near_walls(wall_bead[b]);
    }
    for (std::uint32_t b = w_first; b < w_end; ++b) {
      const double p = wall_forces(wall_bead[b], update_history);
      if (bead_power != nullptr) bead_power[b] = p;
      power += p;
    }
    return power;
  }
#if DRUMIX_HAVE_LANES
  // The same compiled for AVX2 (where the CPU has it): the scalar code, in VEX encoding.
  DRUMIX_LANES_ENTRY double wall_forces_of_avx2(std::uint32_t w_first, std::uint32_t w_end,
                                                bool update_history, double* bead_power) {
    return wall_forces_of_any(w_first, w_end, update_history, bead_power);
  }
#endif

  // Pass 1 of the wall forces of bead i: which of its candidates are within reach now, into
  // wall_near_, with their elements fetched into the cache. The elements are large (a mesh
  // triangle carries its neighbours' edge and vertex directions) and a bed touches them in no
  // order the cache can guess: reading each one only when its contact is computed cost half
  // the wall forces' time in cache misses.
  DRUMIX_ALWAYS_INLINE void mark_near_walls(std::uint32_t i) {
    const drumix::Vec3& position = p_.position[i];
    const double radius = p_.radius[i];
    // The bead's centre in the frame of the last wall seen: a bead's candidates come by group,
    // so by wall.
    std::uint32_t body_wall = std::numeric_limits<std::uint32_t>::max();
    drumix::Vec3 body = drumix::Vec3::Zero();
    for (std::uint32_t c = wall_candidates_.candidate_start[i];
         c < wall_candidates_.candidate_start[i + 1]; ++c) {
      const std::uint32_t e = wall_candidates_.candidate_element[c];
      const std::uint32_t wall = wall_elements_.wall_of[e];
      if (wall != body_wall) {
        body = poses_[wall].to_body(scene_.walls[wall].motion.origin, position);
        body_wall = wall;
      }
      // Most candidates are out of reach: the exact query would reject them, at more cost.
      // (A primitive has no bound, all zero: always near, and straight to its exact query.)
      const geometry::DistanceBound::Parts d = wall_elements_.distance_bounds[e].parts(body);
      const bool near = !geometry::DistanceBound::beyond(d, radius);
      wall_near_[c] = near;
      // A centre over the triangle's face needs only the bound (element_closest_point); the
      // others go to the exact query, which reads the element.
      if (near && d.outside > 0.0) {
        // A triangle's vertices and edge directions lead the element; its kind (the variant's
        // index) comes after the vertex directions, which only a vertex contact reads.
        const char* element = reinterpret_cast<const char*>(&wall_elements_.elements[e]);
        __builtin_prefetch(element);
        __builtin_prefetch(element + 64);
        __builtin_prefetch(element + 128);
        __builtin_prefetch(element + sizeof(geometry::WallElement) - 1);
      }
    }
  }

  // Pass 2: the wall contacts of bead i, added to its force and torque; returns their power [W].
  DRUMIX_ALWAYS_INLINE double wall_forces(std::uint32_t i, bool update_history) {
    double power = 0.0;
    const contact::ParticleState pi{p_.position[i], p_.velocity[i], p_.angular_velocity[i],
                                    p_.radius[i]};
    for (std::uint32_t c = wall_candidates_.candidate_start[i];
         c < wall_candidates_.candidate_start[i + 1]; ++c) {
      if (mark_walls_ && !wall_near_[c]) continue;
      const std::uint32_t e = wall_candidates_.candidate_element[c];
      const std::uint32_t wall = wall_elements_.wall_of[e];
      const WallPose& pose = poses_[wall];
      const std::uint32_t slot = wall_candidates_.candidate_slot[c];
      // One contact per flat surface: where a bead sits exactly over a seam of a triangulated
      // plane, both triangles may claim it; the first one of the group acts.
      if (!pose.active || slot_now_[slot]) continue;
      const drumix::Vec3 body = pose.to_body(scene_.walls[wall].motion.origin, pi.position);
      drumix::Vec3 point;
      drumix::Vec3 wall_velocity;
      contact::PairKinematics k;
      if (!wall_contact(e, wall, pose, pi, body, k, point, wall_velocity)) continue;
      slot_now_[slot] = 1;
      const auto f = Model::force(
          params_, wall_coefficients(p_.particle_class[i], scene_.walls[wall].material), k, dt_,
          update_history, wall_history_[slot]);
      p_.force[i] += f.force_i;
      p_.torque[i] += f.torque_i;
      power += f.force_i.dot(wall_velocity);
    }
    // Primitive and mesh wall histories end as soon as the contact does (spec §6).
    for (std::uint32_t s = wall_candidates_.slot_start[i]; s < wall_candidates_.slot_start[i + 1];
         ++s) {
      if (slot_touching_[s] && !slot_now_[s]) wall_history_[s] = History{};
      slot_touching_[s] = slot_now_[s];
      slot_now_[s] = 0;
    }
    return power;
  }

  // Pass 1 of the pair forces: which listed pairs overlap now, into contact_q_ and contact_bead_.
  void detect_pair_contacts() {
    // At most one contact per list entry.
    if (contact_q_.size() < pairs_.size()) contact_q_.resize(pairs_.size());
    if (contact_bead_.size() < pairs_.size()) contact_bead_.resize(pairs_.size());
    contact_count_ = detect_contacts_any(0, static_cast<std::uint32_t>(p_.size()),
                                         contact_q_.data(), contact_bead_.data());
  }

  // A contact of parallel_forces' block that reaches into a later block: its partner and its
  // forces.
  struct CrossingForce {
    std::uint32_t j;
    drumix::Vec3 force_i;
    drumix::Vec3 torque_i;
    drumix::Vec3 torque_j;
  };
  // A block's contacts into later blocks, in row order: list entries, beads i, forces.
  struct BlockCrossing {
    std::vector<std::uint32_t> q;
    std::vector<std::uint32_t> bead;
    std::vector<CrossingForce> forces;
  };

  // The forces of a block's contacts into later blocks (parallel_forces' step A), four at a time
  // where the CPU and the model allow (the same bits).
  void crossing_forces_any(BlockCrossing& crossing, bool update_history) {
    crossing.forces.clear();
#if DRUMIX_HAVE_LANES
    if constexpr (Model::kHasLanes) {
      if (lanes_ && update_history) {
        crossing_forces_lanes(crossing);
        return;
      }
    }
#endif
    for (std::size_t k = 0; k < crossing.q.size(); ++k) {
      const std::uint32_t i = crossing.bead[k];
      const std::uint32_t q = crossing.q[k];
      const contact::ParticleState pi{p_.position[i], p_.velocity[i], p_.angular_velocity[i],
                                      p_.radius[i]};
      const auto f = pair_force(i, pi, q, update_history);
      crossing.forces.push_back({pairs_.partner[q], f.force_i, f.torque_i, f.torque_j});
    }
  }
#if DRUMIX_HAVE_LANES
  DRUMIX_LANES_ENTRY void crossing_forces_lanes(BlockCrossing& crossing) {
    using namespace drumix::lanes;
    const auto count = static_cast<std::uint32_t>(crossing.q.size());
    LaneForceRows f[kWidth];
    std::uint32_t j[kWidth];
    for (std::uint32_t first = 0; first < count; first += kWidth) {
      // (Every partner lies below the no-bead mark: every history is written.)
      lane_forces_of(crossing.q.data(), crossing.bead.data(), first, count,
                     std::numeric_limits<std::uint32_t>::max(), f, j);
      for (std::uint32_t l = 0; l < kWidth && first + l < count; ++l) {
        crossing.forces.push_back({j[l], Eigen::Map<const drumix::Vec3>(f[l].force_i),
                                   Eigen::Map<const drumix::Vec3>(f[l].torque_i),
                                   Eigen::Map<const drumix::Vec3>(f[l].torque_j)});
      }
    }
  }
#endif

  // detect_contacts, four list entries at a time where the CPU allows (the same result).
  std::uint32_t detect_contacts_any(std::uint32_t first_bead, std::uint32_t end_bead,
                                    std::uint32_t* q_out, std::uint32_t* bead_out) {
#if DRUMIX_HAVE_LANES
    if (lanes_) return detect_contacts_lanes(first_bead, end_bead, q_out, bead_out);
#endif
    return detect_contacts(first_bead, end_bead, q_out, bead_out);
  }

  // Whether list entry q (of bead i) overlaps now; updates its touching_ flag, and clears its
  // history when it has just separated (with SeparatedHistory::kClear). The same expressions as
  // contact::pair_kinematics, so both agree on who touches. A pair's flag and history change
  // only when it starts or stops touching, which is rare, so the flag is written only then.
  DRUMIX_ALWAYS_INLINE bool entry_touches(const Sphere& si, std::uint32_t q, bool clear_separated) {
    const Sphere& sj = spheres_[pairs_.partner[q]];
    const drumix::Vec3 d(si.x - sj.x, si.y - sj.y, si.z - sj.z);
    const double r_sq = d.squaredNorm();
    const double sum = si.radius + sj.radius;
    const bool now = r_sq < sum * sum && r_sq != 0.0;  // coincident centres: no normal
    note_touching(q, now, clear_separated);
    return now;
  }
  DRUMIX_ALWAYS_INLINE void note_touching(std::uint32_t q, bool now, bool clear_separated) {
    if (touching_[q] != static_cast<std::uint8_t>(now)) {
      if (!now && clear_separated) history_[q] = History{};
      touching_[q] = now;
    }
  }

  // Pass 1 for the rows of beads first_bead .. end_bead - 1: the touching entries q into `q_out`
  // and their bead i into `bead_out`, in list order; returns how many. Only the compact spheres_
  // are read (one 32-byte record per neighbour instead of a position and a radius in two
  // arrays), and the overlapping pairs are appended without a branch, because about two thirds
  // of the list entries do not touch and a branch on that mispredicts.
  std::uint32_t detect_contacts(std::uint32_t first_bead, std::uint32_t end_bead,
                                std::uint32_t* q_out, std::uint32_t* bead_out) {
    const bool clear_separated = scene_.neighbours.separated_history == SeparatedHistory::kClear;
    const std::uint32_t* row_start = pairs_.row_start.data();
    std::uint32_t contacts = 0;
    for (std::uint32_t i = first_bead; i < end_bead; ++i) {
      const Sphere si = spheres_[i];
      for (std::uint32_t q = row_start[i]; q < row_start[i + 1]; ++q) {
        const bool now = entry_touches(si, q, clear_separated);
        q_out[contacts] = q;
        bead_out[contacts] = i;
        contacts += now;
      }
    }
    return contacts;
  }

#if DRUMIX_HAVE_LANES
  // detect_contacts with the overlap test of four consecutive list entries at once (the same
  // comparisons), over the block's entries as one flat range: pair_owner_ gives each entry's
  // bead.
  DRUMIX_LANES_ENTRY std::uint32_t detect_contacts_lanes(std::uint32_t first_bead,
                                                         std::uint32_t end_bead,
                                                         std::uint32_t* q_out,
                                                         std::uint32_t* bead_out) {
    using namespace drumix::lanes;
    const bool clear_separated = scene_.neighbours.separated_history == SeparatedHistory::kClear;
    const std::uint32_t* partner = pairs_.partner.data();
    const std::uint32_t* owner = pair_owner_.data();
    const Sphere* spheres = spheres_.data();
    const std::uint8_t* touching = touching_.data();
    const std::uint32_t end = pairs_.row_start[end_bead];
    std::uint32_t contacts = 0;
    std::uint32_t q = pairs_.row_start[first_bead];
    for (; q + kWidth <= end; q += kWidth) {
      const std::uint32_t* i = owner + q;
      const std::uint32_t* j = partner + q;
      const double* pi[kWidth];
      const double* pj[kWidth];
      for (int l = 0; l < kWidth; ++l) {
        pi[l] = &spheres[i[l]].x;
        pj[l] = &spheres[j[l]].x;
      }
      const Quad si = gather_quad(pi);
      const Quad sj = gather_quad(pj);
      // entry_touches' expressions.
      const Real dx = si.x - sj.x;
      const Real dy = si.y - sj.y;
      const Real dz = si.z - sj.z;
      const Real r_sq = dx * dx + dy * dy + dz * dz;
      const Real sum = si.w + sj.w;
      const unsigned now = bits((r_sq < sum * sum) & (r_sq != 0.0));
      // The touching lanes' entries and beads packed to the front of four words each, stored
      // whole (the words past the touching ones are overwritten by the next group's).
      static_assert(kWidth == 4);
      const __m128i entries =
          _mm_add_epi32(_mm_set1_epi32(static_cast<int>(q)), _mm_setr_epi32(0, 1, 2, 3));
      store_words(q_out + contacts, pack_words(entries, now));
      store_words(bead_out + contacts, pack_words(load_words(i), now));
      contacts += kLanesSet[now];
      // The four entries' flags as one word, one byte per entry: they rarely change.
      std::uint32_t flags;
      std::memcpy(&flags, touching + q, sizeof flags);
      if (flags != kTouchingFlags[now]) {
        for (std::uint32_t l = 0; l < kWidth; ++l) {
          note_touching(q + l, (now >> l) & 1u, clear_separated);
        }
      }
    }
    for (; q < end; ++q) {
      const bool now = entry_touches(spheres[owner[q]], q, clear_separated);
      q_out[contacts] = q;
      bead_out[contacts] = owner[q];
      contacts += now;
    }
    return contacts;
  }
#endif

  // Pass 2: the forces of the overlapping pairs, in list order (rows by i, each by partner), so
  // the sums are the same whatever else the list holds.
  void pair_forces(bool update_history) {
    run_contacts_any(contact_q_.data(), contact_bead_.data(), contact_count_, update_history,
                     static_cast<std::uint32_t>(p_.size()), nullptr);
  }

  // run_contacts, four contacts at a time where the CPU and the model allow (the same bits).
  void run_contacts_any(const std::uint32_t* q_list, const std::uint32_t* bead_list,
                        std::uint32_t contacts, bool update_history, std::uint32_t end_bead,
                        const CrossingForce* kept) {
#if DRUMIX_HAVE_LANES
    if constexpr (Model::kHasLanes) {
      // The setup pass (no history update) is rare: it takes the scalar code.
      if (lanes_ && update_history) {
        run_contacts_lanes(q_list, bead_list, contacts, end_bead, kept);
        return;
      }
    }
#endif
    run_contacts(q_list, bead_list, contacts, update_history, end_bead, kept);
  }

  // The force of listed pair q (bead i, in state pi, and its partner).
  DRUMIX_ALWAYS_INLINE contact::ContactForces pair_force(std::uint32_t i,
                                                         const contact::ParticleState& pi,
                                                         std::uint32_t q, bool update_history) {
    const std::uint32_t j = pairs_.partner[q];
    const contact::ParticleState pj{p_.position[j], p_.velocity[j], p_.angular_velocity[j],
                                    p_.radius[j]};
    const drumix::Vec3 d = pi.position - pj.position;
    const contact::PairKinematics kin = contact::pair_kinematics_at(d, d.squaredNorm(), pi, pj);
    return Model::force(params_, pair_coefficients(p_.particle_class[i], p_.particle_class[j]), kin,
                        dt_, update_history, history_[q]);
  }

  // The contacts q_list[k] of beads bead_list[k] (k < contacts, in list order), row by row: bead
  // i's sums stay in registers over its row and are added to it at the row's end (a flat loop
  // adding to force[i] per contact was 10 % slower), each partner j gets -F at once. Contacts
  // whose partner lies at or beyond `end_bead` were computed beforehand (parallel_forces):
  // their forces come from `kept`, in order, and only i's side is added here.
  DRUMIX_ALWAYS_INLINE void run_contacts(const std::uint32_t* q_list,
                                         const std::uint32_t* bead_list, std::uint32_t contacts,
                                         bool update_history, std::uint32_t end_bead,
                                         const CrossingForce* kept) {
    const std::uint32_t* partner = pairs_.partner.data();
    drumix::Vec3* force = p_.force.data();
    drumix::Vec3* torque = p_.torque.data();
    std::uint32_t k = 0;
    while (k < contacts) {
      const std::uint32_t i = bead_list[k];
      const contact::ParticleState pi{p_.position[i], p_.velocity[i], p_.angular_velocity[i],
                                      p_.radius[i]};
      drumix::Vec3 force_i = drumix::Vec3::Zero();
      drumix::Vec3 torque_i = drumix::Vec3::Zero();
      do {
        const std::uint32_t q = q_list[k];
        const std::uint32_t j = partner[q];
        if (j >= end_bead) {
          force_i += kept->force_i;
          torque_i += kept->torque_i;
          ++kept;
        } else {
          const auto f = pair_force(i, pi, q, update_history);
          force_i += f.force_i;
          torque_i += f.torque_i;
          force[j] -= f.force_i;
          torque[j] += f.torque_j;
        }
        ++k;
      } while (k < contacts && bead_list[k] == i);
      force[i] += force_i;
      torque[i] += torque_i;
    }
  }

#if DRUMIX_HAVE_LANES
  // run_contacts with update_history, in chunks of kLaneChunk contacts: first the forces of the
  // chunk, four consecutive contacts at a time in AVX2 lanes (Model::force_lanes, bit for bit the
  // scalar force) into a buffer, then their sums onto the beads one contact after the other
  // in run_contacts' order, so every sum is the same. The last group repeats its last contact in
  // the unused lanes, which are dropped; so are the lanes of contacts whose forces come from
  // `kept`, whose histories are not written either.
  DRUMIX_LANES_ENTRY void run_contacts_lanes(const std::uint32_t* q_list,
                                             const std::uint32_t* bead_list, std::uint32_t contacts,
                                             std::uint32_t end_bead, const CrossingForce* kept) {
    using namespace drumix::lanes;
    drumix::Vec3* force = p_.force.data();
    drumix::Vec3* torque = p_.torque.data();
    drumix::Vec3 force_i = drumix::Vec3::Zero();
    drumix::Vec3 torque_i = drumix::Vec3::Zero();
    // This thread's chunk of forces (and 4 beyond, for the last group's unused lanes).
    LaneForceRows lane_forces[kLaneChunk + kWidth];
    // Their partners j, as lane_forces_of read them: the sums below then need not look them up
    // again through q_list and the list (two dependent loads a contact).
    std::uint32_t lane_partner[kLaneChunk + kWidth];
    for (std::uint32_t chunk = 0; chunk < contacts; chunk += kLaneChunk) {
      const std::uint32_t chunk_end = std::min(contacts, chunk + kLaneChunk);
      for (std::uint32_t first = chunk; first < chunk_end; first += kWidth) {
        // The histories lie scattered over the list: fetched ahead, their loads do not stall
        // the lanes (15 % of this function's time without).
        for (std::uint32_t k = first + kPrefetchAhead;
             k < std::min(contacts, first + kPrefetchAhead + kWidth); ++k) {
          __builtin_prefetch(&history_[q_list[k]]);
        }
        lane_forces_of(q_list, bead_list, first, chunk_end, end_bead, &lane_forces[first - chunk],
                       &lane_partner[first - chunk]);
      }
      for (std::uint32_t k = chunk; k < chunk_end; ++k) {
        const std::uint32_t j = lane_partner[k - chunk];
        if (j >= end_bead) {
          force_i += kept->force_i;
          torque_i += kept->torque_i;
          ++kept;
        } else {
          const LaneForceRows& f = lane_forces[k - chunk];
          const Eigen::Map<const drumix::Vec3> f_i(f.force_i);
          force_i += f_i;
          torque_i += Eigen::Map<const drumix::Vec3>(f.torque_i);
          force[j] -= f_i;
          torque[j] += Eigen::Map<const drumix::Vec3>(f.torque_j);
        }
        if (k + 1 == contacts || bead_list[k + 1] != bead_list[k]) {
          force[bead_list[k]] += force_i;
          torque[bead_list[k]] += torque_i;
          force_i = drumix::Vec3::Zero();
          torque_i = drumix::Vec3::Zero();
        }
      }
    }
  }

  // Per mask of four touching lanes (bit l: lane l), the four touching_ flags as one
  // little-endian word (byte l: lane l).
  static constexpr auto kTouchingFlags = [] {
    std::array<std::uint32_t, 16> flags{};
    for (unsigned mask = 0; mask < 16; ++mask) {
      for (unsigned l = 0; l < 4; ++l) flags[mask] |= (mask >> l & 1u) << (8 * l);
    }
    return flags;
  }();

  // One contact's forces as run_contacts_lanes keeps them: x, y, z and a spare double each.
  struct alignas(32) LaneForceRows {
    double force_i[4];
    double torque_i[4];
    double torque_j[4];
  };
  static constexpr std::uint32_t kLaneChunk = 64;      // contacts; 6 KiB of forces, in L1
  static constexpr std::uint32_t kPrefetchAhead = 16;  // contacts

  // The forces of contacts first .. first + 3 (those before `end`) into out[0..3] and their
  // partners into out_partner[0..3], and their histories written back (except for contacts with
  // a partner at or beyond end_bead).
  DRUMIX_LANES void lane_forces_of(const std::uint32_t* q_list, const std::uint32_t* bead_list,
                                   std::uint32_t first, std::uint32_t end, std::uint32_t end_bead,
                                   LaneForceRows* out, std::uint32_t* out_partner) {
    // With one class of bead (a mono-disperse bed) every lane has the same coefficients: the
    // compiler then loads each once instead of gathering four.
    // A block that ends before the last bead may have partners in a later block (kMayCross).
    const bool may_cross = end_bead < p_.size();
    if (pair_coefficients_.size() == 1) {
      if (may_cross) {
        lane_forces_with<true, true>(q_list, bead_list, first, end, end_bead, out, out_partner);
      } else {
        lane_forces_with<true, false>(q_list, bead_list, first, end, end_bead, out, out_partner);
      }
    } else if (may_cross) {
      lane_forces_with<false, true>(q_list, bead_list, first, end, end_bead, out, out_partner);
    } else {
      lane_forces_with<false, false>(q_list, bead_list, first, end, end_bead, out, out_partner);
    }
  }
  template <bool kOneClass, bool kMayCross>
  DRUMIX_LANES void lane_forces_with(const std::uint32_t* q_list, const std::uint32_t* bead_list,
                                     std::uint32_t first, std::uint32_t end, std::uint32_t end_bead,
                                     LaneForceRows* out, std::uint32_t* out_partner) {
    using namespace drumix::lanes;
    const std::uint32_t* partner = pairs_.partner.data();
    const Sphere* spheres = spheres_.data();
    const drumix::Vec3* velocity = p_.velocity.data();
    const drumix::Vec3* omega = p_.angular_velocity.data();
    const std::uint16_t* particle_class = p_.particle_class.data();
    const std::uint32_t last = std::min(end, first + kWidth) - 1;
    std::uint32_t i[kWidth];
    std::uint32_t j[kWidth];
    const typename Model::Coefficients* c[kWidth];
    History* h[kWidth];
    bool keep[kWidth];
    for (int l = 0; l < kWidth; ++l) {
      const std::uint32_t k = first + static_cast<std::uint32_t>(l);
      const std::uint32_t q = q_list[std::min(k, last)];
      i[l] = bead_list[std::min(k, last)];
      j[l] = partner[q];
      c[l] = kOneClass ? &pair_coefficients_[0]
                       : &pair_coefficients(particle_class[i[l]], particle_class[j[l]]);
      h[l] = &history_[q];
      keep[l] = k <= last && j[l] < end_bead;
      out_partner[l] = j[l];
    }
    // Positions and radii from spheres_ (the same values as position and radius), in one aligned
    // record per bead.
    const double* psi[kWidth];
    const double* psj[kWidth];
    const double* pvi[kWidth];
    const double* pvj[kWidth];
    const double* pwi[kWidth];
    const double* pwj[kWidth];
    for (int l = 0; l < kWidth; ++l) {
      // A partner at or beyond end_bead belongs to a later thread's block, which may be kicking
      // it by now (parallel_forces): its lane, whose force is dropped, reads bead i instead.
      const std::uint32_t read_j = !kMayCross || j[l] < end_bead ? j[l] : i[l];
      psi[l] = &spheres[i[l]].x;
      psj[l] = &spheres[read_j].x;
      pvi[l] = velocity[i[l]].data();
      pvj[l] = velocity[read_j].data();
      pwi[l] = omega[i[l]].data();
      pwj[l] = omega[read_j].data();
    }
    const Quad si = gather_quad(psi);
    const Quad sj = gather_quad(psj);
    const Vec3 d{si.x - sj.x, si.y - sj.y, si.z - sj.z};
    const contact::LanePairKinematics kin =
        contact::pair_kinematics_lanes(d, squared_norm(d), si.w, sj.w, gather_vec3(pvi),
                                       gather_vec3(pvj), gather_vec3(pwi), gather_vec3(pwj));
    typename Model::LaneHistory history = Model::load_lanes(h);
    const typename Model::LaneForces f = Model::force_lanes(params_, c, kin, dt_, history);
    Model::store_lanes(history, h, keep);
    const Rows force_rows = transpose(f.force_i);
    const Rows torque_i_rows = transpose(f.torque_i);
    const Rows torque_j_rows = transpose(f.torque_j);
    for (int l = 0; l < kWidth; ++l) {
      _mm256_store_pd(out[l].force_i, force_rows.row[l]);
      _mm256_store_pd(out[l].torque_i, torque_i_rows.row[l]);
      _mm256_store_pd(out[l].torque_j, torque_j_rows.row[l]);
    }
  }
#endif

  const typename Model::Coefficients& pair_coefficients(std::uint16_t class_i,
                                                        std::uint16_t class_j) const {
    return pair_coefficients_[static_cast<std::size_t>(class_i) * tables_.class_count() + class_j];
  }
  const typename Model::Coefficients& wall_coefficients(std::uint16_t class_i,
                                                        std::size_t wall_material) const {
    return wall_coefficients_[static_cast<std::size_t>(class_i) * tables_.wall_material_count() +
                              wall_material];
  }

  // Copies positions and radii into spheres_ (after a load, a restore or a reorder).
  void sync_spheres() {
    const std::size_t n = p_.size();
    spheres_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      spheres_[i] = {p_.position[i].x(), p_.position[i].y(), p_.position[i].z(), p_.radius[i]};
    }
  }

  // The closest point of wall element e to `body` (a centre in its wall's body frame) within
  // max_distance: a triangle's face straight from its distance bound when the centre projects
  // onto it (most mesh contacts, at a fraction of the exact query's cost and none of its reads
  // of the large element), else the element's exact query.
  DRUMIX_ALWAYS_INLINE std::optional<geometry::ClosestPoint> element_closest_point(
      std::uint32_t e, const drumix::Vec3& body, double max_distance) const {
    std::optional<geometry::ClosestPoint> face;
    if (wall_elements_.distance_bounds[e].face_point(body, max_distance, face)) return face;
    return geometry::closest_point(wall_elements_.elements[e].element, body, max_distance);
  }

  // The contact of particle i with a wall element, if they overlap: its kinematics, the contact
  // point and the wall's velocity there, all in the world frame.
  // `body` is pi's centre in the wall's body frame (WallPose::to_body).
  DRUMIX_ALWAYS_INLINE bool wall_contact(std::uint32_t e, std::uint32_t wall, const WallPose& pose,
                                         const contact::ParticleState& pi, const drumix::Vec3& body,
                                         contact::PairKinematics& k, drumix::Vec3& point,
                                         drumix::Vec3& wall_velocity) const {
    const auto& motion = scene_.walls[wall].motion;
    const auto cp = element_closest_point(e, body, pi.radius);
    if (!cp) return false;
    const double delta = geometry::overlap(*cp, pi.radius);
    if (!(delta > 0.0)) return false;
    drumix::Vec3 normal = cp->normal;
    point = cp->point;
    wall_velocity = drumix::Vec3::Zero();
    if (pose.moving) {
      // (Subexpressions evaluated one by one, so that GCC inlines Eigen's products and cross.)
      const drumix::Vec3 body_offset = cp->point - motion.origin;
      const drumix::Vec3 turned = pose.rotation * body_offset;
      point = motion.origin + turned;
      normal = pose.rotation * cp->normal;
      const drumix::Vec3 arm = point - motion.origin;
      const drumix::Vec3 around = motion.axis.cross(arm);
      wall_velocity = pose.angular_speed * around;
    }
    k = contact::wall_kinematics_along(pi, normal, delta, wall_velocity);
    return true;
  }

  template <class Visit>
  void for_each_pair_contact(Visit visit) const {
    for (std::uint32_t i = 0; i < p_.size(); ++i) {
      const contact::ParticleState pi{p_.position[i], p_.velocity[i], p_.angular_velocity[i],
                                      p_.radius[i]};
      for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q) {
        const std::uint32_t j = pairs_.partner[q];
        const contact::ParticleState pj{p_.position[j], p_.velocity[j], p_.angular_velocity[j],
                                        p_.radius[j]};
        if (const auto k = contact::pair_kinematics(pi, pj)) visit(i, j, q, *k);
      }
    }
  }

  template <class Visit>
  void for_each_wall_contact(Visit visit) const {
    for (std::uint32_t i = 0; i < p_.size(); ++i) {
      const contact::ParticleState pi{p_.position[i], p_.velocity[i], p_.angular_velocity[i],
                                      p_.radius[i]};
      // Candidates come sorted by group: a slot that already gave a contact gives no second one,
      // as in compute_forces.
      std::uint32_t last_slot = std::numeric_limits<std::uint32_t>::max();
      for (std::uint32_t c = wall_candidates_.candidate_start[i];
           c < wall_candidates_.candidate_start[i + 1]; ++c) {
        const std::uint32_t e = wall_candidates_.candidate_element[c];
        const WallElementRef& ref = wall_elements_.elements[e];
        const WallPose& pose = poses_[ref.wall];
        const std::uint32_t slot = wall_candidates_.candidate_slot[c];
        if (slot == last_slot) continue;
        drumix::Vec3 point;
        drumix::Vec3 wall_velocity;
        contact::PairKinematics k;
        if (!pose.active) continue;
        const drumix::Vec3 body = pose.to_body(scene_.walls[ref.wall].motion.origin, pi.position);
        if (!wall_contact(e, ref.wall, pose, pi, body, k, point, wall_velocity)) continue;
        last_slot = slot;
        visit(i, slot, ref, k, wall_velocity);
      }
    }
  }

  Scene scene_;
  Params params_;
  Particles p_;
  ContactTables tables_;
  // Model::coefficients of tables_' pairs, in the same order (pair_coefficients()).
  std::vector<typename Model::Coefficients> pair_coefficients_;
  std::vector<typename Model::Coefficients> wall_coefficients_;
  drumix::Random random_;
  double dt_ = 0.0;
  double time_ = 0.0;
  std::uint64_t step_ = 0;
  double skin_ = 0.001;
  double max_radius_ = 0.0;
  double min_radius_ = 0.0;
  std::vector<std::size_t> index_of_id_;
  std::vector<std::string> warnings_;

  // Pair neighbour list with the contact history stored beside it.
  PairList pairs_;
  std::vector<History> history_;
  std::vector<std::uint8_t> touching_;

  // Kept equal to p_.position and p_.radius by the drift and sync_spheres.
  std::vector<Sphere> spheres_;
  // The previous build's pair lists (see build_lists).
  PairList previous_pairs_;
  std::vector<std::uint8_t> previous_touching_;
  // Reused by every neighbour build, so a build allocates (and page-faults) nothing new.
  PairListBuilder pair_list_builder_;
  std::vector<std::uint32_t> scratch_order_;
  std::vector<std::uint64_t> scratch_keys_;
  // The pairs touching now, from detect_pair_contacts: their list entries q and their bead i, in
  // list order. Both arrays are sized for the whole list; the first contact_count_ are in use.
  std::vector<std::uint32_t> contact_q_;
  std::vector<std::uint32_t> contact_bead_;
  std::uint32_t contact_count_ = 0;
  // Each list entry's bead i (row), for the lanes' flat pass over the list (detect_contacts_lanes).
  std::vector<std::uint32_t> pair_owner_;

  // Threads (set_threads) and what the threaded loops need beyond the serial ones; chunks of
  // kChunk beads are the unit of their fixed-order partial results.
  static constexpr std::size_t kChunk = 1024;
  int threads_ = 1;
  // Pair forces four at a time (run_contacts_lanes): the model has lanes, the CPU AVX2, the scene
  // allows it.
  bool lanes_ = false;
  bool integration_lanes_ = false;  // the integration passes four beads at a time
  std::vector<double> chunk_power_;
  std::vector<double> wall_bead_power_;  // per wall bead, where a chunk is split (parallel_forces)
  // Per thread of parallel_forces: the first bead of its block (and n at the end) for a team of
  // bead_split_team_ (0: to be split again, after a build), its contacts into later blocks, in
  // row order, and whether those are done, for this call (the call's generation).
  std::vector<std::uint32_t> block_start_;
  int bead_split_team_ = 0;
  // Per thread: its share of the estimated work (split_beads), the estimated work of its block
  // and the time it has spent on that block since the split [s].
  std::vector<double> block_share_;
  std::vector<double> block_work_;
  std::vector<double> block_busy_;
  std::vector<double> chunk_work_;  // per chunk of beads, its estimated work (chunk_works)
  std::vector<BlockCrossing> crossing_;
  // Per thread: the first bead of its block's tail, the rows from the first one with a partner
  // in a later block (first_crossing_row, after each split).
  std::vector<std::uint32_t> block_tail_;
  std::vector<drumix::ReadyFlag> crossing_done_;
  std::uint64_t forces_generation_ = 0;
  // split_beads' estimate of the work of a bead's list entry, touching pair, wall candidate and
  // of the bead itself, in units of a list entry.
  static constexpr double kEntryCost = 1.0;
  static constexpr double kContactCost = 14.0;
  static constexpr double kCandidateCost = 20.0;
  static constexpr double kBeadCost = 1.0;
  static constexpr std::uint32_t kBlockAlign = 8;  // beads: 192 bytes of a Vec3 array

  // Walls: elements, history groups (wall, local group), current poses, per-particle candidates
  // and history slots (one per group a particle is near).
  WallElements wall_elements_;
  std::vector<WallPose> poses_;
  WallCandidates wall_candidates_;
  WallCandidateBuilder wall_candidate_builder_;
  std::vector<History> wall_history_;
  std::vector<std::uint8_t> slot_touching_;
  std::vector<std::uint8_t> slot_now_;
  std::vector<std::uint8_t> wall_near_;    // per candidate: within reach this step (pass 1)
  std::vector<std::uint32_t> wall_beads_;  // beads with wall candidates, in order
  std::vector<std::uint32_t> chunk_wall_bead_start_;  // per chunk, its first in wall_beads_
  bool mark_walls_ = false;  // some element has a distance bound: run pass 1
                             // (not with reference_search)

  double time_at_build_ = 0.0;
  std::uint64_t builds_ = 0;
  double work_by_walls_ = 0.0;
  double initial_energy_ = 0.0;
};

}  // namespace dem
