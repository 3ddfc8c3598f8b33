// What a drum job hands its sink: the files of DrumJobOutput (samples.csv, the snapshot series
// and its XDMF, the section pictures), the stop hook, and determinism of the samples.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "core/error.h"
#include "job/drum_job_output.h"
#include "job/drum_run.h"
#include "job_test_support.h"
#include "store/snapshot_series.h"

namespace {

namespace fs = std::filesystem;
using jobtest::json;
using jobtest::resolve;
using ::testing::HasSubstr;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string piece;
  while (std::getline(s, piece, sep)) out.push_back(piece);
  return out;
}

class DrumJobOutputTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new fs::path(jobtest::fresh_folder("output"));
    job_ = new study::DrumJob(resolve(jobtest::tiny_drum_job()));
    output_ = new job::DrumJobOutput(*job_, *folder_ / "run");
    summary_ = new job::DrumJobSummary(job::run_drum_job(*job_, *output_));
    csv_before_commit_ = fs::exists(*folder_ / "run" / "samples.csv");
    files_ = new std::vector<fs::path>(output_->commit());
  }
  static void TearDownTestSuite() {
    delete files_;
    delete summary_;
    delete output_;
    delete job_;
    fs::remove_all(*folder_);
    delete folder_;
  }
  static fs::path run_folder() { return *folder_ / "run"; }

  static fs::path* folder_;
  static study::DrumJob* job_;
  static job::DrumJobOutput* output_;
  static job::DrumJobSummary* summary_;
  static std::vector<fs::path>* files_;
  static bool csv_before_commit_;
};

fs::path* DrumJobOutputTest::folder_ = nullptr;
study::DrumJob* DrumJobOutputTest::job_ = nullptr;
job::DrumJobOutput* DrumJobOutputTest::output_ = nullptr;
job::DrumJobSummary* DrumJobOutputTest::summary_ = nullptr;
std::vector<fs::path>* DrumJobOutputTest::files_ = nullptr;
bool DrumJobOutputTest::csv_before_commit_ = true;

TEST_F(DrumJobOutputTest, SamplesCsvIsLongFormAtEverySamplingTime) {
  // Written under a temporary name until commit(): an interrupted run leaves no samples.csv.
  EXPECT_FALSE(csv_before_commit_);
  EXPECT_FALSE(fs::exists(run_folder() / "samples.csv.partial"));
  ASSERT_TRUE(fs::exists(run_folder() / "samples.csv"));
  std::ifstream in(run_folder() / "samples.csv");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "t,index,region,value");
  std::map<double, std::set<std::string>> keys;  // t -> "index/region"
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const auto cells = split(line, ',');
    ASSERT_EQ(cells.size(), 4u) << line;
    std::size_t used = 0;
    const double t = std::stod(cells[0], &used);
    EXPECT_EQ(used, cells[0].size()) << line;
    const double value = std::stod(cells[3], &used);
    EXPECT_EQ(used, cells[3].size()) << line;
    EXPECT_TRUE(std::isfinite(value)) << line;
    EXPECT_FALSE(cells[1].empty());
    EXPECT_THAT(cells[2], ::testing::AnyOf("all", "near_wall", "middle")) << line;
    keys[t].insert(cells[1] + "/" + cells[2]);
    ++rows;
  }
  EXPECT_EQ(rows, output_->all_samples().size());
  // Samples at 0, every, 2 every, ... up to the duration: 0, 0.125, 0.25, 0.375, 0.5.
  ASSERT_EQ(keys.size(), 5u);
  std::size_t k = 0;
  for (const auto& [t, names] : keys) {
    // Printed with 6 significant digits: exact for these multiples of 1/8.
    EXPECT_DOUBLE_EQ(t, 0.125 * static_cast<double>(k)) << k;
    for (const char* want : {"nn/all", "nn/near_wall", "nn/middle", "nn_normalised/all",
                             "kinetic_energy/all", "froude/all", "lacey_3x2x3/all"}) {
      EXPECT_TRUE(names.count(want)) << want << " missing at t = " << t;
    }
    // The regime from the first revolution on: at t = 0 the bed has not felt the drum's speed.
    EXPECT_EQ(names.count("flow_regime/all"), k == 0 ? 0u : 1u) << t;
    ++k;
  }
}

