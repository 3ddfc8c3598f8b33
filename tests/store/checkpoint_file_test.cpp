#include "store/checkpoint_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"

// HDF5 1.10.8 leaks 56 bytes when an object header fails its metadata checksum (seen with the C
// API alone: H5Gopen2 of a damaged group), which FlippedByteInAnAttributeIsAChecksumMismatch does
// on purpose. LeakSanitizer takes this hook from the test binary in sanitizer builds; it excuses
// only allocations made inside libhdf5.
extern "C" const char* __lsan_default_suppressions() { return "leak:libhdf5\n"; }

namespace store {
namespace {

namespace fs = std::filesystem;
using drumix::Vec3;
using ::testing::HasSubstr;

constexpr const char* kJob = "9f3c0a1b2c3d4e5f";
constexpr const char* kSpec = "5a17e0c3b2a19f88";
// A step no other 8 bytes of the file are likely to repeat, so the test can find its attribute.
constexpr std::uint64_t kMarkedStep = 0xD1B54A32D192ED03ULL;

dem::EngineState make_state(std::size_t n, std::size_t pairs, std::size_t walls, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coordinate(-0.2, 0.2);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto vec = [&] { return Vec3(normal(rng), normal(rng), normal(rng)); };
  dem::EngineState s;
  s.step = 123456789;
  s.time = 12.345678901234567;
  for (std::size_t i = 0; i < n; ++i) {
    s.id.push_back(static_cast<std::uint32_t>(rng()));
    s.species.push_back(static_cast<std::uint8_t>(i % 3));
    s.radius.push_back(0.003 * (1.0 + 1e-3 * normal(rng)));
    s.position.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng));
    s.velocity.push_back(vec());
    s.angular_velocity.push_back(vec() * 100.0);
    s.force.push_back(vec() * 1e-3);
    s.torque.push_back(vec() * 1e-7);
    s.position_at_build.push_back(s.position.back() + 1e-5 * vec());
  }
  for (std::size_t i = 0; i < pairs; ++i) {
    dem::EngineState::PairHistory h;
    h.id_a = static_cast<std::uint32_t>(rng());
    h.id_b = h.id_a + 1 + static_cast<std::uint32_t>(rng() % 1000);
    for (double& v : h.values) v = 1e-6 * normal(rng);
    s.pair_histories.push_back(h);
  }
  for (std::size_t i = 0; i < walls; ++i) {
    dem::EngineState::WallHistory h;
    h.id = static_cast<std::uint32_t>(rng());
    h.wall = static_cast<std::uint32_t>(i % 4);
    h.group = static_cast<std::uint32_t>(i % 2);
    for (double& v : h.values) v = 1e-6 * normal(rng);
    s.wall_histories.push_back(h);
  }
  s.time_at_build = s.time - 1e-4;
  s.neighbour_builds = 98765;
  s.work_by_walls = 0.1 / 3.0;
  s.initial_energy = 4.2e-2;
  return s;
}

Checkpoint make_checkpoint(std::size_t n, std::size_t pairs, std::size_t walls, unsigned seed) {
  Checkpoint c;
  c.job_id = kJob;
  c.spec_hash = kSpec;
  c.model_version = "drumix-model-1";
  c.engine = make_state(n, pairs, walls, seed);
  c.counters = {{"next_sample", 17}, {"next_snapshot", 4}, {"waves_done", 3}};
  c.values = {{"wall_seconds", 81.25}};
  return c;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void expect_same_vec3s(const std::vector<Vec3>& expected, const std::vector<Vec3>& actual,
                       const char* what) {
  ASSERT_EQ(expected.size(), actual.size()) << what;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(bits(expected[i][c]), bits(actual[i][c])) << what << "[" << i << "][" << c << "]";
    }
  }
}

