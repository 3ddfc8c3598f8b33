#pragma once

#include <CLI/CLI.hpp>

namespace cli {

// `drumix simulate SCENE.json [--out DIR] [--dry-run]`: one scene job, no study.
void add_simulate_command(CLI::App& app);

}  // namespace cli
