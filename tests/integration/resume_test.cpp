#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "store/checkpoint_file.h"
#include "store/results_database.h"
#include "study_runner.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A study of two small jobs in a 100 mm x 30 mm drum (~850 beads of 6 mm, rotation at 10 rpm
// for 2 s unless the design says otherwise), named `name`.
std::string small_study(const std::string& name, const std::string& design, double snapshots) {
  return R"({"kind": "study", "name": ")" + name + R"(",
  "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
               "bed": {"diameters": [0.006, 0.006]},
               "protocol": {"fill_time": 0.5, "settle_time": 0.5},
               "rotation": {"rpm": 10, "duration": 2}, "sampling": {"every": 0.25},
               "snapshots": {"every": )" +
         std::to_string(snapshots) + R"(}},
  "design": [)" +
         design + "]}";
}

// The resume tests' study: 10 and 20 rpm, checkpointed every 0.3 simulated seconds: a few seconds
// each, many checkpoints to resume from.
const std::string kStudy = small_study("resume", R"({"factors": {"rotation.rpm": [10, 20]}})", 1);

using integration::spawn;
using integration::wait_exit;

// A folder with the study above.
struct Folder : integration::Folder {
  explicit Folder(const std::string& name) : integration::Folder(name, kStudy) {}
  fs::path db() const { return integration::Folder::db("resume"); }
};

pid_t spawn(const Folder& f, const std::string& command) { return spawn(f.dir, command); }

const std::string kRun =
    std::string(DRUMIX_BINARY) + " run study.json --jobs 2 --checkpoint-every 0.3";
// mpirun as root, 3 ranks on however many cores. Under AddressSanitizer, LeakSanitizer would
// fail every rank at exit for Open MPI's own allocations (none of them drumix's), so leak
// checking is off for the ranks; the address checks stay.
const std::string kMpirun =
    "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
    "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" mpirun -n 3 --oversubscribe ";
const std::string kMpiRun = kMpirun + DRUMIX_BINARY + " run study.json --checkpoint-every 0.3";

// Every sample of a study's database as exact text, ordered.
std::vector<std::string> samples(const fs::path& database) {
  store::ResultsDatabase db(database.string(), store::ResultsDatabase::Mode::kReadOnly);
  const auto rows = db.query(
      "SELECT job || ' ' || quote(t) || ' ' || index_name || ' ' || region || ' ' || quote(value) "
      "FROM samples ORDER BY job, t, index_name, region");
  std::vector<std::string> out;
  for (const auto& r : rows.rows) out.push_back(r[0].text);
  return out;
}
std::vector<std::string> samples(const Folder& f) { return samples(f.db()); }

void expect_all_done(const Folder& f) {
  store::ResultsDatabase db(f.db().string(), store::ResultsDatabase::Mode::kReadOnly);
  const auto jobs = db.jobs("resume");
  ASSERT_EQ(jobs.size(), 2u);
  for (const auto& j : jobs) EXPECT_EQ(j.state, store::JobState::kDone) << j.label;
}

// The final state of every job (its last checkpoint), compared bit for bit.
void expect_same_final_states(const Folder& a, const Folder& b) {
  for (const auto& entry : fs::directory_iterator(a.dir / "results/resume/jobs")) {
    const auto name = entry.path().filename();
    const auto x = store::read_checkpoint(entry.path() / "checkpoint.h5").engine;
    const auto y =
        store::read_checkpoint(b.dir / "results/resume/jobs" / name / "checkpoint.h5").engine;
    EXPECT_EQ(x.step, y.step);
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(0, std::memcmp(x.position.data(), y.position.data(),
                             x.position.size() * sizeof(x.position[0])))
        << name;
    EXPECT_EQ(0, std::memcmp(x.velocity.data(), y.velocity.data(),
                             x.velocity.size() * sizeof(x.velocity[0])))
        << name;
    EXPECT_EQ(0, std::memcmp(x.angular_velocity.data(), y.angular_velocity.data(),
                             x.angular_velocity.size() * sizeof(x.angular_velocity[0])))
        << name;
    ASSERT_EQ(x.pair_histories.size(), y.pair_histories.size());
    for (std::size_t k = 0; k < x.pair_histories.size(); ++k) {
      EXPECT_EQ(x.pair_histories[k].values, y.pair_histories[k].values);
    }
  }
}

