// The results database: schema and versioning, transactions that leave nothing half written,
// resume without duplicate samples, the views users query, and a read-only mode that cannot write.
#include "store/results_database.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/shortest_decimal.h"
#include "schema_downgrade.h"

namespace store {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ResultsDatabaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ =
        fs::temp_directory_path() / ("drumix-db-" + std::to_string(getpid()) + "-" + info->name());
    fs::remove_all(folder_);
    fs::create_directories(folder_);
    path_ = (folder_ / "study.sqlite").string();
  }
  void TearDown() override { fs::remove_all(folder_); }

  // Runs SQL through a plain SQLite connection, as another program (or a sqlite3 user) would.
  void raw_exec(const std::string& sql) { ASSERT_EQ(testing::raw_exec(path_, sql), ""); }

  // Takes a database of this drumix back to what schema `version` had (each migration undone),
  // as an older drumix would have left it.
  void downgrade_to(int version) { ASSERT_EQ(testing::downgrade_database(path_, version), ""); }

  static JobRecord make_job(const std::string& id, const std::string& label,
                            const std::string& drum, double rpm) {
    JobRecord job;
    job.id = id;
    job.label = label;
    job.spec_json = R"({"drum":")" + drum + R"(","rotation":{"rpm":)" + std::to_string(rpm) + "}}";
    job.particles = 1000;
    job.estimated_core_hours = 0.5;
    job.factors = {{"drum", drum, std::nullopt}, {"rotation.rpm", "8", rpm}};
    return job;
  }

  static void register_paper(ResultsDatabase& db) {
    db.register_study("paper", "jobs/paper.json", "{}", {"drum", "rotation.rpm"});
    db.upsert_job("paper", make_job("aaaa", "case 1", "ordinary", 8));
    db.upsert_job("paper", make_job("bbbb", "case 4", "C", 8));
  }

  static std::string scalar(ResultsDatabase& db, const std::string& sql) {
    const QueryResult result = db.query(sql);
    if (result.rows.size() != 1 || result.rows[0].size() != 1) {
      throw std::runtime_error("not one value: " + sql);
    }
    return result.rows[0][0].is_null() ? "NULL" : result.rows[0][0].text;
  }

  fs::path folder_;
  std::string path_;
};

TEST_F(ResultsDatabaseTest, NewDatabaseHasSchemaVersionWalAndDescribesItself) {
  ResultsDatabase db(path_);
  EXPECT_EQ(db.schema_version(), kResultsSchemaVersion);
  EXPECT_EQ(db.journal_mode(), "wal");
  EXPECT_EQ(scalar(db, "PRAGMA application_id"), std::to_string(kResultsApplicationId));

  // Every table and view is described in `about`, so a sqlite3 user can find their way.
  const QueryResult objects = db.query(
      "SELECT name FROM sqlite_schema WHERE type IN ('table', 'view') AND name NOT LIKE "
      "'sqlite_%' ORDER BY name");
  std::set<std::string> described;
  for (const auto& row : db.query("SELECT name FROM about").rows) described.insert(row[0].text);
  ASSERT_GE(objects.rows.size(), 12u);
  for (const auto& row : objects.rows) EXPECT_EQ(described.count(row[0].text), 1u) << row[0].text;
  EXPECT_EQ(described.size(), objects.rows.size());
}

TEST_F(ResultsDatabaseTest, ReopeningKeepsEverything) {
  {
    ResultsDatabase db(path_);
    register_paper(db);
    db.mark_running("aaaa", "host:1");
    db.record_samples("aaaa", {{1.0, "nn", "bed", 0.25}, {2.0, "nn", "bed", 0.5}});
    db.mark_done("aaaa", {1000, 5000, 1e-5, 12.5});
  }
  for (auto mode : {ResultsDatabase::Mode::kReadWrite, ResultsDatabase::Mode::kReadOnly}) {
    ResultsDatabase db(path_, mode);
    EXPECT_EQ(db.schema_version(), kResultsSchemaVersion);
    ASSERT_EQ(db.studies().size(), 1u);
    EXPECT_EQ(db.studies()[0].file, "jobs/paper.json");
    EXPECT_EQ(db.study_factors("paper"), (std::vector<std::string>{"drum", "rotation.rpm"}));
    const auto jobs = db.jobs("paper");
    ASSERT_EQ(jobs.size(), 2u);
    EXPECT_EQ(jobs[0].id, "aaaa");
    EXPECT_EQ(jobs[0].label, "case 1");
    EXPECT_EQ(jobs[0].state, JobState::kDone);
    EXPECT_EQ(jobs[0].steps, 5000);
    EXPECT_EQ(jobs[0].wall_seconds, 12.5);
    EXPECT_EQ(jobs[0].progress, 1.0);
    EXPECT_FALSE(jobs[0].started_at.empty());
    EXPECT_FALSE(jobs[0].finished_at.empty());
    ASSERT_EQ(jobs[0].factors.size(), 2u);
    EXPECT_EQ(jobs[0].factors[0].factor, "drum");
    EXPECT_EQ(jobs[0].factors[0].text, "ordinary");
    EXPECT_FALSE(jobs[0].factors[0].number.has_value());
    EXPECT_EQ(jobs[0].factors[1].number, 8.0);
    EXPECT_EQ(jobs[1].state, JobState::kPending);
    EXPECT_EQ(db.samples("aaaa").size(), 2u);
    EXPECT_FALSE(db.job("cccc").has_value());
  }
}

TEST_F(ResultsDatabaseTest, NewerSchemaIsRefusedNamingTheFile) {
  { ResultsDatabase db(path_); }
  raw_exec("PRAGMA user_version = 99");
  for (auto mode : {ResultsDatabase::Mode::kReadWrite, ResultsDatabase::Mode::kReadOnly}) {
    try {
      ResultsDatabase db(path_, mode);
      FAIL() << "opened a newer database";
    } catch (const drumix::Error& e) {
      EXPECT_EQ(e.where(), path_);
      EXPECT_THAT(e.message(), HasSubstr("newer drumix (schema version 99"));
      EXPECT_EQ(e.kind(), drumix::Error::Kind::kInput);
    }
  }
}

TEST_F(ResultsDatabaseTest, OlderSchemaIsMigratedReadWriteAndRefusedReadOnly) {
  // A version-0 database is an empty file: the migration list takes it to the current version.
  { std::ofstream(path_).flush(); }
  try {
    ResultsDatabase db(path_, ResultsDatabase::Mode::kReadOnly);
    FAIL() << "read an unmigrated database";
  } catch (const drumix::Error& e) {
    EXPECT_THAT(e.message(), HasSubstr("not a drumix results database"));
  }
  ResultsDatabase db(path_);
  EXPECT_EQ(db.schema_version(), kResultsSchemaVersion);
}

