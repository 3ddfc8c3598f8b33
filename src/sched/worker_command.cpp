#include "sched/worker_command.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <exception>
#include <filesystem>

#include "core/error.h"
#include "sched/study_database.h"
#include "sched/worker.h"

namespace sched {

std::string this_program() {
  std::error_code error;
  const auto path = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) {
    throw drumix::Error("drumix run",
                        "cannot find this program's path to start its workers: " + error.message());
  }
  return path.string();
}

std::vector<std::string> worker_command(const std::string& program, const study::Study& study,
                                        const study::StudyJob& job, int threads,
                                        double checkpoint_every, int protocol_fd, int grant_fd) {
  std::vector<std::string> argv = {program,
                                   "worker",
                                   std::filesystem::absolute(study.file).string(),
                                   "--job",
                                   job.id(),
                                   "--threads",
                                   std::to_string(std::max(1, threads)),
                                   "--checkpoint-every",
                                   fmt::format("{:.17g}", checkpoint_every),
                                   "--protocol-fd",
                                   std::to_string(protocol_fd)};
  if (grant_fd >= 0) {
    argv.push_back("--grant-fd");
    argv.push_back(std::to_string(grant_fd));
  }
  return argv;
}

void run_worker_command(const std::string& study_file, const std::string& job_id, int threads,
                        double checkpoint_every, int protocol_fd, int grant_fd) {
  if (protocol_fd == STDOUT_FILENO) {
    // The protocol gets standard output to itself: anything else printed goes to stderr.
    protocol_fd = ::dup(STDOUT_FILENO);
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
  }
  try {
    const study::Study study = study::load_study(study_file);
    const auto job = std::find_if(study.jobs.begin(), study.jobs.end(),
                                  [&](const study::StudyJob& j) { return j.id() == job_id; });
    if (job == study.jobs.end()) {
      throw drumix::Error(study_file, fmt::format("the study no longer holds job {} (was the file "
                                                  "edited under a running study?)",
                                                  job_id));
    }
    run_worker(*job, job_folder(study, *job), protocol_fd, grant_fd, checkpoint_every, {}, threads);
  } catch (const std::exception& e) {
    fail_worker(protocol_fd, e.what());
  }
}

}  // namespace sched
