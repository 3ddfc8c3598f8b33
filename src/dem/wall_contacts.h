#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "contact/kinematics.h"
#include "core/error.h"
#include "core/inline.h"
#include "core/lanes.h"
#include "dem/block_schedule.h"
#include "dem/cell_grid.h"
#include "dem/contact_tables.h"
#include "dem/engine_state.h"
#include "dem/history_carry.h"
#include "dem/history_packing.h"
#include "dem/particles.h"
#include "dem/scene.h"
#include "dem/wall_candidates.h"
#include "dem/wall_elements.h"
#include "geometry/element.h"

namespace dem {

// The bead-wall contacts: the walls' elements and poses, each bead's candidate elements and
// history slots (one per history group it is near) from the last build, and the force loop over
// them in two passes per bead: which candidates are within reach (near-wall marking), then
// their forces. The walls' power is summed per fixed chunk of beads (kBeadChunk), and the chunks
// in order, so that the work done by the walls is the same on any thread count.
template <class Model>
class WallContacts {
 public:
  using History = typename Model::History;
  using Params = typename Model::Params;
  using Coefficients = typename Model::Coefficients;

  explicit WallContacts(Particles& p) : p_(p) {}
  WallContacts(const WallContacts&) = delete;
  WallContacts& operator=(const WallContacts&) = delete;

  // The model's coefficients of every class and wall material, and the walls' elements and
  // poses at `time`. `walls` must outlive this.
  void setup(const std::vector<Wall>& walls, const Params& params, const ContactTables& tables,
             double dt, bool lanes, bool reference_search, double time) {
    walls_ = &walls;
    params_ = params;
    dt_ = dt;
    lanes_ = lanes;
    reference_search_ = reference_search;
    wall_material_count_ = tables.wall_material_count();
    coefficients_.clear();
    for (std::size_t a = 0; a < tables.class_count(); ++a) {
      for (std::size_t w = 0; w < wall_material_count_; ++w) {
        const auto& t = tables.wall(static_cast<std::uint16_t>(a), w);
        coefficients_.push_back(Model::coefficients(params, t.material, t.quantities));
      }
    }
    elements_ = collect_wall_elements(walls);
    // Without a mesh (the analytic drum), or for the oracle, every candidate goes to its exact
    // query: no first pass.
    mark_walls_ = !reference_search &&
                  std::any_of(elements_.distance_bounds.begin(), elements_.distance_bounds.end(),
                              [](const geometry::DistanceBound& b) { return !b.none(); });
    poses_.assign(walls.size(), WallPose{});
    update_poses(time);
  }

  void update_poses(double time) { update_wall_poses(*walls_, time, poses_); }

  // How far the walls' moving elements may have moved between the two times [m].
  double max_shift(double from, double to) const {
    double shift = 0.0;
    for (std::size_t w = 0; w < walls_->size(); ++w) {
      if (elements_.moving_bounds[w].is_empty() || !poses_[w].active) continue;
      shift = std::max(shift,
                       (*walls_)[w].motion.max_displacement(elements_.moving_bounds[w], from, to));
    }
    return shift;
  }

