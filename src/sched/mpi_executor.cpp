#include "sched/mpi_executor.h"

#include <fmt/format.h>
#include <mpi.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "core/error.h"
#include "sched/stop_signal.h"
#include "sched/study_book.h"
#include "sched/study_database.h"
#include "sched/worker.h"

namespace sched {

namespace {

using Clock = std::chrono::steady_clock;

// Message tags.
constexpr int kReady = 1;     // worker -> 0: idle, give me a job (no payload)
constexpr int kLines = 2;     // worker -> 0: protocol text of its current job
constexpr int kFinished = 3;  // worker -> 0: int exit status of its current job
constexpr int kJob = 4;       // 0 -> worker: int index of the job in the study
constexpr int kStop = 5;      // 0 -> worker: no more jobs, finish

int rank_count() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

void send_text(const std::string& text, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD);
}

int run_worker_rank(const study::Study& study, const RunOptions& options, int rank) {
  while (true) {
    MPI_Send(nullptr, 0, MPI_CHAR, 0, kReady, MPI_COMM_WORLD);
    MPI_Status status;
    int index = -1;
    MPI_Recv(&index, 1, MPI_INT, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    if (status.MPI_TAG == kStop) return 0;
    const study::StudyJob& job = study.jobs.at(static_cast<std::size_t>(index));
    const std::string folder = job_folder(study, job);
    std::filesystem::create_directories(folder);
    const std::function<void(const std::string&)> write = [](const std::string& text) {
      send_text(text, kLines);
    };
    const std::function<bool()> stop = [] { return stop_signal() != 0; };
    const int threads = std::max(1, options.threads_per_job);
    int code = options.job_runner
                   ? options.job_runner(job, folder, options.checkpoint_every, write, stop)
                   : run_job_streaming(job, folder, options.checkpoint_every, write, stop, threads);
    MPI_Send(&code, 1, MPI_INT, 0, kFinished, MPI_COMM_WORLD);
    (void)rank;
    if (code == 4) {
      // Stopped by a signal: wait for rank 0's stop, take no new job.
      MPI_Recv(&index, 1, MPI_INT, 0, kStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      return 0;
    }
  }
}

int run_coordinator(const study::Study& study, const RunOptions& options) {
  const int ranks = rank_count();
  RunOptions o = options;
  StudyBook book(study, o.database, o.retries);
  const auto queued = book.open(static_cast<std::size_t>(ranks - 1));
  std::map<const study::StudyJob*, std::size_t> index_of;
  for (std::size_t k = 0; k < study.jobs.size(); ++k) index_of[&study.jobs[k]] = k;
  std::deque<const study::StudyJob*> queue(queued.begin(), queued.end());
  std::map<int, const study::StudyJob*> busy;  // rank -> its job
  int stopped_ranks = 0;
  bool stopping = false;
  Clock::time_point last_status = Clock::now();
  const auto stop_rank = [&](int rank) {
    int none = 0;
    MPI_Send(&none, 1, MPI_INT, rank, kStop, MPI_COMM_WORLD);
    ++stopped_ranks;
  };
  while (stopped_ranks < ranks - 1) {
    if (!book.disk_full().empty() && !stopping) {
      // No new job; the ranks that run one finish it (or stop at their own full disk).
      stopping = true;
      book.log(book.disk_full() +
               ": no new job is started; free space, then run the same "
               "command to resume");
    }
    if (stop_signal() != 0 && !stopping) {
      stopping = true;
      book.log(
          fmt::format("{}: every rank checkpoints its job and stops; run the same command "
                      "to resume",
                      stop_signal() == SIGINT ? "interrupted" : "terminated"));
    }
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (Clock::now() - last_status > std::chrono::seconds(30)) {
        last_status = Clock::now();
        book.print_status(queue.size());
      }
      continue;
    }
    const int source = status.MPI_SOURCE;
    if (status.MPI_TAG == kReady) {
      MPI_Recv(nullptr, 0, MPI_CHAR, source, kReady, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (stopping || queue.empty()) {
        stop_rank(source);
        continue;
      }
      const study::StudyJob* job = queue.front();
      queue.pop_front();
      book.started(*job, fmt::format("mpi rank {} pid {}", source, ::getpid()));
      busy[source] = job;
      int index = static_cast<int>(index_of[job]);
      MPI_Send(&index, 1, MPI_INT, source, kJob, MPI_COMM_WORLD);
    } else if (status.MPI_TAG == kLines) {
      int count = 0;
      MPI_Get_count(&status, MPI_CHAR, &count);
      std::string text(static_cast<std::size_t>(count), '\0');
      MPI_Recv(text.data(), count, MPI_CHAR, source, kLines, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      book.output(*busy.at(source), text);
    } else if (status.MPI_TAG == kFinished) {
      int code = 0;
      MPI_Recv(&code, 1, MPI_INT, source, kFinished, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      const study::StudyJob* job = busy.at(source);
      busy.erase(source);
      if (code == 4) {
        book.interrupted(*job, stop_signal() == SIGINT ? "SIGINT" : "SIGTERM");
        stop_rank(source);
      } else if (book.finished(*job, code)) {
        queue.push_back(job);
      }
    } else {
      // Unknown message: take it off the queue.
      MPI_Recv(nullptr, 0, MPI_CHAR, source, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
  }
  book.summary();
  if (!book.disk_full().empty()) return 1;
  return stopping ? (stop_signal() == SIGINT ? 130 : 0) : book.exit_code();
}

}  // namespace

bool launched_with_several_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"}) {
    if (const char* value = std::getenv(name)) return std::atoi(value) > 1;
  }
  return false;
}

int run_study_mpi(const study::Study& study, const RunOptions& options) {
  MPI_Init(nullptr, nullptr);
  install_stop_handlers();  // again: MPI_Init may have set its own
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int code = 0;
  if (rank_count() < 2) {
    code = run_study(study, options);
  } else if (rank == 0) {
    try {
      code = run_coordinator(study, options);
    } catch (const drumix::Error& e) {
      // The other ranks wait for jobs that will never come (a study locked by another run, a
      // damaged database): end them all, with the exit code a one-process run would give.
      std::cerr << "drumix: " << e.what() << std::endl;
      MPI_Abort(MPI_COMM_WORLD, e.kind() == drumix::Error::Kind::kInput ? 2 : 1);
    }
  } else {
    code = run_worker_rank(study, options, rank);
  }
  MPI_Finalize();
  return code;
}

}  // namespace sched
