#include "cli/simulate_command.h"

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>

#include "cli/option_parsing.h"
#include "core/parallel.h"
#include "job/csv_scene_output.h"
#include "job/drum_job_output.h"
#include "job/drum_run.h"
#include "job/drum_scene.h"
#include "job/scene_job.h"
#include "job/scene_run.h"
#include "study/drum_job.h"
#include "study/json_document.h"
#include "study/makespan.h"

namespace cli {

namespace {

struct SimulateOptions {
  std::string file;
  std::string out;
  bool dry_run = false;
  int threads = 0;  // 0: every core
};

// Progress of a drum job on stderr: a line about every ten seconds of wall time.
class ProgressPrinter : public job::DrumJobOutput {
 public:
  using DrumJobOutput::DrumJobOutput;
  void progress(const job::JobProgress& p) override {
    if (++calls_ % 10 != 1) return;
    std::cerr << fmt::format("drumix: {} t = {:.2f} / {:.2f} s, {:.3g} particle-steps/s\n", p.phase,
                             p.time, p.end_time, p.particle_steps_per_second);
  }
  void settling_prolonged(const study::DrumJob& as_run, const std::string& remark) override {
    DrumJobOutput::settling_prolonged(as_run, remark);
    std::cerr << "drumix: " << remark << "\n";
  }

 private:
  int calls_ = 0;
};

// How the job runs: on --threads threads, or on `default_threads`.
job::RunControl run_control(const SimulateOptions& options, int default_threads) {
  job::RunControl control;
  control.threads = options.threads > 0 ? options.threads : default_threads;
  return control;
}

std::string describe_counts(const study::DrumJob& job) {
  const double v0 = std::numbers::pi / 6.0 * std::pow(job.bed.diameters[0], 3);
  const double v1 = std::numbers::pi / 6.0 * std::pow(job.bed.diameters[1], 3);
  return fmt::format(
      "{} + {} beads of {:g} mm and {:g} mm (solid volume ratio {:.4f}), {}", job.bed.counts[0],
      job.bed.counts[1], 1e3 * job.bed.diameters[0], 1e3 * job.bed.diameters[1],
      job.bed.counts[0] * v0 / (job.bed.counts[1] * v1),
      job.bed.counts_given
          ? std::string("counts as given")
          : fmt::format("fill {:g} of the free volume at bulk packing {:.4f} ({}), {} fill",
                        job.bed.fill_fraction, job.bed.packing_fraction,
                        job.bed.packing_source == "given" ? "given" : "calibrated",
                        job.protocol.fill == study::FillMethod::kLattice ? "lattice" : "poured"));
}

void run_drum(const SimulateOptions& options) {
  const study::DrumJob job = study::load_drum_job(options.file);
  std::cout << fmt::format(
      "{}: drum {} ({:g} x {:g} mm, {} paddles), {} bed: {}\n"
      "time step {:.4g} s, {} steps: fill {:g} s, settle {:g} s, rotate {:g} s at {:g} rpm\n",
      job.name, job.drum.name, 1e3 * job.drum.diameter, 1e3 * job.drum.width,
      job.drum.paddles.size(),
      job.bed.dispersity == study::Dispersity::kBi ? "bi-disperse" : "mono-disperse",
      describe_counts(job), job.time_step, job.total_steps(), job.protocol.fill_time,
      job.protocol.settle_time, job.rotation.duration, job.rotation.rpm);
  if (options.dry_run) {
    const job::DrumJobCheck check = job::check_drum_job(job);
    std::cout << fmt::format("shortest contact {:.4g} s ({:.1f} steps)\n",
                             check.shortest_contact_time,
                             check.shortest_contact_time / check.time_step);
    for (const auto& warning : check.warnings) {
      std::cerr << "drumix: warning: " << warning << "\n";
    }
    return;
  }
  const std::string folder = options.out.empty() ? "results/" + job.name : options.out;
  ProgressPrinter output(job, folder);
  const job::DrumJobSummary summary = job::run_drum_job(
      job, output,
      run_control(options, study::default_thread_count(
                               static_cast<double>(job.bed.counts[0] + job.bed.counts[1]),
                               drumix::hardware_threads())));
  for (const auto& warning : summary.warnings) std::cerr << "drumix: warning: " << warning << "\n";
  const auto files = output.commit();
  std::cout << fmt::format(
      "done: {} steps in {:.2f} s of stepping ({:.3g} particle-steps/s), indices {:.2f} s, "
      "snapshots {:.2f} s; at rest before rotation (after {:g} s of settling): {:.3g} J/kg; "
      "largest initial overlap {:.3g} of a radius\n",
      summary.steps, summary.step_seconds, summary.particle_steps_per_second(),
      summary.sample_seconds, summary.snapshot_seconds, summary.settle_time,
      summary.rest_energy_at_rotation, summary.max_initial_overlap);
  for (const auto& file : files) std::cout << "wrote " << file.string() << "\n";
}

void run_simulate(const SimulateOptions& options) {
  const study::JsonDocument document = study::read_json_file(options.file);
  if (document.root.is_object() && document.root.value("kind", "") == "drum") {
    run_drum(options);
    return;
  }
  const job::SceneJob job = job::load_scene_job(options.file);
  const job::SceneJobSteps steps = job::scene_job_steps(job);
  std::cout << fmt::format("{}: {} particles, {} walls, time step {:.4g} s, {} steps for {} s\n",
                           job.name, job.scene.particles.size(), job.scene.walls.size(),
                           steps.time_step, steps.steps, job.duration);
  if (options.dry_run) {
    for (const auto& warning : job::check_scene_job(job)) {
      std::cerr << "drumix: warning: " << warning << "\n";
    }
    return;
  }
  const std::string folder = options.out.empty() ? "results/" + job.name : options.out;
  job::CsvSceneOutput output(folder);
  // One thread unless asked: most scenes are a few beads, for which threads cost more than they
  // give.
  const job::SceneRunSummary summary = job::run_scene(job, output, run_control(options, 1));
  for (const auto& warning : summary.warnings) std::cerr << "drumix: warning: " << warning << "\n";
  const auto files = output.commit();
  const double rate = static_cast<double>(summary.particles) * static_cast<double>(summary.steps) /
                      std::max(summary.wall_seconds, 1e-9);
  std::cout << fmt::format(
      "done in {:.2f} s ({:.3g} particle-steps/s); energy {:.6g} J, "
      "dissipated {:.6g} J\n",
      summary.wall_seconds, rate, summary.final_energy.total(), summary.final_energy.dissipated);
  for (const auto& file : files) std::cout << "wrote " << file.string() << "\n";
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Run one job: a drum mixing job (kind \"drum\", schemas/job.schema.json: index series, "
      "snapshots, pictures) or a scene (kind \"scene\", schemas/scene.schema.json: CSV records)");
  cmd->add_option("JOB", options->file, "Job or scene file (JSON)")->required();
  cmd->add_option("--out", options->out, "Output folder (default: results/<job name>)");
  cmd->add_option(
         "--threads", options->threads,
         "Engine threads (default for a drum job: as many cores as still speed it up by 10 % "
         "each, from its bead count: 1 for the demo, every core of a 2-core machine for the "
         "study's beds; 1 for a scene; results do not depend on it)")
      ->check(thread_count());
  cmd->add_flag("--dry-run", options->dry_run,
                "Check the job and print bead counts, time step and steps; run nothing");
  cmd->callback([options] { run_simulate(*options); });
}

}  // namespace cli