  // The candidates of the current positions and poses; with keep_history the histories of the
  // old slots move to the new ones: new bead i was old bead order[i]. Until the next build a
  // bead moves, and the walls move, by at most half the skin in all: an element farther than
  // R + skin / 2 cannot reach the bead before then. (A pair needs the whole skin, as both of its
  // beads move.) The slack covers the roundings of the two distance computations.
  void build(const CellGrid& grid, const std::vector<std::uint32_t>& order, bool keep_history,
             double time, double max_radius, double skin, int threads) {
    const std::size_t n = p_.size();
    std::vector<std::uint32_t> old_slot_start = std::move(candidates_.slot_start);
    std::vector<std::uint32_t> old_slot_group = std::move(candidates_.slot_group);
    std::vector<History> old_history = std::move(history_);
    std::vector<std::uint8_t> old_slot_touching = std::move(slot_touching_);
    const double margin = 0.5 * skin * (1.0 + 1e-6);
    if (reference_search_) {
      list_every_wall_element(elements_, poses_, n, candidates_);
    } else {
      builder_.build(grid, *walls_, elements_, poses_, time, p_.position, p_.radius, max_radius,
                     margin, candidates_, threads);
    }
    const std::vector<std::uint32_t> no_old_slots;
    carry_wall_histories(candidates_, order, keep_history ? old_slot_start : no_old_slots,
                         old_slot_group, old_history, old_slot_touching, history_, slot_touching_);
    slot_now_.assign(candidates_.slot_group.size(), 0);
    near_.assign(candidates_.candidate_element.size(), 0);
    // The beads with candidates, in order, and where each chunk of beads starts among them.
    beads_.clear();
    chunk_bead_start_.assign(1, 0);
    for (std::uint32_t i = 0; i < n; ++i) {
      if (candidates_.candidate_start[i] != candidates_.candidate_start[i + 1]) {
        beads_.push_back(i);
      }
      if ((i + 1) % kBeadChunk == 0 || i + 1 == n) {
        chunk_bead_start_.push_back(static_cast<std::uint32_t>(beads_.size()));
      }
    }
  }

  const WallCandidates& candidates() const { return candidates_; }

  // The non-zero histories, keyed by particle id and wall/group, bead by bead.
  void save_histories(std::vector<EngineState::WallHistory>& out) const {
    for (std::uint32_t i = 0; i < p_.size(); ++i) {
      for (std::uint32_t q = candidates_.slot_start[i]; q < candidates_.slot_start[i + 1]; ++q) {
        if (detail::is_zero(history_[q])) continue;
        const auto& g = elements_.groups[candidates_.slot_group[q]];
        out.push_back({p_.id[i], g.first, g.second, detail::pack_history(history_[q])});
      }
    }
  }

  // A saved history back onto bead i's slot of the wall's history group.
  void restore_history(std::uint32_t i, std::uint32_t wall, std::uint32_t group,
                       const std::array<double, 6>& values) {
    bool found = false;
    for (std::uint32_t q = candidates_.slot_start[i]; q < candidates_.slot_start[i + 1]; ++q) {
      if (elements_.groups[candidates_.slot_group[q]] == std::make_pair(wall, group)) {
        history_[q] = detail::unpack_history<History>(values);
        slot_touching_[q] = 1;
        found = true;
      }
    }
    if (!found) throw drumix::Error("engine state", "a wall history has no candidate entry");
  }

  // Every wall contact now: visit(i, slot, element, kinematics), read only. Candidates come
  // sorted by group: a slot that already gave a contact gives no second one, as in the forces.
  template <class Visit>
  void for_each_contact(Visit visit) const {
    for (std::uint32_t i = 0; i < p_.size(); ++i) {
      const contact::ParticleState pi{p_.position[i], p_.velocity[i], p_.angular_velocity[i],
                                      p_.radius[i]};
      std::uint32_t last_slot = std::numeric_limits<std::uint32_t>::max();
      for (std::uint32_t c = candidates_.candidate_start[i]; c < candidates_.candidate_start[i + 1];
           ++c) {
        const std::uint32_t e = candidates_.candidate_element[c];
        const WallElementRef& ref = elements_.elements[e];
        const WallPose& pose = poses_[ref.wall];
        const std::uint32_t slot = candidates_.candidate_slot[c];
        if (slot == last_slot) continue;
        drumix::Vec3 point;
        drumix::Vec3 wall_velocity;
        contact::PairKinematics k;
        if (!pose.active) continue;
        const drumix::Vec3 body = pose.to_body((*walls_)[ref.wall].motion.origin, pi.position);
        if (!wall_contact(e, ref.wall, pose, pi, body, k, point, wall_velocity)) continue;
        last_slot = slot;
        visit(i, slot, ref, k);
      }
    }
  }

  double elastic_energy(std::uint32_t i, std::uint32_t slot, const WallElementRef& element,
                        const contact::PairKinematics& k) const {
    return Model::elastic_energy(
        coefficients(p_.particle_class[i], (*walls_)[element.wall].material), k, history_[slot]);
  }