TEST_F(DrumJobOutputTest, CsvValuesAreTheSinksSamplesToFullPrecision) {
  std::ifstream in(run_folder() / "samples.csv");
  std::string line;
  std::getline(in, line);
  for (const auto& s : output_->all_samples()) {
    ASSERT_TRUE(std::getline(in, line));
    const auto cells = split(line, ',');
    ASSERT_EQ(cells.size(), 4u);
    EXPECT_EQ(cells[1], s.index);
    EXPECT_EQ(cells[2], s.region);
    // %.17g reads back as the same double.
    EXPECT_EQ(std::stod(cells[3]), s.value) << line;
  }
}

TEST_F(DrumJobOutputTest, XdmfListsTheFramesOfTheHdf5File) {
  const std::string xdmf = slurp(run_folder() / "snapshots.xdmf");
  ASSERT_FALSE(xdmf.empty());
  EXPECT_THAT(xdmf, HasSubstr(R"(CollectionType="Temporal")"));
  const std::regex grid_re(
      R"re(<Grid Name="(step_\d+)" GridType="Uniform">\s*<Time Value="([^"]+)"/>\s*<Topology TopologyType="Polyvertex" NumberOfElements="(\d+)")re");
  std::vector<std::tuple<std::string, double, std::size_t>> grids;
  for (auto it = std::sregex_iterator(xdmf.begin(), xdmf.end(), grid_re);
       it != std::sregex_iterator(); ++it) {
    grids.emplace_back((*it)[1].str(), std::stod((*it)[2].str()), std::stoul((*it)[3].str()));
  }
  // Snapshots at rotation 0, 0.25 and 0.5 s.
  ASSERT_EQ(grids.size(), 3u) << xdmf;
  const std::size_t n = job_->bed.counts[0] + job_->bed.counts[1];
  for (std::size_t k = 0; k < grids.size(); ++k) {
    const auto& [name, time, count] = grids[k];
    const store::SnapshotFrame frame = store::read_snapshot(run_folder() / "snapshots.h5", k);
    EXPECT_EQ(time, frame.time) << name;  // the XDMF prints the shortest exact text
    EXPECT_DOUBLE_EQ(frame.time, 0.25 * static_cast<double>(k));
    EXPECT_EQ(count, n);
    EXPECT_EQ(frame.positions.size(), n);
    EXPECT_EQ(frame.velocities.size(), n);
    EXPECT_EQ(frame.radii.size(), n);
    EXPECT_EQ(frame.ids.size(), n);
    // Every data item points into snapshots.h5 at this frame's group.
    EXPECT_THAT(xdmf, HasSubstr("snapshots.h5:/" + name + "/positions"));
    std::set<std::uint32_t> ids(frame.ids.begin(), frame.ids.end());
    EXPECT_EQ(ids.size(), n);
    for (double r : frame.radii) EXPECT_DOUBLE_EQ(r, 0.003);
  }
  // No frame beyond those listed.
  EXPECT_THROW(store::read_snapshot(run_folder() / "snapshots.h5", grids.size()), drumix::Error);
}

TEST_F(DrumJobOutputTest, H5dumpSeesTheSameGroupsAsTheXdmf) {
  // An outside reader of the file (Debian's hdf5-tools), so the file is plain HDF5.
  const fs::path listing = *folder_ / "h5dump.txt";
  const int status = std::system(("h5dump -n '" + (run_folder() / "snapshots.h5").string() +
                                  "' > '" + listing.string() + "' 2>&1")
                                     .c_str());
  if (status != 0 && !fs::exists("/usr/bin/h5dump")) GTEST_SKIP() << "no h5dump";
  ASSERT_EQ(status, 0) << slurp(listing);
  const std::string text = slurp(listing);
  std::set<std::string> groups;
  const std::regex group_re(R"(group\s+/(step_\d+)\s)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), group_re);
       it != std::sregex_iterator(); ++it) {
    groups.insert((*it)[1].str());
  }
  EXPECT_EQ(groups, (std::set<std::string>{"step_000000", "step_000001", "step_000002"})) << text;
}

TEST_F(DrumJobOutputTest, ParaViewOpensTheWalls) {
  const fs::path pvpython = "/usr/bin/pvpython";
  if (!fs::exists(pvpython)) GTEST_SKIP() << "no /usr/bin/pvpython (Debian package paraview)";
  const fs::path script = fs::path(DRUMIX_SOURCE_DIR) / "tests" / "store" / "pv_read_snapshots.py";
  const fs::path listing = *folder_ / "pvpython-walls.txt";
  const int status =
      std::system(("env -u DISPLAY " + pvpython.string() + " '" + script.string() + "' '" +
                   (run_folder() / "walls.xdmf").string() + "' > '" + listing.string() + "' 2>&1")
                      .c_str());
  const std::string text = slurp(listing);
  ASSERT_EQ(status, 0) << text;
  std::map<std::string, std::size_t> frames;  // reader -> frames read
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string kind, reader, time, arrays;
    std::size_t index = 0, points = 0, cells = 0;
    if (!(words >> kind) || kind != "frame") continue;
    ASSERT_TRUE(words >> reader >> index >> time >> points >> cells >> arrays) << line;
    EXPECT_EQ(points, 386u) << line;
    EXPECT_EQ(cells, 384u) << line;  // the triangles
    EXPECT_EQ(arrays, "cells:wall") << line;
    EXPECT_EQ(std::stod(time), 0.25 * static_cast<double>(index)) << line;
    ++frames[reader];
  }
  EXPECT_EQ(frames, (std::map<std::string, std::size_t>{{"XDMFReader", 3}, {"Xdmf3ReaderS", 3}}))
      << text;
}

// scripts/render_snapshot.py, as docs/cluster.md shows it: beads and walls in one picture, under
// a virtual X server (Debian's ParaView renders through X only); ~6 s. The server is started
// here, on a display of this process's own, rather than by xvfb-run, so that a failed start can
// be seen (xvfb.txt) and tried again.
TEST_F(DrumJobOutputTest, ParaViewRendersBeadsAndWallsHeadless) {
  const fs::path pvpython = "/usr/bin/pvpython", xvfb = "/usr/bin/Xvfb";
  if (!fs::exists(pvpython) || !fs::exists(xvfb)) {
    GTEST_SKIP() << "needs /usr/bin/pvpython and /usr/bin/Xvfb (paraview, xvfb)";
  }
  const fs::path script = fs::path(DRUMIX_SOURCE_DIR) / "scripts" / "render_snapshot.py";
  const fs::path png = *folder_ / "render.png", log = *folder_ / "render.txt";
  const fs::path xvfb_log = *folder_ / "xvfb.txt";
  const std::string display = std::to_string(300 + ::getpid() % 30000);
  const std::string socket = "/tmp/.X11-unix/X" + display;
  // Up to three servers, each given a second beyond its socket: on a loaded machine the first
  // may not take connections yet, and pvpython then aborts ("bad X server connection").
  const std::string attempt =
      xvfb.string() + " :" + display + " -screen 0 1024x768x24 -nolisten tcp 2>>\"" +
      xvfb_log.string() + "\" & x=$!; i=0; while [ ! -S " + socket +
      " ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i + 1)); done; sleep 1; DISPLAY=:" + display + " " +
      pvpython.string() + " \"" + script.string() + "\" \"" +
      (run_folder() / "snapshots.xdmf").string() + "\" \"" + png.string() + "\" 0.3 > \"" +
      log.string() + "\" 2>&1; r=$?; kill $x; wait $x; ";
  const std::string command =
      "sh -c 'for n in 1 2 3; do " + attempt + "[ $r -eq 0 ] && exit 0; done; exit $r'";
  const int status = std::system(command.c_str());
  ASSERT_EQ(status, 0) << slurp(log) << "\nXvfb: " << slurp(xvfb_log);
  EXPECT_THAT(slurp(log), HasSubstr("(t = 0.25 s)")) << "the frame at or before 0.3 s";
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  EXPECT_EQ(be32(16), 800u);
  EXPECT_EQ(be32(20), 600u);
}

TEST_F(DrumJobOutputTest, ParaViewOpensTheSeries) {
  // ParaView's own XDMF readers (Debian's paraview), through the script the snapshot-series
  // tests use (tests/store/pv_read_snapshots.py); ~2.5 s.
  const fs::path pvpython = "/usr/bin/pvpython";
  if (!fs::exists(pvpython)) GTEST_SKIP() << "no /usr/bin/pvpython (Debian package paraview)";
  const fs::path script = fs::path(DRUMIX_SOURCE_DIR) / "tests" / "store" / "pv_read_snapshots.py";
  const fs::path listing = *folder_ / "pvpython.txt";
  const int status = std::system(("env -u DISPLAY " + pvpython.string() + " '" + script.string() +
                                  "' '" + (run_folder() / "snapshots.xdmf").string() + "' > '" +
                                  listing.string() + "' 2>&1")
                                     .c_str());
  const std::string text = slurp(listing);
  ASSERT_EQ(status, 0) << text;
  const std::size_t n = job_->bed.counts[0] + job_->bed.counts[1];
  std::map<std::string, std::vector<double>> times;  // reader -> frame times
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string kind, reader, arrays;
    std::size_t index = 0, points = 0, cells = 0;
    std::string time;
    if (!(words >> kind) || kind != "frame") continue;
    ASSERT_TRUE(words >> reader >> index >> time >> points >> cells >> arrays) << line;
    EXPECT_EQ(points, n) << line;
    EXPECT_EQ(cells, n) << line;  // one Polyvertex cell per bead
    EXPECT_EQ(arrays, "id,radius,species,velocity") << line;
    times[reader].push_back(std::stod(time));
  }
  ASSERT_EQ(times.size(), 2u) << text;  // XDMFReader and Xdmf3ReaderS
  for (const auto& [reader, t] : times) {
    EXPECT_EQ(t, (std::vector<double>{0.0, 0.25, 0.5})) << reader;
  }
}

