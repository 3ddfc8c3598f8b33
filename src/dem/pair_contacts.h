#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "contact/kinematics.h"
#include "core/inline.h"
#include "core/lanes.h"
#include "dem/block_schedule.h"
#include "dem/cell_grid.h"
#include "dem/contact_tables.h"
#include "dem/engine_state.h"
#include "dem/history_carry.h"
#include "dem/history_packing.h"
#include "dem/pair_list.h"
#include "dem/particles.h"
#include "dem/scene.h"
#include "dem/sphere.h"

namespace dem {

// The bead-bead contacts: the neighbour list with each pair's contact history beside it, and the
// force loop over it in two passes: which listed pairs touch now (detect), then their forces
// (run), in list order (rows by i, each by partner), so that the sums are the same whatever else
// the list holds. Both passes go four list entries or contacts at a time in AVX2 lanes where the
// CPU and the model allow, with the same bits.
template <class Model>
class PairContacts {
 public:
  using History = typename Model::History;
  using Params = typename Model::Params;
  using Coefficients = typename Model::Coefficients;

  explicit PairContacts(Particles& p) : p_(p) {}
  PairContacts(const PairContacts&) = delete;
  PairContacts& operator=(const PairContacts&) = delete;

  // The model's coefficients of every pair of classes, and how the loop runs.
  void setup(const Params& params, const ContactTables& tables, double dt, bool lanes,
             const NeighbourSettings& neighbours) {
    params_ = params;
    dt_ = dt;
    lanes_ = lanes;
    neighbours_ = neighbours;
    class_count_ = tables.class_count();
    coefficients_.clear();
    for (std::size_t a = 0; a < class_count_; ++a) {
      for (std::size_t b = 0; b < class_count_; ++b) {
        const auto& t = tables.pair(static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b));
        coefficients_.push_back(Model::coefficients(params, t.material, t.quantities));
      }
    }
  }

  bool uses_lanes() const { return lanes_; }
  const PairList& list() const { return pairs_; }
  const std::vector<std::uint8_t>& touching() const { return touching_; }
  // Each bead's centre and radius, kept equal to the particles' by the drift and sync_spheres():
  // the overlap test reads one 32-byte record per neighbour instead of two arrays.
  std::vector<Sphere>& spheres() { return spheres_; }

