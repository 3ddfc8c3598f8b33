#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "../store/schema_downgrade.h"
#include "run_drumix.h"
#include "store/results_database.h"

namespace cli::testing {
namespace {

using nlohmann::json;

json valid_study() {
  return json::parse(R"({
    "kind": "study", "name": "bad-study",
    "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.04},
                 "bed": {"diameters": [0.008, 0.008]}, "rotation": {"rpm": 10, "duration": 1}},
    "design": [{"factors": {"rotation.rpm": [10, 20]}}]
  })");
}

struct Malformed {
  const char* what;
  const char* pointer;  // must appear in the message
  std::function<void(json&)> edit;
};

// Every malformed study is refused by `drumix run` with exit 2, a message naming the file and the
// JSON pointer, and no results folder (so no half-made database).
TEST(StudyCommands, MalformedStudiesAreRefusedWithTheirPathAndLeaveNoDatabase) {
  const std::vector<Malformed> cases = {
      {"no name", "/", [](json& s) { s.erase("name"); }},
      {"unknown top-level key", "/", [](json& s) { s["desing"] = json::array(); }},
      {"wrong kind", "/kind", [](json& s) { s["kind"] = "job"; }},
      {"empty design", "/design", [](json& s) { s["design"] = json::array(); }},
      {"design not an array", "/design", [](json& s) { s["design"] = json::object(); }},
      {"empty levels", "/design/0/factors/rotation.rpm",
       [](json& s) { s["design"][0]["factors"]["rotation.rpm"] = json::array(); }},
      {"levels not an array", "/design/0/factors/rotation.rpm",
       [](json& s) { s["design"][0]["factors"]["rotation.rpm"] = 10; }},
      {"unknown factor path", "/design/0/factors/rotation.rpmm",
       [](json& s) {
         s["design"][0]["factors"] = {{"rotation.rpmm", {1, 2}}};
       }},
      {"label as factor", "/design/0/factors/name",
       [](json& s) {
         s["design"][0]["factors"] = {{"name", {"a", "b"}}};
       }},
      {"case label count", "/design/0",
       [](json& s) { s["design"][0]["case_labels"] = {"only one"}; }},
      {"unknown block key", "/design/0", [](json& s) { s["design"][0]["factor"] = 1; }},
      {"negative rpm level", "/design/0",
       [](json& s) {
         s["design"][0]["factors"]["rotation.rpm"] = {10, -5};
       }},
      {"unknown drum", "/base_job/drum", [](json& s) { s["base_job"]["drum"] = "Z"; }},
      {"unknown material", "/base_job/bed/material",
       [](json& s) { s["base_job"]["bed"]["material"] = "steel"; }},
      {"fill fraction above 1", "/base_job/bed/fill_fraction",
       [](json& s) { s["base_job"]["bed"]["fill_fraction"] = 1.2; }},
      {"zero duration", "/base_job/rotation/duration",
       [](json& s) { s["base_job"]["rotation"]["duration"] = 0; }},
      {"typo in the base job", "/base_job",
       [](json& s) { s["base_job"]["rotaton"] = json::object(); }},
      {"time step above the stability limit", "/base_job/time_step/value",
       [](json& s) {
         s["base_job"]["time_step"] = {{"value", 0.01}};
       }},
      {"paddle reaching the wall", "/base_job/drum/paddles/0/length",
       [](json& s) {
         s["base_job"]["drum"]["shaft_radius"] = 0.005;
         s["base_job"]["drum"]["paddles"] = {
             {{"angle_deg", 0}, {"length", 0.06}, {"thickness", 0.002}}};
       }},
      {"bad name", "/name", [](json& s) { s["name"] = "a b/c"; }},
      {"reference level of no factor", "/reference_levels/drum",
       [](json& s) {
         s["reference_levels"] = {{"drum", "C"}};
       }},
      {"sampling longer than the rotation", "/base_job/sampling/every",
       [](json& s) {
         s["base_job"]["sampling"] = {{"every", 5}};
       }},
      {"name '.' (results/ itself)", "/name", [](json& s) { s["name"] = "."; }},
      {"name '..' (beside results/)", "/name", [](json& s) { s["name"] = ".."; }},
      {"a rotation of 1e12 s", "/base_job/rotation/duration",
       [](json& s) { s["base_job"]["rotation"]["duration"] = 1e12; }},
      {"a time step of 1e-12 s", "/base_job/time_step/value",
       [](json& s) {
         s["base_job"]["time_step"] = {{"value", 1e-12}};
       }},
      {"a fill of an hour", "/base_job/protocol/fill_time",
       [](json& s) {
         s["base_job"]["protocol"] = {{"fill_time", 3600}};
       }},
      {"published finding of no block", "/published/findings/0/block",
       [](json& s) {
         s["published"] = json::parse(R"({"source": "a paper", "findings": [{"block": "speeds",
             "factor": "rotation.rpm", "kind": "optimum", "level": 10}]})");
       }},
      {"published level not in its block", "/published/findings/1/level",
       [](json& s) {
         s["published"] = json::parse(R"({"source": "a paper", "findings": [
             {"block": "block 1", "factor": "rotation.rpm", "kind": "optimum", "level": 10},
             {"block": "block 1", "factor": "rotation.rpm", "kind": "percent_change",
              "level": 30, "value": 5}]})");
       }},
      {"average_every of 0 s", "/report/average_every",
       [](json& s) {
         s["report"] = {{"average_every", 0}};
       }},
      {"ten million sample times", "/base_job/sampling/every",
       [](json& s) {
         s["base_job"]["rotation"]["duration"] = 1000;
         s["base_job"]["sampling"] = {{"every", 1e-4}};
       }},
  };
  ASSERT_GE(cases.size(), 20u);
  const auto dir = scratch_dir() / "malformed";
  std::filesystem::create_directories(dir);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    json study = valid_study();
    cases[k].edit(study);
    const auto file = (dir / ("bad" + std::to_string(k) + ".json")).string();
    std::ofstream(file) << study.dump(2);
    const auto r = run_drumix("run " + file + " --db " + (dir / "x.sqlite").string());
    EXPECT_EQ(r.exit_code, 2) << cases[k].what << ": " << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << cases[k].what << ": " << r.err;
    EXPECT_NE(r.err.find(cases[k].pointer), std::string::npos)
        << cases[k].what << ": expected " << cases[k].pointer << " in: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.sqlite")) << cases[k].what;
  }
  // The unedited study is valid: the test itself is not what fails.
  const auto good = (dir / "good.json").string();
  std::ofstream(good) << valid_study().dump(2);
  EXPECT_EQ(run_drumix("validate " + good).exit_code, 0);
}