std::string format_number(const char* format, double v) {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

// Each job folder's samples.csv holds the same samples as the database: times as the CSV writes
// them (6 digits), values to the last bit (17 digits).
void expect_csv_matches_database(const Folder& f) {
  store::ResultsDatabase db(f.db().string(), store::ResultsDatabase::Mode::kReadOnly);
  for (const auto& job : db.jobs("resume")) {
    std::ifstream csv(f.dir / "results/resume/jobs" / job.id / "samples.csv");
    ASSERT_TRUE(csv) << job.id;
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line, "t,index,region,value");
    std::vector<std::string> from_csv;
    while (std::getline(csv, line)) {
      const auto last = line.rfind(',');
      from_csv.push_back(line.substr(0, last) + "," +
                         format_number("%.17g", std::stod(line.substr(last + 1))));
    }
    std::vector<std::string> from_db;
    for (const auto& s : db.samples(job.id)) {
      from_db.push_back(format_number("%.6g", s.t) + "," + s.index_name + "," + s.region + "," +
                        format_number("%.17g", s.value));
    }
    std::sort(from_csv.begin(), from_csv.end());
    std::sort(from_db.begin(), from_db.end());
    EXPECT_EQ(from_csv.size(), from_db.size()) << job.label;
    EXPECT_EQ(from_csv, from_db) << job.label;
  }
}

class Resume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    straight_ = new Folder("straight");
    const auto start = Clock::now();
    ASSERT_EQ(wait_exit(spawn(*straight_, kRun)), 0);
    run_seconds_ = std::chrono::duration<double>(Clock::now() - start).count();
  }
  static void TearDownTestSuite() {
    fs::remove_all(straight_->dir.parent_path());
    delete straight_;
  }
  static Folder* straight_;
  static double run_seconds_;
};
Folder* Resume::straight_ = nullptr;
double Resume::run_seconds_ = 0.0;

// Killed with SIGKILL at three random moments and resumed each time: every sample and the final
// state equal the uninterrupted run's bit for bit.
TEST_F(Resume, ThreeKillsGiveTheUninterruptedResult) {
  Folder f("killed");
  std::mt19937 random(2026);
  for (int k = 0; k < 3; ++k) {
    const double at = std::uniform_real_distribution<double>(0.15, 0.3)(random) * run_seconds_;
    const pid_t pid = spawn(f, kRun);
    std::this_thread::sleep_for(std::chrono::duration<double>(at));
    ::kill(pid, SIGKILL);
    wait_exit(pid);
  }
  ASSERT_EQ(wait_exit(spawn(f, kRun)), 0);
  expect_all_done(f);
  EXPECT_EQ(samples(f), samples(*straight_));
  expect_same_final_states(*straight_, f);
  expect_csv_matches_database(f);
}

// SIGTERM: the workers checkpoint and stop, the coordinator exits 0 with the jobs interrupted; the
// next run resumes them to the same result.
TEST_F(Resume, SigtermStopsCleanlyAndResumesExactly) {
  Folder f("terminated");
  const pid_t pid = spawn(f, kRun);
  std::this_thread::sleep_for(std::chrono::duration<double>(0.4 * run_seconds_));
  ::kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit(pid), 0);
  {
    store::ResultsDatabase db(f.db().string(), store::ResultsDatabase::Mode::kReadOnly);
    int interrupted = 0;
    for (const auto& j : db.jobs("resume")) interrupted += j.state == store::JobState::kInterrupted;
    EXPECT_GT(interrupted, 0);
  }
  ASSERT_EQ(wait_exit(spawn(f, kRun)), 0);
  expect_all_done(f);
  EXPECT_EQ(samples(f), samples(*straight_));
  expect_same_final_states(*straight_, f);
}

