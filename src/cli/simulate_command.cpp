#include "cli/simulate_command.h"

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "dem/engine.h"
#include "job/csv_scene_output.h"
#include "job/scene_run.h"
#include "study/scene_spec.h"

namespace cli {

namespace {

struct SimulateOptions {
  std::string file;
  std::string out;
  bool dry_run = false;
};

void run_simulate(const SimulateOptions& options) {
  const study::SceneJob job = study::load_scene_job(options.file);
  const double dt = dem::scene_time_step(job.scene);
  const auto steps = static_cast<long long>(std::llround(job.duration / dt));
  std::cout << fmt::format("{}: {} particles, {} walls, time step {:.4g} s, {} steps for {} s\n",
                           job.name, job.scene.particles.size(), job.scene.walls.size(), dt, steps,
                           job.duration);
  if (options.dry_run) {
    // Building the engine runs every check the run would (materials, classes, contact setup).
    const auto engine = job::build_engine(job);
    for (const auto& warning : engine->warnings()) {
      std::cerr << "drumix: warning: " << warning << "\n";
    }
    return;
  }
  const std::string folder = options.out.empty() ? "results/" + job.name : options.out;
  job::CsvSceneOutput output(folder);
  const job::SceneRunSummary summary = job::run_scene(job, output);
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
      "simulate", "Run one scene job (schemas/scene.schema.json) and write its records as CSV");
  cmd->add_option("SCENE", options->file, "Scene file (JSON)")->required();
  cmd->add_option("--out", options->out, "Output folder (default: results/<scene name>)");
  cmd->add_flag("--dry-run", options->dry_run,
                "Check the scene and print particles, time step and steps; run nothing");
  cmd->callback([options] { run_simulate(*options); });
}

}  // namespace cli