void expect_bit_exact(const Checkpoint& expected, const Checkpoint& actual) {
  EXPECT_EQ(expected.job_id, actual.job_id);
  EXPECT_EQ(expected.spec_hash, actual.spec_hash);
  EXPECT_EQ(expected.model_version, actual.model_version);
  const dem::EngineState& e = expected.engine;
  const dem::EngineState& a = actual.engine;
  EXPECT_EQ(e.step, a.step);
  EXPECT_EQ(bits(e.time), bits(a.time));
  EXPECT_EQ(e.id, a.id);
  EXPECT_EQ(e.species, a.species);
  ASSERT_EQ(e.radius.size(), a.radius.size());
  for (std::size_t i = 0; i < e.radius.size(); ++i) ASSERT_EQ(bits(e.radius[i]), bits(a.radius[i]));
  expect_same_vec3s(e.position, a.position, "position");
  expect_same_vec3s(e.velocity, a.velocity, "velocity");
  expect_same_vec3s(e.angular_velocity, a.angular_velocity, "angular_velocity");
  expect_same_vec3s(e.force, a.force, "force");
  expect_same_vec3s(e.torque, a.torque, "torque");
  expect_same_vec3s(e.position_at_build, a.position_at_build, "position_at_build");
  ASSERT_EQ(e.pair_histories.size(), a.pair_histories.size());
  for (std::size_t i = 0; i < e.pair_histories.size(); ++i) {
    ASSERT_EQ(e.pair_histories[i].id_a, a.pair_histories[i].id_a) << i;
    ASSERT_EQ(e.pair_histories[i].id_b, a.pair_histories[i].id_b) << i;
    for (int k = 0; k < 6; ++k) {
      ASSERT_EQ(bits(e.pair_histories[i].values[k]), bits(a.pair_histories[i].values[k])) << i;
    }
  }
  ASSERT_EQ(e.wall_histories.size(), a.wall_histories.size());
  for (std::size_t i = 0; i < e.wall_histories.size(); ++i) {
    ASSERT_EQ(e.wall_histories[i].id, a.wall_histories[i].id) << i;
    ASSERT_EQ(e.wall_histories[i].wall, a.wall_histories[i].wall) << i;
    ASSERT_EQ(e.wall_histories[i].group, a.wall_histories[i].group) << i;
    for (int k = 0; k < 6; ++k) {
      ASSERT_EQ(bits(e.wall_histories[i].values[k]), bits(a.wall_histories[i].values[k])) << i;
    }
  }
  EXPECT_EQ(bits(e.time_at_build), bits(a.time_at_build));
  EXPECT_EQ(e.neighbour_builds, a.neighbour_builds);
  EXPECT_EQ(bits(e.work_by_walls), bits(a.work_by_walls));
  EXPECT_EQ(bits(e.initial_energy), bits(a.initial_energy));
  EXPECT_EQ(expected.counters, actual.counters);
  ASSERT_EQ(expected.values.size(), actual.values.size());
  for (auto ei = expected.values.begin(), ai = actual.values.begin(); ei != expected.values.end();
       ++ei, ++ai) {
    EXPECT_EQ(ei->first, ai->first);
    EXPECT_EQ(bits(ei->second), bits(ai->second)) << ei->first;
  }
}

std::vector<char> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void flip_byte(const fs::path& path, std::uint64_t offset) {
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekg(static_cast<std::streamoff>(offset));
  char byte = 0;
  file.read(&byte, 1);
  byte = static_cast<char>(byte ^ 0x5A);
  file.seekp(static_cast<std::streamoff>(offset));
  file.write(&byte, 1);
  ASSERT_TRUE(file.good()) << path;
}

// Where the first chunk of a dataset lies in the file, and its size.
std::pair<haddr_t, hsize_t> first_chunk(const fs::path& path, const char* dataset) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t set = H5Dopen2(file, dataset, H5P_DEFAULT);
  const hsize_t origin[2] = {0, 0};
  unsigned filter_mask = 0;
  haddr_t address = HADDR_UNDEF;
  hsize_t size = 0;
  const herr_t status = H5Dget_chunk_info_by_coord(set, origin, &filter_mask, &address, &size);
  H5Dclose(set);
  H5Fclose(file);
  EXPECT_GE(status, 0);
  return {address, size};
}

