#pragma once

#include <CLI/CLI.hpp>

namespace cli {

// `drumix index FILE ...`: the mixing indices of a particle file, one result per timestep.
void add_index_command(CLI::App& app);

}  // namespace cli
