// One drum job's rotation on several thread counts (issue 13): the job is filled and settled once
// (on every core), then its rotation is run from that same state on each thread count asked for,
// timed in wall and CPU seconds, and its final state hashed (FNV-1a over every particle array and
// contact history of the final checkpoint): the engine promises the same bits on any count.
//
// usage: thread_scaling_bench JOB.json [--threads 1,2,3] [--rotate SECONDS] [--write-dump FILE]
//   bench/jobs/full_bi_C.json: the study's largest bed (full size, configuration C, bi-disperse)
//   --write-dump FILE: also write the bed at the start of rotation in the layout of LIGGGHTS'
//   settled dumps, for engine_drum_bench --from-dump (bench/ab_compare.sh does)
//
// Prints one line per thread count:
//   threads=T particles=N steps=S wall_s=W cpu_s=C particle_steps_per_s=R speedup=X
//     efficiency=E state_hash=H peak_rss_MiB=M
// speedup and efficiency are against the first count of the list (in the same run). Exits 1
// when the hashes differ, 2 on a usage or job error.
#include <fmt/format.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bed_dump.h"
#include "core/parallel.h"
#include "job/drum_run.h"
#include "peak_memory.h"
#include "state_hash.h"
#include "study/drum_job.h"

namespace {

// Keeps the job's checkpoints; stops it at the first sample when asked.
class StateKeeper : public job::DrumJobSink {
 public:
  explicit StateKeeper(bool stop_at_rotation) : stop_at_rotation_(stop_at_rotation) {}
  void samples(double, const std::vector<job::Sample>&) override { sampled_ = true; }
  void snapshot(double, const dem::Engine&) override {}
  bool stop_requested() override { return stop_at_rotation_ && sampled_; }
  void checkpoint(const job::JobResumeState& state) override { last = state; }
  std::optional<job::JobResumeState> last;

 private:
  bool stop_at_rotation_;
  bool sampled_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  std::string file;
  std::vector<int> counts{1, 2, 3};
  double rotate = 0.5;
  std::string dump;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--threads") && a + 1 < argc) {
      counts.clear();
      std::istringstream list(argv[++a]);
      std::string item;
      while (std::getline(list, item, ',')) counts.push_back(std::stoi(item));
    } else if (!std::strcmp(argv[a], "--rotate") && a + 1 < argc) {
      rotate = std::stod(argv[++a]);
    } else if (!std::strcmp(argv[a], "--write-dump") && a + 1 < argc) {
      dump = argv[++a];
    } else if (file.empty() && argv[a][0] != '-') {
      file = argv[a];
    } else {
      file.clear();
      break;
    }
  }
  if (file.empty() || counts.empty()) {
    std::cerr << "usage: thread_scaling_bench JOB.json [--threads 1,2,3] [--rotate SECONDS] "
                 "[--write-dump FILE]\n";
    return 2;
  }
  try {
    study::DrumJob job = study::load_drum_job(file);
    job.rotation.duration = rotate;
    // Fill and settle once, on every core; rotation starts from the state at its first sample.
    StateKeeper settled(true);
    job::RunControl fill;
    fill.threads = drumix::hardware_threads();
    try {
      job::run_drum_job(job, settled, fill);
    } catch (const job::JobStopped&) {
      // Stopped at the start of rotation, as asked.
    }
    if (!settled.last) throw std::runtime_error("the job gave no state at the start of rotation");
    const job::JobResumeState start = *settled.last;
    std::cerr << "thread_scaling_bench: filled and settled " << file << "\n";
    if (!dump.empty()) bench::write_bed_dump(dump, start.engine);

    double base_wall = 0.0;
    std::optional<std::uint64_t> first_hash;
    bool identical = true;
    for (const int threads : counts) {
      StateKeeper end(false);
      job::RunControl control;
      control.resume = &start;
      control.threads = threads;
      const double cpu0 = bench::cpu_seconds();
      const auto t0 = std::chrono::steady_clock::now();
      const job::DrumJobSummary summary = job::run_drum_job(job, end, control);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = bench::cpu_seconds() - cpu0;
      const std::uint64_t hash = bench::state_hash(end.last->engine);
      if (!first_hash) {
        first_hash = hash;
        base_wall = wall;
      }
      identical = identical && hash == *first_hash;
      const double steps = static_cast<double>(summary.steps - start.engine.step);
      const double n = static_cast<double>(start.engine.id.size());
      const double speedup = base_wall / wall;
      std::cout << fmt::format(
          "threads={} particles={} steps={:.0f} wall_s={:.2f} cpu_s={:.2f} "
          "particle_steps_per_s={:.3e} speedup={:.2f} efficiency={:.2f} state_hash={:016x} "
          "peak_rss_MiB={:.1f}\n",
          threads, start.engine.id.size(), steps, wall, cpu, n * steps / wall, speedup,
          speedup * counts.front() / threads, hash, bench::peak_resident_mib());
      std::cout.flush();
    }
    std::cout << (identical ? "final states identical on every thread count\n"
                            : "FINAL STATES DIFFER between thread counts\n");
    return identical ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "thread_scaling_bench: error: " << e.what() << "\n";
    return 2;
  }
}