TEST_F(ResultsDatabaseTest, VersionOneDatabaseGainsTheFillViewKeepingItsData) {
  // A database as drumix wrote it before schema version 2: no job_fill view.
  {
    ResultsDatabase db(path_);
    register_paper(db);
    db.record_samples("aaaa", {{0.0, "fill_fraction", "all", 0.71},
                               {0.0, "fill_solid_fraction", "all", 0.595},
                               {0.0, "nn", "all", 0.03},
                               {0.5, "nn", "all", 0.2}});
  }
  downgrade_to(1);
  try {
    ResultsDatabase db(path_, ResultsDatabase::Mode::kReadOnly);
    FAIL() << "read a version 1 database without upgrading it";
  } catch (const drumix::Error& e) {
    EXPECT_THAT(e.message(), HasSubstr("older drumix (schema version 1"));
  }
  ResultsDatabase db(path_);
  EXPECT_EQ(db.schema_version(), kResultsSchemaVersion);
  EXPECT_EQ(db.samples("aaaa").size(), 4u);
  EXPECT_EQ(scalar(db, "SELECT fill_fraction = 0.71 FROM job_fill WHERE job = 'aaaa'"), "1");
  EXPECT_EQ(scalar(db, "SELECT solid_fraction = 0.595 FROM job_fill WHERE job = 'aaaa'"), "1");
  EXPECT_EQ(scalar(db, "SELECT surface_height IS NULL FROM job_fill WHERE job = 'aaaa'"), "1");
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM job_fill"), "1");  // bbbb has no fill samples
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM about WHERE name = 'job_fill'"), "1");
}

TEST_F(ResultsDatabaseTest, VersionTwoDatabaseGainsTheSeriesViewKeepingItsData) {
  // A database as drumix wrote it before schema version 3: no sample_times, no job_series.
  {
    ResultsDatabase db(path_);
    register_paper(db);
    db.record_samples("aaaa", {{0.0, "nn", "all", 0.03}, {0.5, "nn", "all", 0.2}});
  }
  downgrade_to(2);
  EXPECT_THROW(ResultsDatabase(path_, ResultsDatabase::Mode::kReadOnly), drumix::Error);
  ResultsDatabase db(path_);
  EXPECT_EQ(db.schema_version(), kResultsSchemaVersion);
  EXPECT_EQ(db.samples("aaaa").size(), 2u);
  // Jobs registered before version 3 never knew their count: not known, never "incomplete".
  EXPECT_EQ(scalar(db, "SELECT recorded_times FROM job_series WHERE job = 'aaaa'"), "2");
  EXPECT_EQ(scalar(db, "SELECT complete IS NULL FROM job_series WHERE job = 'aaaa'"), "1");
  EXPECT_FALSE(db.job("aaaa")->sample_times.has_value());
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM about WHERE name = 'job_series'"), "1");
  // Registered again by this drumix, the count is filled in.
  JobRecord again = make_job("aaaa", "case 1", "ordinary", 8);
  again.sample_times = 3;
  db.upsert_job("paper", again);
  EXPECT_EQ(scalar(db, "SELECT expected_times FROM job_series WHERE job = 'aaaa'"), "3");
  EXPECT_EQ(scalar(db, "SELECT complete FROM job_series WHERE job = 'aaaa'"), "0");
}

// A done job that holds fewer sample times than its spec asks for is flagged, and can be
// reopened (back to pending, with the reason among its events); a whole one is not flagged.
TEST_F(ResultsDatabaseTest, DoneJobWithAShortSeriesIsFlaggedAndReopened) {
  ResultsDatabase db(path_);
  db.register_study("paper", "jobs/paper.json", "{}", {"drum", "rotation.rpm"});
  JobRecord job = make_job("aaaa", "case 1", "ordinary", 8);
  job.sample_times = 3;
  db.upsert_job("paper", job);
  db.mark_running("aaaa", "w");
  db.record_samples("aaaa", {{0.0, "nn", "all", 0.1},
                             {0.0, "lacey", "all", 0.1},
                             {0.5, "nn", "all", 0.2},
                             {0.5, "lacey", "all", 0.2},
                             {1.0, "nn", "all", 0.3}});
  db.mark_done("aaaa", {});
  EXPECT_EQ(db.job("aaaa")->recorded_times, 3);
  EXPECT_FALSE(db.job("aaaa")->incomplete_series());
  EXPECT_EQ(db.sample_times_before("aaaa", 1.0).count, 2);
  EXPECT_EQ(db.sample_times_before("aaaa", 1.0).last, 0.5);
  EXPECT_TRUE(std::isnan(db.sample_times_before("aaaa", 0.0).last));

  db.replace_samples_from("aaaa", 0.5, {});
  const auto short_job = db.job("aaaa");
  EXPECT_EQ(short_job->recorded_times, 1);
  EXPECT_TRUE(short_job->incomplete_series());
  db.reopen("aaaa", "lost samples");
  EXPECT_EQ(db.job("aaaa")->state, JobState::kPending);
  EXPECT_EQ(scalar(db, "SELECT detail FROM job_events WHERE event = 'reopened'"), "lost samples");
  EXPECT_THROW(db.reopen("aaaa", "twice"), drumix::Error);  // only a done job is reopened
}