  // Starts a force evaluation of `beads` beads: every chunk's power at zero.
  void begin_forces(std::size_t beads) {
    chunk_power_.assign((beads + kBeadChunk - 1) / kBeadChunk, 0.0);
  }
  // The walls' power summed over the chunks in order [W].
  double power() const {
    double power = 0.0;
    for (const double p : chunk_power_) power += p;
    return power;
  }

  // The wall forces of chunk c's beads, on one thread.
  void chunk_forces(std::size_t c, bool update_history) {
    chunk_power_[c] =
        forces_of(chunk_bead_start_[c], chunk_bead_start_[c + 1], update_history, nullptr);
  }

  // Room for each bead's power, for the chunks that two threads' blocks share.
  void prepare_blocks() {
    if (bead_power_.size() < beads_.size()) bead_power_.resize(beads_.size());
  }

  // The wall forces of beads first .. end - 1 (a thread's block): a chunk wholly inside gets its
  // power into its chunk's sum, the beads of a chunk the block shares with another theirs one
  // by one (sum_shared_chunks adds them up).
  void block_forces(std::uint32_t first, std::uint32_t end, bool update_history) {
    if (first >= end) return;
    const std::uint32_t* bead = beads_.data();
    for (std::size_t c = first / kBeadChunk; c <= (end - 1) / kBeadChunk; ++c) {
      const auto chunk_first = static_cast<std::uint32_t>(c * kBeadChunk);
      const auto chunk_end = static_cast<std::uint32_t>(std::min(p_.size(), (c + 1) * kBeadChunk));
      std::uint32_t w_first = chunk_bead_start_[c];
      std::uint32_t w_end = chunk_bead_start_[c + 1];
      if (first <= chunk_first && chunk_end <= end) {
        chunk_power_[c] = forces_of(w_first, w_end, update_history, nullptr);
        continue;
      }
      w_first =
          static_cast<std::uint32_t>(std::lower_bound(bead + w_first, bead + w_end, first) - bead);
      w_end =
          static_cast<std::uint32_t>(std::lower_bound(bead + w_first, bead + w_end, end) - bead);
      forces_of(w_first, w_end, update_history, bead_power_.data());
    }
  }

  // After every block's block_forces: the power of the chunks that two blocks shared, their
  // beads' powers summed in order, as one thread sums a whole chunk.
  void sum_shared_chunks(const std::vector<std::uint32_t>& block_starts) {
    const std::size_t n = p_.size();
    for (std::size_t k = 1; k + 1 < block_starts.size(); ++k) {
      const std::uint32_t b = block_starts[k];
      if (b % kBeadChunk == 0 || b >= n) continue;
      const std::size_t c = b / kBeadChunk;
      double power = 0.0;
      for (std::uint32_t w = chunk_bead_start_[c]; w < chunk_bead_start_[c + 1]; ++w) {
        power += bead_power_[w];
      }
      chunk_power_[c] = power;
    }
  }

  std::size_t memory_bytes() const {
    const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(candidates_.candidate_start) + bytes(candidates_.candidate_element) +
           bytes(candidates_.candidate_slot) + bytes(candidates_.slot_start) +
           bytes(candidates_.slot_group) + bytes(history_) + bytes(slot_touching_) +
           bytes(slot_now_) + bytes(near_) + bytes(beads_) + bytes(chunk_bead_start_) +
           builder_.memory_bytes() + bytes(chunk_power_) + bytes(bead_power_);
  }

 private:
  const Coefficients& coefficients(std::uint16_t class_i, std::size_t wall_material) const {
    return coefficients_[static_cast<std::size_t>(class_i) * wall_material_count_ + wall_material];
  }

