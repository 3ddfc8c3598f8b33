#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/parallel.h"
#include "dem/pair_list.h"
#include "dem/wall_candidates.h"

namespace dem {

// Contact histories carried over a neighbour build. A history lives beside its list entry, so
// a new list needs its own: each pair (or wall slot) that the old list also holds keeps its
// history and its touching flag, every other starts from zero. The particles may have been
// reordered by the build: new particle i was old particle old_index[i]; particles added since
// the old build (old_index[i] beyond the old list's rows) have no history.

// The pair histories of `list` into `history` and `touching`, from those of `old_list`. A pair
// present in both keeps its history only where keep(i, j) (new indices) says so: LIGGGHTS keeps
// one over a rebuild only for pairs that overlap then. Row by row on `threads` threads, each
// row writing only its own entries, so the result is the same on any thread count.
template <class History, class Keep>
void carry_pair_histories(const PairList& list, const std::vector<std::uint32_t>& old_index,
                          const PairList& old_list, const std::vector<History>& old_history,
                          const std::vector<std::uint8_t>& old_touching, const Keep& keep,
                          int threads, std::vector<History>& history,
                          std::vector<std::uint8_t>& touching) {
  history.assign(list.size(), History{});
  touching.assign(list.size(), 0);
  if (old_list.row_start.empty()) return;
  const auto n = static_cast<std::uint32_t>(list.rows());
  const std::size_t old_count = old_list.rows();
  const std::vector<std::uint32_t>& old_row = old_list.row_start;
  const std::vector<std::uint32_t>& old_partner = old_list.partner;
  DRUMIX_OMP(omp parallel for num_threads(threads) schedule(static) if (threads > 1))
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t q = list.row_start[i]; q < list.row_start[i + 1]; ++q) {
      const std::uint32_t j = list.partner[q];
      std::uint32_t a = old_index[i];
      std::uint32_t b = old_index[j];
      if (a > b) std::swap(a, b);
      if (b >= old_count) continue;  // a bead added since (Engine::add_particles)
      for (std::uint32_t r = old_row[a]; r < old_row[a + 1]; ++r) {
        if (old_partner[r] != b) continue;
        if (!keep(i, j)) break;
        history[q] = old_history[r];
        touching[q] = old_touching[r];
        break;
      }
    }
  }
}

// The wall-contact histories of the slots of `candidates` into `history` and `touching`, from
// those of the old slots (old_slot_start, old_slot_group: the old WallCandidates' slots). A
// particle's slot keeps the history of its old slot of the same history group.
template <class History>
void carry_wall_histories(const WallCandidates& candidates,
                          const std::vector<std::uint32_t>& old_index,
                          const std::vector<std::uint32_t>& old_slot_start,
                          const std::vector<std::uint32_t>& old_slot_group,
                          const std::vector<History>& old_history,
                          const std::vector<std::uint8_t>& old_touching,
                          std::vector<History>& history, std::vector<std::uint8_t>& touching) {
  const std::vector<std::uint32_t>& slot_start = candidates.slot_start;
  const std::vector<std::uint32_t>& slot_group = candidates.slot_group;
  history.assign(slot_group.size(), History{});
  touching.assign(slot_group.size(), 0);
  if (old_slot_start.empty()) return;
  const std::size_t n = slot_start.empty() ? 0 : slot_start.size() - 1;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t a = old_index[i];
    if (a + 1 >= old_slot_start.size()) continue;  // a bead added since
    for (std::uint32_t q = slot_start[i]; q < slot_start[i + 1]; ++q) {
      for (std::uint32_t r = old_slot_start[a]; r < old_slot_start[a + 1]; ++r) {
        if (old_slot_group[r] != slot_group[q]) continue;
        history[q] = old_history[r];
        touching[q] = old_touching[r];
        break;
      }
    }
  }
}

}  // namespace dem
