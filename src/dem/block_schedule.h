#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/ready_flag.h"
#include "core/vec3.h"
#include "dem/pair_list.h"
#include "dem/wall_candidates.h"

namespace dem {

// Beads per chunk: the unit of the fixed-order partial sums (the walls' power) that make a
// threaded step give the serial step's bits.
inline constexpr std::size_t kBeadChunk = 1024;

// A contact of a thread's block whose partner lies in a later block: its partner and its forces.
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

// How the threads of a step share the beads: each thread takes a block of consecutive beads
// with about an equal share of the step's work, estimated from the neighbour lists and
// corrected by how long each thread took. Blocks change only after a build or for another team
// size; any split gives the same bits, so the split only decides the speed.
class BlockSchedule {
 public:
  // Whether the blocks are split for a team of `team` threads (more than one).
  bool split_for(int team) const { return team > 1 && team == split_team_; }
  // Thread t's block: beads block_start(t) .. block_start(t + 1) - 1.
  std::uint32_t block_start(std::size_t t) const { return block_start_[t]; }
  // The first bead of thread t's tail, the rows from the first one with a partner in a later
  // block.
  std::uint32_t block_tail(std::size_t t) const { return block_tail_[t]; }
  const std::vector<std::uint32_t>& block_starts() const { return block_start_; }

  // After a neighbour build: the next threaded step splits again.
  void invalidate() { split_team_ = 0; }

  // Called by every thread of a parallel region of `team` threads: when the blocks are not split
  // for this team, estimates the work (shared out among the team) and splits the beads, with
  // barriers; then each thread finds its block's tail.
  void split_if_needed(int team, std::size_t t, std::uint32_t beads, const PairList& pairs,
                       const std::vector<std::uint8_t>& touching, const WallCandidates& candidates);

  // Thread t's contacts into later blocks, and whether they are done in this step's generation.
  BlockCrossing& crossing(std::size_t t) { return crossing_[t]; }
  const BlockCrossing& crossing(std::size_t t) const { return crossing_[t]; }
  drumix::ReadyFlag& crossing_done(std::size_t t) { return crossing_done_[t]; }
  // A new generation for each threaded force evaluation, so the flags never need resetting.
  std::uint64_t next_generation() { return ++generation_; }

  // Thread t spent `seconds` on its block.
  void add_busy(std::size_t t, double seconds) { block_busy_[t] += seconds; }

  std::size_t memory_bytes() const;

 private:
  void split_beads(int team, std::uint32_t beads, const PairList& pairs,
                   const std::vector<std::uint8_t>& touching, const WallCandidates& candidates);
  void chunk_works(std::uint32_t beads, const PairList& pairs,
                   const std::vector<std::uint8_t>& touching, const WallCandidates& candidates);
  std::uint32_t first_crossing_row(const PairList& pairs, std::uint32_t first,
                                   std::uint32_t end) const;

  // Per thread: the first bead of its block (and the bead count at the end) for a team of
  // split_team_ (0: to be split again), and the first bead of its tail.
  std::vector<std::uint32_t> block_start_;
  std::vector<std::uint32_t> block_tail_;
  int split_team_ = 0;
  // Per thread: its share of the estimated work, the estimated work of its block and the time it
  // has spent on that block since the split [s].
  std::vector<double> block_share_;
  std::vector<double> block_work_;
  std::vector<double> block_busy_;
  std::vector<double> chunk_work_;  // per chunk of beads, its estimated work
  std::vector<BlockCrossing> crossing_;
  std::vector<drumix::ReadyFlag> crossing_done_;
  std::uint64_t generation_ = 0;
};

}  // namespace dem