// Hostile input: a directory as the study, a 2 MB line with escape sequences. Located, short,
// printable messages with exit 2.
TEST(StudyCommands, AFolderOrAHugeLineGetsAShortClearMessage) {
  const auto dir = scratch_dir() / "hostile";
  std::filesystem::create_directories(dir / "study.json");
  auto r = run_drumix("validate " + (dir / "study.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("is a folder, not a JSON file"), std::string::npos) << r.err;

  const auto huge = (dir / "huge.json").string();
  std::ofstream(huge) << "{\"kind\": \"study\", \"name\": \"x\", \"design\": \x1b[31m"
                      << std::string(2'000'000, 'y') << "\n";
  r = run_drumix("validate " + huge);
  EXPECT_EQ(r.exit_code, 2) << r.err.substr(0, 500);
  EXPECT_NE(r.err.find(huge + ":1:"), std::string::npos) << r.err.substr(0, 500);
  EXPECT_LT(r.err.size(), 1000u);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << "an escape sequence reached the terminal";
}

// Whether process `pid` catches SIGTERM yet (its handler installed): /proc/PID/status, SigCgt.
// Whether the process holds SIGTERM back (blocked, as main() does first) or catches it.
bool catches_sigterm(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  bool held = false;
  while (std::getline(status, line)) {
    if (line.rfind("SigCgt:", 0) == 0 || line.rfind("SigBlk:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      held = held || ((mask >> (SIGTERM - 1)) & 1u);
    }
  }
  return held;
}

// SIGTERM in the first moments of `drumix run` (from main()'s first line, while the options are
// parsed, the study loads and the database opens): the documented clean stop, exit 0. The first
// signal goes the instant main() holds it back, the others a little later; before that instant
// the process is still being loaded by the dynamic linker and none of drumix's code has run.
TEST(StudyCommands, SigtermInTheFirstMomentsExitsZero) {
  const auto dir = scratch_dir() / "early-term";
  std::filesystem::create_directories(dir);
  json study = valid_study();
  study["name"] = "early-term";
  const auto file = (dir / "study.json").string();
  std::ofstream(file) << study.dump(2);
  for (const int delay_ms : {0, 20, 60}) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      std::filesystem::current_path(dir);
      ::freopen("/dev/null", "w", stderr);
      ::execl(DRUMIX_BINARY, DRUMIX_BINARY, "run", file.c_str(), "--jobs", "1",
              static_cast<char*>(nullptr));
      _exit(127);
    }
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!catches_sigterm(pid) && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (delay_ms == 0) {
      // Caught before anything is read or written: the first run has no database yet.
      EXPECT_FALSE(std::filesystem::exists(dir / "results/early-term/study.sqlite"));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(pid, SIGTERM);
    int status = 0;
    ::waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status))
        << "killed by signal " << WTERMSIG(status) << " at " << delay_ms << " ms";
    EXPECT_EQ(WEXITSTATUS(status), 0) << "SIGTERM " << delay_ms << " ms after the handler";
  }
}

