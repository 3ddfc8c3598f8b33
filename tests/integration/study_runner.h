#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace integration {

namespace fs = std::filesystem;

// A scratch folder of this test process holding a study file, where studies run.
struct Folder {
  fs::path dir;
  Folder(const std::string& name, const std::string& study_text)
      : dir(fs::temp_directory_path() / ("drumix-it-" + std::to_string(::getpid())) / name) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "study.json") << study_text;
  }
  fs::path db(const std::string& study) const { return dir / "results" / study / "study.sqlite"; }
};

// Runs a shell command in `dir`, output appended to dir/run.log; returns its pid (the command
// replaces the shell, so signals reach it).
inline pid_t spawn(const fs::path& dir, const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    fs::current_path(dir);
    const std::string line = "exec " + command + " >>run.log 2>&1";
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// The exit code, or 128 + the signal that ended it.
inline int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace integration
