#include <CLI/CLI.hpp>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <string>
#include <string_view>

#include "cli/calibrate_command.h"
#include "cli/index_command.h"
#include "cli/simulate_command.h"
#include "cli/study_commands.h"
#include "core/error.h"
#include "core/version.h"
#include "sched/stop_signal.h"

namespace {

// "filesystem error: cannot create directories: Read-only file system [results/demo]" as
// "results/demo: cannot create directories: Read-only file system".
std::string describe_filesystem_error(const std::filesystem::filesystem_error& e) {
  std::string what = e.what();
  constexpr std::string_view kPrefix = "filesystem error: ";
  if (what.rfind(kPrefix, 0) == 0) what.erase(0, kPrefix.size());
  for (const auto* path : {&e.path2(), &e.path1()}) {
    const std::string suffix = " [" + path->string() + "]";
    if (!path->empty() && what.size() >= suffix.size() &&
        what.compare(what.size() - suffix.size(), suffix.size(), suffix) == 0) {
      what.erase(what.size() - suffix.size());
    }
  }
  return e.path1().empty() ? what : e.path1().string() + ": " + what;
}

}  // namespace

// Exit codes (docs/commands.md): 0 success, 1 a run with failed jobs or an internal error,
// 2 bad input or usage.
int main(int argc, char** argv) {
  // `run` stops a study cleanly on SIGTERM and SIGINT (exit 0 and 130, jobs checkpointed), once
  // its handler is in place: until then the signals are held back, not left to kill drumix
  // while it parses and loads the study. Every other command lets them act at once.
  const sigset_t stop_signals = sched::stop_signal_set();
  sigprocmask(SIG_BLOCK, &stop_signals, nullptr);
  if (argc < 2 || std::string_view(argv[1]) != "run") {
    sigprocmask(SIG_UNBLOCK, &stop_signals, nullptr);
  }
  CLI::App app{"drumix: DEM simulation and mixing analysis of rotating drum mixers", "drumix"};
  app.set_version_flag("--version", drumix::kVersion);
  app.require_subcommand(1);
  cli::add_calibrate_command(app);
  cli::add_index_command(app);
  cli::add_simulate_command(app);
  cli::add_study_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "drumix: " << e.what() << "\n"
              << "Run 'drumix --help' for the commands and their options.\n";
    return 2;
  } catch (const drumix::Error& e) {
    std::cerr << "drumix: " << e.what() << "\n";
    return e.kind() == drumix::Error::Kind::kInput ? 2 : 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // A folder or file the system refused (a read-only file system, no permission): the
    // machine's answer, said with the path first as every other error is.
    std::cerr << "drumix: " << describe_filesystem_error(e) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "drumix: internal error: " << e.what() << "\n";
    return 1;
  }
  return cli::command_exit_code();
}
