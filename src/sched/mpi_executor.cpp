#include "sched/mpi_executor.h"

#include <fmt/format.h>
#include <mpi.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/safe_file.h"
#include "sched/stop_signal.h"
#include "sched/study_book.h"
#include "sched/study_database.h"
#include "sched/worker.h"
#include "sched/worker_exit.h"

namespace sched {

namespace {

using Clock = std::chrono::steady_clock;

// Message tags.
constexpr int kReady = 1;     // worker -> 0: idle, give me a job (no payload)
constexpr int kLines = 2;     // worker -> 0: protocol text of its current job
constexpr int kFinished = 3;  // worker -> 0: int exit status of its current job
constexpr int kJob = 4;       // 0 -> worker: int index of the job in the study
constexpr int kStop = 5;      // 0 -> worker: no more jobs, finish
constexpr int kThreads = 6;   // 0 -> worker: int engine threads of its current job from now on
// 0 -> worker: drop the current job, whose output broke the protocol: its series can no longer be
// trusted (the local executor kills such a worker); the rank reports kWorkerAbandoned and goes on.
constexpr int kAbandon = 7;
// 0 -> worker: checkpoint the current job and stop: the coordinator cannot record more (its disk
// is full), as a SIGTERM does for the local executor's workers.
constexpr int kCheckpointStop = 8;

int rank_count() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

// Where each rank runs: which node (the world rank of the node's first rank) and the CPUs its
// affinity allows, gathered on rank 0 at the start so that it can share a node's cores among the
// jobs that node still runs.
struct RankPlace {
  int node = 0;
  cpu_set_t cpus;
};

std::vector<RankPlace> gather_places() {
  MPI_Comm node_comm;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node_comm);
  int world_rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
  RankPlace mine;
  mine.node = world_rank;
  MPI_Bcast(&mine.node, 1, MPI_INT, 0, node_comm);  // the node's first rank names it
  MPI_Comm_free(&node_comm);
  CPU_ZERO(&mine.cpus);
  if (::sched_getaffinity(0, sizeof mine.cpus, &mine.cpus) != 0) CPU_SET(0, &mine.cpus);
  std::vector<RankPlace> places(world_rank == 0 ? static_cast<std::size_t>(rank_count()) : 0);
  MPI_Gather(&mine, sizeof mine, MPI_BYTE, places.data(), sizeof mine, MPI_BYTE, 0, MPI_COMM_WORLD);
  return places;
}

// The newest grant rank 0 sent this rank (kThreads), or `current`.
int received_threads(int current) {
  while (true) {
    int flag = 0;
    MPI_Iprobe(0, kThreads, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
    if (!flag) return current;
    MPI_Recv(&current, 1, MPI_INT, 0, kThreads, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
}

void send_text(const std::string& text, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD);
}

// Whether rank 0 has sent `tag` (an order about the current job); takes it off the queue.
bool received(int tag) {
  int flag = 0;
  MPI_Iprobe(0, tag, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
  if (!flag) return false;
  int payload = 0;
  MPI_Recv(&payload, 1, MPI_INT, 0, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return true;
}

// The next kJob or kStop from rank 0; an order about a job that has already ended (a grant, an
// abandon, a stop at a checkpoint) is dropped.
int receive_order(int& index) {
  while (true) {
    MPI_Status status;
    MPI_Recv(&index, 1, MPI_INT, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    if (status.MPI_TAG != kThreads && status.MPI_TAG != kAbandon &&
        status.MPI_TAG != kCheckpointStop) {
      return status.MPI_TAG;
    }
  }
}

int run_worker_rank(const study::Study& study, const RunOptions& options) {
  while (true) {
    MPI_Send(nullptr, 0, MPI_CHAR, 0, kReady, MPI_COMM_WORLD);
    int index = -1;
    if (receive_order(index) == kStop) return 0;
    const study::StudyJob& job = study.jobs.at(static_cast<std::size_t>(index));
    const std::string folder = job_folder(study, job);
    std::filesystem::create_directories(folder);
    int threads = std::max(1, options.threads_per_job);
    JobChannel channel;
    bool abandoned = false;
    bool told_to_stop = false;
    channel.write = [](const std::string& text) { send_text(text, kLines); };
    channel.stop = [&] {
      abandoned = abandoned || received(kAbandon);
      told_to_stop = told_to_stop || received(kCheckpointStop);
      return stop_signal() != 0 || abandoned || told_to_stop;
    };
    channel.threads = [&threads] { return threads = received_threads(threads); };
    int code = options.job_runner
                   ? options.job_runner(job, folder, options.checkpoint_every, channel)
                   : run_job_streaming(job, folder, options.checkpoint_every, channel);
    if (abandoned) code = kWorkerAbandoned;
    MPI_Send(&code, 1, MPI_INT, 0, kFinished, MPI_COMM_WORLD);
    if (code == kWorkerStopped) {
      // Stopped by a signal: wait for rank 0's stop, take no new job.
      while (receive_order(index) != kStop) {
      }
      return 0;
    }
  }
}

// Once no job waits, rank 0 shares each node's CPUs among the ranks of that node that still run
// a job, as the local executor shares a machine's: an equal share each, one more for those with
// the most work left. A rank runs only on its own CPU set (its affinity), so the ranks share by
// set: those that may run on the same CPUs share those CPUs (all of them, for ranks left unbound:
// launch with --bind-to none), and a rank bound to one core stays on one thread. CPUs of idle
// ranks that no busy rank may run on stay idle; a node whose busy ranks' sets overlap only in
// part is left as it is.
class NodeCoreSharing {
 public:
  explicit NodeCoreSharing(std::vector<RankPlace> places) : places_(std::move(places)) {}

  void share(const std::map<int, const study::StudyJob*>& busy, StudyBook& book) {
    // The busy ranks of each node, grouped by their CPU set: ranks left unbound all have the
    // node's (or the allocation's); ranks bound to a socket, that socket's.
    std::map<int, std::vector<CpuGroup>> groups;  // by node
    for (const auto& [rank, job] : busy) {
      const RankPlace& place = places_[static_cast<std::size_t>(rank)];
      auto& node = groups[place.node];
      auto group = std::find_if(node.begin(), node.end(),
                                [&](const CpuGroup& g) { return CPU_EQUAL(&g.cpus, &place.cpus); });
      if (group == node.end()) group = node.insert(node.end(), CpuGroup{place.cpus, {}});
      group->ranks.push_back(rank);
    }
    for (auto& [node, node_groups] : groups) {
      if (!disjoint(node_groups)) continue;  // CPU sets that overlap in part: whose are whose?
      for (auto& group : node_groups) share_set(group.cpus, group.ranks, busy, book);
    }
  }
  // A rank took a new job: it starts on one thread again.
  void started(int rank) { granted_[rank] = 1; }

 private:
  struct CpuGroup {
    cpu_set_t cpus;
    std::vector<int> ranks;
  };

  static bool disjoint(const std::vector<CpuGroup>& groups) {
    for (std::size_t a = 0; a < groups.size(); ++a) {
      for (std::size_t b = a + 1; b < groups.size(); ++b) {
        cpu_set_t both;
        CPU_AND(&both, &groups[a].cpus, &groups[b].cpus);
        if (CPU_COUNT(&both) > 0) return false;
      }
    }
    return true;
  }

  // The CPUs of `set` among the busy ranks that may run on exactly those: an equal share each,
  // one more for those with the most work left (as much left: those on more threads already).
  void share_set(const cpu_set_t& set, std::vector<int>& ranks,
                 const std::map<int, const study::StudyJob*>& busy, StudyBook& book) {
    const int total = CPU_COUNT(&set);
    const int count = static_cast<int>(ranks.size());
    if (count >= total) return;
    const auto left = [&](int r) {
      const study::StudyJob& job = *busy.at(r);
      return job.estimated_core_hours * book.fraction_left(job);
    };
    std::stable_sort(ranks.begin(), ranks.end(), [&](int a, int b) {
      if (left(a) != left(b)) return left(a) > left(b);
      return granted(a) > granted(b);
    });
    for (int k = 0; k < count; ++k) {
      const int rank = ranks[static_cast<std::size_t>(k)];
      int threads = total / count + (k < total % count ? 1 : 0);
      if (threads == granted(rank)) continue;
      book.threads_granted(*busy.at(rank), threads, granted(rank),
                           fmt::format(" on MPI rank {}", rank));
      granted_[rank] = threads;
      MPI_Send(&threads, 1, MPI_INT, rank, kThreads, MPI_COMM_WORLD);
    }
  }

  int granted(int rank) const {
    const auto found = granted_.find(rank);
    return found == granted_.end() ? 1 : found->second;
  }

  std::vector<RankPlace> places_;
  std::map<int, int> granted_;  // rank -> the threads its current job runs on
};

int run_coordinator(const study::Study& study, const RunOptions& options,
                    std::vector<RankPlace> places) {
  const int ranks = rank_count();
  NodeCoreSharing sharing(std::move(places));
  const bool share_cores = options.threads_per_job <= 0;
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
  std::set<int> abandoned;  // ranks told to drop their job (kAbandon)
  const auto order = [](int rank, int tag) {
    int none = 0;
    MPI_Send(&none, 1, MPI_INT, rank, tag, MPI_COMM_WORLD);
  };
  const auto stop_rank = [&](int rank) {
    order(rank, kStop);
    ++stopped_ranks;
  };
  // A write to the database that may meet a full disk (the coordinator's, not a job's): false when
  // it did, and the study then stops as the local executor's does, every job at a checkpoint.
  const auto record = [&](auto write) {
    try {
      write();
      return true;
    } catch (const drumix::Error& e) {
      if (!drumix::is_disk_full(e)) throw;
      book.storage_full(e.what());
      return false;
    }
  };
  while (stopped_ranks < ranks - 1) {
    if (!book.disk_full().empty() && !stopping) {
      stopping = true;
      book.log(
          fmt::format("{}: stopping {} running job(s) at a checkpoint; free space, then run "
                      "the same command to resume",
                      book.disk_full(), busy.size()));
      for (const auto& [rank, job] : busy) order(rank, kCheckpointStop);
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
        // This rank's CPUs are free now: the node's running jobs may take them.
        if (share_cores && !stopping) sharing.share(busy, book);
        continue;
      }
      const study::StudyJob* job = queue.front();
      if (!record(
              [&] { book.started(*job, fmt::format("mpi rank {} pid {}", source, ::getpid())); })) {
        stop_rank(source);  // the job stays queued, in the database as it was
        continue;
      }
      queue.pop_front();
      busy[source] = job;
      sharing.started(source);
      int index = static_cast<int>(index_of[job]);
      MPI_Send(&index, 1, MPI_INT, source, kJob, MPI_COMM_WORLD);
    } else if (status.MPI_TAG == kLines) {
      int count = 0;
      MPI_Get_count(&status, MPI_CHAR, &count);
      std::string text(static_cast<std::size_t>(count), '\0');
      MPI_Recv(text.data(), count, MPI_CHAR, source, kLines, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      bool trusted = true;
      record([&] { trusted = book.output(*busy.at(source), text); });
      // A malformed line fails the job (the book has logged why): the rank drops it at its next
      // step, as the local executor kills such a worker.
      if (!trusted && abandoned.insert(source).second) order(source, kAbandon);
    } else if (status.MPI_TAG == kFinished) {
      int code = 0;
      MPI_Recv(&code, 1, MPI_INT, source, kFinished, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      const study::StudyJob* job = busy.at(source);
      busy.erase(source);
      abandoned.erase(source);
      if (code == kWorkerStopped) {
        const std::string reason = stop_signal() == SIGINT    ? "SIGINT"
                                   : stop_signal() == SIGTERM ? "SIGTERM"
                                                              : book.disk_full();
        record([&] { book.interrupted(*job, reason); });
        stop_rank(source);
      } else {
        bool again = false;
        record([&] { again = book.finished(*job, code); });
        if (again) queue.push_back(job);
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
  // Funneled: only the main thread calls MPI; the engine's OpenMP threads never do.
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  install_stop_handlers();  // again: MPI_Init may have set its own
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int code = 0;
  if (rank_count() < 2) {
    code = run_study(study, options);
    MPI_Finalize();
    return code;
  }
  std::vector<RankPlace> places = gather_places();
  if (rank == 0) {
    try {
      code = run_coordinator(study, options, std::move(places));
    } catch (const drumix::Error& e) {
      // The other ranks wait for jobs that will never come (a study locked by another run, a
      // damaged database): end them all, with the exit code a one-process run would give.
      std::cerr << "drumix: " << e.what() << std::endl;
      MPI_Abort(MPI_COMM_WORLD, e.kind() == drumix::Error::Kind::kInput ? 2 : 1);
    }
  } else {
    code = run_worker_rank(study, options);
    MPI_Finalize();
    // A worker rank ends as a forked worker does (worker.cpp): its job's files are closed, its
    // results are rank 0's, and HDF5's exit-time clean-up crashes on a checkpoint file whose
    // write met a full disk.
    std::cout.flush();
    std::cerr.flush();
    _exit(code);
  }
  MPI_Finalize();
  return code;
}

}  // namespace sched