// A page overwritten on disk (a bad sector, a copy cut short and patched): the open refuses the
// file with an input error, before writing anything into it, read-write and read-only alike.
TEST_F(ResultsDatabaseTest, DamagedDatabaseIsRefusedBeforeAnythingIsWritten) {
  {
    ResultsDatabase db(path_);
    register_paper(db);
    std::vector<Sample> samples;
    for (int k = 0; k < 4000; ++k) samples.push_back({0.01 * k, "nn", "all", 0.001 * k});
    db.record_samples("aaaa", samples);
  }
  ASSERT_FALSE(fs::exists(path_ + "-wal"));
  const auto size = fs::file_size(path_);
  ASSERT_GT(size, 8u * 4096u);
  {
    std::fstream file(path_, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(size / 2 / 4096 * 4096));  // a page in the middle
    const std::string garbage(600, '\xa5');
    file.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  const auto read_all = [&] {
    std::ifstream in(path_, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string damaged = read_all();
  for (const auto mode : {ResultsDatabase::Mode::kReadWrite, ResultsDatabase::Mode::kReadOnly}) {
    try {
      ResultsDatabase db(path_, mode);
      ADD_FAILURE() << "opened a damaged database";
    } catch (const drumix::Error& e) {
      EXPECT_EQ(e.kind(), drumix::Error::Kind::kInput);
      EXPECT_EQ(e.where(), path_);
      EXPECT_THAT(e.message(), HasSubstr("the database is damaged"));
    }
    EXPECT_EQ(read_all(), damaged) << "the open wrote into the damaged file";
  }
}

// A reader leaves nothing beside a database nobody writes: no -wal, no -shm.
TEST_F(ResultsDatabaseTest, ReadOnlyOpenCreatesNoFileBesideTheDatabase) {
  {
    ResultsDatabase db(path_);
    register_paper(db);
  }
  ASSERT_FALSE(fs::exists(path_ + "-wal"));
  {
    ResultsDatabase reader(path_, ResultsDatabase::Mode::kReadOnly);
    EXPECT_EQ(reader.jobs("paper").size(), 2u);
    EXPECT_EQ(scalar(reader, "SELECT COUNT(*) FROM jobs"), "2");
  }
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder_)) {
    names.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(names, std::vector<std::string>{"study.sqlite"});
}

// On read-only media (a read-only bind mount here; needs root and mount rights, else skipped).
TEST_F(ResultsDatabaseTest, ReadOnlyMediaCanBeQueried) {
  {
    ResultsDatabase db(path_);
    register_paper(db);
  }
  const fs::path mount = folder_ / "ro";
  fs::create_directories(mount);
  const std::string bind = "mount --bind " + folder_.string() + " " + mount.string() +
                           " 2>/dev/null && mount -o remount,ro,bind " + mount.string() +
                           " 2>/dev/null";
  if (std::system(bind.c_str()) != 0) {
    std::system(("umount " + mount.string() + " 2>/dev/null").c_str());
    GTEST_SKIP() << "cannot make a read-only bind mount here (needs root and mount rights)";
  }
  const std::string ro_path = (mount / "study.sqlite").string();
  std::string failure;
  try {
    ResultsDatabase reader(ro_path, ResultsDatabase::Mode::kReadOnly);
    if (reader.jobs("paper").size() != 2u) failure = "wrong job count";
  } catch (const drumix::Error& e) {
    failure = e.what();
  }
  bool refused_write = false;
  try {
    ResultsDatabase writer(ro_path);
  } catch (const drumix::Error&) {
    refused_write = true;
  }
  std::system(("umount " + mount.string()).c_str());
  EXPECT_EQ(failure, "");
  EXPECT_TRUE(refused_write);
}

// A database copied to read-only media with its write-ahead log but no -shm file (SQLite must
// create one to read the log): refused with what to do, not "not an SQLite database"; reading
// the main file alone would miss what the log holds.
TEST_F(ResultsDatabaseTest, ALogWithoutItsIndexOnReadOnlyMediaIsExplained) {
  const fs::path source = folder_ / "source";
  fs::create_directories(source);
  const std::string db_path = (source / "study.sqlite").string();
  {
    ResultsDatabase db(db_path);
    register_paper(db);
  }
  const fs::path media = folder_ / "media";
  fs::create_directories(media);
  if (std::system(("mount -t tmpfs -o size=4m tmpfs " + media.string() + " 2>/dev/null").c_str()) !=
      0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root and mount rights)";
  }
  // A writer's log, copied while the writer holds it open: a transaction in the -wal, not yet
  // folded into the database (closing the last connection would fold it in).
  sqlite3* writer = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &writer), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(writer, "PRAGMA wal_autocheckpoint = 0; UPDATE jobs SET attempts = 7;",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  ASSERT_TRUE(fs::exists(db_path + "-wal"));
  fs::copy_file(db_path, media / "study.sqlite");
  fs::copy_file(db_path + "-wal", media / "study.sqlite-wal");
  sqlite3_close(writer);
  std::system(("mount -o remount,ro " + media.string()).c_str());
  std::string message;
  try {
    ResultsDatabase reader((media / "study.sqlite").string(), ResultsDatabase::Mode::kReadOnly);
  } catch (const drumix::Error& e) {
    message = e.what();
  }
  std::system(("umount " + media.string()).c_str());
  EXPECT_THAT(message, HasSubstr("its write-ahead log"));
  EXPECT_THAT(message, HasSubstr("Copy the database and its -wal file"));
}

// Blocks and memberships round-trip; the views give per block the jobs with their factors as
// columns and their index summaries; registering again replaces them.
TEST_F(ResultsDatabaseTest, BlocksKeepTheirFactorsLevelsAndJobs) {
  ResultsDatabase db(path_);
  register_paper(db);
  db.record_samples("aaaa", {{0.0, "nn", "all", 0.1}, {1.0, "nn", "all", 0.3}});
  BlockRecord setups{
      "set-ups at 8 rpm",
      "factorial",
      {{"drum", {{"ordinary", std::nullopt}, {"C", std::nullopt}}}, {"rotation.rpm", {{"8", 8.0}}}},
      {}};
  BlockRecord speeds{"speeds", "cases", {{"rotation.rpm", {{"8", 8.0}}}}, {}};
  db.register_blocks("paper", {setups, speeds},
                     {{0, "aaaa", "case 1", 0, "case 1", 0},
                      {0, "bbbb", "case 4", 1, "case 4", 0},
                      {1, "bbbb", "C 8, replicate 2", 0, "C 8", 1}});
  const auto blocks = db.blocks("paper");
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].label, "set-ups at 8 rpm");
  EXPECT_EQ(blocks[0].kind, "factorial");
  ASSERT_EQ(blocks[0].factors.size(), 2u);
  EXPECT_EQ(blocks[0].factors[0].levels.size(), 2u);
  EXPECT_EQ(blocks[0].factors[1].levels[0].number, 8.0);
  ASSERT_EQ(blocks[0].jobs.size(), 2u);
  EXPECT_EQ(blocks[0].jobs[1].label, "case 4");
  EXPECT_EQ(blocks[1].kind, "cases");
  ASSERT_EQ(blocks[1].jobs.size(), 1u);
  EXPECT_EQ(blocks[1].jobs[0].job, "bbbb");
  // The database counts blocks and replicates from 1, as the labels and the report's files do.
  EXPECT_EQ(scalar(db,
                   "SELECT mean_value FROM block_index_summary WHERE block = 1 AND job = "
                   "'aaaa' AND index_name = 'nn'"),
            "0.2");
  EXPECT_EQ(scalar(db, "SELECT drum FROM block_jobs_wide WHERE block = 2"), "C");
  EXPECT_EQ(scalar(db, "SELECT case_label FROM block_jobs_wide WHERE block = 2"), "C 8");
  EXPECT_EQ(scalar(db, "SELECT replicate FROM block_jobs_wide WHERE block = 2"), "2");
  EXPECT_EQ(scalar(db, "SELECT group_concat(block) FROM study_blocks"), "1,2");
  EXPECT_EQ(blocks[1].jobs[0].replicate, 1u) << "the record counts from 0";
  // The design changed: one block left.
  db.register_blocks("paper", {speeds}, {{0, "aaaa", "fast", 0, "fast", 0}});
  EXPECT_EQ(db.blocks("paper").size(), 1u);
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM block_jobs"), "1");
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM block_factors"), "1");
}

