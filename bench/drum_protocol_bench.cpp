// A drum job's whole protocol (fill, settle, rotation), timed per phase: what `drumix simulate
// JOB.json --out DIR` runs (the same job::run_drum_job and job::DrumJobOutput, so the same samples,
// snapshots and pictures are written), plus the wall time of each phase.
//
// usage: drum_protocol_bench JOB.json --out DIR [--label NAME]
//
// Prints one line (all times wall seconds):
//   drumix NAME particles=N steps=S dt=DT fill_s=F settle_s=T rotate_s=R total_s=W step_s=X
//     cpu_s=C indices_s=I snapshots_s=P samples=K frames=M neighbour_builds=B peak_rss_MiB=M
//     particle_steps_per_s=(N*S/W)
// fill_s starts before the scene is built (lattice, engine set-up) and ends at the step of
// t = fill_time, interpolated between the progress reports (about one a second of wall time, so
// the fill/settle split is good to about a second); settle_s ends where the first sample
// (rotation time 0) is taken; rotate_s runs from there to the end, after the output files are
// committed. total_s = fill_s + settle_s + rotate_s; cpu_s: user + system CPU of the process.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "job/drum_job_output.h"
#include "job/drum_run.h"
#include "peak_memory.h"
#include "study/drum_job.h"

namespace {

using Clock = std::chrono::steady_clock;

class TimedOutput : public job::DrumJobOutput {
 public:
  TimedOutput(const study::DrumJob& job, const std::string& folder, Clock::time_point start)
      : DrumJobOutput(job, folder), start_(start) {}

  void samples(double rotation_time, const std::vector<job::Sample>& samples) override {
    if (samples_ == 0) rotation_start_s_ = now_s();  // the first sample is taken at t_rot = 0
    ++samples_;
    DrumJobOutput::samples(rotation_time, samples);
  }
  void snapshot(double rotation_time, const dem::Engine& engine) override {
    ++frames_;
    DrumJobOutput::snapshot(rotation_time, engine);
  }
  void progress(const job::JobProgress& p) override {
    reports_.push_back({p.steps, now_s()});
    if (++calls_ % 10 == 1) {
      std::cerr << fmt::format(
          "drum_protocol_bench: {} t = {:.2f} / {:.2f} s, {:.3g} particle-steps/s\n", p.phase,
          p.time, p.end_time, p.particle_steps_per_second);
    }
  }

  double now_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  // Wall time when the engine reached `step`, interpolated between progress reports.
  double wall_at_step(std::uint64_t step, double fallback) const {
    Report before{0, 0.0};
    for (const auto& r : reports_) {
      if (r.steps >= step) {
        if (r.steps == before.steps) return r.wall;
        const double f =
            static_cast<double>(step - before.steps) / static_cast<double>(r.steps - before.steps);
        return before.wall + f * (r.wall - before.wall);
      }
      before = r;
    }
    return fallback;
  }

  int samples_ = 0;
  int frames_ = 0;
  double rotation_start_s_ = -1.0;

 private:
  struct Report {
    std::uint64_t steps;
    double wall;
  };
  Clock::time_point start_;
  std::vector<Report> reports_;
  int calls_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string file, out, label;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--label" && i + 1 < argc) {
      label = argv[++i];
    } else if (file.empty() && !a.empty() && a[0] != '-') {
      file = a;
    } else {
      std::cerr << "usage: drum_protocol_bench JOB.json --out DIR [--label NAME]\n";
      return 2;
    }
  }
  if (file.empty() || out.empty()) {
    std::cerr << "usage: drum_protocol_bench JOB.json --out DIR [--label NAME]\n";
    return 2;
  }
  try {
    const auto start = Clock::now();
    const study::DrumJob job = study::load_drum_job(file);
    if (label.empty()) label = job.name;
    TimedOutput output(job, out, start);
    const job::DrumJobSummary summary = job::run_drum_job(job, output);
    output.commit();
    const double total = output.now_s();
    for (const auto& w : summary.warnings)
      std::cerr << "drum_protocol_bench: warning: " << w << "\n";
    const double dt = summary.time_step;
    const auto fill_step = static_cast<std::uint64_t>(std::llround(job.protocol.fill_time / dt));
    const double rot0 = output.rotation_start_s_ >= 0.0 ? output.rotation_start_s_ : total;
    const double fill_end = std::min(output.wall_at_step(fill_step, rot0), rot0);
    const std::size_t n = summary.counts[0] + summary.counts[1];
    std::cout << fmt::format(
        "drumix {} particles={} steps={} dt={:.6g} fill_s={:.3f} settle_s={:.3f} rotate_s={:.3f} "
        "total_s={:.3f} cpu_s={:.3f} step_s={:.3f} indices_s={:.3f} snapshots_s={:.3f} samples={} "
        "frames={} "
        "neighbour_builds={} peak_rss_MiB={:.1f} particle_steps_per_s={:.4e}\n",
        label, n, summary.steps, dt, fill_end, rot0 - fill_end, total - rot0, total,
        bench::cpu_seconds(), summary.step_seconds, summary.sample_seconds,
        summary.snapshot_seconds, output.samples_, output.frames_, summary.neighbour_builds,
        bench::peak_resident_mib(),
        static_cast<double>(n) * static_cast<double>(summary.steps) / total);
  } catch (const std::exception& e) {
    std::cerr << "drum_protocol_bench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