TEST(StudyCommands, QueryCannotModifyTheDatabase) {
  const auto db = (scratch_dir() / "query.sqlite").string();
  std::filesystem::remove(db);
  {
    store::ResultsDatabase database(db);
    database.register_study("s", "s.json", "{}", {"rotation.rpm"});
  }
  for (const char* sql : {"DELETE FROM studies", "DROP TABLE samples",
                          "INSERT INTO studies(name, file, spec_json) VALUES ('x', 'y', '{}')",
                          "UPDATE studies SET name = 'z'", "CREATE TABLE t(x)"}) {
    const auto r = run_drumix(std::string("query --db ") + db + " \"" + sql + "\"");
    EXPECT_EQ(r.exit_code, 2) << sql << ": " << r.err;
    EXPECT_NE(r.err.find("readonly"), std::string::npos) << sql << ": " << r.err;
  }
  const auto r = run_drumix("query --db " + db + " --csv \"SELECT name FROM studies\"");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "name\ns\n");
}

// upgrade brings an older database to this schema and runs nothing; the read-only commands name
// it when they refuse an older database.
TEST(StudyCommands, UpgradeBringsAnOlderDatabaseToThisSchema) {
  const auto db = (scratch_dir() / "upgrade.sqlite").string();
  std::filesystem::remove(db);
  {
    store::ResultsDatabase database(db);
    database.register_study("s", "s.json", "{}", {"rotation.rpm"});
  }
  ASSERT_EQ(store::testing::downgrade_database(db, 5), "");
  const auto refused = run_drumix("query --db " + db + " \"SELECT 1\"");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("`drumix upgrade --db " + db + "` brings it to version 6"),
            std::string::npos)
      << refused.err;
  const auto upgraded = run_drumix("upgrade --db " + db);
  EXPECT_EQ(upgraded.exit_code, 0) << upgraded.err;
  EXPECT_EQ(upgraded.out, db + ": schema version 5 -> 6 (docs/formats.md)\n");
  const auto again = run_drumix("upgrade --db " + db);
  EXPECT_EQ(again.out, db + ": already at schema version 6\n");
  const auto r = run_drumix("query --db " + db + " --csv \"SELECT name FROM studies\"");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "name\ns\n");
  EXPECT_EQ(run_drumix("upgrade --db " + db + ".missing").exit_code, 2);
}