TEST_F(ResultsDatabaseTest, VersionThreeDatabaseGainsTheBlockTablesKeepingItsData) {
  {
    ResultsDatabase db(path_);
    register_paper(db);
    db.record_samples("aaaa", {{0.0, "nn", "all", 0.03}});
  }
  downgrade_to(3);
  EXPECT_THROW(ResultsDatabase(path_, ResultsDatabase::Mode::kReadOnly), drumix::Error);
  ResultsDatabase db(path_);
  EXPECT_EQ(db.schema_version(), kResultsSchemaVersion);
  EXPECT_EQ(db.samples("aaaa").size(), 1u);
  EXPECT_TRUE(db.blocks("paper").empty());  // known once the study is registered again
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM about WHERE name LIKE 'block%'"), "4");
  db.register_blocks("paper", {{"all", "factorial", {}, {}}},
                     {{0, "aaaa", "case 1", 0, "case 1", 0}});
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM block_jobs_wide"), "1");
}

// A study's published findings name blocks by number: written after the blocks, replaced when
// written again, gone with the blocks they name when the blocks are written anew.
TEST_F(ResultsDatabaseTest, PublishedFindingsAreKeptReplacedAndRemovedWithTheirBlocks) {
  ResultsDatabase db(path_);
  register_paper(db);
  const BlockRecord setups{
      "set-ups", "factorial", {{"drum", {{"ordinary", std::nullopt}, {"C", std::nullopt}}}}, {}};
  const std::vector<BlockMember> members = {{0, "aaaa", "case 1", 0, "case 1", 0},
                                            {0, "bbbb", "case 4", 1, "case 4", 0}};
  db.register_blocks("paper", {setups}, members);
  EXPECT_FALSE(db.published("paper"));
  PublishedRecord published{"A. Author (2020)", "one run per case", "signs_and_rankings", {}};
  PublishedFindingRecord change;
  change.block = 0;
  change.block_label = "set-ups";
  change.factor = "drum";
  change.kind = "percent_change";
  change.index_name = "nn";
  change.level = "C";
  change.reference = "ordinary";
  change.given_json = R"({"bed.dispersity":"mono"})";
  change.value = 15.36;
  change.where = "abstract";
  PublishedFindingRecord best = change;
  best.kind = "optimum";
  best.reference.reset();
  best.value.reset();
  best.quote = "C mixes best";
  published.findings = {change, best};
  db.register_published("paper", published);
  auto back = db.published("paper");
  ASSERT_TRUE(back);
  EXPECT_EQ(back->source, "A. Author (2020)");
  EXPECT_EQ(back->note, "one run per case");
  EXPECT_EQ(back->scope, "signs_and_rankings");
  ASSERT_EQ(back->findings.size(), 2u);
  EXPECT_EQ(back->findings[0].level, "C");
  EXPECT_EQ(back->findings[0].reference, "ordinary");
  EXPECT_EQ(back->findings[0].given_json, R"({"bed.dispersity":"mono"})");
  EXPECT_EQ(back->findings[0].value, 15.36);
  EXPECT_EQ(back->findings[0].where, "abstract");
  EXPECT_FALSE(back->findings[1].reference);
  EXPECT_FALSE(back->findings[1].value);
  EXPECT_EQ(back->findings[1].quote, "C mixes best");
  EXPECT_EQ(scalar(db, "SELECT value FROM published_findings WHERE position = 0"), "15.36");
  // Written again (a resume, or an edited file): replaced, not added to.
  published.findings = {best};
  db.register_published("paper", published);
  EXPECT_EQ(db.published("paper")->findings.size(), 1u);
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM published_findings"), "1");
  // The blocks written anew: the findings named the old ones and go with them.
  db.register_blocks("paper", {setups}, members);
  EXPECT_TRUE(db.published("paper")->findings.empty());
  db.register_published("paper", published);
  EXPECT_EQ(db.published("paper")->findings.size(), 1u);
  db.register_published("paper", std::nullopt);
  EXPECT_FALSE(db.published("paper"));
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM published_findings"), "0");
  // A finding must name a block of its study.
  best.block = 7;
  published.findings = {best};
  EXPECT_THROW(db.register_published("paper", published), drumix::Error);
  EXPECT_FALSE(db.published("paper")) << "the failed write left nothing behind";
}

TEST_F(ResultsDatabaseTest, VersionFourDatabaseGainsThePublishedTablesKeepingItsData) {
  {
    ResultsDatabase db(path_);
    register_paper(db);
    db.record_samples("aaaa", {{0.0, "nn", "all", 0.03}});
    db.register_blocks("paper",
                       {{"all", "factorial", {{"drum", {{"ordinary", std::nullopt}}}}, {}}},
                       {{0, "aaaa", "case 1", 0, "case 1", 0}});
  }
  downgrade_to(4);
  try {
    ResultsDatabase db(path_, ResultsDatabase::Mode::kReadOnly);
    FAIL() << "read a version 4 database without upgrading it";
  } catch (const drumix::Error& e) {
    EXPECT_THAT(e.message(), HasSubstr("older drumix (schema version 4"));
  }
  ResultsDatabase db(path_);
  EXPECT_EQ(db.schema_version(), kResultsSchemaVersion);
  EXPECT_EQ(db.samples("aaaa").size(), 1u);
  ASSERT_EQ(db.blocks("paper").size(), 1u);
  EXPECT_EQ(db.blocks("paper")[0].jobs.size(), 1u);
  EXPECT_FALSE(db.published("paper"));  // known once the study is registered again
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM about WHERE name LIKE '%published%'"), "2");
  PublishedFindingRecord best;
  best.block_label = "all";
  best.factor = "drum";
  best.kind = "optimum";
  best.index_name = "nn";
  best.level = "ordinary";
  db.register_published("paper", PublishedRecord{"source", "", "numbers", {best}});
  EXPECT_EQ(scalar(db, "SELECT kind FROM published_findings"), "optimum");
}

