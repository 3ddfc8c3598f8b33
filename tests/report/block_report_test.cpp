// The report by design block: per case the mean over replicates with its interval, per factor
// the % change against the block's reference level with its interval and verdict; means taken
// every report.average_every seconds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "read_text.h"
#include "report/study_report.h"
#include "store/results_database.h"

namespace report {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// One block "speeds": rpm 8 (the reference) and rpm 16, three replicates each, whose mean NN
// indices are 0.9, 1.0, 1.1 and 1.1, 1.2, 1.3 (constant series); and a second block with one
// run at rpm 16 only.
TEST(BlockReport, CasesAndEffectsWithIntervalsPerBlock) {
  const fs::path dir =
      fs::temp_directory_path() / ("drumix-block-report-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    store::ResultsDatabase db((dir / "study.sqlite").string());
    db.register_study("s", "s.json", R"({"reference_levels": {"rotation.rpm": 8}})",
                      {"rotation.rpm"});
    const double values[2][3] = {{0.9, 1.0, 1.1}, {1.1, 1.2, 1.3}};
    std::vector<store::BlockMember> members;
    for (int level = 0; level < 2; ++level) {
      for (int r = 0; r < 3; ++r) {
        store::JobRecord job;
        job.id = "job" + std::to_string(level) + std::to_string(r);
        const std::string rpm = level == 0 ? "8" : "16";
        job.label = "rpm " + rpm + (r ? ", replicate " + std::to_string(r + 1) : "");
        job.spec_json = "{}";
        job.sample_times = 2;
        job.factors = {{"rotation.rpm", rpm, level == 0 ? 8.0 : 16.0}};
        db.upsert_job("s", job);
        db.mark_running(job.id, "w");
        db.record_samples(
            job.id, {{0.0, "nn", "all", values[level][r]}, {1.0, "nn", "all", values[level][r]}});
        db.mark_done(job.id, {});
        members.push_back({0, job.id, job.label, static_cast<std::size_t>(3 * level + r),
                           "rpm " + rpm, static_cast<std::size_t>(r)});
      }
    }
    members.push_back({1, "job10", "alone", 0, "alone", 0});
    db.register_blocks("s",
                       {{"speeds", "factorial", {{"rotation.rpm", {{"8", 8.0}, {"16", 16.0}}}}, {}},
                        {"one run", "cases", {{"rotation.rpm", {{"16", 16.0}}}}, {}}},
                       members);
  }
  store::ResultsDatabase db((dir / "study.sqlite").string(),
                            store::ResultsDatabase::Mode::kReadOnly);
  write_study_report(db, (dir / "report").string(), "csv");
  const std::string cases = read(dir / "report/block_1_cases.csv");
  EXPECT_THAT(cases, HasSubstr("rpm 8,8,3,1.0000 ± 0.2484,"));
  EXPECT_THAT(cases, HasSubstr("rpm 16,16,3,1.2000 ± 0.2484,"));
  const std::string factors = read(dir / "report/block_1_factors.csv");
  // Each run's index is the same at every sample, so its final value and maximum change alike.
  EXPECT_THAT(factors, HasSubstr("rotation.rpm,16,,3,1.2000 ± 0.2484,8,+20.0 ± 25.4,within "
                                 "run-to-run noise,+20.0 ± 25.4,+20.0 ± 25.4\n"));
  EXPECT_THAT(factors, HasSubstr("change of the final value [%],change of the maximum [%]"));
  // The JSON tables keep numbers as numbers ("runs": 3, not "3"), names and levels as text.
  write_study_report(db, (dir / "report").string(), "json");
  const auto rows = nlohmann::json::parse(read(dir / "report/block_1_factors.json"));
  ASSERT_FALSE(rows.empty());
  EXPECT_TRUE(rows[0]["runs"].is_number_integer()) << rows[0].dump();
  EXPECT_EQ(rows[0]["runs"], 3);
  EXPECT_TRUE(rows[0]["level"].is_string()) << rows[0].dump();
  EXPECT_THAT(factors, HasSubstr("rotation.rpm,8,,3,1.0000 ± 0.2484,(reference),,"));
  EXPECT_THAT(read(dir / "report/block_2_cases.csv"), HasSubstr("alone,16,1,1.1000 (one run),"));
  // Two blocks: no table or figure pooled over both (the 16 rpm level would mix them).
  EXPECT_FALSE(fs::exists(dir / "report/factors.csv"));
  EXPECT_FALSE(fs::exists(dir / "report/index_vs_time_rotation_rpm.svg"));
  EXPECT_FALSE(fs::exists(dir / "report/mean_vs_rotation_rpm.svg"));
  // The block's figures: case labels in the legend (never JSON), axes with units, ticks drawn.
  const std::string series = read(dir / "report/block_1_index_vs_time.svg");
  const auto has = [](const std::string& svg, const std::string& text) {
    return svg.find(text) != std::string::npos;
  };
  EXPECT_TRUE(has(series, "<text>rpm 8</text>"));
  EXPECT_TRUE(has(series, "<text>rotation time [s]</text>"));
  EXPECT_TRUE(has(series, "<text>nn index (all) [-]</text>"));
  const std::string means = read(dir / "report/block_1_mean_vs_rotation_rpm.svg");
  EXPECT_TRUE(has(means, "<text>rotation.rpm [rpm]</text>"));
  EXPECT_TRUE(has(means, "<text> 16</text>")) << "x tick labels";
  fs::remove_all(dir);
}

// report.average_every (in the study's spec_json, where the report reads report.index too): the
// mean index over the rotation is the mean at the multiples, in every table but the all-indices
// one.
// A report of a study still running: a job's series so far is shown as such and never averaged
// with the finished runs of its case (a running replicate at 0.2 would pull 1.2 down to 0.7).
TEST(BlockReport, AJobNotDoneIsShownButLeftOutOfItsCase) {
  const fs::path dir =
      fs::temp_directory_path() / ("drumix-block-running-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    store::ResultsDatabase db((dir / "study.sqlite").string());
    db.register_study("s", "s.json", "{}", {"rotation.rpm"});
    std::vector<store::BlockMember> members;
    for (int r = 0; r < 2; ++r) {
      store::JobRecord job;
      job.id = "job" + std::to_string(r);
      job.label = "rpm 16, replicate " + std::to_string(r + 1);
      job.spec_json = "{}";
      job.sample_times = 3;
      job.factors = {{"rotation.rpm", "16", 16.0}};
      db.upsert_job("s", job);
      db.mark_running(job.id, "w");
      const double v = r == 0 ? 1.2 : 0.2;
      if (r == 0) {
        db.record_samples(job.id,
                          {{0.0, "nn", "all", v}, {1.0, "nn", "all", v}, {2.0, "nn", "all", v}});
        db.mark_done(job.id, {});
      } else {
        db.record_samples(job.id, {{0.0, "nn", "all", v}});  // still running
      }
      members.push_back({0, job.id, job.label, static_cast<std::size_t>(r), "rpm 16",
                         static_cast<std::size_t>(r)});
    }
    db.register_blocks("s", {{"one", "cases", {{"rotation.rpm", {{"16", 16.0}}}}, {}}}, members);
  }
  store::ResultsDatabase db((dir / "study.sqlite").string(),
                            store::ResultsDatabase::Mode::kReadOnly);
  write_study_report(db, (dir / "report").string(), "csv");
  EXPECT_THAT(read(dir / "report/cases.csv"),
              HasSubstr("NOT DONE (running): 1 sample times so far of 3"));
  EXPECT_THAT(read(dir / "report/block_1_cases.csv"), HasSubstr("rpm 16,16,1,1.2000 (one run),"));
  fs::remove_all(dir);
}

TEST(BlockReport, MeansAreTakenEveryGivenSecondsWhenTheStudyAsks) {
  const fs::path dir =
      fs::temp_directory_path() / ("drumix-average-every-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    store::ResultsDatabase db((dir / "study.sqlite").string());
    db.register_study("s", "s.json", R"({"report": {"average_every": 1}})", {"rotation.rpm"});
    store::JobRecord job;
    job.id = "job";
    job.label = "rpm 8";
    job.spec_json = "{}";
    job.sample_times = 5;
    job.factors = {{"rotation.rpm", "8", 8.0}};
    db.upsert_job("s", job);
    db.mark_running("job", "w");
    // Every 0.5 s: 0, 1, 0, 1, 0. The mean of all five is 0.4, of those at t = 0, 1, 2 zero.
    db.record_samples("job", {{0.0, "nn", "all", 0.0},
                              {0.5, "nn", "all", 1.0},
                              {1.0, "nn", "all", 0.0},
                              {1.5, "nn", "all", 1.0},
                              {2.0, "nn", "all", 0.0}});
    db.mark_done("job", {});
    db.register_blocks("s", {{"one", "cases", {{"rotation.rpm", {{"8", 8.0}}}}, {}}},
                       {{0, "job", "rpm 8", 0, "rpm 8", 0}});
  }
  store::ResultsDatabase db((dir / "study.sqlite").string(),
                            store::ResultsDatabase::Mode::kReadOnly);
  write_study_report(db, (dir / "report").string(), "");
  const std::string cases = read(dir / "report/block_1_cases.md");
  EXPECT_THAT(cases, HasSubstr("rpm 8 | 8 | 1 | 0.0000 (one run)"));
  EXPECT_THAT(cases, HasSubstr("the index averaged every 1 s"));
  EXPECT_THAT(read(dir / "report/cases.csv"), HasSubstr("rpm 8,job,8,0.0000,0.0000,1.0000,"));
  // The all-indices table keeps the database's plain mean over every sample.
  EXPECT_THAT(read(dir / "report/cases_all_indices.csv"), HasSubstr(",0.4,"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace report