  // The wall forces of beads_[w_first .. w_end - 1]: pass 1, then pass 2; returns their power
  // [W], the sum bead after bead, and with `bead_power` keeps each bead's there too.
  double forces_of(std::uint32_t w_first, std::uint32_t w_end, bool update_history,
                   double* bead_power) {
#if DRUMIX_HAVE_LANES
    if (lanes_) return forces_of_avx2(w_first, w_end, update_history, bead_power);
#endif
    return forces_of_any(w_first, w_end, update_history, bead_power);
  }
  DRUMIX_ALWAYS_INLINE double forces_of_any(std::uint32_t w_first, std::uint32_t w_end,
                                            bool update_history, double* bead_power) {
    double power = 0.0;
    const std::uint32_t* bead = beads_.data();
    if (mark_walls_) {
      for (std::uint32_t b = w_first; b < w_end; ++b) mark_near(bead[b]);
    }
    for (std::uint32_t b = w_first; b < w_end; ++b) {
      const double p = bead_forces(bead[b], update_history);
      if (bead_power != nullptr) bead_power[b] = p;
      power += p;
    }
    return power;
  }
#if DRUMIX_HAVE_LANES
  // The same compiled for AVX2 (where the CPU has it): the scalar code, in VEX encoding.
  DRUMIX_LANES_ENTRY double forces_of_avx2(std::uint32_t w_first, std::uint32_t w_end,
                                           bool update_history, double* bead_power) {
    return forces_of_any(w_first, w_end, update_history, bead_power);
  }
#endif

  // Pass 1 of bead i: which of its candidates are within reach now, into near_, with their
  // elements fetched into the cache. The elements are large (a mesh triangle carries its
  // neighbours' edge and vertex directions) and a bed touches them in no order the cache can
  // guess: reading each one only when its contact is computed cost half the wall forces' time in
  // cache misses.
  DRUMIX_ALWAYS_INLINE void mark_near(std::uint32_t i) {
    const drumix::Vec3& position = p_.position[i];
    const double radius = p_.radius[i];
    // The bead's centre in the frame of the last wall seen: a bead's candidates come by group,
    // so by wall.
    std::uint32_t body_wall = std::numeric_limits<std::uint32_t>::max();
    drumix::Vec3 body = drumix::Vec3::Zero();
    for (std::uint32_t c = candidates_.candidate_start[i]; c < candidates_.candidate_start[i + 1];
         ++c) {
      const std::uint32_t e = candidates_.candidate_element[c];
      const std::uint32_t wall = elements_.wall_of[e];
      if (wall != body_wall) {
        body = poses_[wall].to_body((*walls_)[wall].motion.origin, position);
        body_wall = wall;
      }
      // Most candidates are out of reach: the exact query would reject them, at more cost.
      // (A primitive has no bound, all zero: always near, and straight to its exact query.)
      const geometry::DistanceBound::Parts d = elements_.distance_bounds[e].parts(body);
      const bool near = !geometry::DistanceBound::beyond(d, radius);
      near_[c] = near;
      // A centre over the triangle's face needs only the bound (element_closest_point); the
      // others go to the exact query, which reads the element.
      if (near && d.outside > 0.0) {
        // A triangle's vertices and edge directions lead the element; its kind (the variant's
        // index) comes after the vertex directions, which only a vertex contact reads.
        const char* element = reinterpret_cast<const char*>(&elements_.elements[e]);
        __builtin_prefetch(element);
        __builtin_prefetch(element + 64);
        __builtin_prefetch(element + 128);
        __builtin_prefetch(element + sizeof(geometry::WallElement) - 1);
      }
    }
  }

