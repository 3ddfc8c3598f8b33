#include "store/snapshot_series.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace store {
namespace {

namespace fs = std::filesystem;
using drumix::Vec3;
using ::testing::HasSubstr;

SnapshotFrame make_frame(std::size_t n, double time, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coordinate(-0.2, 0.2);
  std::normal_distribution<double> speed(0.0, 0.3);
  SnapshotFrame frame;
  frame.time = time;
  for (std::size_t i = 0; i < n; ++i) {
    frame.positions.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng));
    frame.velocities.emplace_back(speed(rng), speed(rng), speed(rng));
    frame.radii.push_back(i % 2 ? 0.003 : 0.0045 * (1.0 + 1e-3 * coordinate(rng)));
    frame.species.push_back(static_cast<std::uint8_t>(i % 2));
    frame.ids.push_back(static_cast<std::uint32_t>(rng()));
  }
  if (n >= 3) {
    // Values a text or float conversion would not carry through unchanged.
    frame.positions[0] = Vec3(-0.0, 5e-324, 0.1);
    frame.velocities[1] = Vec3(1.0 / 3.0, -1e300, 2.2250738585072014e-308);
    frame.ids[2] = 0xFFFFFFFFu;
    frame.species[2] = 255;
  }
  return frame;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_bit_exact(const SnapshotFrame& expected, const SnapshotFrame& actual) {
  EXPECT_TRUE(same_bits(expected.time, actual.time));
  ASSERT_EQ(expected.positions.size(), actual.positions.size());
  ASSERT_EQ(expected.velocities.size(), actual.velocities.size());
  for (std::size_t i = 0; i < expected.positions.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(same_bits(expected.positions[i][c], actual.positions[i][c])) << i << "," << c;
      EXPECT_TRUE(same_bits(expected.velocities[i][c], actual.velocities[i][c])) << i << "," << c;
    }
  }
  ASSERT_EQ(expected.radii.size(), actual.radii.size());
  for (std::size_t i = 0; i < expected.radii.size(); ++i) {
    EXPECT_TRUE(same_bits(expected.radii[i], actual.radii[i])) << i;
  }
  EXPECT_EQ(expected.species, actual.species);
  EXPECT_EQ(expected.ids, actual.ids);
  ASSERT_EQ(expected.wall_points.size(), actual.wall_points.size());
  for (std::size_t i = 0; i < expected.wall_points.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(same_bits(expected.wall_points[i][c], actual.wall_points[i][c])) << i;
    }
  }
  EXPECT_EQ(expected.wall_triangles, actual.wall_triangles);
  EXPECT_EQ(expected.wall_parts, actual.wall_parts);
}

// A frame with walls: a unit square in two triangles (wall 0) and one more triangle (wall 1),
// turned by `angle` about y.
SnapshotFrame with_walls(SnapshotFrame frame, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (const Vec3& p :
       {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}) {
    frame.wall_points.emplace_back(c * p.x() + s * p.z(), p.y(), -s * p.x() + c * p.z());
  }
  frame.wall_triangles = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}};
  frame.wall_parts = {0, 0, 1};
  return frame;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs a shell command; returns its exit status and stdout (stderr goes to `err_file`).
