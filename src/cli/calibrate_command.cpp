#include "cli/calibrate_command.h"

#include <fmt/format.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>

#include "core/error.h"
#include "job/packing_calibration.h"
#include "study/json_document.h"
#include "study/packing_table.h"

namespace cli {

namespace {

struct CalibrateOptions {
  std::string file;
  std::string table;
  int seeds = 2;
  bool dry_run = false;
};

std::string today() {
  const std::time_t now = std::time(nullptr);
  char text[16];
  std::strftime(text, sizeof text, "%Y-%m-%d", std::gmtime(&now));
  return text;
}

void run_calibrate(const CalibrateOptions& options) {
  const study::JsonDocument document = study::read_json_file(options.file);
  std::string table_path = options.table;
  if (table_path.empty()) {
    const auto found = study::find_packing_table(options.file);
    if (!found) {
      throw drumix::Error(options.file,
                          "no calibration/packing.json beside the job or in the source tree's "
                          "jobs/: give --table FILE");
    }
    table_path = *found;
  }
  const auto result =
      job::calibrate_packing(document, options.seeds, [](const job::CalibrationRun& run) {
        std::cout << fmt::format(
            "seed {}: {} + {} beads, bulk packing {:.4f}, interior {:.4f}, surface at {:.2f} mm, "
            "fill {:.4f} ({:.0f} s of CPU)\n",
            run.seed, run.counts[0], run.counts[1], run.fill.bulk_packing,
            run.fill.interior_solid_fraction, 1e3 * run.fill.surface_height, run.fill.fill_fraction,
            run.cpu_seconds);
      });
  study::PackingEntry entry = result.entry;
  entry.measured = fmt::format("drumix calibrate {} --seeds {}: {}; {}", options.file,
                               options.seeds, result.drum, today());
  std::cout << fmt::format(
      "{}, d/D = {:.4f}: bulk packing {:.4f} +- {:.4f} (sd over {} seeds), interior {:.4f}\n",
      entry.key.describe(), entry.bead_to_drum, entry.bulk_packing, entry.spread, entry.seeds,
      entry.interior_packing);
  if (options.dry_run) return;
  study::PackingTable table;
  table.path = table_path;
  if (std::filesystem::exists(table_path)) table = study::read_packing_table(table_path);
  study::upsert(table, entry);
  study::write_packing_table(table);
  std::cout << "wrote " << table_path << "\n";
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto options = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Measure the bulk packing of a drum job's bed as drumix fills and settles it (in the job's "
      "drum without internals) and record it in the packing table that turns fill fractions "
      "into bead counts (docs/fill.md)");
  cmd->add_option("JOB", options->file, "Drum job file (JSON, kind \"drum\")")->required();
  cmd->add_option("--seeds", options->seeds,
                  "Fills to average, seeds seed, seed+1, ... (default 2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--table", options->table,
                  "Packing table to update (default: the calibration/packing.json the job uses)");
  cmd->add_flag("--dry-run", options->dry_run, "Measure and print; write nothing");
  cmd->callback([options] { run_calibrate(*options); });
}

}  // namespace cli