// A truncated newest checkpoint is detected; the job falls back to the previous one, says why in
// the database, and still ends with the uninterrupted result.
TEST_F(Resume, TruncatedCheckpointFallsBackWithItsReasonRecorded) {
  Folder f("truncated");
  const pid_t pid = spawn(f, kRun);
  std::this_thread::sleep_for(std::chrono::duration<double>(0.5 * run_seconds_));
  ::kill(pid, SIGKILL);
  wait_exit(pid);
  int truncated = 0;
  for (const auto& entry : fs::directory_iterator(f.dir / "results/resume/jobs")) {
    const auto file = entry.path() / "checkpoint.h5";
    if (fs::exists(file) && fs::exists(entry.path() / "checkpoint.prev.h5")) {
      fs::resize_file(file, fs::file_size(file) / 2);
      ++truncated;
    }
  }
  ASSERT_GT(truncated, 0) << "no job had two checkpoints yet";
  ASSERT_EQ(wait_exit(spawn(f, kRun)), 0);
  store::ResultsDatabase db(f.db().string(), store::ResultsDatabase::Mode::kReadOnly);
  const auto events = db.query("SELECT detail FROM job_events WHERE event = 'checkpoint_refused'");
  ASSERT_EQ(events.rows.size(), static_cast<std::size_t>(truncated));
  EXPECT_NE(events.rows[0][0].text.find("truncated"), std::string::npos) << events.rows[0][0].text;
  EXPECT_NE(events.rows[0][0].text.find("checkpoint.prev.h5"), std::string::npos);
  expect_all_done(f);
  EXPECT_EQ(samples(f), samples(*straight_));
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string host_name() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  return host;
}

// A second `drumix run` while one runs exits 2 at once, naming the first one's pid and host, and
// touches nothing: the first run completes with the uninterrupted result.
TEST_F(Resume, ASecondRunnerIsRefusedWhileOneRuns) {
  Folder f("second-runner");
  const pid_t first = spawn(f, kRun);
  std::this_thread::sleep_for(std::chrono::duration<double>(0.3 * run_seconds_));
  const auto asked = Clock::now();
  EXPECT_EQ(wait_exit(spawn(f, kRun)), 2);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - asked).count(), 5.0);
  const std::string log = read_text(f.dir / "run.log");
  EXPECT_NE(
      log.find("in use by drumix run, pid " + std::to_string(first) + " on host " + host_name()),
      std::string::npos)
      << log;
  ASSERT_EQ(wait_exit(first), 0) << log;
  expect_all_done(f);
  EXPECT_EQ(samples(f), samples(*straight_));
  // The lock died with its holder: the next run starts (and finds nothing to do).
  EXPECT_EQ(wait_exit(spawn(f, kRun)), 0);
}

// Two runners started at the same instant: exactly one runs the study, the other exits 2.
TEST_F(Resume, TwoRunnersStartedTogetherRunTheStudyOnce) {
  Folder f("two-runners");
  const pid_t a = spawn(f, kRun);
  const pid_t b = spawn(f, kRun);
  const int ea = wait_exit(a);
  const int eb = wait_exit(b);
  EXPECT_EQ(std::min(ea, eb), 0) << read_text(f.dir / "run.log");
  EXPECT_EQ(std::max(ea, eb), 2) << read_text(f.dir / "run.log");
  expect_all_done(f);
  EXPECT_EQ(samples(f), samples(*straight_));
}

// The database deleted while the jobs' checkpoints survive: no job resumes into a database that
// lacks its earlier samples. Each restarts from t = 0, says why in job_events, and the series are
// whole again.
TEST_F(Resume, ADeletedDatabaseRestartsJobsWhoseCheckpointsItCannotBack) {
  Folder f("deleted-db");
  const pid_t pid = spawn(f, kRun);
  std::this_thread::sleep_for(std::chrono::duration<double>(0.5 * run_seconds_));
  ::kill(pid, SIGKILL);
  wait_exit(pid);
  // Only a checkpoint past the first sample needs samples the new database lacks; one taken
  // during the fill or settling (next_sample 0) agrees with an empty database and is resumed.
  int checkpointed = 0;
  int with_samples = 0;
  for (const auto& entry : fs::directory_iterator(f.dir / "results/resume/jobs")) {
    const fs::path file = entry.path() / "checkpoint.h5";
    if (!fs::exists(file)) continue;
    ++checkpointed;
    with_samples += store::read_checkpoint(file).counters.at("next_sample") > 0;
  }
  ASSERT_GT(checkpointed, 0) << "no job had a checkpoint yet";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(f.db().string() + suffix);
  ASSERT_EQ(wait_exit(spawn(f, kRun)), 0);
  store::ResultsDatabase db(f.db().string(), store::ResultsDatabase::Mode::kReadOnly);
  const auto events =
      db.query("SELECT detail FROM job_events WHERE event = 'checkpoint_discarded'");
  EXPECT_EQ(events.rows.size(), static_cast<std::size_t>(with_samples));
  if (!events.rows.empty()) {
    EXPECT_NE(events.rows[0][0].text.find("restarts from t = 0"), std::string::npos)
        << events.rows[0][0].text;
  }
  expect_all_done(f);
  EXPECT_EQ(samples(f), samples(*straight_));
  const auto whole = db.query("SELECT COUNT(*) FROM job_series WHERE complete = 1");
  EXPECT_EQ(whole.rows[0][0].text, "2");
}