// `drumix worker`, what `drumix run` starts for each job: the job's protocol lines on standard
// output, from "R 0" to its "D" line, its files in the job's folder, and no database. A job id
// the study does not hold is a failed job (exit 3) whose E line says so.
TEST(StudyCommands, WorkerStreamsOneJobsProtocolAndWritesNoDatabase) {
  const auto dir = scratch_dir() / "worker";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  json study = valid_study();
  study["name"] = "worker";
  std::ofstream(dir / "study.json") << study.dump();
  const auto plan = run_drumix("plan study.json --json", dir);
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const std::string id = json::parse(plan.out)["jobs"][0]["id"];

  const auto r = run_drumix("worker study.json --job " + id + " --checkpoint-every 0", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("R 0\n", 0), 0u) << r.out.substr(0, 200);
  EXPECT_NE(r.out.find("\nS 0 nn all "), std::string::npos);
  EXPECT_NE(r.out.find("\nD "), std::string::npos) << "its done line";
  EXPECT_TRUE(std::filesystem::exists(dir / "results/worker/jobs" / id / "samples.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "results/worker/study.sqlite"));

  const auto missing = run_drumix("worker study.json --job 0123456789abcdef", dir);
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.out.find("E "), std::string::npos);
  EXPECT_NE(missing.out.find("no longer holds job 0123456789abcdef"), std::string::npos)
      << missing.out;
}

// A small tmpfs at `folder` (root and mount rights; false otherwise), for the tests of a
// read-only file system and of a full disk.
bool mount_tmpfs(const std::filesystem::path& folder, const std::string& options) {
  std::filesystem::create_directories(folder);
  return std::system(
             ("mount -t tmpfs -o " + options + " tmpfs '" + folder.string() + "' 2>/dev/null")
                 .c_str()) == 0;
}

constexpr const char* kTinyStudy = R"({"kind": "study", "name": "q",
    "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
                 "bed": {"diameters": [0.006, 0.006], "counts": [40, 40]},
                 "protocol": {"fill_time": 0.3, "settle_time": 0.3},
                 "rotation": {"rpm": 10, "duration": 0.2}, "sampling": {"every": 0.1}},
    "design": [{"factors": {"rotation.rpm": [10]}}]})";

// A folder the system refuses (here a read-only file system) is said with its path and the
// system's reason, exit 1: not an internal error.
TEST(StudyCommands, AReadOnlyFolderIsSaidPlainly) {
  const auto folder = scratch_dir() / "read-only";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "q.json") << kTinyStudy;
  const auto ro = folder / "ro";
  if (!mount_tmpfs(ro, "size=1m,ro")) GTEST_SKIP() << "cannot mount a tmpfs here";
  const auto run = run_drumix("run ../q.json", ro);
  const auto report = run_drumix("report --db ../missing.sqlite", ro);
  std::system(("umount '" + ro.string() + "'").c_str());
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(run.err, "drumix: results/q: cannot create directories: Read-only file system\n");
  EXPECT_EQ(report.exit_code, 2) << "a missing database is the user's input: " << report.err;
}

// A disk that fills while the database is being created: exit 1 and the plain message, as for a
// full disk later in the run; with room again the same command runs the study.
TEST(StudyCommands, ADiskFullWhileTheDatabaseIsCreatedExitsOneAndTheRerunWorks) {
  const auto folder = scratch_dir() / "full-at-create";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "q.json") << kTinyStudy;
  const auto small = folder / "small";
  if (!mount_tmpfs(small, "size=100k")) GTEST_SKIP() << "cannot mount a tmpfs here";
  const auto full = run_drumix("run ../q.json", small);
  std::system(("mount -o remount,size=64m '" + small.string() + "'").c_str());
  const auto again = run_drumix("run ../q.json", small);
  std::system(("umount '" + small.string() + "'").c_str());
  EXPECT_EQ(full.exit_code, 1) << full.err;
  EXPECT_NE(full.err.find("no space left on device while writing results/q/study.sqlite"),
            std::string::npos)
      << full.err;
  EXPECT_EQ(full.err.find("internal"), std::string::npos) << full.err;
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

