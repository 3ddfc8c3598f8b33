#include "dem/block_schedule.h"

#include <algorithm>

#include "core/parallel.h"

namespace dem {

namespace {

// The estimate of the work of a bead's list entry, touching pair, wall candidate and of the bead
// itself, in units of a list entry, measured on one core of the bi-disperse configuration C bed
// (docs/benchmarks.md).
constexpr double kEntryCost = 1.0;
constexpr double kContactCost = 14.0;
constexpr double kCandidateCost = 20.0;
constexpr double kBeadCost = 1.0;
// Blocks start at multiples of this many beads (192 bytes of a Vec3 array), so that two threads
// share hardly a cache line of the bead arrays, and no group of four in lanes.
constexpr std::uint32_t kBlockAlign = 8;

// The estimated work of bead i in a threaded force evaluation, from what the last build left.
double bead_work(std::uint32_t i, const PairList& pairs, const std::vector<std::uint8_t>& touching,
                 const WallCandidates& candidates) {
  const std::uint32_t* row_start = pairs.row_start.data();
  const std::uint32_t* candidate_start = candidates.candidate_start.data();
  std::uint32_t touching_entries = 0;
  for (std::uint32_t q = row_start[i]; q < row_start[i + 1]; ++q) touching_entries += touching[q];
  return kEntryCost * (row_start[i + 1] - row_start[i]) + kContactCost * touching_entries +
         kCandidateCost * (candidate_start[i + 1] - candidate_start[i]) + kBeadCost;
}

}  // namespace

void BlockSchedule::split_if_needed(int team, std::size_t t, std::uint32_t beads,
                                    const PairList& pairs,
                                    const std::vector<std::uint8_t>& touching,
                                    const WallCandidates& candidates) {
  // (Every thread reads split_team_ before the single below can change it.)
  if (split_team_ == team) return;
  chunk_works(beads, pairs, touching, candidates);  // (an implicit barrier)
  DRUMIX_OMP(omp single) { split_beads(team, beads, pairs, touching, candidates); }
  block_tail_[t] = first_crossing_row(pairs, block_start_[t], block_start_[t + 1]);
}

// chunk_work_: each chunk's bead_work summed, shared out among the team of the calling region.
void BlockSchedule::chunk_works(std::uint32_t beads, const PairList& pairs,
                                const std::vector<std::uint8_t>& touching,
                                const WallCandidates& candidates) {
  const std::size_t n = beads;
  const std::size_t chunks = (n + kBeadChunk - 1) / kBeadChunk;
  DRUMIX_OMP(omp single) { chunk_work_.resize(chunks); }
  DRUMIX_OMP(omp for schedule(static))
  for (std::size_t c = 0; c < chunks; ++c) {
    double w = 0.0;
    for (std::size_t i = c * kBeadChunk; i < std::min(n, (c + 1) * kBeadChunk); ++i) {
      w += bead_work(static_cast<std::uint32_t>(i), pairs, touching, candidates);
    }
    chunk_work_[c] = w;
  }
}

// Runs of consecutive beads (multiples of kBlockAlign) with about equal shares of the work.
void BlockSchedule::split_beads(int team, std::uint32_t beads, const PairList& pairs,
                                const std::vector<std::uint8_t>& touching,
                                const WallCandidates& candidates) {
  const auto threads = static_cast<std::size_t>(team);
  // Each thread's share of the estimated work: equal at first, then corrected by how long each
  // took since the last split for the work it had. The estimate's costs vary from one region
  // of a bed to another (the walls cost more where they are meshes, say).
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
  const std::uint32_t n = beads;
  double total = 0.0;
  for (const double w : chunk_work_) total += w;
  block_start_.assign(threads + 1, n);
  block_start_[0] = 0;
  std::vector<double> work_before(threads + 1, total);  // at each block's start
  work_before[0] = 0.0;
  double before = 0.0;  // the work of beads 0 .. i - 1
  double target = 0.0;
  std::uint32_t i = 0;
  const auto work_of = [&](std::uint32_t b) { return bead_work(b, pairs, touching, candidates); };
  for (std::size_t k = 1; k < threads; ++k) {
    target += total * block_share_[k - 1];
    while (i < n) {
      const std::size_t c = i / kBeadChunk;
      if (i % kBeadChunk == 0 && before + chunk_work_[c] <= target) {  // a whole chunk
        before += chunk_work_[c];
        i = static_cast<std::uint32_t>(std::min<std::size_t>(n, (c + 1) * kBeadChunk));
      } else if (before + work_of(i) <= target) {
        before += work_of(i++);
      } else {
        break;
      }
    }
    block_start_[k] = std::max(block_start_[k - 1], i - i % kBlockAlign);
    work_before[k] = before;
  }
  for (std::size_t k = 0; k < threads; ++k) block_work_[k] = work_before[k + 1] - work_before[k];
  crossing_.resize(threads);
  block_tail_.resize(threads);
  if (crossing_done_.size() < threads) crossing_done_ = std::vector<drumix::ReadyFlag>(threads);
  split_team_ = team;
}

// The first row of beads first .. end - 1 whose last (largest) partner lies at or beyond end
// (end if none).
std::uint32_t BlockSchedule::first_crossing_row(const PairList& pairs, std::uint32_t first,
                                                std::uint32_t end) const {
  const std::uint32_t* row_start = pairs.row_start.data();
  for (std::uint32_t b = first; b < end; ++b) {
    if (row_start[b + 1] > row_start[b] && pairs.partner[row_start[b + 1] - 1] >= end) return b;
  }
  return end;
}

std::size_t BlockSchedule::memory_bytes() const {
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t total = bytes(block_start_) + bytes(block_tail_) + bytes(block_share_) +
                      bytes(block_work_) + bytes(block_busy_) + bytes(chunk_work_) +
                      bytes(crossing_done_);
  for (const auto& c : crossing_) total += bytes(c.q) + bytes(c.bead) + bytes(c.forces);
  return total;
}

}  // namespace dem