// Samples of a done job lost afterwards (rows deleted by hand): status flags the job, and the
// next run reruns it to a whole series.
TEST_F(Resume, ADoneJobThatLostSamplesIsFlaggedAndRerun) {
  Folder f("lost-samples");
  fs::copy(straight_->dir / "results", f.dir / "results", fs::copy_options::recursive);
  std::string id;
  {
    store::ResultsDatabase db(f.db().string());
    id = db.jobs("resume").at(0).id;
    db.replace_samples_from(id, 1.0, {});
  }
  const std::string status =
      "cd " + f.dir.string() + " && " + DRUMIX_BINARY + " status study.json > status.txt";
  ASSERT_EQ(std::system(status.c_str()), 0);
  const std::string shown = read_text(f.dir / "status.txt");
  EXPECT_NE(shown.find("INCOMPLETE: 4 of 9 sample times"), std::string::npos) << shown;
  ASSERT_EQ(wait_exit(spawn(f, kRun)), 0);
  store::ResultsDatabase db(f.db().string(), store::ResultsDatabase::Mode::kReadOnly);
  const auto events = db.query("SELECT job FROM job_events WHERE event = 'reopened'");
  ASSERT_EQ(events.rows.size(), 1u);
  EXPECT_EQ(events.rows[0][0].text, id);
  expect_all_done(f);
  EXPECT_EQ(samples(f), samples(*straight_));
}

// A disk that fills up mid-study (a 700 kB tmpfs under results/; needs root and mount rights,
// else skipped): the study stops with a plain message and exit 1, the jobs are interrupted, not
// failed, and no retry is spent; with room again, the same command finishes them with the
// uninterrupted result. The local executor and mpirun alike.
void expect_a_full_disk_stops_cleanly(Folder& f, const std::string& run,
                                      const std::vector<std::string>& straight) {
  const fs::path results = f.dir / "results";
  fs::create_directories(results);
  const std::string mount =
      "mount -t tmpfs -o size=700k tmpfs " + results.string() + " 2>/dev/null";
  if (std::system(mount.c_str()) != 0) {
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root and mount rights)";
  }
  const int first = wait_exit(spawn(f, run));
  const std::string log = read_text(f.dir / "run.log");
  std::vector<store::JobRecord> jobs;
  {
    store::ResultsDatabase db(f.db().string(), store::ResultsDatabase::Mode::kReadOnly);
    jobs = db.jobs("resume");
  }
  const std::string grow = "mount -o remount,size=64m " + results.string();
  const bool grown = std::system(grow.c_str()) == 0;
  std::vector<std::string> resumed;
  if (grown) {
    EXPECT_EQ(wait_exit(spawn(f, run)), 0) << read_text(f.dir / "run.log");
    resumed = samples(f);
  }
  // Copy what is needed before the tmpfs goes.
  std::system(("umount " + results.string()).c_str());

  EXPECT_EQ(first, 1) << log;
  EXPECT_NE(log.find("no space left on device while writing"), std::string::npos) << log;
  EXPECT_EQ(log.find("18446744073709551615"), std::string::npos) << "HDF5 internals: " << log;
  EXPECT_NE(log.find("free space, then run the same command to resume"), std::string::npos);
  ASSERT_EQ(jobs.size(), 2u);
  for (const auto& j : jobs) {
    EXPECT_NE(j.state, store::JobState::kFailed) << j.label << ": " << j.error;
    EXPECT_NE(j.state, store::JobState::kDone) << j.label;
  }
  ASSERT_TRUE(grown);
  EXPECT_EQ(resumed, straight);
}