// Schema 6: blocks and replicates renumbered from 1 (the findings' blocks with them), the sample
// rows of done jobs counted, and the units table.
TEST_F(ResultsDatabaseTest, VersionFiveDatabaseIsRenumberedFromOneKeepingItsData) {
  {
    ResultsDatabase db(path_);
    register_paper(db);
    db.record_samples("aaaa", {{0.0, "nn", "all", 0.03}, {0.0, "lacey_5x5x5", "all", 0.1}});
    db.mark_running("aaaa", "w");
    db.mark_done("aaaa", {});
    db.register_blocks("paper",
                       {{"one", "factorial", {{"drum", {{"ordinary", std::nullopt}}}}, {}},
                        {"two", "factorial", {{"drum", {{"ordinary", std::nullopt}}}}, {}}},
                       {{0, "aaaa", "case 1", 0, "case 1", 0},
                        {1, "aaaa", "case 1, replicate 3", 0, "case 1", 2}});
    PublishedFindingRecord best;
    best.block = 1;
    best.block_label = "two";
    best.factor = "drum";
    best.kind = "optimum";
    best.index_name = "nn";
    best.level = "ordinary";
    db.register_published("paper", PublishedRecord{"source", "", "numbers", {best}});
  }
  downgrade_to(5);
  {
    ResultsDatabase old(path_);  // migrates
    EXPECT_EQ(old.schema_version_at_open(), 5);
    EXPECT_EQ(old.schema_version(), kResultsSchemaVersion);
  }
  ResultsDatabase db(path_, ResultsDatabase::Mode::kReadOnly);
  EXPECT_EQ(db.schema_version_at_open(), kResultsSchemaVersion);
  EXPECT_EQ(scalar(db, "SELECT group_concat(block) FROM study_blocks"), "1,2");
  EXPECT_EQ(scalar(db, "SELECT group_concat(block || ':' || replicate) FROM block_jobs"),
            "1:1,2:3");
  EXPECT_EQ(scalar(db, "SELECT block FROM published_findings"), "2");
  const auto blocks = db.blocks("paper");
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[1].jobs.at(0).replicate, 2u);
  EXPECT_EQ(db.published("paper")->findings.at(0).block, 1u);
  EXPECT_EQ(db.job("aaaa")->sample_rows, 2) << "a done job counts what it holds";
  EXPECT_EQ(scalar(db, "SELECT unit FROM units WHERE name = 'samples.t'"), "s");
  EXPECT_EQ(scalar(db, "SELECT unit FROM units WHERE name = 'index:fill_surface_height'"), "m");
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM about WHERE name = 'units'"), "1");
}

// One index of one region lost at one time leaves every sample time there: the rows counted when
// the job was done show it, in the record and in job_series.
TEST_F(ResultsDatabaseTest, DoneJobThatLostOneSeriesRowIsIncomplete) {
  ResultsDatabase db(path_);
  db.register_study("paper", "jobs/paper.json", "{}", {"drum", "rotation.rpm"});
  JobRecord job = make_job("aaaa", "case 1", "ordinary", 8);
  job.sample_times = 2;
  db.upsert_job("paper", job);
  db.mark_running("aaaa", "w");
  db.record_samples("aaaa", {{0.0, "nn", "all", 0.1},
                             {0.0, "nn", "middle", 0.1},
                             {0.5, "nn", "all", 0.2},
                             {0.5, "nn", "middle", 0.2}});
  db.mark_done("aaaa", {});
  EXPECT_EQ(db.job("aaaa")->sample_rows, 4);
  EXPECT_FALSE(db.job("aaaa")->incomplete_series());
  EXPECT_EQ(scalar(db, "SELECT complete FROM job_series"), "1");
  raw_exec("DELETE FROM samples WHERE t = 0.5 AND region = 'middle'");
  const auto lost = db.job("aaaa");
  EXPECT_EQ(lost->recorded_times, 2) << "every time is still there";
  EXPECT_TRUE(lost->incomplete_series());
  EXPECT_EQ(lost->series_shortfall(), "3 of 4 sample rows");
  EXPECT_EQ(scalar(db, "SELECT complete FROM job_series"), "0");
  EXPECT_EQ(scalar(db, "SELECT expected_rows || '/' || recorded_rows FROM job_series"), "4/3");
}

TEST_F(ResultsDatabaseTest, AnotherProgramsFileIsRefusedAndLeftAlone) {
  raw_exec("CREATE TABLE contacts (name TEXT)");
  EXPECT_THROW(ResultsDatabase db(path_), drumix::Error);
  {
    std::ofstream out(path_ + ".txt");
    out << "not a database at all, just some text that is long enough to have a header.....\n";
  }
  try {
    ResultsDatabase db(path_ + ".txt");
    FAIL();
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), path_ + ".txt");
    EXPECT_THAT(e.message(), HasSubstr("not an SQLite database"));
  }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path_.c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  sqlite3_prepare_v2(raw, "SELECT COUNT(*) FROM sqlite_schema", -1, &statement, nullptr);
  ASSERT_EQ(sqlite3_step(statement), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(statement, 0), 1) << "drumix added tables to a foreign file";
  sqlite3_finalize(statement);
  sqlite3_close(raw);
}

TEST_F(ResultsDatabaseTest, ReadOnlyOpenOfAMissingFileCreatesNothing) {
  try {
    ResultsDatabase db(path_, ResultsDatabase::Mode::kReadOnly);
    FAIL();
  } catch (const drumix::Error& e) {
    EXPECT_EQ(std::string(e.what()), path_ + ": no such results database");
  }
  EXPECT_FALSE(fs::exists(path_));
}