// query takes the study file as status and report do; without either it says so, once.
TEST(StudyCommands, QueryFindsTheDatabaseOfAStudyFile) {
  const auto folder = scratch_dir() / "query-study";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder / "results" / "q");
  std::ofstream(folder / "q.json") << R"({"kind": "study", "name": "q",
    "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
                 "bed": {"diameters": [0.006, 0.006]}, "rotation": {"rpm": 10, "duration": 1}},
    "design": [{"factors": {"rotation.rpm": [10]}}]})";
  {
    store::ResultsDatabase database((folder / "results/q/study.sqlite").string());
    database.register_study("q", "q.json", "{}", {"rotation.rpm"});
  }
  const auto r = run_drumix(
      "query " + (folder / "q.json").string() + " --csv \"SELECT name FROM studies\"", folder);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "name\nq\n");
  for (const char* command : {"status", "query \"SELECT 1\""}) {
    const auto none = run_drumix(command, folder);
    EXPECT_EQ(none.exit_code, 2);
    EXPECT_EQ(none.err, "drumix: usage: give a study file or --db FILE\n") << command;
  }
}

// status --jobs lists each job's label, state and hash-named folder beside the database.
TEST(StudyCommands, StatusJobsListsEachLabelWithItsFolder) {
  const auto folder = scratch_dir() / "status-jobs";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder / "jobs" / "abc123");
  const auto db = (folder / "study.sqlite").string();
  {
    store::ResultsDatabase database(db);
    database.register_study("s", "s.json", "{}", {"rotation.rpm"});
    store::JobRecord job;
    job.id = "abc123";
    job.label = "C 16 rpm";
    job.spec_json = "{}";
    database.upsert_job("s", job);
    job.id = "def456";
    job.label = "C 32 rpm";
    database.upsert_job("s", job);
  }
  const auto r = run_drumix("status --jobs --db " + db);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("C 16 rpm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find((folder / "jobs" / "abc123").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find((folder / "jobs" / "def456").string() + "  (no folder yet)"),
            std::string::npos)
      << r.out;
}

// A study file edited after its run (a level removed, one added): status and report show the
// design the database recorded, and say that the file differs and how.
TEST(StudyCommands, AnEditedStudyFileIsSaidToDifferFromItsDatabase) {
  const auto folder = scratch_dir() / "edited";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const auto file = (folder / "edited.json").string();
  std::ofstream(file) << R"({"kind": "study", "name": "edited",
    "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
                 "bed": {"diameters": [0.006, 0.006]}, "rotation": {"rpm": 10, "duration": 1}},
    "design": [{"factors": {"rotation.rpm": [10, 20]}}]})";
  const auto db = (folder / "study.sqlite").string();
  {
    store::ResultsDatabase database(db);
    database.register_study("edited", file, "the file as it was", {"rotation.rpm"});
    store::JobRecord job;
    job.id = "0123456789abcdef";
    job.label = "rotation.rpm=30";
    job.spec_json = "{}";
    database.upsert_job("edited", job);
  }
  for (const std::string& command : std::vector<std::string>{
           "status", "report --format csv --out " + (folder / "report").string()}) {
    const auto r = run_drumix(command + " --db " + db + " " + file);
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.err;
    EXPECT_NE(r.err.find("has changed since the database recorded it"), std::string::npos)
        << command << ": " << r.err;
    EXPECT_NE(r.err.find("2 of its 2 jobs are not in the database, and 1 of the database's 1 are "
                         "no longer in the file"),
              std::string::npos)
        << command << ": " << r.err;
  }
  // As it was recorded: no word.
  {
    store::ResultsDatabase database(db);
    std::stringstream text;
    text << std::ifstream(file).rdbuf();
    database.register_study("edited", file, text.str(), {"rotation.rpm"});
  }
  EXPECT_EQ(run_drumix("status --db " + db + " " + file).err.find("has changed"),
            std::string::npos);
}