void rewrite_i32_attribute(const fs::path& path, const char* object, const char* name,
                           std::int32_t value) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  // Through the object rather than H5Aopen_by_name: HDF5 1.10.8 cannot write an attribute opened
  // by name on a group other than the root ("can't locate open attribute").
  const hid_t holder = H5Oopen(file, object, H5P_DEFAULT);
  ASSERT_GE(holder, 0);
  const hid_t attribute = H5Aopen(holder, name, H5P_DEFAULT);
  ASSERT_GE(attribute, 0);
  EXPECT_GE(H5Awrite(attribute, H5T_NATIVE_INT32, &value), 0);
  H5Aclose(attribute);
  H5Oclose(holder);
  EXPECT_GE(H5Fclose(file), 0);
}

class CheckpointFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("drumix-checkpoint-" + std::to_string(getpid()) + "-" + info->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path current() const { return dir_ / "checkpoint.h5"; }
  fs::path previous() const { return dir_ / "checkpoint.prev.h5"; }

  // Two checkpoints: the newer (step 2) as checkpoint.h5, the older (step 1) as the fallback.
  void write_two() {
    Checkpoint first = make_checkpoint(500, 800, 20, 1);
    first.engine.step = 1;
    write_checkpoint(dir_, first);
    Checkpoint second = make_checkpoint(500, 800, 20, 2);
    second.engine.step = 2;
    write_checkpoint(dir_, second);
  }

  void expect_fell_back(const std::string& reason) {
    const CheckpointLoad load = load_newest_checkpoint(dir_, kJob, kSpec);
    ASSERT_TRUE(load.checkpoint.has_value());
    EXPECT_EQ(load.checkpoint->engine.step, 1u);
    EXPECT_EQ(load.file, previous());
    ASSERT_EQ(load.problems.size(), 1u);
    EXPECT_THAT(load.problems[0], HasSubstr("checkpoint.h5: "));
    EXPECT_THAT(load.problems[0], HasSubstr(reason));
    EXPECT_THAT(load.problems[0], HasSubstr("fell back to checkpoint.prev.h5"));
  }

  fs::path dir_;
};

TEST_F(CheckpointFileTest, RoundTripIsBitExact) {
  Checkpoint c = make_checkpoint(1000, 3000, 60, 7);
  // Values a text or float conversion would not carry through unchanged.
  c.engine.step = std::numeric_limits<std::uint64_t>::max();
  c.engine.neighbour_builds = std::numeric_limits<std::uint64_t>::max() - 1;
  c.engine.position[0] = Vec3(-0.0, 5e-324, 2.2250738585072009e-308);
  c.engine.velocity[1] = Vec3(std::numeric_limits<double>::infinity(), -1e300, 1.0 / 3.0);
  c.engine.force[2] = Vec3(std::bit_cast<double>(0x7FF800000000BEEFULL), -0.0, -5e-324);
  c.engine.pair_histories[0].values = {-0.0, 5e-324, -4.9e-324, 0.0, 1e-310, -1e-310};
  c.engine.wall_histories[0].values[5] = -0.0;
  c.engine.id[3] = 0xFFFFFFFFu;
  c.engine.species[3] = 255;
  c.engine.time = -0.0;
  c.engine.work_by_walls = 4.9406564584124654e-324;
  c.counters["min"] = std::numeric_limits<std::int64_t>::min();
  c.counters["max"] = std::numeric_limits<std::int64_t>::max();
  c.counters[""] = -1;
  c.values["negative zero"] = -0.0;
  c.values["denormal"] = 1e-320;
  c.values["a much longer name than the others, to widen the string type"] = 2.0;

  write_checkpoint(dir_, c);
  EXPECT_TRUE(fs::exists(current()));
  EXPECT_FALSE(fs::exists(previous()));
  EXPECT_FALSE(fs::exists(dir_ / "checkpoint.h5.partial"));
  expect_bit_exact(c, read_checkpoint(current()));
}

TEST_F(CheckpointFileTest, EmptyStateRoundTrips) {
  Checkpoint c;
  c.job_id = kJob;
  c.spec_hash = kSpec;
  write_checkpoint(dir_, c);
  expect_bit_exact(c, read_checkpoint(current()));
}