TEST_F(ResultsDatabaseTest, ExceptionInsideATransactionRollsEverythingBack) {
  ResultsDatabase db(path_);
  db.register_study("paper", "jobs/paper.json", "{}", {"drum"});
  try {
    ResultsDatabase::Transaction transaction(db);
    db.upsert_job("paper", make_job("aaaa", "case 1", "ordinary", 8));
    db.upsert_job("paper", make_job("bbbb", "case 2", "A", 8));
    throw std::runtime_error("the planner failed midway");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(db.jobs("paper").empty());
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM job_factors"), "0");
}

TEST_F(ResultsDatabaseTest, FailedWriteLeavesNoHalfJob) {
  ResultsDatabase db(path_);
  db.register_study("paper", "jobs/paper.json", "{}", {"drum"});
  JobRecord job = make_job("aaaa", "case 1", "ordinary", 8);
  job.factors.push_back({"", "x", std::nullopt});  // the last row written violates a CHECK
  EXPECT_THROW(db.upsert_job("paper", job), drumix::Error);
  EXPECT_FALSE(db.job("aaaa").has_value());
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM job_factors"), "0");
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM study_jobs"), "0");
  // The connection is usable afterwards.
  db.upsert_job("paper", make_job("aaaa", "case 1", "ordinary", 8));
  EXPECT_TRUE(db.job("aaaa").has_value());
}

TEST_F(ResultsDatabaseTest, UpsertingAgainKeepsStateAndUpdatesLabel) {
  ResultsDatabase db(path_);
  register_paper(db);
  db.mark_running("aaaa", "w");
  JobRecord again = make_job("aaaa", "case 1 (renamed)", "ordinary", 8);
  again.particles.reset();
  db.upsert_job("paper", again);
  const auto job = db.job("aaaa");
  ASSERT_TRUE(job.has_value());
  EXPECT_EQ(job->state, JobState::kRunning);
  EXPECT_EQ(job->attempts, 1);
  EXPECT_EQ(job->label, "case 1 (renamed)");
  EXPECT_EQ(job->particles, 1000) << "an absent plan figure keeps the stored one";
  EXPECT_EQ(db.jobs("paper").size(), 2u);
}

// A study whose design was edited: the job it dropped leaves the study's listing (and so its
// views, status and report) but keeps its results, and comes back done if the design returns it.
TEST_F(ResultsDatabaseTest, JobDroppedFromTheDesignIsUnlistedButKeepsItsResults) {
  ResultsDatabase db(path_);
  register_paper(db);
  db.mark_running("aaaa", "w");
  db.record_samples("aaaa", {{0.0, "nn", "bed", 0.1}, {0.5, "nn", "bed", 0.3}});
  db.mark_done("aaaa", {});
  db.upsert_job("paper", make_job("cccc", "case 9", "C", 16));

  EXPECT_EQ(db.keep_only_study_jobs("paper", {"bbbb", "cccc"}), std::vector<std::string>{"aaaa"});
  std::vector<std::string> listed;
  for (const auto& job : db.jobs("paper")) listed.push_back(job.id);
  EXPECT_EQ(listed, (std::vector<std::string>{"bbbb", "cccc"}));
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM jobs_wide WHERE job = 'aaaa'"), "0");
  ASSERT_TRUE(db.job("aaaa").has_value());
  EXPECT_EQ(db.job("aaaa")->state, JobState::kDone);
  EXPECT_EQ(db.samples("aaaa").size(), 2u);
  EXPECT_TRUE(db.keep_only_study_jobs("paper", {"bbbb", "cccc"}).empty());

  db.upsert_job("paper", make_job("aaaa", "case 1", "ordinary", 8));
  EXPECT_EQ(db.jobs("paper").size(), 3u);
  EXPECT_EQ(db.job("aaaa")->state, JobState::kDone);
}

TEST_F(ResultsDatabaseTest, KilledWriterLeavesTheLastCommittedState) {
  {
    ResultsDatabase db(path_);
    register_paper(db);
    db.record_samples("aaaa", {{0.0, "nn", "bed", 0.1}});
  }
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child writes thousands of samples in a transaction and dies before committing.
    ResultsDatabase db(path_);
    ResultsDatabase::Transaction transaction(db);
    std::vector<Sample> samples;
    for (int i = 1; i <= 5000; ++i) samples.push_back({0.01 * i, "nn", "bed", 0.5});
    db.record_samples("aaaa", samples);
    kill(getpid(), SIGKILL);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  ResultsDatabase db(path_);
  EXPECT_EQ(scalar(db, "PRAGMA integrity_check"), "ok");
  ASSERT_EQ(db.samples("aaaa").size(), 1u);
  db.record_samples("aaaa", {{1.0, "nn", "bed", 0.2}});
  EXPECT_EQ(db.samples("aaaa").size(), 2u);
}

TEST_F(ResultsDatabaseTest, ReplaceSamplesFromGivesNoDuplicatesAndNoGaps) {
  ResultsDatabase db(path_);
  register_paper(db);
  std::vector<Sample> first;
  for (int t = 0; t <= 5; ++t) {
    first.push_back({double(t), "nn", "bed", 0.1 * t});
    first.push_back({double(t), "lacey", "bed", 0.05 * t});
  }
  db.record_samples("aaaa", first);
  EXPECT_THROW(db.record_samples("aaaa", {{5.0, "nn", "bed", 0.9}}), drumix::Error)
      << "a sample stored twice is a scheduler bug";

  // The job resumes from its checkpoint at t = 3 and records t = 3..7 again.
  std::vector<Sample> rerun;
  for (int t = 3; t <= 7; ++t) {
    rerun.push_back({double(t), "nn", "bed", 0.11 * t});
    rerun.push_back({double(t), "lacey", "bed", 0.06 * t});
  }
  db.replace_samples_from("aaaa", 3.0, rerun);
  const auto samples = db.samples("aaaa");
  ASSERT_EQ(samples.size(), 16u);
  std::set<std::pair<double, std::string>> keys;
  for (const auto& s : samples) keys.emplace(s.t, s.index_name);
  EXPECT_EQ(keys.size(), 16u);
  for (const auto& s : samples) {
    if (s.index_name != "nn") continue;
    EXPECT_DOUBLE_EQ(s.value, s.t < 3.0 ? 0.1 * s.t : 0.11 * s.t) << "t = " << s.t;
  }
  const auto events = db.events("aaaa");
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().event, "samples_replaced");
  EXPECT_EQ(events.back().detail, "from t = 3 s: 6 removed, 10 written");
}

TEST_F(ResultsDatabaseTest, FailedReplacementKeepsTheOldSamples) {
  ResultsDatabase db(path_);
  register_paper(db);
  db.record_samples("aaaa", {{0.0, "nn", "bed", 0.1}, {1.0, "nn", "bed", 0.2}});
  const auto before = db.samples("aaaa");
  // The second replacement sample repeats the first: the insert fails after the delete ran.
  EXPECT_THROW(
      db.replace_samples_from("aaaa", 1.0, {{1.0, "nn", "bed", 0.3}, {1.0, "nn", "bed", 0.4}}),
      drumix::Error);
  EXPECT_EQ(db.samples("aaaa"), before);
  EXPECT_THROW(db.replace_samples_from("aaaa", 1.0, {{0.5, "nn", "bed", 0.3}}), drumix::Error)
      << "a sample before the resume time";
  EXPECT_THROW(db.replace_samples_from("aaaa", 1.0,
                                       {{1.0, "nn", "bed", 0.3}, {2.0, "nn", "bed", std::nan("")}}),
               drumix::Error)
      << "a NaN index value";
  EXPECT_EQ(db.samples("aaaa"), before);
}

