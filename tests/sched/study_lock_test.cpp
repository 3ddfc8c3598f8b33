// The run lock belongs to the database file, however it is reached: a runner started in another
// folder with --db, or through a hard or symbolic link, is refused while the first one runs.
#include "sched/study_lock.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "sched/study_book.h"
#include "study/study_spec.h"

namespace sched {
namespace {

namespace fs = std::filesystem;

class StudyLockTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("drumix-study-lock-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "a" / "results" / "one");
    fs::create_directories(dir_ / "b");
    db_ = dir_ / "a" / "results" / "one" / "study.sqlite";
    std::ofstream(db_) << "SQLite format 3";  // contents a lock must leave alone
  }
  void TearDown() override { fs::remove_all(dir_); }

  bool refused(const fs::path& path) const {
    try {
      StudyLock second(path.string(), "the results database", StudyLock::Holder::kNotWritten);
      return false;
    } catch (const drumix::Error& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("is in use by another `drumix run`"));
      return true;
    }
  }

  fs::path dir_;
  fs::path db_;
};

TEST_F(StudyLockTest, EveryPathToTheDatabaseMeetsOneLock) {
  const StudyLock first(db_.string(), "the results database", StudyLock::Holder::kNotWritten);
  ASSERT_TRUE(first.held());
  EXPECT_TRUE(refused(dir_ / "b" / ".." / "a" / "results" / "one" / "study.sqlite"));
  fs::create_hard_link(db_, dir_ / "b" / "hard.sqlite");
  EXPECT_TRUE(refused(dir_ / "b" / "hard.sqlite"));
  fs::create_symlink(db_, dir_ / "b" / "soft.sqlite");
  EXPECT_TRUE(refused(dir_ / "b" / "soft.sqlite"));
  std::stringstream contents;
  contents << std::ifstream(db_).rdbuf();
  EXPECT_EQ(contents.str(), "SQLite format 3") << "the database's bytes are not written";
}

TEST_F(StudyLockTest, TheLockGoesWithItsHolder) {
  { const StudyLock first(db_.string(), "the results database", StudyLock::Holder::kNotWritten); }
  EXPECT_FALSE(refused(db_));
}

// Runner A runs `one.json` in folder a; runner B, in folder b, names A's database with --db, or a
// hard link to it: both are refused while A holds its study, though B's results folder differs.
TEST_F(StudyLockTest, ARunnerInAnotherFolderIsRefusedTheSameDatabase) {
  constexpr const char* kStudy = R"({
    "kind": "study", "name": "one",
    "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
                 "bed": {"diameters": [0.006, 0.006]}, "rotation": {"rpm": 10, "duration": 1}},
    "design": [{"factors": {"rotation.rpm": [10]}}]
  })";
  const fs::path start = fs::current_path();
  fs::remove(db_);
  std::ofstream(dir_ / "a" / "one.json") << kStudy;
  std::ofstream(dir_ / "b" / "one.json") << kStudy;
  fs::current_path(dir_ / "a");
  const study::Study in_a = study::load_study("one.json");
  const StudyBook a(in_a, "", 0);
  fs::current_path(dir_ / "b");
  const study::Study in_b = study::load_study("one.json");
  const auto refused_book = [&](const std::string& database) {
    try {
      const StudyBook b(in_b, database, 0);
      return false;
    } catch (const drumix::Error& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("in use")) << e.what();
      return true;
    }
  };
  EXPECT_TRUE(refused_book("../a/results/one/study.sqlite"));
  fs::create_hard_link(db_, dir_ / "b" / "linked.sqlite");
  EXPECT_TRUE(refused_book("linked.sqlite"));
  EXPECT_FALSE(refused_book("own.sqlite")) << "another database is another study's";
  fs::current_path(start);
}

}  // namespace
}  // namespace sched