TEST_F(CheckpointFileTest, EveryDatasetIsChunkedWithFletcher32) {
  write_checkpoint(dir_, make_checkpoint(10, 0, 3, 1));
  const hid_t file = H5Fopen(current().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  int datasets = 0;
  for (const char* group : {"/engine", "/cursor"}) {
    const hid_t g = H5Gopen2(file, group, H5P_DEFAULT);
    H5G_info_t info;
    ASSERT_GE(H5Gget_info(g, &info), 0);
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      char name[64] = {};
      H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
      const hid_t set = H5Dopen2(g, name, H5P_DEFAULT);
      const hid_t dcpl = H5Dget_create_plist(set);
      EXPECT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED) << group << "/" << name;
      bool fletcher = false;
      for (int f = 0; f < H5Pget_nfilters(dcpl); ++f) {
        unsigned flags = 0;
        std::size_t n_values = 0;
        fletcher |= H5Pget_filter2(dcpl, static_cast<unsigned>(f), &flags, &n_values, nullptr, 0,
                                   nullptr, nullptr) == H5Z_FILTER_FLETCHER32;
      }
      EXPECT_TRUE(fletcher) << group << "/" << name;
      H5Pclose(dcpl);
      H5Dclose(set);
      ++datasets;
    }
    H5Gclose(g);
  }
  H5Fclose(file);
  // 13 engine arrays (the pair histories empty here, still present) and 4 cursor arrays.
  EXPECT_EQ(datasets, 17);
}

TEST_F(CheckpointFileTest, SecondWriteKeepsTheFirstAsPrevious) {
  write_two();
  EXPECT_EQ(read_checkpoint(current()).engine.step, 2u);
  EXPECT_EQ(read_checkpoint(previous()).engine.step, 1u);
  EXPECT_FALSE(fs::exists(dir_ / "checkpoint.h5.partial"));

  Checkpoint third = make_checkpoint(5, 0, 0, 3);
  third.engine.step = 3;
  write_checkpoint(dir_, third);
  EXPECT_EQ(read_checkpoint(current()).engine.step, 3u);
  EXPECT_EQ(read_checkpoint(previous()).engine.step, 2u);

  const CheckpointLoad load = load_newest_checkpoint(dir_, kJob, kSpec);
  ASSERT_TRUE(load.checkpoint.has_value());
  EXPECT_EQ(load.checkpoint->engine.step, 3u);
  EXPECT_EQ(load.file, current());
  EXPECT_TRUE(load.problems.empty());
}

TEST_F(CheckpointFileTest, TruncatedCheckpointFallsBackToPrevious) {
  write_two();
  fs::resize_file(current(), fs::file_size(current()) / 2);
  try {
    read_checkpoint(current());
    FAIL() << "a truncated checkpoint was read";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), current().string());
    EXPECT_THAT(e.message(), HasSubstr("truncated"));
  }
  expect_fell_back("truncated");
}

TEST_F(CheckpointFileTest, FlippedByteInDatasetIsAChecksumMismatch) {
  write_two();
  const auto [address, size] = first_chunk(current(), "/engine/position");
  ASSERT_NE(address, HADDR_UNDEF);
  ASSERT_GT(size, 1000u);
  flip_byte(current(), address + size / 2);
  try {
    read_checkpoint(current());
    FAIL() << "a damaged checkpoint was read";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), current().string());
    EXPECT_EQ(e.message(), "checksum mismatch in /engine/position");
  }
  expect_fell_back("checksum mismatch in /engine/position");
}

TEST_F(CheckpointFileTest, FlippedByteInAnAttributeIsAChecksumMismatch) {
  Checkpoint c = make_checkpoint(100, 10, 1, 5);
  c.engine.step = kMarkedStep;
  write_checkpoint(dir_, c);
  const std::vector<char> bytes = read_bytes(current());
  char pattern[sizeof kMarkedStep];
  std::memcpy(pattern, &kMarkedStep, sizeof pattern);
  const auto found =
      std::search(bytes.begin(), bytes.end(), std::begin(pattern), std::end(pattern));
  ASSERT_NE(found, bytes.end());
  ASSERT_EQ(std::search(found + 1, bytes.end(), std::begin(pattern), std::end(pattern)),
            bytes.end());
  flip_byte(current(), static_cast<std::uint64_t>(found - bytes.begin()) + 3);
  try {
    read_checkpoint(current());
    FAIL() << "a damaged attribute was read";
  } catch (const drumix::Error& e) {
    EXPECT_THAT(e.message(), HasSubstr("checksum mismatch"));
  }
}

