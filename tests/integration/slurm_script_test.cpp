#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <thread>

#include "store/results_database.h"
#include "study_runner.h"

namespace {

using integration::Folder;
using integration::spawn;
using integration::wait_exit;

// One small job (~850 beads, 3 s of rotation): long enough to be stopped midway.
constexpr const char* kStudy = R"({
  "kind": "study", "name": "slurm",
  "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
               "bed": {"diameters": [0.006, 0.006]},
               "protocol": {"fill_time": 0.5, "settle_time": 0.5},
               "rotation": {"rpm": 10, "duration": 3}, "sampling": {"every": 0.25},
               "snapshots": {"every": 0}},
  "design": [{"factors": {"rotation.rpm": [10]}}]
})";

// scripts/slurm/drumix.sbatch as Slurm would run it on 3 tasks (without Slurm: its #SBATCH lines
// are comments): its launch line runs the study under mpirun; SIGTERM to the script, as
// --signal=B:TERM sends it before the time limit, leaves the job interrupted at a checkpoint and
// the script exits 0; run again, it finishes the study.
TEST(SlurmScript, LaunchLineRunsTheStudyAndATermSignalLeavesItResumable) {
  Folder f("slurm", kStudy);
  const std::string script = std::string(DRUMIX_SOURCE_DIR) + "/scripts/slurm/drumix.sbatch";
  const std::string command =
      "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 SLURM_NTASKS=3 "
      "STUDY=study.json DRUMIX=" +
      std::string(DRUMIX_BINARY) +
      " MPIRUN_ARGS=--oversubscribe DRUMIX_ARGS='--checkpoint-every 0.3' bash " + script;
  const pid_t pid = spawn(f.dir, command);
  // Stop it once the job has started its rotation (its first samples are in the database).
  bool sampling = false;
  for (int k = 0; k < 600 && !sampling; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (!std::filesystem::exists(f.db("slurm"))) continue;
    try {
      store::ResultsDatabase db(f.db("slurm").string(), store::ResultsDatabase::Mode::kReadOnly);
      sampling = !db.query("SELECT 1 FROM samples LIMIT 1").rows.empty();
    } catch (const std::exception&) {
      // Being created.
    }
  }
  ASSERT_TRUE(sampling) << "no sample in 120 s; see " << f.dir / "run.log";
  ::kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit(pid), 0) << "see " << f.dir / "run.log";
  {
    store::ResultsDatabase db(f.db("slurm").string(), store::ResultsDatabase::Mode::kReadOnly);
    const auto jobs = db.jobs("slurm");
    ASSERT_EQ(jobs.size(), 1u);
    EXPECT_EQ(jobs[0].state, store::JobState::kInterrupted);
  }
  ASSERT_EQ(wait_exit(spawn(f.dir, command)), 0) << "see " << f.dir / "run.log";
  store::ResultsDatabase db(f.db("slurm").string(), store::ResultsDatabase::Mode::kReadOnly);
  const auto jobs = db.jobs("slurm");
  EXPECT_EQ(jobs[0].state, store::JobState::kDone);
  // 3 s sampled every 0.25 s: 13 sample times, each once.
  EXPECT_EQ(db.query("SELECT COUNT(*) FROM samples WHERE index_name = 'nn' AND region = 'all'")
                .rows[0][0]
                .text,
            "13");
  std::filesystem::remove_all(f.dir.parent_path());
}

}  // namespace