int run(const std::string& command, std::string& out, const fs::path& err_file) {
  const std::string full = command + " 2>'" + err_file.string() + "' </dev/null";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[4096];
  out.clear();
  for (std::size_t got; (got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
    out.append(buffer, got);
  }
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class SnapshotSeriesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("drumix_snapshot_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // One folder per job, as under results/<study>/jobs/<id>/.
  fs::path job() const { return dir_ / "jobs" / "abc123"; }

  // The h5dump text of `object` in the series' file (header only, or a full attribute).
  std::string h5dump(const std::string& options) {
    std::string out;
    const int status =
        run("/usr/bin/h5dump -m %.17g " + options + " '" + (job() / "snapshots.h5").string() + "'",
            out, dir_ / "h5dump.err");
    EXPECT_EQ(status, 0) << options << ": " << slurp(dir_ / "h5dump.err");
    return out;
  }

  fs::path dir_;
};

TEST_F(SnapshotSeriesTest, FramesRoundTripBitExact) {
  const std::vector<SnapshotFrame> frames = {make_frame(100, 0.0, 1), make_frame(57, 0.125, 2),
                                             make_frame(1, 12.5, 3)};
  SnapshotSeries series(job());
  for (const auto& frame : frames) series.append(frame);
  EXPECT_EQ(series.frames(), 3u);
  series.close();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE(i);
    expect_bit_exact(frames[i], read_snapshot(job() / "snapshots.h5", i));
  }
}

TEST_F(SnapshotSeriesTest, EmptyFrameRoundTrips) {
  SnapshotSeries series(job());
  series.append(make_frame(0, 0.5, 1));
  expect_bit_exact(make_frame(0, 0.5, 1), read_snapshot(series.h5_path(), 0));
}

// Each XDMF grid must name, relative to its own folder, datasets that h5dump finds in the file
// with the dimensions and types the XDMF declares, and the time the group carries.
TEST_F(SnapshotSeriesTest, XdmfListsEachFrameAsHdf5HoldsIt) {
  ASSERT_TRUE(fs::exists("/usr/bin/h5dump")) << "install hdf5-tools (scripts/setup.sh)";
  const std::vector<SnapshotFrame> frames = {make_frame(40, 0.1, 1), make_frame(25, 0.2, 2),
                                             make_frame(33, 1.0 / 3.0, 3)};
  SnapshotSeries series(job());
  for (const auto& frame : frames) series.append(frame);
  EXPECT_EQ(series.xdmf_path(), job() / "snapshots.xdmf");
  EXPECT_FALSE(fs::exists(job() / "snapshots.xdmf.tmp"));

  const std::string xdmf = slurp(series.xdmf_path());
  EXPECT_THAT(xdmf, HasSubstr(R"(<Xdmf Version="3.0")"));
  EXPECT_THAT(xdmf, HasSubstr(R"(GridType="Collection" CollectionType="Temporal")"));

  const std::regex grid_pattern(
      R"re(<Grid Name="(step_\d+)" GridType="Uniform">([\s\S]*?)</Grid>)re");
  const std::regex time_pattern(R"re(<Time Value="([^"]+)"/>)re");
  const std::regex topology_pattern(
      R"re(<Topology TopologyType="Polyvertex" NumberOfElements="(\d+)" NodesPerElement="1">)re");
  const std::regex item_pattern(
      R"re(<DataItem Dimensions="([^"]+)" NumberType="(\w+)" Precision="(\d)" Format="HDF">snapshots\.h5:(/step_\d+/(\w+))</DataItem>)re");
  const std::regex attribute_pattern(
      R"re(<Attribute Name="(\w+)" AttributeType="(\w+)" Center="Node">)re");
  const std::regex dataspace_pattern(R"re(DATASPACE\s+SIMPLE \{ \( ([0-9, ]+) \))re");
  const std::regex datatype_pattern(R"re(DATATYPE\s+(H5T_\w+))re");
  const std::regex value_pattern(R"re(\(0\): (\S+))re");
  const std::map<std::string, std::string> hdf5_type = {
      {"Float8", "H5T_IEEE_F64LE"}, {"Int4", "H5T_STD_I32LE"}, {"UInt4", "H5T_STD_U32LE"}};

  std::size_t index = 0;
  for (auto g = std::sregex_iterator(xdmf.begin(), xdmf.end(), grid_pattern);
       g != std::sregex_iterator(); ++g, ++index) {
    ASSERT_LT(index, frames.size());
    SCOPED_TRACE((*g)[1].str());
    const std::string group = "/" + (*g)[1].str();
    const std::string body = (*g)[2].str();
    const std::size_t n = frames[index].positions.size();
    std::smatch m;

    ASSERT_TRUE(std::regex_search(body, m, time_pattern));
    EXPECT_EQ(std::stod(m[1].str()), frames[index].time);
    const std::string time_dump = h5dump("-a " + group + "/time");
    ASSERT_TRUE(std::regex_search(time_dump, m, value_pattern)) << time_dump;
    EXPECT_EQ(std::stod(m[1].str()), frames[index].time);

    ASSERT_TRUE(std::regex_search(body, m, topology_pattern));
    EXPECT_EQ(std::stoul(m[1].str()), n);

    std::vector<std::string> datasets;
    for (auto d = std::sregex_iterator(body.begin(), body.end(), item_pattern);
         d != std::sregex_iterator(); ++d) {
      const std::string path = (*d)[4].str();
      SCOPED_TRACE(path);
      EXPECT_EQ(path.rfind(group + "/", 0), 0u);
      datasets.push_back((*d)[5].str());
      const bool vector = datasets.back() == "positions" || datasets.back() == "velocities";
      EXPECT_EQ((*d)[1].str(), vector ? std::to_string(n) + " 3" : std::to_string(n));

      const std::string header = h5dump("-H -d " + path);
      ASSERT_TRUE(std::regex_search(header, m, dataspace_pattern)) << header;
      std::string dims = m[1].str();
      dims.erase(std::remove(dims.begin(), dims.end(), ','), dims.end());
      EXPECT_EQ(dims, (*d)[1].str());
      ASSERT_TRUE(std::regex_search(header, m, datatype_pattern)) << header;
      EXPECT_EQ(m[1].str(), hdf5_type.at((*d)[2].str() + (*d)[3].str()));
    }
    EXPECT_THAT(datasets, ::testing::ElementsAre("connectivity", "positions", "velocities",
                                                 "radius", "species", "id"));

    std::vector<std::string> attributes;
    for (auto a = std::sregex_iterator(body.begin(), body.end(), attribute_pattern);
         a != std::sregex_iterator(); ++a) {
      attributes.push_back((*a)[1].str() + ":" + (*a)[2].str());
    }
    EXPECT_THAT(attributes, ::testing::ElementsAre("velocity:Vector", "radius:Scalar",
                                                   "species:Scalar", "id:Scalar"));
  }
  EXPECT_EQ(index, frames.size());

  // The connectivity is what gives Xdmf3Reader its cells: 0..N-1.
  const hid_t file = H5Fopen(series.h5_path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t set = H5Dopen2(file, "/step_000001/connectivity", H5P_DEFAULT);
  std::vector<std::int32_t> connectivity(25, -1);
  EXPECT_GE(H5Dread(set, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, connectivity.data()), 0);
  H5Dclose(set);
  H5Fclose(file);
  for (std::size_t i = 0; i < connectivity.size(); ++i) EXPECT_EQ(connectivity[i], int(i));
}

// The drum's walls ride in the frames (format version 2) and get an XDMF file of their own, so
// that ParaView shows the paddles turning beside the beads.
TEST_F(SnapshotSeriesTest, WallsRoundTripAndGetTheirOwnXdmf) {
  SnapshotSeries series(job());
  EXPECT_FALSE(fs::exists(series.walls_xdmf_path())) << "no walls drawn yet: no file";
  const std::vector<SnapshotFrame> frames = {with_walls(make_frame(10, 0.0, 1), 0.0),
                                             with_walls(make_frame(10, 0.5, 2), 0.3)};
  for (const auto& frame : frames) series.append(frame);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    expect_bit_exact(frames[i], read_snapshot(series.h5_path(), i));
  }
  const std::string walls = slurp(series.walls_xdmf_path());
  EXPECT_THAT(walls, HasSubstr(R"(<Topology TopologyType="Triangle" NumberOfElements="3")"));
  EXPECT_THAT(walls, HasSubstr(R"(Dimensions="5 3" NumberType="Float" Precision="8" )"
                               R"(Format="HDF">snapshots.h5:/step_000001/wall_points)"));
  EXPECT_THAT(walls, HasSubstr(R"(<Time Value="0.5"/>)"));
  EXPECT_THAT(slurp(series.xdmf_path()), ::testing::Not(HasSubstr("wall")))
      << "the beads' file stays beads only";
  // A corner that is no point of the frame is a caller's bug.
  SnapshotFrame bad = with_walls(make_frame(3, 1.0, 3), 0.0);
  bad.wall_triangles[1][2] = 5;
  EXPECT_THROW(series.append(bad), drumix::Error);
}

TEST_F(SnapshotSeriesTest, ResumeKeepsTheWallsOfTheKeptFrames) {
  {
    SnapshotSeries series(job());
    series.append(with_walls(make_frame(4, 0.1, 1), 0.1));
    series.append(with_walls(make_frame(4, 0.2, 2), 0.2));
    series.append(with_walls(make_frame(4, 0.3, 3), 0.3));
  }
  SnapshotSeries resumed = SnapshotSeries::resume(job(), 0.2);
  const std::string walls = slurp(resumed.walls_xdmf_path());
  EXPECT_THAT(walls, HasSubstr("step_000001/wall_points"));
  EXPECT_THAT(walls, ::testing::Not(HasSubstr("step_000002")));
  resumed.append(with_walls(make_frame(4, 0.25, 4), 0.25));
  expect_bit_exact(with_walls(make_frame(4, 0.2, 2), 0.2), read_snapshot(resumed.h5_path(), 1));
  EXPECT_THAT(slurp(resumed.walls_xdmf_path()), HasSubstr(R"(<Time Value="0.25"/>)"));
  // A fresh start of the job drops the old series' walls file with its frames.
  SnapshotSeries again(job());
  EXPECT_FALSE(fs::exists(again.walls_xdmf_path()));
}

TEST_F(SnapshotSeriesTest, FileCarriesFormatVersion) {
  SnapshotSeries series(job());
  const std::string header = h5dump("-A -g /");
  EXPECT_THAT(header, HasSubstr(R"("drumix-snapshots")"));
  const std::regex version(R"re(ATTRIBUTE "format_version" \{[^}]*\{\s*\(0\): 2\s*\})re");
  EXPECT_TRUE(std::regex_search(header, version)) << header;
}

TEST_F(SnapshotSeriesTest, NewerFormatVersionIsRefused) {
  {
    SnapshotSeries series(job());
    series.append(make_frame(5, 0.0, 1));
  }
  const fs::path h5 = job() / "snapshots.h5";
  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t attribute = H5Aopen(file, "format_version", H5P_DEFAULT);
  const int newer = kSnapshotFormatVersion + 1;
  EXPECT_GE(H5Awrite(attribute, H5T_NATIVE_INT, &newer), 0);
  H5Aclose(attribute);
  H5Fclose(file);
  try {
    read_snapshot(h5, 0);
    FAIL() << "read a newer format";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), h5.string());
    EXPECT_THAT(e.message(), HasSubstr("version 3 is not supported"));
  }
  EXPECT_THROW(SnapshotSeries::resume(job(), 1.0), drumix::Error);
}

TEST_F(SnapshotSeriesTest, RestartedJobTruncatesTheSeries) {
  {
    SnapshotSeries series(job());
    series.append(make_frame(10, 0.0, 1));
    series.append(make_frame(10, 0.5, 2));
  }
  SnapshotSeries again(job());
  EXPECT_EQ(again.frames(), 0u);
  EXPECT_THAT(slurp(again.xdmf_path()), ::testing::Not(HasSubstr("step_")));
  EXPECT_THROW(read_snapshot(again.h5_path(), 0), drumix::Error);
  again.append(make_frame(7, 3.0, 3));
  expect_bit_exact(make_frame(7, 3.0, 3), read_snapshot(again.h5_path(), 0));
}

TEST_F(SnapshotSeriesTest, ResumeKeepsFramesUpToTheCheckpoint) {
  {
    SnapshotSeries series(job());
    series.append(make_frame(10, 0.1, 1));
    series.append(make_frame(11, 0.2, 2));
    series.append(make_frame(12, 0.3, 3));
  }
  SnapshotSeries resumed = SnapshotSeries::resume(job(), 0.2);
  EXPECT_EQ(resumed.frames(), 2u);
  const std::string xdmf = slurp(resumed.xdmf_path());
  EXPECT_THAT(xdmf, HasSubstr("step_000001"));
  EXPECT_THAT(xdmf, ::testing::Not(HasSubstr("step_000002")));
  EXPECT_THROW(read_snapshot(resumed.h5_path(), 2), drumix::Error);

  resumed.append(make_frame(13, 0.25, 4));
  expect_bit_exact(make_frame(10, 0.1, 1), read_snapshot(resumed.h5_path(), 0));
  expect_bit_exact(make_frame(11, 0.2, 2), read_snapshot(resumed.h5_path(), 1));
  expect_bit_exact(make_frame(13, 0.25, 4), read_snapshot(resumed.h5_path(), 2));
  EXPECT_THAT(slurp(resumed.xdmf_path()), HasSubstr(R"(<Time Value="0.25"/>)"));
}

// A frame cut short by a crash (here: a group with its positions but no time attribute) is
// dropped on resume, and its slot is written again.
TEST_F(SnapshotSeriesTest, ResumeDropsAnIncompleteFrame) {
  {
    SnapshotSeries series(job());
    series.append(make_frame(10, 0.1, 1));
  }
  const fs::path h5 = job() / "snapshots.h5";
  {
    const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t group = H5Gcreate2(file, "step_000001", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[2] = {4, 3};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t set = H5Dcreate2(group, "positions", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(set);
    H5Sclose(space);
    H5Gclose(group);
    H5Fclose(file);
  }
  EXPECT_THROW(read_snapshot(h5, 1), drumix::Error);
  SnapshotSeries resumed = SnapshotSeries::resume(job(), 100.0);
  EXPECT_EQ(resumed.frames(), 1u);
  EXPECT_THAT(slurp(resumed.xdmf_path()), ::testing::Not(HasSubstr("step_000001")));
  resumed.append(make_frame(9, 0.2, 2));
  expect_bit_exact(make_frame(9, 0.2, 2), read_snapshot(h5, 1));
}

TEST_F(SnapshotSeriesTest, ResumeWithoutASeriesStartsFresh) {
  SnapshotSeries resumed = SnapshotSeries::resume(job(), 1.0);
  EXPECT_EQ(resumed.frames(), 0u);
  EXPECT_TRUE(fs::exists(job() / "snapshots.xdmf"));
  resumed.append(make_frame(3, 1.5, 1));
  expect_bit_exact(make_frame(3, 1.5, 1), read_snapshot(resumed.h5_path(), 0));
}

// Tests run as root here, so permission bits do not make a folder unwritable; a regular file where
// a folder must go does, whoever runs.
TEST_F(SnapshotSeriesTest, UncreatableFolderIsAnErrorNamingIt) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "jobs") << "not a folder";
  try {
    SnapshotSeries series(job());
    FAIL() << "created a series under a regular file";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), job().string());
    EXPECT_THAT(e.message(), HasSubstr("cannot create snapshot folder"));
  }
}

// HDF5's own failure: its error stack must not be printed, and the error names the file.
TEST_F(SnapshotSeriesTest, UnwritableSnapshotFileIsAnErrorNamingIt) {
  fs::create_directories(job() / "snapshots.h5");
  ::testing::internal::CaptureStderr();
  try {
    SnapshotSeries series(job());
    ADD_FAILURE() << "created snapshots.h5 over a folder";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), (job() / "snapshots.h5").string());
    EXPECT_THAT(e.message(), HasSubstr("cannot create snapshot file"));
    EXPECT_GT(e.message().size(), std::string("cannot create snapshot file").size());
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST_F(SnapshotSeriesTest, ReadingAMissingFileOrFrameNamesTheFile) {
  const fs::path missing = dir_ / "none.h5";
  ::testing::internal::CaptureStderr();
  try {
    read_snapshot(missing, 0);
    ADD_FAILURE() << "read a missing file";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), missing.string());
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");

  SnapshotSeries series(job());
  series.append(make_frame(3, 0.0, 1));
  try {
    read_snapshot(series.h5_path(), 1);
    FAIL() << "read a frame never written";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), series.h5_path().string());
    EXPECT_THAT(e.message(), HasSubstr("step_000001"));
  }
}

