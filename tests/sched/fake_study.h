// The study the executor tests run with fake job runners: two jobs (10 and 20 rpm) of 1 s sampled
// every 0.5 s, 3 sample times each, never simulated.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "study/study_spec.h"

namespace sched::fakes {

inline constexpr const char* kFakeStudy = R"({
  "kind": "study", "name": "fake",
  "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
               "bed": {"diameters": [0.006, 0.006]},
               "rotation": {"rpm": 10, "duration": 1}, "sampling": {"every": 0.5}},
  "design": [{"factors": {"rotation.rpm": [10, 20]}}]
})";

// A scratch folder named after the running test, made the current folder (results/ goes there;
// each test runs in its own process), holding the fake study; removed when it goes.
class FakeStudyFolder {
 public:
  explicit FakeStudyFolder(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (prefix + std::to_string(::getpid()) + "-" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    std::filesystem::current_path(dir_);
    std::ofstream("study.json") << kFakeStudy;
  }
  ~FakeStudyFolder() {
    std::filesystem::current_path(std::filesystem::temp_directory_path());
    std::filesystem::remove_all(dir_);
  }
  study::Study study() const { return study::load_study("study.json"); }

 private:
  std::filesystem::path dir_;
};

}  // namespace sched::fakes
