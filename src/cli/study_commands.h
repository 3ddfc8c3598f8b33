#pragma once

#include <CLI/CLI.hpp>

namespace cli {

// The exit code a command asks main() to return (0 unless a run had failed jobs or was stopped).
int& command_exit_code();

// `drumix validate|plan|run|status|query` over a study and its results database.
void add_study_commands(CLI::App& app);

}  // namespace cli