TEST_F(SnapshotSeriesTest, MisuseIsAnInternalError) {
  SnapshotSeries series(job());
  SnapshotFrame ragged = make_frame(5, 0.0, 1);
  ragged.radii.pop_back();
  const auto kind_of = [&](const SnapshotFrame& frame) {
    try {
      series.append(frame);
    } catch (const drumix::Error& e) {
      return e.kind();
    }
    return drumix::Error::Kind::kInput;
  };
  EXPECT_EQ(kind_of(ragged), drumix::Error::Kind::kInternal);
  series.append(make_frame(5, 1.0, 1));
  EXPECT_EQ(kind_of(make_frame(5, 1.0, 2)), drumix::Error::Kind::kInternal);
  EXPECT_EQ(kind_of(make_frame(5, 0.5, 2)), drumix::Error::Kind::kInternal);
  EXPECT_EQ(series.frames(), 1u);
  series.close();
  EXPECT_EQ(kind_of(make_frame(5, 2.0, 2)), drumix::Error::Kind::kInternal);
  // Rejected frames left nothing behind.
  EXPECT_THAT(slurp(series.xdmf_path()), ::testing::Not(HasSubstr("step_000001")));
}

// What a user does: open snapshots.xdmf in ParaView. Reading needs no X display (rendering would).
TEST_F(SnapshotSeriesTest, ParaViewReadsTheSeries) {
  const fs::path pvpython = "/usr/bin/pvpython";
  if (!fs::exists(pvpython)) GTEST_SKIP() << "no /usr/bin/pvpython (Debian package paraview)";
  const std::vector<SnapshotFrame> frames = {make_frame(120, 0.5, 1), make_frame(80, 1.0, 2),
                                             make_frame(150, 1.25, 3)};
  SnapshotSeries series(job());
  for (const auto& frame : frames) series.append(frame);

  const fs::path script = fs::path(DRUMIX_SOURCE_DIR) / "tests/store/pv_read_snapshots.py";
  std::string out;
  // Without DISPLAY, as on a cluster node: reading must not need X.
  const int status = run("env -u DISPLAY " + pvpython.string() + " '" + script.string() + "' '" +
                             series.xdmf_path().string() + "'",
                         out, dir_ / "pvpython.err");
  ASSERT_EQ(status, 0) << out << slurp(dir_ / "pvpython.err");

  for (const std::string reader : {"XDMFReader", "Xdmf3ReaderS"}) {
    SCOPED_TRACE(reader);
    EXPECT_THAT(out, HasSubstr("timesteps " + reader + " 3\n")) << out;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const std::regex line("frame " + reader + " " + std::to_string(i) +
                            R"re( (\S+) (\d+) (\d+) (\S+)\n)re");
      std::smatch m;
      ASSERT_TRUE(std::regex_search(out, m, line)) << out;
      const std::size_t n = frames[i].positions.size();
      EXPECT_EQ(std::stod(m[1].str()), frames[i].time);
      EXPECT_EQ(std::stoul(m[2].str()), n);
      EXPECT_EQ(std::stoul(m[3].str()), n);
      EXPECT_EQ(m[4].str(), "id,radius,species,velocity");
    }
  }
}

}  // namespace
}  // namespace store
