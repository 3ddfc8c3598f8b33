// The coordinator's behaviours, each once, against a fake launcher (tests/sched/fake_launcher.h):
// no process, pipe or MPI rank, every event in an order the test sets. The real launchers go
// through the same behaviours in executor_test.cpp (worker processes) and mpi_executor_test.cpp
// (MPI ranks).
#include "sched/coordinator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "fake_launcher.h"
#include "fake_study.h"
#include "sched/protocol.h"
#include "store/results_database.h"
#include "study/study_spec.h"

namespace sched {
namespace {

namespace fs = std::filesystem;
namespace p = protocol;
using fakes::FakeAttempt;
using fakes::FakeLauncher;
using ::testing::HasSubstr;

class Coordinator : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_.emplace("drumix-coordinator-");
    study_ = folder_->study();
    options_.retries = 0;
  }

  store::ResultsDatabase database() const {
    return store::ResultsDatabase("results/fake/study.sqlite",
                                  store::ResultsDatabase::Mode::kReadOnly);
  }
  std::optional<store::JobRecord> job(std::size_t k) const {
    return database().job(study_.jobs[k].id());
  }

  // The protocol text of sample times 0, 0.5, ... up to `last`, a chunk each, after "R 0".
  static std::vector<std::string> series(double last) {
    std::vector<std::string> chunks = {p::format(p::Resumed{0.0})};
    for (double t = 0.0; t <= last + 1e-9; t += 0.5) {
      chunks.push_back(p::format(p::Sample{t, "nn", "all", 0.25 + t}) +
                       p::format(p::SampleTimeDone{t}));
    }
    return chunks;
  }
  static std::string done() { return p::format(p::Done{1000, 5000, 1e-5, 0.25}); }
  // The whole series (3 sample times), then done.
  static FakeAttempt complete() {
    FakeAttempt a;
    a.chunks = series(1.0);
    a.chunks.push_back(done());
    return a;
  }

  int run(FakeLauncher& launcher) { return run_coordinator(study_, options_, launcher); }

  std::optional<fakes::FakeStudyFolder> folder_;
  study::Study study_;
  RunOptions options_;
};

TEST_F(Coordinator, RecordsEveryJobWholeAndLetsTheWorkersGo) {
  FakeLauncher launcher(2, 2, [](const study::StudyJob&, int) { return complete(); });
  EXPECT_EQ(run(launcher), 0);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(job(k)->state, store::JobState::kDone);
    EXPECT_EQ(database().samples(study_.jobs[k].id()).size(), 3u);
  }
  EXPECT_TRUE(launcher.finished());
}

TEST_F(Coordinator, AMalformedLineAbandonsTheWorkerAndFailsItsJob) {
  FakeLauncher launcher(2, 2, [](const study::StudyJob&, int) {
    FakeAttempt a = complete();
    a.chunks.insert(a.chunks.begin() + 2, "S 0.5 nn all notanumber\n");
    return a;
  });
  EXPECT_EQ(run(launcher), 1);
  for (const auto& [id, w] : launcher.workers()) EXPECT_TRUE(w.abandoned);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(job(k)->state, store::JobState::kFailed);
    EXPECT_THAT(job(k)->error, HasSubstr("malformed line 'S 0.5 nn all notanumber'"));
    EXPECT_EQ(database().samples(study_.jobs[k].id()).size(), 1u)
        << "the sample time before it, nothing after";
  }
}

TEST_F(Coordinator, AWorkerThatCrashesIsRetriedAndTheRetryCompletes) {
  options_.retries = 1;
  FakeLauncher launcher(2, 2, [](const study::StudyJob&, int attempt) {
    if (attempt > 1) return complete();
    FakeAttempt crash;
    crash.chunks = series(0.5);
    crash.status = 128 + SIGSEGV;
    crash.ending = "the worker was killed by signal 11";
    return crash;
  });
  EXPECT_EQ(run(launcher), 0);
  EXPECT_EQ(launcher.workers().size(), 4u) << "two attempts of each job";
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(job(k)->state, store::JobState::kDone);
    EXPECT_EQ(job(k)->attempts, 2);
    EXPECT_EQ(database().samples(study_.jobs[k].id()).size(), 3u) << "no duplicates";
  }
}