TEST_F(CheckpointFileTest, CursorReadGivesTheFullReadsIdentityAndCursor) {
  Checkpoint first = make_checkpoint(500, 800, 20, 1);
  write_checkpoint(dir_, first);
  Checkpoint second = make_checkpoint(500, 800, 20, 2);
  second.counters["next_sample"] = 18;
  second.values["wall_seconds"] = 90.5;
  write_checkpoint(dir_, second);
  const Checkpoint full = read_checkpoint(current());
  const CheckpointCursor cursor = read_checkpoint_cursor(current());
  EXPECT_EQ(cursor.job_id, full.job_id);
  EXPECT_EQ(cursor.spec_hash, full.spec_hash);
  EXPECT_EQ(cursor.model_version, full.model_version);
  EXPECT_EQ(cursor.counters, full.counters);
  EXPECT_EQ(cursor.values, full.values);
  const CursorLoad load = load_newest_checkpoint_cursor(dir_, kJob, kSpec);
  ASSERT_TRUE(load.cursor.has_value());
  EXPECT_EQ(load.file, current());
  EXPECT_TRUE(load.problems.empty());
  EXPECT_EQ(load.cursor->counters.at("next_sample"), 18);
}

TEST_F(CheckpointFileTest, CursorReadRefusesWhatTheFullReadRefusesOfItsCursor) {
  Checkpoint first = make_checkpoint(10, 0, 0, 1);
  first.counters["next_sample"] = 5;
  write_checkpoint(dir_, first);
  Checkpoint second = make_checkpoint(10, 0, 0, 2);
  second.spec_hash = "ffffffffffffffff";
  write_checkpoint(dir_, second);
  const CursorLoad load = load_newest_checkpoint_cursor(dir_, kJob, kSpec);
  ASSERT_TRUE(load.cursor.has_value());
  EXPECT_EQ(load.file, previous());
  EXPECT_EQ(load.cursor->counters.at("next_sample"), 5);
  ASSERT_EQ(load.problems.size(), 1u);
  EXPECT_THAT(load.problems[0], HasSubstr("written for spec hash ffffffffffffffff"));

  rewrite_i32_attribute(previous(), "/", "format_version", kCheckpointFormatVersion + 1);
  EXPECT_FALSE(load_newest_checkpoint_cursor(dir_, kJob, kSpec).cursor.has_value());
  fs::resize_file(current(), fs::file_size(current()) / 2);
  EXPECT_THROW(read_checkpoint_cursor(current()), drumix::Error);
}

// The engine's datasets are not read: their damage is for the worker's full read to find.
TEST_F(CheckpointFileTest, CursorReadLeavesTheEngineUnread) {
  write_two();
  const auto [address, size] = first_chunk(current(), "/engine/position");
  ASSERT_NE(address, HADDR_UNDEF);
  flip_byte(current(), address + size / 2);
  EXPECT_THROW(read_checkpoint(current()), drumix::Error);
  EXPECT_EQ(read_checkpoint_cursor(current()).counters.at("next_sample"), 17);
}

TEST_F(CheckpointFileTest, WrongJobIdIsRefused) {
  Checkpoint c = make_checkpoint(10, 0, 0, 1);
  c.job_id = "0123456789abcdef";
  write_checkpoint(dir_, c);
  const CheckpointLoad load = load_newest_checkpoint(dir_, kJob, kSpec);
  EXPECT_FALSE(load.checkpoint.has_value());
  EXPECT_TRUE(load.file.empty());
  ASSERT_EQ(load.problems.size(), 1u);
  EXPECT_EQ(load.problems[0],
            std::string("checkpoint.h5: written for job 0123456789abcdef, not for this job ") +
                kJob + "; no valid checkpoint left");
}