  // Copies positions and radii into spheres() (after a load, a restore or a reorder).
  void sync_spheres() {
    const std::size_t n = p_.size();
    spheres_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      spheres_[i] = {p_.position[i].x(), p_.position[i].y(), p_.position[i].z(), p_.radius[i]};
    }
  }

  // The neighbour list of the current positions; with keep_history the histories of the old list
  // move to the new one: new bead i was old bead order[i]. The old list's buffers, with the
  // capacity the last build gave them, take the next build's list, so a build does not allocate
  // and page-fault megabytes afresh; the histories (24 bytes a list entry) are moved instead, to
  // keep the engine's memory per bead low.
  void build(const CellGrid& grid, const std::vector<std::uint32_t>& order, bool keep_history,
             double skin, int threads) {
    const std::size_t n = p_.size();
    std::swap(pairs_, previous_pairs_);
    std::swap(touching_, previous_touching_);
    const std::vector<History> old_history = std::move(history_);
    if (neighbours_.reference_search) {
      build_pair_list_by_brute_force(spheres_, skin, pairs_);
    } else {
      builder_.build(grid, spheres_, skin, threads, pairs_);
    }
    if (lanes_) {
      pair_owner_.resize(pairs_.size());
      for (std::uint32_t i = 0; i < n; ++i) {
        std::fill(pair_owner_.begin() + pairs_.row_start[i],
                  pair_owner_.begin() + pairs_.row_start[i + 1], i);
      }
    }
    const PairList no_old_pairs;
    const bool keep_only_overlapping =
        neighbours_.separated_history == SeparatedHistory::kKeepUntilRebuild;
    const auto keep = [&](std::uint32_t i, std::uint32_t j) {
      const double sum = p_.radius[i] + p_.radius[j];
      return !(keep_only_overlapping &&
               (p_.position[i] - p_.position[j]).squaredNorm() >= sum * sum);
    };
    carry_pair_histories(pairs_, order, keep_history ? previous_pairs_ : no_old_pairs, old_history,
                         previous_touching_, keep, threads, history_, touching_);
  }

  // The non-zero histories, keyed by particle ids, in list order.
  void save_histories(std::vector<EngineState::PairHistory>& out) const {
    for (std::uint32_t i = 0; i < p_.size(); ++i) {
      for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q) {
        if (detail::is_zero(history_[q])) continue;
        const std::uint32_t a = p_.id[i];
        const std::uint32_t b = p_.id[pairs_.partner[q]];
        out.push_back({std::min(a, b), std::max(a, b), detail::pack_history(history_[q])});
      }
    }
  }

  // A saved history back onto the list entry of beads i and j (internal indices).
  void restore_history(std::uint32_t i, std::uint32_t j, const std::array<double, 6>& values) {
    const std::uint32_t a = std::min(i, j);
    const std::uint32_t b = std::max(i, j);
    const auto first = pairs_.partner.begin() + pairs_.row_start[a];
    const auto last = pairs_.partner.begin() + pairs_.row_start[a + 1];
    const auto it = std::lower_bound(first, last, b);
    if (it == last || *it != b) {
      throw drumix::Error("engine state", "a pair history has no neighbour-list entry");
    }
    const auto q = static_cast<std::size_t>(it - pairs_.partner.begin());
    history_[q] = detail::unpack_history<History>(values);
    touching_[q] = 1;
  }

  // Every pair touching now: visit(i, j, list entry, kinematics), read only.
  template <class Visit>
  void for_each_contact(Visit visit) const {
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

  double elastic_energy(std::uint32_t i, std::uint32_t j, std::uint32_t q,
                        const contact::PairKinematics& k) const {
    return Model::elastic_energy(coefficients(p_.particle_class[i], p_.particle_class[j]), k,
                                 history_[q]);
  }

  // Both passes over the whole list, on one thread.
  void forces(bool update_history) {
    reserve_contacts();
    const auto n = static_cast<std::uint32_t>(p_.size());
    const std::uint32_t contacts = detect(0, n, contact_q_.data(), contact_bead_.data());
    run(contact_q_.data(), contact_bead_.data(), contacts, update_history, n, nullptr);
  }

  // Room for one contact per list entry; a block's contacts go to its own part, from its first
  // bead's first entry (contacts_from()).
  void reserve_contacts() {
    if (contact_q_.size() < pairs_.size()) contact_q_.resize(pairs_.size());
    if (contact_bead_.size() < pairs_.size()) contact_bead_.resize(pairs_.size());
  }
  std::uint32_t* contact_entries_from(std::uint32_t bead) {
    return contact_q_.data() + pairs_.row_start[bead];
  }
  std::uint32_t* contact_beads_from(std::uint32_t bead) {
    return contact_bead_.data() + pairs_.row_start[bead];
  }

  // Pass 1 for the rows of beads first_bead .. end_bead - 1: the touching entries q into `q_out`
  // and their bead i into `bead_out`, in list order; returns how many. Updates each entry's
  // touching flag, and clears its history when it has just separated (with
  // SeparatedHistory::kClear).
  std::uint32_t detect(std::uint32_t first_bead, std::uint32_t end_bead, std::uint32_t* q_out,
                       std::uint32_t* bead_out) {
#if DRUMIX_HAVE_LANES
    if (lanes_) return detect_lanes(first_bead, end_bead, q_out, bead_out);
#endif
    return detect_scalar(first_bead, end_bead, q_out, bead_out);
  }

  // Pass 2: the contacts q_list[k] of beads bead_list[k] (k < contacts, in list order), row by
  // row: bead i's sums stay in registers over its row and are added to it at the row's end (a
  // flat loop adding to force[i] per contact was 10 % slower), each partner j gets -F at once.
  // Contacts whose partner lies at or beyond `end_bead` were computed beforehand (crossing
  // forces): their forces come from `kept`, in order, and only i's side is added here.
  void run(const std::uint32_t* q_list, const std::uint32_t* bead_list, std::uint32_t contacts,
           bool update_history, std::uint32_t end_bead, const CrossingForce* kept) {
#if DRUMIX_HAVE_LANES
    if constexpr (Model::kHasLanes) {
      // The setup pass (no history update) is rare: it takes the scalar code.
      if (lanes_ && update_history) {
        run_lanes(q_list, bead_list, contacts, end_bead, kept);
        return;
      }
    }
#endif
    run_scalar(q_list, bead_list, contacts, update_history, end_bead, kept);
  }

  // The forces of a block's contacts into later blocks, before the block's own rows.
  void crossing_forces(BlockCrossing& crossing, bool update_history) {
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

  std::size_t memory_bytes() const {
    const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(pairs_.row_start) + bytes(pairs_.partner) + bytes(history_) + bytes(touching_) +
           bytes(previous_pairs_.row_start) + bytes(previous_pairs_.partner) +
           bytes(previous_touching_) + builder_.memory_bytes() + bytes(spheres_) +
           bytes(contact_q_) + bytes(contact_bead_) + bytes(pair_owner_);
  }

 private:
  const Coefficients& coefficients(std::uint16_t class_i, std::uint16_t class_j) const {
    return coefficients_[static_cast<std::size_t>(class_i) * class_count_ + class_j];
  }

  bool clear_separated() const { return neighbours_.separated_history == SeparatedHistory::kClear; }

  // Whether list entry q (of bead i) overlaps now, with contact::pair_kinematics' expressions, so
  // both agree on who touches. A pair's flag and history change only when it starts or stops
  // touching, which is rare, so the flag is written only then.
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

  // Only the compact spheres_ are read, and the overlapping pairs are appended without a branch,
  // because about two thirds of the list entries do not touch and a branch on that mispredicts.
  std::uint32_t detect_scalar(std::uint32_t first_bead, std::uint32_t end_bead,
                              std::uint32_t* q_out, std::uint32_t* bead_out) {
    const bool clear = clear_separated();
    const std::uint32_t* row_start = pairs_.row_start.data();
    std::uint32_t contacts = 0;
    for (std::uint32_t i = first_bead; i < end_bead; ++i) {
      const Sphere si = spheres_[i];
      for (std::uint32_t q = row_start[i]; q < row_start[i + 1]; ++q) {
        const bool now = entry_touches(si, q, clear);
        q_out[contacts] = q;
        bead_out[contacts] = i;
        contacts += now;
      }
    }
    return contacts;
  }

#if DRUMIX_HAVE_LANES
  // The overlap test of four consecutive list entries at once (the same comparisons), over the
  // block's entries as one flat range: pair_owner_ gives each entry's bead.
  DRUMIX_LANES_ENTRY std::uint32_t detect_lanes(std::uint32_t first_bead, std::uint32_t end_bead,
                                                std::uint32_t* q_out, std::uint32_t* bead_out) {
    using namespace drumix::lanes;
    const bool clear = clear_separated();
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
        for (std::uint32_t l = 0; l < kWidth; ++l) note_touching(q + l, (now >> l) & 1u, clear);
      }
    }
    for (; q < end; ++q) {
      const bool now = entry_touches(spheres[owner[q]], q, clear);
      q_out[contacts] = q;
      bead_out[contacts] = owner[q];
      contacts += now;
    }
    return contacts;
  }
