#include "sched/mpi_executor.h"

#include <fmt/format.h>
#include <mpi.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>
#include <vector>

#include "core/error.h"
#include "sched/coordinator.h"
#include "sched/launcher.h"
#include "sched/local_executor.h"
#include "sched/stop_signal.h"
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
constexpr int kJob = 4;       // 0 -> worker: int index of the job in the study, int threads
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

// The next kJob or kStop from rank 0 (a job's index and threads); an order about a job that has
// already ended (a grant, an abandon, a stop at a checkpoint) is dropped.
int receive_order(int (&job)[2]) {
  while (true) {
    MPI_Status status;
    MPI_Recv(job, 2, MPI_INT, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    if (status.MPI_TAG != kThreads && status.MPI_TAG != kAbandon &&
        status.MPI_TAG != kCheckpointStop) {
      return status.MPI_TAG;
    }
  }
}

int run_worker_rank(const study::Study& study, const RunOptions& options) {
  while (true) {
    MPI_Send(nullptr, 0, MPI_CHAR, 0, kReady, MPI_COMM_WORLD);
    int order[2] = {-1, 1};
    if (receive_order(order) == kStop) return 0;
    const study::StudyJob& job = study.jobs.at(static_cast<std::size_t>(order[0]));
    const std::string folder = job_folder(study, job);
    std::filesystem::create_directories(folder);
    int threads = std::max(1, order[1]);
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
      while (receive_order(order) != kStop) {
      }
      return 0;
    }
  }
}

// The worker ranks as a launcher for the coordinator on rank 0. Each rank runs one job at a time.
// The ranks of a node that may run on the same CPUs (all of them, for ranks left unbound: launch
// with --bind-to none) form one core pool of those CPUs, so that once no job waits the
// coordinator can grow the node's running jobs onto the CPUs of idle ranks; a rank bound to one
// core is a pool of one core, and on a node whose ranks' CPU sets overlap only in part (whose
// CPUs are whose?) each rank is a pool of one core.
class MpiLauncher final : public Launcher {
 public:
  MpiLauncher(const study::Study& study, const std::vector<RankPlace>& places) {
    for (std::size_t k = 0; k < study.jobs.size(); ++k) index_of_[&study.jobs[k]] = k;
    const int ranks = static_cast<int>(places.size());
    rank_.resize(static_cast<std::size_t>(ranks));
    // The worker ranks of each node, grouped by their CPU set.
    std::map<int, std::vector<std::vector<int>>> groups;  // by node: rank lists
    for (int rank = 1; rank < ranks; ++rank) {
      auto& node = groups[places[static_cast<std::size_t>(rank)].node];
      auto same = std::find_if(node.begin(), node.end(), [&](const std::vector<int>& g) {
        return CPU_EQUAL(&places[static_cast<std::size_t>(g.front())].cpus,
                         &places[static_cast<std::size_t>(rank)].cpus);
      });
      if (same == node.end()) same = node.insert(node.end(), std::vector<int>{});
      same->push_back(rank);
    }
    for (const auto& [node, node_groups] : groups) {
      const bool disjoint = sets_disjoint(node_groups, places);
      for (const auto& group : node_groups) {
        if (disjoint) {
          const int cpus = CPU_COUNT(&places[static_cast<std::size_t>(group.front())].cpus);
          pool_cores_.push_back(std::max(1, cpus));
          for (const int rank : group)
            rank_[static_cast<std::size_t>(rank)].pool = pool_cores_.size() - 1;
        } else {
          for (const int rank : group) {
            pool_cores_.push_back(1);
            rank_[static_cast<std::size_t>(rank)].pool = pool_cores_.size() - 1;
          }
        }
      }
    }
  }

  std::vector<CorePool> pools() const override {
    std::vector<CorePool> pools;
    for (const int cores : pool_cores_) pools.push_back(CorePool{cores, 0});
    for (std::size_t rank = 1; rank < rank_.size(); ++rank) {
      if (rank_[rank].idle()) ++pools[rank_[rank].pool].slots;
    }
    return pools;
  }
  bool resizes_running_jobs() const override { return true; }

