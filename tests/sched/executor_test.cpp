// The local executor and its coordinator driven by fake job runners that speak the worker
// protocol without running the DEM: whole series, malformed lines, crashes, failures, short
// series and SIGTERM, each checked in the database the study writes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "fake_study.h"
#include "sched/local_executor.h"
#include "sched/protocol.h"
#include "sched/study_database.h"
#include "store/results_database.h"
#include "study/study_spec.h"

namespace sched {
namespace {

namespace fs = std::filesystem;
namespace p = protocol;
using ::testing::HasSubstr;

using fakes::kFakeStudy;

class Executor : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_.emplace("drumix-sched-");
    study_ = folder_->study();
    options_.jobs = 2;
    options_.retries = 0;
  }

  store::ResultsDatabase database() const {
    return store::ResultsDatabase("results/fake/study.sqlite",
                                  store::ResultsDatabase::Mode::kReadOnly);
  }

  // The value a fake writes for a job's sample at time t: distinct per job, not round.
  static double value(const study::StudyJob& job, double t) {
    return job.job.rotation.rpm / 3.0 + t / 7.0;
  }

  // Writes the sample times 0, 0.5, ... up to `last` (inclusive) of the "nn" index.
  static void write_series(const study::StudyJob& job,
                           const std::function<void(const std::string&)>& write, double last) {
    write(p::format(p::Resumed{0.0}));
    for (double t = 0.0; t <= last + 1e-9; t += 0.5) {
      write(p::format(p::Sample{t, "nn", "all", value(job, t)}) + p::format(p::SampleTimeDone{t}));
    }
  }

  // The whole series, then done: what a runner's attempt that completes writes.
  static int complete(const study::StudyJob& job, const JobChannel& channel) {
    write_series(job, channel.write, 1.0);
    channel.write(p::format(p::Done{1000, 5000, 1e-5, 0.25}));
    return 0;
  }

  // A runner that writes the series up to `last` and says it is done.
  static JobRunner series_then_done(double last) {
    return
        [last](const study::StudyJob& job, const std::string&, double, const JobChannel& channel) {
          write_series(job, channel.write, last);
          channel.write(p::format(p::Done{1000, 5000, 1e-5, 0.25}));
          return 0;
        };
  }

  // Waits (at most 20 s) for the coordinator's stop; the exit status of a stopped worker.
  static int wait_for_stop(const std::function<bool()>& stop) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!stop() && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return stop() ? 4 : 3;
  }

  std::optional<fakes::FakeStudyFolder> folder_;
  study::Study study_;
  RunOptions options_;
};

TEST_F(Executor, FakeJobsThatSpeakTheProtocolAreRecordedWhole) {
  options_.job_runner = series_then_done(1.0);
  EXPECT_EQ(run_study(study_, options_), 0);
  const auto db = database();
  for (const auto& job : study_.jobs) {
    const auto record = db.job(job.id());
    ASSERT_TRUE(record);
    EXPECT_EQ(record->state, store::JobState::kDone);
    EXPECT_EQ(record->particles, 1000);
    EXPECT_EQ(record->recorded_times, 3);
    const auto samples = db.samples(job.id());
    ASSERT_EQ(samples.size(), 3u);
    for (const auto& s : samples) EXPECT_EQ(s.value, value(job, s.t)) << "bit for bit";
  }
  // The design's one block, registered with its two cases.
  const auto blocks = db.blocks("fake");
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0].label, "block 1");
  ASSERT_EQ(blocks[0].jobs.size(), 2u);
  EXPECT_EQ(blocks[0].jobs[0].job, study_.jobs[0].id());
  EXPECT_EQ(blocks[0].factors.at(0).levels.at(1).number, 20.0);
}

// Each job's hash-named folder says what it holds: job.json with its study, label, case, block
// and replicate (numbered from 1, as the report's files), factors and resolved spec.
TEST_F(Executor, EveryJobFolderDescribesItsJob) {
  options_.job_runner = series_then_done(1.0);
  ASSERT_EQ(run_study(study_, options_), 0);
  for (const auto& job : study_.jobs) {
    const fs::path file = fs::path("results/fake/jobs") / job.id() / "job.json";
    ASSERT_TRUE(fs::exists(file)) << file;
    const auto description = nlohmann::json::parse(std::ifstream(file));
    EXPECT_EQ(description["study"], "fake");
    EXPECT_EQ(description["id"], job.id());
    EXPECT_EQ(description["label"], job.expanded.label);
    ASSERT_EQ(description["cases"].size(), 1u);
    EXPECT_EQ(description["cases"][0]["block_number"], 1);
    EXPECT_EQ(description["cases"][0]["replicate"], 1);
    EXPECT_EQ(description["factors"]["rotation.rpm"], job.job.rotation.rpm);
    EXPECT_EQ(description["spec"], job.expanded.spec);
  }
}