#endif

  // The force of listed pair q (bead i, in state pi, and its partner).
  DRUMIX_ALWAYS_INLINE contact::ContactForces pair_force(std::uint32_t i,
                                                         const contact::ParticleState& pi,
                                                         std::uint32_t q, bool update_history) {
    const std::uint32_t j = pairs_.partner[q];
    const contact::ParticleState pj{p_.position[j], p_.velocity[j], p_.angular_velocity[j],
                                    p_.radius[j]};
    const drumix::Vec3 d = pi.position - pj.position;
    const contact::PairKinematics kin = contact::pair_kinematics_at(d, d.squaredNorm(), pi, pj);
    return Model::force(params_, coefficients(p_.particle_class[i], p_.particle_class[j]), kin, dt_,
                        update_history, history_[q]);
  }

  DRUMIX_ALWAYS_INLINE void run_scalar(const std::uint32_t* q_list, const std::uint32_t* bead_list,
                                       std::uint32_t contacts, bool update_history,
                                       std::uint32_t end_bead, const CrossingForce* kept) {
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
  // One contact's forces as the lanes leave them: x, y, z and a spare double each.
  struct alignas(32) LaneForceRows {
    double force_i[4];
    double torque_i[4];
    double torque_j[4];
  };
  static constexpr std::uint32_t kLaneChunk = 64;      // contacts; 6 KiB of forces, in L1
  static constexpr std::uint32_t kPrefetchAhead = 16;  // contacts

  // Per mask of four touching lanes (bit l: lane l), the four touching_ flags as one
  // little-endian word (byte l: lane l).
  static constexpr auto kTouchingFlags = [] {
    std::array<std::uint32_t, 16> flags{};
    for (unsigned mask = 0; mask < 16; ++mask) {
      for (unsigned l = 0; l < 4; ++l) flags[mask] |= (mask >> l & 1u) << (8 * l);
    }
    return flags;
  }();

  // run_scalar with update_history, in chunks of kLaneChunk contacts: first the forces of the
  // chunk, four consecutive contacts at a time (Model::force_lanes, bit for bit the scalar force)
  // into a buffer, then their sums onto the beads one contact after the other in run_scalar's
  // order, so every sum is the same. The last group repeats its last contact in the unused lanes,
  // which are dropped; so are the lanes of contacts whose forces come from `kept`, whose
  // histories are not written either.
  DRUMIX_LANES_ENTRY void run_lanes(const std::uint32_t* q_list, const std::uint32_t* bead_list,
                                    std::uint32_t contacts, std::uint32_t end_bead,
                                    const CrossingForce* kept) {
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
    if (coefficients_.size() == 1) {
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
    const Coefficients* c[kWidth];
    History* h[kWidth];
    bool keep[kWidth];
    for (int l = 0; l < kWidth; ++l) {
      const std::uint32_t k = first + static_cast<std::uint32_t>(l);
      const std::uint32_t q = q_list[std::min(k, last)];
      i[l] = bead_list[std::min(k, last)];
      j[l] = partner[q];
      c[l] =
          kOneClass ? &coefficients_[0] : &coefficients(particle_class[i[l]], particle_class[j[l]]);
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
      // it by now: its lane, whose force is dropped, reads bead i instead.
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

  Particles& p_;
  Params params_{};
  double dt_ = 0.0;
  bool lanes_ = false;  // the model has lanes, the CPU AVX2, the scene allows them
  NeighbourSettings neighbours_;
  // Model::coefficients of every pair of classes (class_i * class_count_ + class_j).
  std::vector<Coefficients> coefficients_;
  std::size_t class_count_ = 0;

  PairList pairs_;
  std::vector<History> history_;        // per list entry
  std::vector<std::uint8_t> touching_;  // per list entry: it touched at the last detect
  std::vector<Sphere> spheres_;
  // The previous build's list, whose buffers take the next build's.
  PairList previous_pairs_;
  std::vector<std::uint8_t> previous_touching_;
  PairListBuilder builder_;
  // The pairs touching now: their list entries q and their bead i, in list order. Both arrays
  // are sized for the whole list.
  std::vector<std::uint32_t> contact_q_;
  std::vector<std::uint32_t> contact_bead_;
  // Each list entry's bead i (row), for the lanes' flat pass over the list (detect_lanes).
  std::vector<std::uint32_t> pair_owner_;
};

}  // namespace dem
