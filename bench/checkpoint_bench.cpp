// What checkpoints cost a drum job: the job runs as `drumix run` runs it (job::run_drum_job with
// the files of job::DrumJobOutput), checkpointing every --every simulated seconds; each
// checkpoint is written with store::write_checkpoint (temporary file, fsync, rename, previous file
// kept: the real thing), timed, then read back with store::read_checkpoint, timed and compared.
//
// usage: checkpoint_bench JOB.json --out DIR [--every SECONDS]   (default every 0.5 s)
//   bench/jobs/full_bi_C.json is the study's largest bed: the full-size drum, configuration C,
//   bi-disperse (3342 x 10 mm + 26737 x 5 mm), rotated 1 s at 8 rpm.
//
// Prints a line per checkpoint, then
//   checkpoint particles=N pair_histories=M wall_histories=K file_MB=S write_s_mean=W
//     write_s_max=X read_s_mean=R stepping_s_per_simulated_s=P cost_at_5s_percent=C
//     peak_rss_MiB=M
// stepping_s_per_simulated_s: the engine's stepping wall time per simulated second over the
// rotation (from the job's own step timer, between the first and the last checkpoint taken while
// rotating); cost_at_5s_percent = write_s_mean / (5 x stepping_s_per_simulated_s), the share of a
// job's run time spent on checkpoints at `drumix run`'s default cadence of one every 5 s.
// Exit 0 when write_s_max < 0.5 s and cost_at_5s_percent < 2 (the targets of the MPI issue), 1
// otherwise, 2 usage or job error.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "job/drum_job_output.h"
#include "job/drum_run.h"
#include "peak_memory.h"
#include "store/checkpoint_file.h"
#include "study/drum_job.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Measured {
  double time = 0.0;  // simulated seconds since the start of filling
  double step_seconds = 0.0;
  std::size_t particles = 0;
  std::size_t pair_histories = 0;
  std::size_t wall_histories = 0;
  double write_s = 0.0;
  double read_s = 0.0;
  std::uintmax_t bytes = 0;
};

class CheckpointingOutput : public job::DrumJobOutput {
 public:
  CheckpointingOutput(const study::DrumJob& job, const std::filesystem::path& folder)
      : DrumJobOutput(job, folder), folder_(folder / "checkpoint") {}

  void checkpoint(const job::JobResumeState& state) override {
    store::Checkpoint c;
    c.job_id = "checkpoint-bench";
    c.spec_hash = "checkpoint-bench";
    c.model_version = "checkpoint-bench";
    c.engine = state.engine;
    c.counters["next_sample"] = static_cast<std::int64_t>(state.next_sample);
    c.values["step_seconds"] = state.step_seconds;
    Measured m;
    m.time = state.engine.time;
    m.step_seconds = state.step_seconds;
    m.particles = state.engine.id.size();
    m.pair_histories = state.engine.pair_histories.size();
    m.wall_histories = state.engine.wall_histories.size();
    auto start = Clock::now();
    store::write_checkpoint(folder_, c);
    m.write_s = seconds_since(start);
    m.bytes = std::filesystem::file_size(folder_ / "checkpoint.h5");
    start = Clock::now();
    const store::Checkpoint back = store::read_checkpoint(folder_ / "checkpoint.h5");
    m.read_s = seconds_since(start);
    if (back.engine.id.size() != m.particles ||
        back.engine.pair_histories.size() != m.pair_histories ||
        back.engine.step != c.engine.step) {
      throw std::runtime_error("the checkpoint read back differs from the one written");
    }
    std::cout << fmt::format(
        "t={:.3f} s particles={} pair_histories={} wall_histories={} file_MB={:.2f} write_s={:.4f} "
        "read_s={:.4f}\n",
        m.time, m.particles, m.pair_histories, m.wall_histories, static_cast<double>(m.bytes) / 1e6,
        m.write_s, m.read_s);
    measured.push_back(m);
  }

  std::vector<Measured> measured;

 private:
  std::filesystem::path folder_;
};

int usage() {
  std::cerr << "usage: checkpoint_bench JOB.json --out DIR [--every SECONDS]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file, out;
  double every = 0.5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--every" && i + 1 < argc) {
      every = std::stod(argv[++i]);
    } else if (file.empty() && !a.empty() && a[0] != '-') {
      file = a;
    } else {
      return usage();
    }
  }
  if (file.empty() || out.empty() || !(every > 0.0)) return usage();
  try {
    const study::DrumJob job = study::load_drum_job(file);
    CheckpointingOutput output(job, out);
    job::RunControl control;
    control.checkpoint_every = every;
    job::run_drum_job(job, output, control);
    output.commit();

    const auto& m = output.measured;
    if (m.empty()) throw std::runtime_error("the job took no checkpoint");
    // The stepping rate while rotating: between the first and the last checkpoint after settling.
    const double rotation_start = job.rotation_start();
    const Measured* first = nullptr;
    const Measured* last = nullptr;
    for (const auto& x : m) {
      if (x.time < rotation_start - 1e-9) continue;
      if (first == nullptr) first = &x;
      last = &x;
    }
    if (first == nullptr || last == first || last->time <= first->time) {
      throw std::runtime_error("rotate for at least two checkpoint intervals (--every)");
    }
    const double stepping = (last->step_seconds - first->step_seconds) / (last->time - first->time);
    double write_sum = 0.0, write_max = 0.0, read_sum = 0.0;
    for (const auto& x : m) {
      write_sum += x.write_s;
      write_max = std::max(write_max, x.write_s);
      read_sum += x.read_s;
    }
    const double write_mean = write_sum / static_cast<double>(m.size());
    const double cost_percent = 100.0 * write_mean / (5.0 * stepping);
    const Measured& final = m.back();
    std::cout << fmt::format(
        "checkpoint particles={} pair_histories={} wall_histories={} file_MB={:.2f} "
        "write_s_mean={:.4f} write_s_max={:.4f} read_s_mean={:.4f} "
        "stepping_s_per_simulated_s={:.2f} "
        "cost_at_5s_percent={:.3f} peak_rss_MiB={:.1f}\n",
        final.particles, final.pair_histories, final.wall_histories,
        static_cast<double>(final.bytes) / 1e6, write_mean, write_max,
        read_sum / static_cast<double>(m.size()), stepping, cost_percent,
        bench::peak_resident_mib());
    return write_max < 0.5 && cost_percent < 2.0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "checkpoint_bench: error: " << e.what() << "\n";
    return 2;
  }
}