TEST_F(DrumJobOutputTest, SectionPicturesArePngsOnePerSnapshot) {
  std::vector<fs::path> pngs;
  for (const auto& entry : fs::directory_iterator(run_folder() / "sections")) {
    pngs.push_back(entry.path());
  }
  ASSERT_EQ(pngs.size(), 3u);
  for (const auto& png : pngs) {
    EXPECT_EQ(png.extension(), ".png");
    const std::string bytes = slurp(png);
    ASSERT_GT(bytes.size(), 8u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
  }
  // commit() lists what it wrote.
  EXPECT_THAT(*files_, ::testing::Contains(run_folder() / "samples.csv"));
  EXPECT_THAT(*files_, ::testing::Contains(run_folder() / "snapshots.h5"));
  EXPECT_THAT(*files_, ::testing::Contains(run_folder() / "snapshots.xdmf"));
  EXPECT_THAT(*files_, ::testing::Contains(run_folder() / "walls.xdmf"));
}

// Each frame carries the drum (its mantle and end plates) as a mesh in its pose at that moment:
// every point on the mantle or an end plate, and the mesh turned by the drum's rotation angle
// since the start of rotation (16 rpm, no ramp in the tiny job), as the beads are at that step.
TEST_F(DrumJobOutputTest, SnapshotsCarryTheDrumTurningWithIt) {
  const double radius = 0.05, width = 0.03;
  std::vector<double> start_angle;
  for (std::size_t k = 0; k < 3; ++k) {
    const store::SnapshotFrame frame = store::read_snapshot(run_folder() / "snapshots.h5", k);
    // Mantle (2 circles of 96) and two end disks (a centre and 96): 386 points, 384 triangles.
    ASSERT_EQ(frame.wall_points.size(), 386u);
    ASSERT_EQ(frame.wall_triangles.size(), 384u);
    EXPECT_EQ(frame.wall_parts, std::vector<std::uint32_t>(384, 0)) << "one wall: the drum";
    for (const auto& p : frame.wall_points) {
      const double r = std::hypot(p.x(), p.z());
      const bool on_mantle = std::abs(r - radius) < 1e-12;
      const bool on_plate =
          (std::abs(p.y()) < 1e-15 || std::abs(p.y() - width) < 1e-15) && r <= radius + 1e-12;
      EXPECT_TRUE(on_mantle || on_plate) << p.transpose();
    }
    start_angle.push_back(std::atan2(frame.wall_points[0].z(), frame.wall_points[0].x()));
  }
  const double omega = 16.0 * 2.0 * std::acos(-1.0) / 60.0;
  for (std::size_t k = 1; k < 3; ++k) {
    // The drum turns about +y: x towards −z.
    const double turned = std::remainder(start_angle[0] - start_angle[k], 2.0 * std::acos(-1.0));
    // A frame is taken at the first step at or after its time: within one step of it.
    EXPECT_NEAR(turned, omega * 0.25 * static_cast<double>(k), omega * job_->time_step) << k;
  }
}

TEST_F(DrumJobOutputTest, SummaryMatchesTheJob) {
  EXPECT_EQ(summary_->counts, job_->bed.counts);
  EXPECT_EQ(summary_->time_step, job_->time_step);
  // The step count that --dry-run announces (DrumJob::total_steps) is the one the run makes.
  EXPECT_EQ(summary_->steps, job_->total_steps());
  // 0.3 + 0.3 + 0.5 s at the resolved step, to within one step of rounding.
  EXPECT_NEAR(static_cast<double>(summary_->steps) * job_->time_step, 1.1, job_->time_step);
  EXPECT_LE(summary_->max_initial_overlap, 0.01);
  EXPECT_LE(summary_->rest_energy_at_rotation, job_->protocol.rest_energy);
  EXPECT_GT(summary_->step_seconds, 0.0);
  EXPECT_GT(summary_->particle_steps_per_second(), 0.0);
}

TEST(DrumJobOutput, NoSnapshotsMeansNoSeriesAndNoPictures) {
  json j = jobtest::tiny_drum_job();
  j["rotation"]["duration"] = 0.1;
  j["sampling"]["every"] = 0.1;
  j["snapshots"] = {{"every", 0}};
  const auto job = resolve(j);
  const fs::path folder = jobtest::fresh_folder("no-snapshots");
  job::DrumJobOutput output(job, folder);
  job::run_drum_job(job, output);
  const auto files = output.commit();
  EXPECT_EQ(files, std::vector<fs::path>{folder / "samples.csv"});
  EXPECT_FALSE(fs::exists(folder / "snapshots.h5"));
  EXPECT_FALSE(fs::exists(folder / "sections"));
  fs::remove_all(folder);
}

// --- the stop hook and determinism -----------------------------------------------------------

TEST(DrumJobStop, StopRequestThrowsJobStoppedAtOnce) {
  const auto job = resolve(jobtest::tiny_drum_job());
  jobtest::MemorySink sink;
  sink.stop_after_samples = 1;  // ask to stop once the sample at rotation time 0 is in
  EXPECT_THROW(job::run_drum_job(job, sink), job::JobStopped);
  // Stopped in the chunk after that sample: no later one came in (the next is 0.125 s, over
  // two thousand steps, away).
  EXPECT_EQ(sink.batches, 1);
  ASSERT_FALSE(sink.all.empty());
  EXPECT_EQ(sink.all.back().t, 0.0);
}

TEST(DrumJobStop, StopDuringFillingStopsBeforeAnySample) {
  const auto job = resolve(jobtest::tiny_drum_job());
  jobtest::MemorySink sink;
  sink.stop_after_samples = 0;  // at the first poll
  EXPECT_THROW(job::run_drum_job(job, sink), job::JobStopped);
  EXPECT_EQ(sink.polls, 1);
  EXPECT_TRUE(sink.all.empty());
  EXPECT_TRUE(sink.frames.empty());
}

// A study coordinator grows a running job's threads as its queue drains (RunControl::
// threads_now, polled between chunks of steps): a job whose thread count changes every chunk,
// 1 -> 2 -> 3 -> 1 ..., gives the samples and beds of one that ran on one thread throughout.
TEST(DrumJobDeterminism, ChangingTheThreadsMidRunChangesNoBit) {
  json j = jobtest::tiny_drum_job();
  j["rotation"]["duration"] = 0.2;
  j["sampling"]["every"] = 0.1;
  j["snapshots"] = {{"every", 0.1}, {"pictures", false}};
  const auto job = resolve(j);
  jobtest::MemorySink serial;
  job::run_drum_job(job, serial);
  jobtest::MemorySink changing;
  job::RunControl control;
  int polls = 0;
  control.threads_now = [&polls] { return 1 + (++polls % 3); };
  job::run_drum_job(job, changing, control);
  EXPECT_GT(polls, 10) << "polled between chunks";
  ASSERT_FALSE(serial.all.empty());
  ASSERT_EQ(serial.all.size(), changing.all.size());
  for (std::size_t i = 0; i < serial.all.size(); ++i) {
    EXPECT_EQ(std::memcmp(&serial.all[i].value, &changing.all[i].value, sizeof(double)), 0)
        << serial.all[i].index << " " << serial.all[i].region;
  }
  ASSERT_EQ(serial.frames.size(), changing.frames.size());
  for (std::size_t k = 0; k < serial.frames.size(); ++k) {
    ASSERT_EQ(serial.frames[k].positions.size(), changing.frames[k].positions.size());
    EXPECT_EQ(std::memcmp(serial.frames[k].positions.data(), changing.frames[k].positions.data(),
                          serial.frames[k].positions.size() * sizeof(jobtest::Vec3)),
              0);
  }
}

TEST(DrumJobDeterminism, TwoRunsGiveBitIdenticalSamplesAndBeds) {
  json j = jobtest::tiny_drum_job();
  j["rotation"]["duration"] = 0.2;
  j["sampling"]["every"] = 0.1;
  j["snapshots"] = {{"every", 0.1}, {"pictures", false}};
  const auto job = resolve(j);
  jobtest::MemorySink a;
  jobtest::MemorySink b;
  const auto sa = job::run_drum_job(job, a);
  const auto sb = job::run_drum_job(job, b);
  EXPECT_EQ(sa.steps, sb.steps);
  ASSERT_EQ(a.all.size(), b.all.size());
  ASSERT_FALSE(a.all.empty());
  for (std::size_t i = 0; i < a.all.size(); ++i) {
    EXPECT_EQ(a.all[i].index, b.all[i].index);
    EXPECT_EQ(a.all[i].region, b.all[i].region);
    EXPECT_EQ(std::memcmp(&a.all[i].t, &b.all[i].t, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a.all[i].value, &b.all[i].value, sizeof(double)), 0)
        << a.all[i].index << " " << a.all[i].region << " " << a.all[i].value << " vs "
        << b.all[i].value;
  }
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.frames[k].ids, b.frames[k].ids);
    ASSERT_EQ(a.frames[k].positions.size(), b.frames[k].positions.size());
    EXPECT_EQ(std::memcmp(a.frames[k].positions.data(), b.frames[k].positions.data(),
                          a.frames[k].positions.size() * sizeof(jobtest::Vec3)),
              0);
  }
  // The bed moved between the first frame and the last (identical frames are not a frozen bed):
  // some bead, found by id, went more than a millimetre.
  ASSERT_GE(a.frames.size(), 2u);
  const auto& first = a.frames.front();
  const auto& last = a.frames.back();
  std::map<std::uint32_t, jobtest::Vec3> start;
  for (std::size_t i = 0; i < first.ids.size(); ++i) start[first.ids[i]] = first.positions[i];
  double moved = 0.0;
  for (std::size_t i = 0; i < last.ids.size(); ++i) {
    moved = std::max(moved, (last.positions[i] - start.at(last.ids[i])).norm());
  }
  EXPECT_GT(moved, 1e-3);
}

}  // namespace