TEST_F(ResultsDatabaseTest, IndexSummaryOnAHandMadeSeries) {
  ResultsDatabase db(path_);
  register_paper(db);
  // Written out of order: the summary orders by t, not by insertion. Final value 0.9 (t = 4);
  // 90 % of it, 0.81, is first reached at t = 2; the maximum 0.95 lies before the end.
  db.record_samples("aaaa", {{4.0, "nn", "bed", 0.9},
                             {0.0, "nn", "bed", 0.1},
                             {2.0, "nn", "bed", 0.92},
                             {1.0, "nn", "bed", 0.5},
                             {3.0, "nn", "bed", 0.95},
                             {0.0, "nn", "wall", 0.2},
                             {1.0, "nn", "wall", 0.4}});
  const QueryResult result = db.query(
      "SELECT region, samples, t_first, t_last, mean_value, final_value, max_value, min_value, "
      "t90 FROM index_summary WHERE job = 'aaaa' AND index_name = 'nn' ORDER BY region");
  ASSERT_EQ(result.rows.size(), 2u);
  const auto& bed = result.rows[0];
  EXPECT_EQ(bed[0].text, "bed");
  EXPECT_EQ(bed[1].text, "5");
  EXPECT_EQ(std::stod(bed[2].text), 0.0);
  EXPECT_EQ(std::stod(bed[3].text), 4.0);
  EXPECT_DOUBLE_EQ(std::stod(bed[4].text), (0.1 + 0.5 + 0.92 + 0.95 + 0.9) / 5);
  EXPECT_EQ(std::stod(bed[5].text), 0.9);
  EXPECT_EQ(std::stod(bed[6].text), 0.95);
  EXPECT_EQ(std::stod(bed[7].text), 0.1);
  EXPECT_EQ(std::stod(bed[8].text), 2.0);
  const auto& wall = result.rows[1];
  EXPECT_EQ(std::stod(wall[5].text), 0.4);
  EXPECT_EQ(std::stod(wall[8].text), 1.0) << "0.2 < 0.36: reached only at the last sample";

  EXPECT_EQ(scalar(db,
                   "SELECT label FROM study_index_summary WHERE job = 'aaaa' AND region = "
                   "'bed' AND study = 'paper'"),
            "case 1");
}

// What the report reads: the summaries and series of a study's jobs, typed, as index_summary
// and the samples table hold them.
TEST_F(ResultsDatabaseTest, SeriesAndTheirSummariesAreReadPerStudy) {
  ResultsDatabase db(path_);
  register_paper(db);
  db.register_study("other", "jobs/other.json", "{}", {"drum"});
  db.upsert_job("other", make_job("cccc", "elsewhere", "A", 8));
  db.record_samples("bbbb", {{1.0, "nn", "bed", 0.5},
                             {0.0, "nn", "bed", 0.1},
                             {2.0, "nn", "bed", 0.6},
                             {0.0, "lacey", "bed", 0.3}});
  db.record_samples("cccc", {{0.0, "nn", "bed", 0.7}});

  const auto summaries = db.series_summaries("paper", "nn", "bed");
  ASSERT_EQ(summaries.size(), 2u);
  EXPECT_EQ(summaries[0].job, "aaaa");
  EXPECT_EQ(summaries[0].label, "case 1");
  EXPECT_FALSE(summaries[0].summary.has_value()) << "no samples: not measured";
  ASSERT_TRUE(summaries[1].summary.has_value());
  EXPECT_EQ(summaries[1].summary->samples, 3);
  EXPECT_DOUBLE_EQ(summaries[1].summary->mean, (0.1 + 0.5 + 0.6) / 3);
  EXPECT_EQ(summaries[1].summary->final_value, 0.6);
  EXPECT_EQ(summaries[1].summary->max, 0.6);
  EXPECT_EQ(summaries[1].summary->t90, 2.0);
  EXPECT_EQ(scalar(db,
                   "SELECT mean_value FROM index_summary WHERE job = 'bbbb' AND index_name = "
                   "'nn'"),
            drumix::shortest_decimal(summaries[1].summary->mean));

  const auto rows = db.index_summaries("paper");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].index_name, "lacey") << "by index name within the job";
  EXPECT_EQ(rows[1].index_name, "nn");
  EXPECT_EQ(rows[1].label, "case 4");
  EXPECT_EQ(rows[1].summary.samples, 3);

  const auto series = db.series("paper", "nn", "bed");
  ASSERT_EQ(series.size(), 1u) << "jobs without samples and other studies' jobs are absent";
  EXPECT_EQ(series.at("bbbb"), (IndexSeries{{0.0, 0.1}, {1.0, 0.5}, {2.0, 0.6}}));
  EXPECT_TRUE(db.series("paper", "nn", "wall").empty());
}

TEST_F(ResultsDatabaseTest, JobsWideHasOneColumnPerFactor) {
  ResultsDatabase db(path_);
  register_paper(db);
  const QueryResult result =
      db.query("SELECT * FROM jobs_wide WHERE study = 'paper' ORDER BY position");
  EXPECT_EQ(result.columns, (std::vector<std::string>{"study", "position", "job", "short_id",
                                                      "label", "state", "drum", "rotation.rpm"}));
  ASSERT_EQ(result.rows.size(), 2u);
  EXPECT_EQ(result.rows[1][4].text, "case 4");
  EXPECT_EQ(result.rows[1][6].text, "C");
  EXPECT_EQ(result.rows[1][7].type, QueryCell::Type::kInteger) << "a whole number reads as one";
  EXPECT_EQ(result.rows[1][7].text, "8");

  // A second study adds its factors; a factor named like a fixed column gets a prefix.
  db.register_study("friction", "jobs/f.json", "{}", {"contact.rolling_friction", "label"});
  JobRecord job = make_job("cccc", "mu 0.01", "C", 60);
  job.factors = {{"contact.rolling_friction", "0.01", 0.01}, {"label", "x", std::nullopt}};
  db.upsert_job("friction", job);
  const QueryResult wide = db.query("SELECT * FROM jobs_wide WHERE study = 'friction'");
  EXPECT_THAT(wide.columns, ::testing::ElementsAre("study", "position", "job", "short_id", "label",
                                                   "state", "drum", "rotation.rpm",
                                                   "contact.rolling_friction", "factor:label"));
  ASSERT_EQ(wide.rows.size(), 1u);
  EXPECT_EQ(wide.rows[0][8].text, "0.01");
  EXPECT_TRUE(wide.rows[0][6].is_null());
  EXPECT_EQ(wide.rows[0][9].text, "x");
}

TEST_F(ResultsDatabaseTest, JobSharedByTwoStudiesIsStoredOnce) {
  ResultsDatabase db(path_);
  register_paper(db);
  db.register_study("extended", "jobs/ext.json", "{}", {"drum"});
  db.upsert_job("extended", make_job("bbbb", "C at 8 rpm", "C", 8));
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM jobs"), "2");
  db.mark_running("bbbb", "w");
  db.mark_done("bbbb", {1, 2, 3, 4});
  EXPECT_EQ(db.jobs("extended")[0].label, "C at 8 rpm");
  EXPECT_EQ(db.jobs("extended")[0].state, JobState::kDone);
  EXPECT_EQ(db.jobs("paper")[1].state, JobState::kDone);
  EXPECT_EQ(db.jobs("paper")[1].label, "case 4");
  EXPECT_THROW(db.upsert_job("nobody", make_job("dddd", "x", "C", 8)), drumix::Error);
}

