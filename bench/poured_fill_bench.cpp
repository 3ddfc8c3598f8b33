// The poured fill of a drum job, timed in CPU seconds: fill (from building the scene to the step
// at which the splitter is lifted, t = fill_time), settle (to the start of rotation, where the
// bed's fill is measured), and both. Rotation is not run.
//
// usage: poured_fill_bench JOB.json [--label NAME]      (bench/jobs/full_bi_fill.json: the study's
//                                                         full-size bi-disperse bed, ~30 000 beads)
//
// Prints one line:
//   poured_fill NAME particles=N steps=S fill_cpu_s=F settle_cpu_s=T total_cpu_s=C
//     fill_fraction=.. solid_fraction=.. bulk_packing=.. neighbour_builds=B peak_rss_MiB=M
//     particle_steps_per_cpu_s=..
// fill_cpu_s is interpolated between the run's progress reports (about one a second of wall
// time), so the fill/settle split is good to about a second; total_cpu_s is exact. Exits 1 when
// the fill takes more than --limit CPU seconds (default 60).
#include <fmt/format.h>

#include <cstdint>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "job/drum_run.h"
#include "peak_memory.h"
#include "study/drum_job.h"

namespace {

class FillTimer : public job::DrumJobSink {
 public:
  void samples(double rotation_time, const std::vector<job::Sample>& samples) override {
    if (rotation_time != 0.0) return;
    settled_cpu = bench::cpu_seconds();
    for (const auto& s : samples) {
      if (s.region == "all") values[s.index] = s.value;
    }
    done = true;
  }
  void snapshot(double, const dem::Engine&) override {}
  void progress(const job::JobProgress& p) override {
    reports.push_back({p.steps, bench::cpu_seconds()});
  }
  bool stop_requested() override { return done; }

  // CPU seconds when the engine reached `step`, interpolated between progress reports.
  double cpu_at_step(std::uint64_t step) const {
    std::pair<std::uint64_t, double> before{0, 0.0};
    for (const auto& r : reports) {
      if (r.first >= step) {
        const double f = static_cast<double>(step - before.first) /
                         static_cast<double>(std::max<std::uint64_t>(1, r.first - before.first));
        return before.second + f * (r.second - before.second);
      }
      before = r;
    }
    return settled_cpu;
  }

  std::vector<std::pair<std::uint64_t, double>> reports;
  std::map<std::string, double> values;
  double settled_cpu = 0.0;
  bool done = false;
};

}  // namespace

int main(int argc, char** argv) {
  std::string file, label;
  double limit = 60.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--label" && i + 1 < argc) {
      label = argv[++i];
    } else if (a == "--limit" && i + 1 < argc) {
      limit = std::stod(argv[++i]);
    } else if (file.empty() && !a.empty() && a[0] != '-') {
      file = a;
    } else {
      std::cerr << "usage: poured_fill_bench JOB.json [--label NAME] [--limit CPU_SECONDS]\n";
      return 2;
    }
  }
  if (file.empty()) {
    std::cerr << "usage: poured_fill_bench JOB.json [--label NAME] [--limit CPU_SECONDS]\n";
    return 2;
  }
  try {
    const study::DrumJob job = study::load_drum_job(file);
    if (label.empty()) label = job.name;
    FillTimer timer;
    const double start = bench::cpu_seconds();
    job::DrumJobSummary summary;
    try {
      summary = job::run_drum_job(job, timer);
    } catch (const job::JobStopped&) {
      // Stopped at the start of rotation, as asked.
    }
    const double dt = job.time_step;
    const auto fill_step = static_cast<std::uint64_t>(std::llround(job.protocol.fill_time / dt));
    const auto settle_step = static_cast<std::uint64_t>(std::llround(job.rotation_start() / dt));
    const double fill_cpu = timer.cpu_at_step(fill_step) - start;
    const double total_cpu = timer.settled_cpu - start;
    const std::size_t n = job.bed.counts[0] + job.bed.counts[1];
    const auto value = [&](const char* name) {
      return timer.values.count(name) ? timer.values.at(name) : 0.0;
    };
    std::cout << fmt::format(
        "poured_fill {} particles={} steps={} fill_cpu_s={:.1f} settle_cpu_s={:.1f} "
        "total_cpu_s={:.1f} fill_fraction={:.4f} solid_fraction={:.4f} bulk_packing={:.4f} "
        "peak_rss_MiB={:.1f} particle_steps_per_cpu_s={:.3e}\n",
        label, n, settle_step, fill_cpu, total_cpu - fill_cpu, total_cpu, value("fill_fraction"),
        value("fill_solid_fraction"), value("fill_bulk_packing"), bench::peak_resident_mib(),
        static_cast<double>(n) * static_cast<double>(settle_step - fill_step) /
            std::max(1e-9, total_cpu - fill_cpu));
    return fill_cpu <= limit ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "poured_fill_bench: error: " << e.what() << "\n";
    return 1;
  }
}