TEST_F(Coordinator, AWorkerStoppedFromOutsideIsRequeuedWithoutSpendingAnAttempt) {
  FakeLauncher launcher(2, 2, [](const study::StudyJob&, int attempt) {
    if (attempt > 1) return complete();
    FakeAttempt preempted;
    preempted.chunks = series(0.5);
    preempted.status = 128 + SIGTERM;
    preempted.ending = "the worker was killed by signal 15";
    preempted.stopped_from_outside = true;
    return preempted;
  });
  EXPECT_EQ(run(launcher), 0) << "no retries to spend, yet both complete";
  EXPECT_EQ(launcher.workers().size(), 4u);
  for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(job(k)->state, store::JobState::kDone);
}

TEST_F(Coordinator, AWorkerKilledWithSigkillSpendsItsAttempt) {
  FakeLauncher launcher(2, 2, [](const study::StudyJob&, int) {
    FakeAttempt killed;
    killed.status = 128 + SIGKILL;
    killed.ending = "the worker was killed by signal 9";
    return killed;
  });
  EXPECT_EQ(run(launcher), 1);
  EXPECT_EQ(launcher.workers().size(), 2u) << "not requeued";
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(job(k)->state, store::JobState::kFailed);
    EXPECT_THAT(job(k)->error, HasSubstr("killed by signal 9"));
  }
}

// SIGTERM and SIGINT to the coordinator: every running job is asked to stop at a checkpoint and
// marked interrupted; exit 0 for SIGTERM (a scheduler's time limit), 130 for SIGINT.
TEST_F(Coordinator, SigtermAndSigintStopEveryJobAtACheckpoint) {
  for (const int signal : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(signal);
    if (::fork() == 0) {  // the stop signal is for good in a process: one process each
      FakeLauncher launcher(2, 2, [](const study::StudyJob&, int) {
        FakeAttempt runs;
        runs.chunks = series(0.0);
        runs.until_stopped = true;
        return runs;
      });
      launcher.on_turn([signal](int turn) {
        if (turn == 3) ::raise(signal);
      });
      const int code = run(launcher);
      bool all_stopped = true;
      for (const auto& [id, w] : launcher.workers()) all_stopped = all_stopped && w.stop_asked;
      bool all_interrupted = true;
      for (std::size_t k = 0; k < 2; ++k) {
        all_interrupted = all_interrupted && job(k)->state == store::JobState::kInterrupted;
      }
      _exit(all_stopped && all_interrupted ? code : 99);
    }
    int status = 0;
    ::wait(&status);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), signal == SIGTERM ? 0 : 130);
    fs::remove_all("results");
  }
}

// A job that runs out of disk space is no failure of the job: the other is stopped at a
// checkpoint, both are interrupted without spending a retry, and the run exits 1.
TEST_F(Coordinator, AJobsFullDiskStopsTheStudyWithoutSpendingRetries) {
  options_.retries = 2;
  const std::string first = study_.jobs[0].id();
  FakeLauncher launcher(2, 2, [first](const study::StudyJob& job, int) {
    FakeAttempt a;
    a.chunks = series(0.0);
    if (job.id() == first) {
      a.chunks.push_back(
          p::format(p::Failed{"no space left on device while writing results/x/checkpoint.h5"}));
      a.status = kWorkerFailed;
    } else {
      a.until_stopped = true;
    }
    return a;
  });
  EXPECT_EQ(run(launcher), 1);
  EXPECT_EQ(launcher.workers().size(), 2u) << "nothing retried";
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(job(k)->state, store::JobState::kInterrupted);
    EXPECT_EQ(job(k)->attempts, 1);
  }
}