TEST_F(ResultsDatabaseTest, StateChangesCountAttemptsAndLogEvents) {
  ResultsDatabase db(path_);
  register_paper(db);
  EXPECT_THROW(db.mark_done("aaaa", {}), drumix::Error) << "a pending job cannot finish";
  db.mark_running("aaaa", "host:1");
  EXPECT_THROW(db.mark_running("aaaa", "host:2"), drumix::Error);
  db.update_progress("aaaa", 0.25);
  EXPECT_EQ(db.job("aaaa")->progress, 0.25);
  EXPECT_THROW(db.update_progress("aaaa", 1.5), drumix::Error);
  db.mark_failed("aaaa", "bead escaped the drum");
  EXPECT_EQ(db.job("aaaa")->error, "bead escaped the drum");
  EXPECT_EQ(db.job("aaaa")->state, JobState::kFailed);
  db.mark_running("aaaa", "host:2");
  EXPECT_EQ(db.job("aaaa")->attempts, 2);
  EXPECT_EQ(db.job("aaaa")->error, "") << "a retry clears the last error";
  EXPECT_EQ(db.job("aaaa")->progress, 0.0);
  db.mark_done("aaaa", {1000, 10, 1e-5, 3.0});
  EXPECT_THROW(db.mark_running("aaaa", "host:3"), drumix::Error) << "done jobs run once";

  db.mark_running("bbbb", "host:1");
  EXPECT_EQ(db.interrupt_running_jobs("coordinator restarted"), 1);
  EXPECT_EQ(db.job("bbbb")->state, JobState::kInterrupted);
  db.mark_running("bbbb", "host:1");
  db.mark_interrupted("bbbb", "SIGTERM");
  db.log_event("bbbb", "resume_fallback", "checkpoint unreadable; restarting");

  std::vector<std::string> names;
  for (const auto& event : db.events("aaaa")) names.push_back(event.event);
  EXPECT_EQ(names, (std::vector<std::string>{"started", "failed", "started", "done"}));
  EXPECT_EQ(db.events("aaaa")[2].detail, "attempt 2 on host:2");
  EXPECT_EQ(db.events("bbbb").back().event, "resume_fallback");
  EXPECT_THROW(db.log_event("zzzz", "x", ""), drumix::Error);
  EXPECT_EQ(scalar(db, "SELECT state || ':' || attempts FROM job_overview WHERE job = 'bbbb'"),
            "interrupted:2");
}

TEST_F(ResultsDatabaseTest, StateColumnAcceptsOnlyKnownStates) {
  ResultsDatabase db(path_);
  register_paper(db);
  EXPECT_THROW(db.query("UPDATE jobs SET state = 'finished' WHERE id = 'aaaa'"), drumix::Error);
  EXPECT_EQ(db.job("aaaa")->state, JobState::kPending);
}

TEST_F(ResultsDatabaseTest, ReadOnlyQueryCannotModifyAnything) {
  {
    ResultsDatabase db(path_);
    register_paper(db);
    db.record_samples("aaaa", {{0.0, "nn", "bed", 0.1}});
  }
  const std::string other = (folder_ / "other.sqlite").string();
  ResultsDatabase db(path_, ResultsDatabase::Mode::kReadOnly);
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM jobs"), "2");
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM pragma_table_info('jobs')"), "18");
  const std::vector<std::string> writes = {
      "INSERT INTO jobs (id, spec_json, created_at, updated_at) VALUES ('x', '{}', '', '')",
      "UPDATE jobs SET state = 'done'",
      "DELETE FROM samples",
      "CREATE TABLE mine (a)",
      "DROP TABLE samples",
      "DROP VIEW index_summary",
      "CREATE INDEX mine ON jobs (state)",
      "ALTER TABLE jobs ADD COLUMN x",
      "PRAGMA query_only = 0",
      "PRAGMA user_version = 7",
      "PRAGMA journal_mode = DELETE",
      "ATTACH DATABASE '" + other + "' AS other",
      "VACUUM INTO '" + other + "'",
      "REINDEX",
  };
  for (const auto& sql : writes) {
    try {
      db.query(sql);
      ADD_FAILURE() << "read-only query ran: " << sql;
    } catch (const drumix::Error& e) {
      EXPECT_EQ(e.where(), path_) << sql;
      EXPECT_EQ(e.kind(), drumix::Error::Kind::kInput) << sql;
    }
  }
  EXPECT_FALSE(fs::exists(other));
  EXPECT_THROW(db.upsert_job("paper", make_job("x", "x", "C", 8)), drumix::Error);
  EXPECT_THROW(db.query("SELECT 1; DELETE FROM samples"), drumix::Error);

  ResultsDatabase check(path_);
  EXPECT_EQ(check.schema_version(), kResultsSchemaVersion);
  EXPECT_EQ(scalar(check, "SELECT COUNT(*) FROM samples"), "1");
  EXPECT_EQ(scalar(check, "SELECT COUNT(*) FROM jobs WHERE state = 'pending'"), "2");
  EXPECT_EQ(scalar(check, "SELECT COUNT(*) FROM sqlite_schema WHERE name = 'mine'"), "0");
}

TEST_F(ResultsDatabaseTest, ReaderSeesCommittedStateWhileTheWriterIsMidTransaction) {
  ResultsDatabase writer(path_);
  register_paper(writer);
  ResultsDatabase::Transaction transaction(writer);
  writer.mark_running("aaaa", "w");
  ResultsDatabase reader(path_, ResultsDatabase::Mode::kReadOnly);
  EXPECT_EQ(reader.job("aaaa")->state, JobState::kPending);
  transaction.commit();
  EXPECT_EQ(reader.job("aaaa")->state, JobState::kRunning);
}

TEST_F(ResultsDatabaseTest, QueryReturnsColumnsAndTypedCells) {
  ResultsDatabase db(path_);
  const QueryResult result = db.query("SELECT 1 AS a, 0.1 AS b, 'x' AS c, NULL AS d;  ");
  EXPECT_EQ(result.columns, (std::vector<std::string>{"a", "b", "c", "d"}));
  ASSERT_EQ(result.rows.size(), 1u);
  EXPECT_EQ(result.rows[0][0].type, QueryCell::Type::kInteger);
  EXPECT_EQ(result.rows[0][1].text, "0.1");
  EXPECT_EQ(result.rows[0][2].text, "x");
  EXPECT_TRUE(result.rows[0][3].is_null());
  try {
    db.query("SELEC 1");
    FAIL();
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), path_);
    EXPECT_THAT(e.message(), HasSubstr("syntax error"));
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInput);
  }
  EXPECT_THROW(db.query("   "), drumix::Error);
}

TEST(JobStateText, RoundTrips) {
  for (JobState state : {JobState::kPending, JobState::kRunning, JobState::kDone, JobState::kFailed,
                         JobState::kInterrupted}) {
    EXPECT_EQ(job_state_from_string(to_string(state)), state);
  }
  EXPECT_THROW(job_state_from_string("finished"), drumix::Error);
}

}  // namespace
}  // namespace store