// Each malformed line fails its job (no retry here) with a message quoting it; the sample times
// completed before it stay, nothing after it is recorded.
TEST_F(Executor, AMalformedLineFailsTheJobNamingTheLine) {
  for (const std::string bad : {"S 0.5 nn all notanumber", "S 0.5 nn all", "Q what", "T"}) {
    SCOPED_TRACE(bad);
    fs::remove_all("results");
    options_.job_runner = [bad](const study::StudyJob& job, const std::string&, double,
                                const JobChannel& channel) {
      write_series(job, channel.write, 0.0);
      channel.write(p::format(p::Sample{0.5, "nn", "all", 0.25}) + bad + "\n");
      channel.write(p::format(p::SampleTimeDone{0.5}));
      channel.write(p::format(p::Done{1000, 5000, 1e-5, 0.25}));
      return 0;
    };
    EXPECT_EQ(run_study(study_, options_), 1);
    const auto db = database();
    for (const auto& job : study_.jobs) {
      const auto record = db.job(job.id());
      EXPECT_EQ(record->state, store::JobState::kFailed);
      EXPECT_THAT(record->error, HasSubstr("malformed line '" + bad + "'"));
      EXPECT_EQ(db.samples(job.id()).size(), 1u) << "only the whole sample time before it";
    }
  }
}

TEST_F(Executor, AWorkerThatDiesIsRetriedAndTheRetryCompletes) {
  options_.retries = 1;
  options_.job_runner = [](const study::StudyJob& job, const std::string& folder, double,
                           const JobChannel& channel) -> int {
    write_series(job, channel.write, 0.5);
    const fs::path mark = fs::path(folder) / "first-attempt";
    if (!fs::exists(mark)) {
      std::ofstream(mark) << "x";
      _exit(9);  // a crash mid-series
    }
    return complete(job, channel);
  };
  EXPECT_EQ(run_study(study_, options_), 0);
  const auto db = database();
  for (const auto& job : study_.jobs) {
    const auto record = db.job(job.id());
    EXPECT_EQ(record->state, store::JobState::kDone);
    EXPECT_EQ(record->attempts, 2);
    EXPECT_EQ(db.samples(job.id()).size(), 3u) << "no duplicate from the crashed attempt";
  }
}

// A signal sent to a worker alone (a user's kill, a preemption) is not a failure of its job: with
// no retries left to spend, the job still resumes and completes, its attempt not counted. A
// worker killed by SIGTERM before it could stop, and one that stopped at its checkpoint, alike.
TEST_F(Executor, AWorkerStoppedFromOutsideResumesWithoutSpendingAnAttempt) {
  options_.retries = 0;
  options_.job_runner = [](const study::StudyJob& job, const std::string& folder, double,
                           const JobChannel& channel) -> int {
    const fs::path mark = fs::path(folder) / "stopped-once";
    if (!fs::exists(mark)) {
      write_series(job, channel.write, 0.5);
      std::ofstream(mark) << "x";
      if (job.job.rotation.rpm == 10) {
        ::kill(::getpid(), SIGTERM);  // the worker's handler asks the job to stop
        return channel.stop() ? 4 : 9;
      }
      ::signal(SIGTERM, SIG_DFL);
      ::kill(::getpid(), SIGTERM);  // killed outright
      return 9;
    }
    return complete(job, channel);
  };
  EXPECT_EQ(run_study(study_, options_), 0);
  const auto db = database();
  for (const auto& job : study_.jobs) {
    const auto record = db.job(job.id());
    EXPECT_EQ(record->state, store::JobState::kDone) << record->error;
    EXPECT_EQ(db.samples(job.id()).size(), 3u);
  }
}

// A worker the kernel kills with SIGKILL (the out-of-memory killer) or that crashes is a failure:
// were it requeued, a job that always dies would never end.
TEST_F(Executor, AWorkerKilledWithSigkillSpendsItsAttempt) {
  options_.retries = 0;
  options_.job_runner = [](const study::StudyJob&, const std::string&, double,
                           const JobChannel&) -> int {
    ::kill(::getpid(), SIGKILL);
    return 9;
  };
  EXPECT_EQ(run_study(study_, options_), 1);
  const auto db = database();
  for (const auto& job : study_.jobs) {
    const auto record = db.job(job.id());
    EXPECT_EQ(record->state, store::JobState::kFailed);
    EXPECT_THAT(record->error, HasSubstr("killed by signal 9"));
  }
}

TEST_F(Executor, AFailureIsRecordedWithItsMessage) {
  options_.job_runner = [](const study::StudyJob&, const std::string&, double,
                           const JobChannel& channel) {
    channel.write(p::format(p::Resumed{0.0}));
    channel.write(p::format(p::Failed{"the bed does not fit\nin the drum"}));
    return 3;
  };
  EXPECT_EQ(run_study(study_, options_), 1);
  for (const auto& job : study_.jobs) {
    EXPECT_EQ(database().job(job.id())->error, "the bed does not fit in the drum");
  }
}

// A worker that says "done" with a sample time missing has not done its job.
TEST_F(Executor, DoneWithAShortSeriesIsAFailure) {
  options_.job_runner = series_then_done(0.5);
  EXPECT_EQ(run_study(study_, options_), 1);
  for (const auto& job : study_.jobs) {
    const auto record = database().job(job.id());
    EXPECT_EQ(record->state, store::JobState::kFailed);
    EXPECT_THAT(record->error, HasSubstr("2 of its 3 sample times"));
  }
}

