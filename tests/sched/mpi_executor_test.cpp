// The MPI executor driven by a fake job runner that speaks the worker protocol, as the local
// executor's tests drive it: the same behaviour on both roads. Each test runs itself again under
// `mpirun -n 3` (rank 0 coordinates, ranks 1 and 2 run the fake jobs) and checks the database the
// ranks wrote, from outside MPI.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "fake_study.h"
#include "sched/local_executor.h"
#include "sched/mpi_executor.h"
#include "sched/protocol.h"
#include "sched/run_options.h"
#include "store/results_database.h"
#include "study/study_spec.h"

namespace sched {
namespace {

namespace fs = std::filesystem;
namespace p = protocol;
using ::testing::HasSubstr;

using fakes::kFakeStudy;

bool inside_mpirun() { return std::getenv("DRUMIX_MPI_TEST_DIR") != nullptr; }

// Outside MPI: runs this test again as 3 ranks in a fresh folder and returns that folder and the
// ranks' exit status. Inside: not called.
int run_as_ranks(const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "study.json") << kFakeStudy;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string filter = std::string(info->test_suite_name()) + "." + info->name();
  const std::string command =
      "cd '" + dir.string() + "' && env DRUMIX_MPI_TEST_DIR='" + dir.string() +
      "' OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
      "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" mpirun -n 3 "
      "--oversubscribe " +
      fs::read_symlink("/proc/self/exe").string() + " --gtest_filter=" + filter +
      " > ranks.log 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_series(const study::StudyJob& job, const JobChannel& channel, double last) {
  channel.write(p::format(p::Resumed{0.0}));
  for (double t = 0.0; t <= last + 1e-9; t += 0.5) {
    channel.write(p::format(p::Sample{t, "nn", "all", job.job.rotation.rpm + t}) +
                  p::format(p::SampleTimeDone{t}));
  }
}

// A malformed line fails the job, as in the local executor, and the rank is told to drop it at
// once rather than run it to its end (a full-size job runs for hours): the fake waits up to 20 s
// for the stop, marks that it came, and stops.
TEST(MpiExecutor, AMalformedLineFailsTheJobAndTheRankDropsIt) {
  if (inside_mpirun()) {
    fs::current_path(std::getenv("DRUMIX_MPI_TEST_DIR"));
    RunOptions options;
    options.retries = 0;
    options.job_runner = [](const study::StudyJob& job, const std::string& folder, double,
                            const JobChannel& channel) {
      write_series(job, channel, 0.0);
      channel.write("S 0.5 nn all notanumber\n");
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (!channel.stop() && std::chrono::steady_clock::now() < give_up) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      if (channel.stop()) std::ofstream(fs::path(folder) / "told-to-stop") << "yes";
      write_series(job, channel, 1.0);
      channel.write(p::format(p::Done{1000, 5000, 1e-5, 0.25}));
      return 0;
    };
    std::exit(run_study_mpi(study::load_study("study.json"), options));
  }
  const fs::path dir = fs::temp_directory_path() / ("drumix-mpi-" + std::to_string(::getpid()));
  const int code = run_as_ranks(dir);
  EXPECT_EQ(code, 1) << slurp(dir / "ranks.log");
  const study::Study study = [&] {
    const fs::path here = fs::current_path();
    fs::current_path(dir);
    study::Study s = study::load_study("study.json");
    fs::current_path(here);
    return s;
  }();
  store::ResultsDatabase db((dir / "results/fake/study.sqlite").string(),
                            store::ResultsDatabase::Mode::kReadOnly);
  for (const auto& job : study.jobs) {
    const auto record = db.job(job.id());
    ASSERT_TRUE(record);
    EXPECT_EQ(record->state, store::JobState::kFailed);
    EXPECT_THAT(record->error, HasSubstr("malformed line 'S 0.5 nn all notanumber'"));
    EXPECT_EQ(db.samples(job.id()).size(), 1u) << "only the whole sample time before it";
    EXPECT_TRUE(fs::exists(dir / "results/fake/jobs" / job.id() / "told-to-stop"))
        << "the rank ran on with a job whose output was refused";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sched