TEST_F(Resume, AFullDiskStopsTheStudyCleanlyAndTheRerunResumes) {
  Folder f("disk-full");
  expect_a_full_disk_stops_cleanly(f, kRun, samples(*straight_));
}

TEST_F(Resume, AFullDiskStopsAnMpiStudyCleanlyAndTheRerunResumes) {
  Folder f("disk-full-mpi");
  expect_a_full_disk_stops_cleanly(f, kMpiRun, samples(*straight_));
}

// mpirun -n 3 (oversubscribed on 2 cores): the same samples as the local executor; a SIGTERM
// mid-study and a relaunch complete it with identical results.
TEST_F(Resume, MpiRunMatchesTheLocalExecutorAndResumesAfterSigterm) {
  Folder whole("mpi");
  ASSERT_EQ(wait_exit(spawn(whole, kMpiRun)), 0) << "see " << whole.dir / "run.log";
  expect_all_done(whole);
  EXPECT_EQ(samples(whole), samples(*straight_));

  Folder f("mpi-terminated");
  const pid_t pid = spawn(f, kMpiRun);
  std::this_thread::sleep_for(std::chrono::duration<double>(0.5 * run_seconds_ + 1.0));
  // As Slurm does before a time limit: SIGTERM to mpirun, which forwards it to every rank.
  ::kill(pid, SIGTERM);
  wait_exit(pid);
  ASSERT_EQ(wait_exit(spawn(f, kMpiRun)), 0) << "see " << f.dir / "run.log";
  expect_all_done(f);
  EXPECT_EQ(samples(f), samples(*straight_));
  expect_same_final_states(*straight_, f);
}

}  // namespace

namespace {

// A short and a long job, for the tail of a study.
const std::string kTailStudy =
    small_study("tail", R"({"factors": {"rotation.duration": [0.5, 2]}})", 0);

// The tail of a study under mpirun (issue 13), ranks unbound as scripts/slurm/drumix.sbatch
// launches them: once the short job has ended and no job waits, rank 0 gives the long job the
// node's free core (a "threads" event in job_events), and the long job still ends with the
// samples of a run on one thread throughout, to the last bit.
TEST(MpiTail, TheLastJobRunningGrowsOntoTheNodesFreeCoresWithTheSameSamples) {
  integration::Folder grown("tail-grown", kTailStudy);
  integration::Folder fixed("tail-fixed", kTailStudy);
  // On two CPUs whatever the machine has, so that the grant is known: 2 threads.
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  if (::sched_getaffinity(0, sizeof cpus, &cpus) != 0 || CPU_COUNT(&cpus) < 2) {
    GTEST_SKIP() << "needs two CPUs";
  }
  std::string two_cpus;
  for (int cpu = 0, found = 0; cpu < CPU_SETSIZE && found < 2; ++cpu) {
    if (!CPU_ISSET(cpu, &cpus)) continue;
    if (found++ > 0) two_cpus += ',';
    two_cpus += std::to_string(cpu);
  }
  const std::string mpirun = "taskset -c " + two_cpus + " " + kMpirun + "--bind-to none " +
                             DRUMIX_BINARY + " run study.json";
  ASSERT_EQ(wait_exit(spawn(grown.dir, mpirun)), 0) << "see " << grown.dir / "run.log";
  ASSERT_EQ(wait_exit(spawn(fixed.dir, std::string(DRUMIX_BINARY) +
                                           " run study.json --jobs 1 --threads-per-job 1")),
            0)
      << "see " << fixed.dir / "run.log";
  {
    store::ResultsDatabase db(grown.db("tail").string(), store::ResultsDatabase::Mode::kReadOnly);
    const auto rows = db.query(
        "SELECT e.detail FROM job_events e JOIN study_jobs sj ON sj.job = e.job "
        "WHERE e.event = 'threads' AND sj.label = 'rotation.duration=2'");
    ASSERT_EQ(rows.rows.size(), 1u) << "the long job was given the short one's core once";
    EXPECT_THAT(rows.rows[0][0].text, ::testing::HasSubstr("2 engine threads instead of 1"));
  }
  EXPECT_EQ(samples(grown.db("tail")), samples(fixed.db("tail")));
  fs::remove_all(grown.dir);
  fs::remove_all(fixed.dir);
}

}  // namespace