// plan and status estimate from the rates this machine recorded for jobs like the planned ones,
// and say so; with none, from the benchmark figure.
TEST(StudyCommands, PlanEstimatesFromRecordedRatesOfSimilarJobs) {
  const auto folder = scratch_dir() / "rates";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder / "results" / "earlier");
  const std::string study = R"({"kind": "study", "name": "rates",
    "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
                 "bed": {"diameters": [0.006, 0.006], "counts": [300, 300]},
                 "rotation": {"rpm": 10, "duration": 1}},
    "design": [{"factors": {"rotation.rpm": [10, 20]}}]})";
  std::ofstream(folder / "rates.json") << study;
  const auto bench = run_drumix("plan rates.json", folder);
  ASSERT_EQ(bench.exit_code, 0) << bench.err;
  EXPECT_NE(bench.out.find("0 of 2 jobs estimated from the recorded rates"), std::string::npos)
      << bench.out;
  // An earlier study on this machine ran a job like these (600 beads, the same drum and beds)
  // at 2e6 particle-steps/s: 5 times slower than the benchmark figure.
  {
    store::ResultsDatabase database((folder / "results/earlier/study.sqlite").string());
    database.register_study("earlier", "earlier.json", "{}", {});
    store::JobRecord job;
    job.id = "e1";
    job.label = "earlier";
    job.spec_json = R"({"drum": {"diameter": 0.1, "paddles": []}, "bed": {"dispersity": "mono"}})";
    database.upsert_job("earlier", job);
    database.mark_running("e1", "w");
    database.mark_done("e1", {600, 1000000, 1e-5, 300.0});
  }
  const auto recorded = run_drumix("plan --json rates.json", folder);
  ASSERT_EQ(recorded.exit_code, 0) << recorded.err;
  const auto plan = nlohmann::json::parse(recorded.out);
  EXPECT_EQ(plan["jobs_from_recorded_rates"], 2);
  for (const auto& job : plan["jobs"]) {
    EXPECT_EQ(job["estimated_from"], "1 job");
    const double work = job["particles"].get<double>() * job["steps"].get<double>();
    EXPECT_NEAR(job["estimated_core_hours"].get<double>(), work / 2e6 / 3600.0, 1e-12);
  }
  const auto text = run_drumix("plan rates.json", folder);
  EXPECT_NE(text.out.find("2 of 2 jobs estimated from the recorded rates"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("wall time on this machine now"), std::string::npos) << text.out;
}

TEST(StudyCommands, ValidateOnAJobFileSaysToUseSimulateDryRun) {
  const auto r = run_drumix(std::string("validate ") + DRUMIX_SOURCE_DIR + "/jobs/demo-job.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/kind: this is a drum job file, not a study"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("drumix simulate --dry-run"), std::string::npos) << r.err;
}

// A user's first study of their own, copied out of jobs/, still finds the shipped drums and
// materials with no setting: the program finds the library of the checkout it sits in.
TEST(StudyCommands, AStudyOutsideJobsFindsTheShippedLibraryWithNoSetting) {
  namespace fs = std::filesystem;
  const fs::path folder = scratch_dir() / "my-own";
  fs::create_directories(folder);
  fs::copy_file(fs::path(DRUMIX_SOURCE_DIR) / "jobs" / "demo.json", folder / "my-study.json",
                fs::copy_options::overwrite_existing);
  const std::string study = (folder / "my-study.json").string();
  // CTest names the source tree's jobs/ in DRUMIX_LIBRARY_PATH for every test; not for this one.
  const std::string given =
      std::getenv("DRUMIX_LIBRARY_PATH") ? std::getenv("DRUMIX_LIBRARY_PATH") : "";
  ::unsetenv("DRUMIX_LIBRARY_PATH");
  const auto v = run_drumix("validate " + study);
  const auto r = run_drumix("plan " + study);
  if (!given.empty()) ::setenv("DRUMIX_LIBRARY_PATH", given.c_str(), 1);
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4 jobs"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace cli::testing
