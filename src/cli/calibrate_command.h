#pragma once

#include <CLI/CLI.hpp>

namespace cli {

// `drumix calibrate JOB.json [--seeds N] [--table FILE] [--dry-run]`: measures the bulk packing of
// a drum job's bed as drumix builds it and records it in the packing calibration table.
void add_calibrate_command(CLI::App& app);

}  // namespace cli