TEST_F(CheckpointFileTest, WrongSpecHashIsRefusedAndPreviousUsed) {
  Checkpoint first = make_checkpoint(10, 0, 0, 1);
  first.engine.step = 1;
  write_checkpoint(dir_, first);
  Checkpoint second = make_checkpoint(10, 0, 0, 2);
  second.spec_hash = "ffffffffffffffff";
  write_checkpoint(dir_, second);
  expect_fell_back("written for spec hash ffffffffffffffff, not for this job's " +
                   std::string(kSpec));
}

TEST_F(CheckpointFileTest, NewerFormatVersionIsRefused) {
  write_two();
  rewrite_i32_attribute(current(), "/", "format_version", kCheckpointFormatVersion + 1);
  try {
    read_checkpoint(current());
    FAIL() << "a newer checkpoint was read";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), current().string());
    EXPECT_THAT(e.message(), HasSubstr("checkpoint format version 2 is newer"));
  }
  expect_fell_back("newer");
}

TEST_F(CheckpointFileTest, NewerEngineStateVersionIsRefused) {
  write_two();
  rewrite_i32_attribute(current(), "/engine", "engine_format_version",
                        dem::EngineState::kFormatVersion + 1);
  expect_fell_back("engine state format version " +
                   std::to_string(dem::EngineState::kFormatVersion + 1) + " is newer");
}

// Engine state version 1 held the engine's random generator, which it never drew from: such a
// checkpoint still reads, the generator passed over.
TEST_F(CheckpointFileTest, EngineStateVersionOneWithItsRandomGeneratorReads) {
  const Checkpoint c = make_checkpoint(50, 40, 10, 7);
  write_checkpoint(dir_, c);
  rewrite_i32_attribute(current(), "/engine", "engine_format_version", 1);
  const hid_t file = H5Fopen(current().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hsize_t size = 4;
  const hid_t space = H5Screate_simple(1, &size, nullptr);
  const hid_t dataset = H5Dcreate2(file, "/engine/random", H5T_STD_U64LE, space, H5P_DEFAULT,
                                   H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(dataset, 0);
  const std::array<std::uint64_t, 4> state = {1, 2, 3, 4};
  EXPECT_GE(H5Dwrite(dataset, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, state.data()), 0);
  H5Dclose(dataset);
  H5Sclose(space);
  EXPECT_GE(H5Fclose(file), 0);
  expect_bit_exact(c, read_checkpoint(current()));
}

TEST_F(CheckpointFileTest, MissingDatasetIsNamed) {
  write_two();
  const hid_t file = H5Fopen(current().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, "/engine/velocity", H5P_DEFAULT), 0);
  ASSERT_GE(H5Fclose(file), 0);
  expect_fell_back("missing dataset /engine/velocity");
}

TEST_F(CheckpointFileTest, OtherFilesAreNotCheckpoints) {
  fs::create_directories(dir_);
  std::ofstream(current()) << "not an HDF5 file\n";
  try {
    read_checkpoint(current());
    FAIL() << "a text file was read";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), current().string());
    EXPECT_THAT(e.message(), HasSubstr("not a drumix checkpoint"));
  }

  const fs::path other = dir_ / "other.h5";
  H5Fclose(H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  try {
    read_checkpoint(other);
    FAIL() << "an HDF5 file without the format attribute was read";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), other.string());
    EXPECT_THAT(e.message(), HasSubstr("not a drumix checkpoint"));
  }

  const CheckpointLoad load = load_newest_checkpoint(dir_, kJob, kSpec);
  EXPECT_FALSE(load.checkpoint.has_value());
  ASSERT_EQ(load.problems.size(), 1u);
  EXPECT_THAT(load.problems[0], HasSubstr("not a drumix checkpoint"));
}

TEST_F(CheckpointFileTest, NoFilesGiveAnEmptyResult) {
  fs::create_directories(dir_);
  const CheckpointLoad load = load_newest_checkpoint(dir_, kJob, kSpec);
  EXPECT_FALSE(load.checkpoint.has_value());
  EXPECT_TRUE(load.file.empty());
  EXPECT_TRUE(load.problems.empty());
  EXPECT_TRUE(load_newest_checkpoint(dir_ / "never-created", kJob, kSpec).problems.empty());
}