  // Pass 2: the wall contacts of bead i, added to its force and torque; returns their power [W].
  DRUMIX_ALWAYS_INLINE double bead_forces(std::uint32_t i, bool update_history) {
    double power = 0.0;
    const contact::ParticleState pi{p_.position[i], p_.velocity[i], p_.angular_velocity[i],
                                    p_.radius[i]};
    for (std::uint32_t c = candidates_.candidate_start[i]; c < candidates_.candidate_start[i + 1];
         ++c) {
      if (mark_walls_ && !near_[c]) continue;
      const std::uint32_t e = candidates_.candidate_element[c];
      const std::uint32_t wall = elements_.wall_of[e];
      const WallPose& pose = poses_[wall];
      const std::uint32_t slot = candidates_.candidate_slot[c];
      // One contact per flat surface: where a bead sits exactly over a seam of a triangulated
      // plane, both triangles may claim it; the first one of the group acts.
      if (!pose.active || slot_now_[slot]) continue;
      const drumix::Vec3 body = pose.to_body((*walls_)[wall].motion.origin, pi.position);
      drumix::Vec3 point;
      drumix::Vec3 wall_velocity;
      contact::PairKinematics k;
      if (!wall_contact(e, wall, pose, pi, body, k, point, wall_velocity)) continue;
      slot_now_[slot] = 1;
      const auto f =
          Model::force(params_, coefficients(p_.particle_class[i], (*walls_)[wall].material), k,
                       dt_, update_history, history_[slot]);
      p_.force[i] += f.force_i;
      p_.torque[i] += f.torque_i;
      power += f.force_i.dot(wall_velocity);
    }
    // Primitive and mesh wall histories end as soon as the contact does (spec §6).
    for (std::uint32_t s = candidates_.slot_start[i]; s < candidates_.slot_start[i + 1]; ++s) {
      if (slot_touching_[s] && !slot_now_[s]) history_[s] = History{};
      slot_touching_[s] = slot_now_[s];
      slot_now_[s] = 0;
    }
    return power;
  }

  // The closest point of wall element e to `body` (a centre in its wall's body frame) within
  // max_distance: a triangle's face straight from its distance bound when the centre projects
  // onto it (most mesh contacts, at a fraction of the exact query's cost and none of its reads
  // of the large element), else the element's exact query.
  DRUMIX_ALWAYS_INLINE std::optional<geometry::ClosestPoint> element_closest_point(
      std::uint32_t e, const drumix::Vec3& body, double max_distance) const {
    std::optional<geometry::ClosestPoint> face;
    if (elements_.distance_bounds[e].face_point(body, max_distance, face)) return face;
    return geometry::closest_point(elements_.elements[e].element, body, max_distance);
  }

  // The contact of particle i with a wall element, if they overlap: its kinematics, the contact
  // point and the wall's velocity there, all in the world frame.
  // `body` is pi's centre in the wall's body frame (WallPose::to_body).
  DRUMIX_ALWAYS_INLINE bool wall_contact(std::uint32_t e, std::uint32_t wall, const WallPose& pose,
                                         const contact::ParticleState& pi, const drumix::Vec3& body,
                                         contact::PairKinematics& k, drumix::Vec3& point,
                                         drumix::Vec3& wall_velocity) const {
    const auto& motion = (*walls_)[wall].motion;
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

  Particles& p_;
  const std::vector<Wall>* walls_ = nullptr;
  Params params_{};
  double dt_ = 0.0;
  bool lanes_ = false;  // compile the loop for AVX2
  bool reference_search_ = false;
  // Model::coefficients of every class and wall material (class * wall_material_count_ + material).
  std::vector<Coefficients> coefficients_;
  std::size_t wall_material_count_ = 0;

  WallElements elements_;
  std::vector<WallPose> poses_;  // per wall, at the current time
  WallCandidates candidates_;
  WallCandidateBuilder builder_;
  std::vector<History> history_;                 // per slot
  std::vector<std::uint8_t> slot_touching_;      // per slot: it touched at the last step
  std::vector<std::uint8_t> slot_now_;           // per slot: it gave a contact this step (pass 2)
  std::vector<std::uint8_t> near_;               // per candidate: within reach this step (pass 1)
  std::vector<std::uint32_t> beads_;             // beads with candidates, in order
  std::vector<std::uint32_t> chunk_bead_start_;  // per chunk, its first in beads_
  bool mark_walls_ = false;                      // some element has a distance bound: run pass 1
  std::vector<double> chunk_power_;              // per chunk of beads
  std::vector<double> bead_power_;  // per bead in beads_, where two blocks share its chunk
};

}  // namespace dem