// A job that runs out of disk space is no failure of the job: it is interrupted without spending
// a retry, the other running job is stopped at a checkpoint, and the run exits 1.
TEST_F(Executor, AFullDiskInterruptsTheStudyWithoutSpendingRetries) {
  options_.retries = 2;
  options_.job_runner = [](const study::StudyJob& job, const std::string&, double,
                           const JobChannel& channel) {
    write_series(job, channel.write, 0.0);
    if (job.job.rotation.rpm == 10) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      channel.write(
          p::format(p::Failed{"no space left on device while writing results/x/checkpoint.h5"}));
      return 3;
    }
    return wait_for_stop(channel.stop);
  };
  EXPECT_EQ(run_study(study_, options_), 1);
  const auto db = database();
  for (const auto& job : study_.jobs) {
    const auto record = db.job(job.id());
    EXPECT_EQ(record->state, store::JobState::kInterrupted) << job.expanded.label;
    EXPECT_EQ(record->attempts, 1) << "no retry";
  }
}

// Waits (at most 20 s) until the job's granted threads equal `want`; returns the last seen.
int wait_for_threads(const JobChannel& channel, int want) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  int seen = channel.threads();
  while (seen != want && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    seen = channel.threads();
  }
  return seen;
}

// The tail of a study (issue 13): on 3 cores the two jobs start with 3 threads between them (2
// and 1); when the first ends, the other grows to all 3. Each fake records in its folder
// the threads it was granted at its start and at its end.
TEST_F(Executor, RunningJobsGrowOntoTheCoresOfJobsThatEnded) {
  options_.jobs = 0;
  options_.cores = 3;
  options_.job_runner = [](const study::StudyJob& job, const std::string& folder, double,
                           const JobChannel& channel) {
    std::ofstream seen(fs::path(folder) / "threads-seen");
    write_series(job, channel.write, 1.0);
    seen << channel.threads();
    // Beside the job folders: the 20 rpm job has read its first count.
    const fs::path read_first = fs::path(folder).parent_path() / "20-read-first";
    if (job.job.rotation.rpm == 10) {
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (!fs::exists(read_first) && std::chrono::steady_clock::now() < give_up) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      seen << " " << channel.threads();
    } else {
      std::ofstream(read_first) << "x";
      seen << " " << wait_for_threads(channel, 3);  // the other job's cores too, once it ended
    }
    channel.write(p::format(p::Done{1000, 5000, 1e-5, 0.25}));
    return 0;
  };
  EXPECT_EQ(run_study(study_, options_), 0);
  std::map<double, std::pair<int, int>> seen;
  for (const auto& job : study_.jobs) {
    std::ifstream in(fs::path(job_folder(study_, job)) / "threads-seen");
    auto& [first, last] = seen[job.job.rotation.rpm];
    in >> first >> last;
  }
  EXPECT_EQ(seen[20].second, 3) << "the last job running has every core";
  EXPECT_GE(seen[10].first, 1);
  EXPECT_GE(seen[20].first, 1);
  EXPECT_LE(seen[10].first + seen[20].first, 3) << "never more threads than cores";
  EXPECT_EQ(seen[10].second, seen[10].first) << "nothing changed while both ran";
}

// --threads-per-job is the user's word: nothing grows.
TEST_F(Executor, ThreadsPerJobIsKeptWhenCoresFreeUp) {
  options_.jobs = 0;
  options_.cores = 4;
  options_.threads_per_job = 1;
  options_.job_runner = [](const study::StudyJob& job, const std::string& folder, double,
                           const JobChannel& channel) {
    write_series(job, channel.write, 1.0);
    if (job.job.rotation.rpm == 20) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // outlives the other
    }
    std::ofstream(fs::path(folder) / "threads-seen") << channel.threads();
    channel.write(p::format(p::Done{1000, 5000, 1e-5, 0.25}));
    return 0;
  };
  EXPECT_EQ(run_study(study_, options_), 0);
  for (const auto& job : study_.jobs) {
    std::ifstream in(fs::path(job_folder(study_, job)) / "threads-seen");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "1") << job.expanded.label;
  }
}

// SIGTERM to the coordinator: the workers are asked to stop, their jobs end interrupted (to be
// resumed by the next run), and the run exits 0.
TEST_F(Executor, SigtermInterruptsTheRunningJobsAndExitsZero) {
  options_.job_runner = [](const study::StudyJob& job, const std::string&, double,
                           const JobChannel& channel) {
    write_series(job, channel.write, 0.0);
    return wait_for_stop(channel.stop);
  };
  std::thread signaller([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ::kill(::getpid(), SIGTERM);
  });
  EXPECT_EQ(run_study(study_, options_), 0);
  signaller.join();
  {
    const auto db = database();
    for (const auto& job : study_.jobs) {
      EXPECT_EQ(db.job(job.id())->state, store::JobState::kInterrupted);
    }
  }
}

}  // namespace
}  // namespace sched