TEST_F(CheckpointFileTest, OnlyPreviousLeftIsUsedSilently) {
  // What a crash between write_checkpoint's two renames leaves behind.
  write_two();
  fs::remove(current());
  const CheckpointLoad load = load_newest_checkpoint(dir_, kJob, kSpec);
  ASSERT_TRUE(load.checkpoint.has_value());
  EXPECT_EQ(load.checkpoint->engine.step, 1u);
  EXPECT_TRUE(load.problems.empty());
}

TEST_F(CheckpointFileTest, UnwritableFolderIsNamed) {
  // A regular file where a folder should be: refused even to root, unlike a chmod'ed folder.
  fs::create_directories(dir_);
  std::ofstream(dir_ / "plain-file") << "x";
  const fs::path folder = dir_ / "plain-file" / "job";
  try {
    write_checkpoint(folder, make_checkpoint(10, 0, 0, 1));
    FAIL() << "wrote into " << folder;
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), folder.string());
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInput);
  }
}

TEST_F(CheckpointFileTest, FailedWriteKeepsTheCurrentCheckpoint) {
  write_two();
  // A non-empty folder in the partial file's place makes the new file impossible to create.
  fs::create_directories(dir_ / "checkpoint.h5.partial" / "blocker");
  try {
    write_checkpoint(dir_, make_checkpoint(10, 0, 0, 9));
    FAIL() << "wrote over a folder";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), (dir_ / "checkpoint.h5.partial").string());
    EXPECT_THAT(e.message(), HasSubstr("cannot create checkpoint file"));
  }
  EXPECT_EQ(read_checkpoint(current()).engine.step, 2u);
  EXPECT_EQ(read_checkpoint(previous()).engine.step, 1u);
}

TEST_F(CheckpointFileTest, MalformedStatesAreInternalErrors) {
  Checkpoint c = make_checkpoint(10, 0, 0, 1);
  c.engine.velocity.pop_back();
  try {
    write_checkpoint(dir_, c);
    FAIL() << "wrote unequal arrays";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInternal);
  }
  Checkpoint d = make_checkpoint(10, 0, 0, 1);
  d.counters[std::string("a\0b", 3)] = 1;
  try {
    write_checkpoint(dir_, d);
    FAIL() << "wrote a name with a NUL";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInternal);
  }
  EXPECT_FALSE(fs::exists(current()));
  EXPECT_FALSE(fs::exists(dir_ / "checkpoint.h5.partial"));
}

// STYLE habit 5: a process killed at any moment of a write leaves a complete checkpoint behind.
TEST_F(CheckpointFileTest, KilledMidWriteLeavesAValidCheckpoint) {
  const auto numbered = [](std::int64_t sequence) {
    Checkpoint c = make_checkpoint(5000, 5000, 100, static_cast<unsigned>(sequence % 4));
    c.counters["sequence"] = sequence;
    return c;
  };
  const std::array<Checkpoint, 4> expected = {numbered(0), numbered(1), numbered(2), numbered(3)};
  write_checkpoint(dir_, expected[0]);
  std::int64_t last = 0;
  // A write here takes a few tens of milliseconds (mostly the two fsyncs), so the kills fall
  // inside the first write, between later ones and between the renames.
  for (const int delay_ms : {3, 11, 26, 47, 78, 120, 170, 230}) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        for (std::int64_t sequence = last + 1;; ++sequence) {
          Checkpoint c = expected[static_cast<std::size_t>(sequence % 4)];
          c.counters["sequence"] = sequence;
          write_checkpoint(dir_, c);
        }
      } catch (...) {
        _exit(1);  // seen by the parent as an exit rather than the kill
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));

    const CheckpointLoad load = load_newest_checkpoint(dir_, kJob, kSpec);
    ASSERT_TRUE(load.checkpoint.has_value()) << "after " << delay_ms << " ms";
    EXPECT_TRUE(load.problems.empty()) << load.problems.front();
    const std::int64_t sequence = load.checkpoint->counters.at("sequence");
    EXPECT_GE(sequence, last);
    Checkpoint want = expected[static_cast<std::size_t>(sequence % 4)];
    want.counters["sequence"] = sequence;
    expect_bit_exact(want, *load.checkpoint);
    last = sequence;
  }
}

}  // namespace
}  // namespace store