  WorkerId start(const study::StudyJob& job, std::size_t pool, int threads) override {
    // An idle rank of the pool, one that has said it is ready first.
    int chosen = -1;
    for (std::size_t rank = 1; rank < rank_.size(); ++rank) {
      const RankState& r = rank_[rank];
      if (r.pool != pool || !r.idle()) continue;
      if (chosen < 0 || (r.ready && !rank_[static_cast<std::size_t>(chosen)].ready)) {
        chosen = static_cast<int>(rank);
      }
    }
    if (chosen < 0)
      throw drumix::Error("drumix run", "no idle MPI rank in the pool",
                          drumix::Error::Kind::kInternal);
    RankState& r = rank_[static_cast<std::size_t>(chosen)];
    if (!r.ready) {
      // It is between jobs and says so at once (kReady follows its kFinished, or its start).
      MPI_Recv(nullptr, 0, MPI_CHAR, chosen, kReady, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    r.ready = false;
    r.busy = true;
    int order[2] = {static_cast<int>(index_of_.at(&job)), std::max(1, threads)};
    MPI_Send(order, 2, MPI_INT, chosen, kJob, MPI_COMM_WORLD);
    return chosen;
  }
  std::string where(WorkerId worker) const override { return fmt::format("MPI rank {}", worker); }
  bool grant(WorkerId worker, int threads) override {
    MPI_Send(&threads, 1, MPI_INT, worker, kThreads, MPI_COMM_WORLD);
    return true;
  }
  void stop(WorkerId worker) override { order(worker, kCheckpointStop); }
  void abandon(WorkerId worker) override { order(worker, kAbandon); }

  std::vector<LauncherEvent> wait(std::chrono::milliseconds timeout) override {
    std::vector<LauncherEvent> events;
    const auto give_up = Clock::now() + timeout;
    while (events.empty() && Clock::now() < give_up) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (!flag) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      for (; flag; MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status)) {
        receive(status, events);
      }
    }
    return events;
  }

  // Every rank that has not left takes its kStop once it is idle (it says kReady).
  void finish() override {
    for (std::size_t rank = 1; rank < rank_.size(); ++rank) {
      RankState& r = rank_[rank];
      if (r.gone) continue;
      if (!r.ready) {
        MPI_Recv(nullptr, 0, MPI_CHAR, static_cast<int>(rank), kReady, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
      }
      order(static_cast<int>(rank), kStop);
      r.gone = true;
    }
  }

 private:
  struct RankState {
    std::size_t pool = 0;
    bool busy = false;   // runs a job
    bool ready = false;  // its kReady has come and no job was sent since
    bool gone = false;   // told kStop: it takes no more jobs
    bool idle() const { return !busy && !gone; }
  };

  static bool sets_disjoint(const std::vector<std::vector<int>>& groups,
                            const std::vector<RankPlace>& places) {
    for (std::size_t a = 0; a < groups.size(); ++a) {
      for (std::size_t b = a + 1; b < groups.size(); ++b) {
        cpu_set_t both;
        CPU_AND(&both, &places[static_cast<std::size_t>(groups[a].front())].cpus,
                &places[static_cast<std::size_t>(groups[b].front())].cpus);
        if (CPU_COUNT(&both) > 0) return false;
      }
    }
    return true;
  }

  static void order(int rank, int tag) {
    int none = 0;
    MPI_Send(&none, 1, MPI_INT, rank, tag, MPI_COMM_WORLD);
  }

  void receive(const MPI_Status& status, std::vector<LauncherEvent>& events) {
    const int source = status.MPI_SOURCE;
    RankState& r = rank_[static_cast<std::size_t>(source)];
    if (status.MPI_TAG == kReady) {
      MPI_Recv(nullptr, 0, MPI_CHAR, source, kReady, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      r.ready = true;
    } else if (status.MPI_TAG == kLines) {
      int count = 0;
      MPI_Get_count(&status, MPI_CHAR, &count);
      std::string text(static_cast<std::size_t>(count), '\0');
      MPI_Recv(text.data(), count, MPI_CHAR, source, kLines, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      events.push_back(LauncherEvent::output(source, std::move(text)));
    } else if (status.MPI_TAG == kFinished) {
      int code = 0;
      MPI_Recv(&code, 1, MPI_INT, source, kFinished, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      r.busy = false;
      if (code == kWorkerStopped) {
        // A rank stopped by a signal takes no new job: it waits for its kStop.
        order(source, kStop);
        r.gone = true;
      }
      events.push_back(LauncherEvent::end(
          source, code, fmt::format("the job on MPI rank {} ended with status {}", source, code),
          code == kWorkerStopped));
    } else {
      // Unknown message: take it off the queue.
      MPI_Recv(nullptr, 0, MPI_CHAR, source, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
  }

  std::map<const study::StudyJob*, std::size_t> index_of_;
  std::vector<RankState> rank_;  // by rank; rank 0 (the coordinator) unused
  std::vector<int> pool_cores_;
};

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
      MpiLauncher launcher(study, places);
      code = run_coordinator(study, options, launcher);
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