// The coordinator's own disk fills (the database on a 400 kB tmpfs; needs root and mount rights,
// else skipped): every running job is asked to stop at a checkpoint, none is failed, the run exits
// 1, and what the database held before stays readable.
TEST_F(Coordinator, ItsOwnFullDiskStopsEveryJobAtACheckpoint) {
  fs::create_directories("results");
  if (std::system("mount -t tmpfs -o size=400k tmpfs results 2>/dev/null") != 0) {
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root and mount rights)";
  }
  FakeLauncher launcher(2, 2, [](const study::StudyJob&, int) {
    // Sample times of 500 samples each, about 30 kB of database apiece, then on until stopped.
    FakeAttempt a;
    a.chunks = {p::format(p::Resumed{0.0})};
    for (int k = 0; k < 40; ++k) {
      std::string chunk;
      for (int i = 0; i < 500; ++i) {
        chunk += p::format(p::Sample{0.5 * k, "index_" + std::to_string(i), "all", 0.1 * i});
      }
      a.chunks.push_back(chunk + p::format(p::SampleTimeDone{0.5 * k}));
    }
    a.until_stopped = true;
    return a;
  });
  const int code = run(launcher);
  std::vector<store::JobRecord> jobs;
  {
    store::ResultsDatabase db("results/fake/study.sqlite", store::ResultsDatabase::Mode::kReadOnly);
    jobs = db.jobs("fake");
  }
  std::system("umount results");
  EXPECT_EQ(code, 1);
  ASSERT_EQ(launcher.workers().size(), 2u);
  for (const auto& [id, w] : launcher.workers()) EXPECT_TRUE(w.stop_asked);
  ASSERT_EQ(jobs.size(), 2u);
  for (const auto& j : jobs) EXPECT_NE(j.state, store::JobState::kFailed) << j.error;
}

// On 3 cores the two jobs start on 2 and 1 threads; once the first ends and none waits, the other
// grows onto all 3.
TEST_F(Coordinator, TheLastJobRunningGrowsOntoTheCoresOfJobsThatEnded) {
  const std::string first = study_.jobs[0].id();
  FakeLauncher launcher(3, 3, [first](const study::StudyJob& job, int) {
    FakeAttempt a = complete();
    if (job.id() != first) a.chunks.insert(a.chunks.begin() + 1, 6, "W still running\n");
    return a;
  });
  EXPECT_EQ(run(launcher), 0);
  ASSERT_EQ(launcher.workers().size(), 2u);
  const auto& a = launcher.workers().at(1);
  const auto& b = launcher.workers().at(2);
  ASSERT_EQ(a.job->id(), first) << "the queue's order";
  EXPECT_EQ(a.thread_log, (std::vector<int>{2}));
  EXPECT_EQ(b.thread_log, (std::vector<int>{1, 3}));
}

TEST_F(Coordinator, ThreadsPerJobIsKeptWhenCoresFreeUp) {
  options_.threads_per_job = 1;
  const std::string first = study_.jobs[0].id();
  FakeLauncher launcher(4, 4, [first](const study::StudyJob& job, int) {
    FakeAttempt a = complete();
    if (job.id() != first) a.chunks.insert(a.chunks.begin() + 1, 6, "W still running\n");
    return a;
  });
  EXPECT_EQ(run(launcher), 0);
  for (const auto& [id, w] : launcher.workers()) EXPECT_EQ(w.thread_log, (std::vector<int>{1}));
}

// Where a job keeps the threads it starts on (srun steps), it starts on no more than its size
// pays for (the fake study's beds: one), leaving the other cores to other jobs, and never grows.
TEST_F(Coordinator, AJobThatCannotGrowStartsOnWhatItsSizePaysFor) {
  const std::string first = study_.jobs[0].id();
  FakeLauncher launcher(
      4, 4,
      [first](const study::StudyJob& job, int) {
        FakeAttempt a = complete();
        if (job.id() != first) a.chunks.insert(a.chunks.begin() + 1, 6, "W still running\n");
        return a;
      },
      false);
  EXPECT_EQ(run(launcher), 0);
  for (const auto& [id, w] : launcher.workers()) EXPECT_EQ(w.thread_log, (std::vector<int>{1}));
}

// With one job slot, jobs run one after the other, each on every core.
TEST_F(Coordinator, OneSlotRunsTheJobsInTurnEachOnEveryCore) {
  FakeLauncher launcher(2, 1, [](const study::StudyJob&, int) { return complete(); });
  EXPECT_EQ(run(launcher), 0);
  ASSERT_EQ(launcher.workers().size(), 2u);
  for (const auto& [id, w] : launcher.workers()) EXPECT_EQ(w.thread_log, (std::vector<int>{2}));
}

}  // namespace
}  // namespace sched
