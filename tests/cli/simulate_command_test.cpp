#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "run_drumix.h"

namespace cli {
namespace {

using testing::run_drumix;
using testing::scratch_dir;
using testing::slurp;
using testing::write_temp_file;

const std::string kScenes = std::string(DRUMIX_SOURCE_DIR) + "/jobs/scenes/";

// The last row of a CSV file, split at commas.
std::vector<double> last_row(const std::filesystem::path& path) {
  std::istringstream lines(slurp(path));
  std::string line;
  std::string last;
  while (std::getline(lines, line)) {
    if (!line.empty()) last = line;
  }
  std::vector<double> values;
  std::istringstream fields(last);
  std::string field;
  while (std::getline(fields, field, ',')) values.push_back(std::stod(field));
  return values;
}

TEST(SimulateCommand, BeadOnPlaneSceneRollsAtFiveSevenths) {
  const auto out = scratch_dir() / "bead-on-plane";
  const auto r = run_drumix("simulate " + kScenes + "bead-on-plane.json --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 particles, 1 walls, time step 1e-06 s, 60000 steps"), std::string::npos)
      << r.out;
  const auto trajectory = last_row(out / "trajectories.csv");
  ASSERT_EQ(trajectory.size(), 11u);
  EXPECT_NEAR(trajectory[0], 0.06, 1e-12);                    // t
  EXPECT_NEAR(trajectory[5], 5.0 / 7.0 * 0.5, 0.005 * 0.36);  // vx
  const auto energy = last_row(out / "energy.csv");
  ASSERT_EQ(energy.size(), 8u);
  // Sliding friction took (1/2) m v0^2 (1 - 5/7) of the kinetic energy.
  const double m = 2700.0 * 4.0 / 3.0 * std::numbers::pi * 0.005 * 0.005 * 0.005;
  EXPECT_NEAR(energy[7], 0.5 * m * 0.25 * 2.0 / 7.0, 0.01 * 0.5 * m * 0.25 * 2.0 / 7.0);
  EXPECT_TRUE(std::filesystem::exists(out / "final_state.csv"));
  EXPECT_FALSE(std::filesystem::exists(out / "energy.csv.tmp"));
}

TEST(SimulateCommand, DryRunChecksAndRunsNothing) {
  const auto out = scratch_dir() / "dry";
  const auto r = run_drumix("simulate --dry-run " + kScenes + "pile-in-rotating-drum.json --out " +
                            out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("528 particles, 4 walls"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// --threads 100000 crashed the job with SIGSEGV (the threads' stacks); --threads-per-job too.
TEST(SimulateCommand, ThreadCountsFarBeyondTheMachineAreRefused) {
  const auto r = run_drumix("simulate --threads 100000 " + kScenes + "bead-on-plane.json --out " +
                            (scratch_dir() / "threads").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--threads: 100000 threads is more than"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(scratch_dir() / "threads"));
  const auto study = run_drumix("run --threads-per-job 100000 no-such-study.json");
  EXPECT_EQ(study.exit_code, 2) << study.err;
  EXPECT_NE(study.err.find("--threads-per-job: 100000 threads is more than"), std::string::npos)
      << study.err;
}

TEST(SimulateCommand, BadSceneIsExitTwoWithPathAndNoOutput) {
  const auto path = write_temp_file("bad-scene.json",
                                    R"({"kind": "scene", "name": "x", "materials": {},
                                        "species": [], "particles": [], "duration": 1})");
  const auto out = scratch_dir() / "bad-out";
  const auto r = run_drumix("simulate " + path + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("drumix: " + path + ": /", 0), 0u) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// `drumix simulate FILE --threads T` into a fresh folder; the named output files, one after
// another (empty when the run fails, which the test then reports).
std::string simulate_on_threads(const std::string& file, int threads,
                                const std::vector<std::string>& outputs) {
  const auto out =
      scratch_dir() / (std::filesystem::path(file).stem().string() + "-" + std::to_string(threads));
  const auto r = run_drumix("simulate " + file + " --threads " + std::to_string(threads) +
                            " --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  std::string text;
  if (r.exit_code == 0) {
    for (const auto& name : outputs) text += slurp(out / name);
  }
  return text;
}

// A scene goes through the job layer's thread count as a drum job does (issue 13): the rotating
// pile (528 beads, a turning paddle) for 0.1 s on 1 and on 2 threads writes the same records.
TEST(SimulateCommand, ASceneGivesTheSameRecordsOnAnyThreadCount) {
  std::string scene = slurp(kScenes + "pile-in-rotating-drum.json");
  const auto at = scene.find("\"duration\": 1.0");
  ASSERT_NE(at, std::string::npos);
  scene.replace(at, 15, "\"duration\": 0.1");
  const std::string path = write_temp_file("threads-scene.json", scene);
  const std::vector<std::string> records{"energy.csv", "trajectories.csv", "final_state.csv"};
  const std::string serial = simulate_on_threads(path, 1, records);
  EXPECT_GT(serial.size(), 1000u);
  EXPECT_EQ(serial, simulate_on_threads(path, 2, records));
}

// Threads inside a job (issue 13): a small drum job (~900 beads poured, settled and turned at
// 30 rpm, configuration C's paddles) on 1 and on 2 threads writes the same samples, to the
// last digit.
TEST(SimulateCommand, ADrumJobGivesTheSameSamplesOnAnyThreadCount) {
  const std::string job = write_temp_file("threads-job.json", R"({
    "kind": "drum", "name": "threads",
    "drum": {"like": "C", "scale": 0.3},
    "bed": {"dispersity": "mono", "diameter_scale": 0.6, "fill_fraction": 0.5},
    "protocol": {"fill_time": 0.3, "settle_time": 0.3},
    "rotation": {"rpm": 30, "duration": 0.4},
    "sampling": {"every": 0.1},
    "snapshots": {"every": 0}
  })");
  const std::string serial = simulate_on_threads(job, 1, {"samples.csv"});
  EXPECT_GT(serial.size(), 200u);
  EXPECT_EQ(serial, simulate_on_threads(job, 2, {"samples.csv"}));
}

}  // namespace
}  // namespace cli
