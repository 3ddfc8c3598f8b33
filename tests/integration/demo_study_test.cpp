#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "store/results_database.h"
#include "study_runner.h"

namespace {

namespace fs = std::filesystem;

using integration::spawn;
using integration::wait_exit;

// The quick-start study end to end with real drum jobs: the coordinator is killed with SIGKILL
// once a job has finished and others are running, the same command is run again, and every job
// ends done exactly once, with its full series (no duplicate or missing sample) and the report.
TEST(DemoStudy, SurvivesAKilledCoordinatorAndFinishesEveryJobOnce) {
  const fs::path dir = fs::temp_directory_path() / ("drumix-demo-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string study = std::string(DRUMIX_SOURCE_DIR) + "/jobs/demo.json";
  const fs::path db = dir / "results/demo/study.sqlite";
  const fs::path log = dir / "run.log";  // where spawn() writes

  const pid_t first = spawn(dir, std::string(DRUMIX_BINARY) + " run " + study + " --jobs 2");
  // Wait for the first finished job (the demo's jobs take 10-25 s each on one core).
  bool one_done = false;
  for (int k = 0; k < 600 && !one_done; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (!fs::exists(db)) continue;
    try {
      store::ResultsDatabase database(db.string(), store::ResultsDatabase::Mode::kReadOnly);
      for (const auto& j : database.jobs("demo")) one_done |= j.state == store::JobState::kDone;
    } catch (const std::exception&) {
      // The coordinator may be creating the schema.
    }
  }
  ASSERT_TRUE(one_done) << "no job finished in 120 s";
  ::kill(first, SIGKILL);
  wait_exit(first);
  {
    store::ResultsDatabase database(db.string(), store::ResultsDatabase::Mode::kReadOnly);
    int unfinished = 0;
    for (const auto& j : database.jobs("demo")) unfinished += j.state != store::JobState::kDone;
    ASSERT_GT(unfinished, 0) << "the kill came too late to test a resume";
  }

  const pid_t second = spawn(dir, std::string(DRUMIX_BINARY) + " run " + study + " --jobs 2");
  ASSERT_EQ(wait_exit(second), 0) << "see " << log;
  store::ResultsDatabase database(db.string(), store::ResultsDatabase::Mode::kReadOnly);
  const auto jobs = database.jobs("demo");
  ASSERT_EQ(jobs.size(), 4u);
  for (const auto& j : jobs) {
    EXPECT_EQ(j.state, store::JobState::kDone) << j.label;
    // A job done before the kill ran once; one running then ran twice; none more.
    EXPECT_GE(j.attempts, 1) << j.label;
    EXPECT_LE(j.attempts, 2) << j.label;
    // 4 s of rotation sampled every 0.5 s: t = 0, 0.5, ..., 4, each time once.
    const auto times = database.query(
        "SELECT COUNT(DISTINCT t), MIN(t), MAX(t) FROM samples "
        "WHERE index_name = 'nn' AND region = 'all' AND job = '" +
        j.id + "'");
    EXPECT_EQ(times.rows[0][0].text, "9") << j.label;
    EXPECT_EQ(times.rows[0][1].text, "0") << j.label;
    EXPECT_EQ(times.rows[0][2].text, "4") << j.label;
    const auto per_time = database.query(
        "SELECT COUNT(*) FROM samples WHERE index_name = 'nn' AND region = 'all' AND job = '" +
        j.id + "'");
    EXPECT_EQ(per_time.rows[0][0].text, "9") << j.label;
  }

  const pid_t report = spawn(dir, std::string(DRUMIX_BINARY) + " report --db " + db.string());
  ASSERT_EQ(wait_exit(report), 0) << "see " << log;
  for (const char* file : {"cases.md", "cases.csv", "cases.json", "block_1_factors.md",
                           "block_1_index_vs_time.png", "block_1_mean_vs_rotation_rpm.svg"}) {
    EXPECT_TRUE(fs::exists(dir / "results/demo/report" / file)) << file;
  }
  // Nothing pooled over the whole study: the block's tables are the analysis.
  for (const char* file : {"factors.md", "index_vs_time_rotation_rpm.png", "mean_vs_drum.svg"}) {
    EXPECT_FALSE(fs::exists(dir / "results/demo/report" / file)) << file;
  }
  fs::remove_all(dir);
}

}  // namespace
