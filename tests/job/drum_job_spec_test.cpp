// The drum job's spec: bead counts of the fill rule (through the library and through
// `drumix simulate --dry-run`), resolution of defaults and errors that name file and pointer.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <regex>
#include <string>

#include "core/error.h"
#include "job_test_support.h"
#include "study/drum_job.h"
#include "study/library_folders.h"
#include "study/packing_table.h"

namespace {

namespace fs = std::filesystem;
using jobtest::json;
using jobtest::kPi;
using jobtest::resolve;
using jobtest::sphere_volume;
using ::testing::HasSubstr;

// The fill rule written out: per species floor(fill x packing x V_free x share / v_bead), V_free
// the drum's volume less shaft and paddles (v_free; the whole cylinder of D x W by default).
std::array<std::size_t, 2> expected_counts(double D, double W, double fill, double packing,
                                           std::array<double, 2> d, double ratio = 1.0,
                                           double v_free = 0.0) {
  const double v_drum = v_free > 0.0 ? v_free : kPi * 0.25 * D * D * W;
  const double share0 = ratio / (1.0 + ratio);
  const double n0 = fill * packing * v_drum * share0 / sphere_volume(d[0]);
  const double n1 = fill * packing * v_drum * (1.0 - share0) / sphere_volume(d[1]);
  // The floor is only unambiguous when the exact count is not within rounding of an integer.
  EXPECT_GT(n0 - std::floor(n0), 1e-6);
  EXPECT_GT(n1 - std::floor(n1), 1e-6);
  return {static_cast<std::size_t>(std::floor(n0)), static_cast<std::size_t>(std::floor(n1))};
}

// The packing the shipped calibration table gives the bed of `job`, looked up here by hand.
double table_packing(const study::DrumJob& job) {
  const auto path = study::find_packing_table(jobtest::inline_path());
  EXPECT_TRUE(path);
  study::PackingKey key;
  key.material = "glass";
  const double large = std::max(job.bed.diameters[0], job.bed.diameters[1]);
  key.size_ratio = std::min(job.bed.diameters[0], job.bed.diameters[1]) / large;
  const auto packing =
      study::calibrated_packing(study::read_packing_table(*path), key, large / job.drum.diameter);
  EXPECT_TRUE(packing) << key.describe();
  return packing.value_or(0.0);
}

// Runs a shell command; its stdout, and its exit status in `status`.
std::string run(const std::string& command, int& status) {
  std::string out;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) {
    status = -1;
    return out;
  }
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  status = ::pclose(pipe);
  return out;
}

// The counts `drumix simulate FILE --dry-run` prints ("N0 + N1 beads of ...").
std::array<std::size_t, 2> dry_run_counts(const json& job, const std::string& name) {
  const fs::path folder = jobtest::fresh_folder("dry-" + name);
  const fs::path file = folder / (name + ".json");
  std::ofstream(file) << job.dump(2);
  int status = 0;
  const std::string out = run(std::string(DRUMIX_BINARY) + " simulate '" + file.string() +
                                  "' --dry-run --out '" + (folder / "out").string() + "'",
                              status);
  EXPECT_EQ(status, 0) << out;
  std::smatch m;
  const std::regex counts(R"((\d+) \+ (\d+) beads of)");
  EXPECT_TRUE(std::regex_search(out, m, counts)) << out;
  // A dry run runs nothing, so it writes no output folder.
  EXPECT_FALSE(fs::exists(folder / "out")) << out;
  fs::remove_all(folder);
  if (m.empty()) return {0, 0};
  return {std::stoul(m[1].str()), std::stoul(m[2].str())};
}

// --- counts of the full-size study drum ------------------------------------------------------

TEST(DrumJobCounts, FullSizeMonoAndBiMatchTheFillRuleThroughDryRun) {
  // The study's drum (280 x 140 mm, 70 % fill, the calibrated packing of each bed): mono 10 + 10
  // mm, bi 10 + 5 mm. The dry run builds the engine with the first batch, so this is the real
  // drum (~1 s).
  const json mono = {{"kind", "drum"}, {"drum", "ordinary"}};
  const json bi = {{"kind", "drum"}, {"drum", "ordinary"}, {"bed", {{"dispersity", "bi"}}}};
  const auto mono_job = resolve(mono);
  const auto bi_job = resolve(bi);
  const double mono_packing = table_packing(mono_job);
  const double bi_packing = table_packing(bi_job);
  EXPECT_DOUBLE_EQ(mono_job.bed.packing_fraction, mono_packing);
  EXPECT_DOUBLE_EQ(bi_job.bed.packing_fraction, bi_packing);
  const auto want_mono = expected_counts(0.28, 0.14, 0.7, mono_packing, {0.01, 0.01});
  const auto want_bi = expected_counts(0.28, 0.14, 0.7, bi_packing, {0.01, 0.005});
  EXPECT_EQ(dry_run_counts(mono, "mono"), want_mono);
  EXPECT_EQ(dry_run_counts(bi, "bi"), want_bi);
  EXPECT_EQ(mono_job.bed.counts, want_mono);
  EXPECT_EQ(bi_job.bed.counts, want_bi);
  // The rule's size by hand: 0.7 x packing x 8.62e-3 m3 / 2 / 5.236e-7 m3 = 5762 x packing.
  EXPECT_NEAR(static_cast<double>(want_mono[0]), 5762.3 * mono_packing, 1.0);
  EXPECT_NEAR(static_cast<double>(want_bi[1]), 8.0 * 5762.3 * bi_packing, 1.0);
}

TEST(DrumJobCounts, SpeciesSolidVolumesAreOneToOneWithinOneBead) {
  for (const char* dispersity : {"mono", "bi"}) {
    const auto job =
        resolve({{"kind", "drum"}, {"drum", "ordinary"}, {"bed", {{"dispersity", dispersity}}}});
    const double v0 = sphere_volume(job.bed.diameters[0]);
    const double v1 = sphere_volume(job.bed.diameters[1]);
    const double solid0 = job.bed.counts[0] * v0;
    const double solid1 = job.bed.counts[1] * v1;
    // Each species is rounded down separately, so they differ by less than one (larger) bead.
    EXPECT_LT(std::abs(solid0 - solid1), std::max(v0, v1)) << dispersity;
    // And neither exceeds its share of the requested solid volume (rounded down, never up).
    const double share = 0.5 * 0.7 * table_packing(job) * kPi * 0.14 * 0.14 * 0.14;
    EXPECT_LE(solid0, share * (1.0 + 1e-12)) << dispersity;
    EXPECT_LE(solid1, share * (1.0 + 1e-12)) << dispersity;
  }
}

TEST(DrumJobCounts, ConfigurationCGetsThePackingOfItsFreeVolume) {
  // The rule takes the free volume: the 8 paddles and the shaft of C take their volume out of
  // the bed, at the calibrated packing of the same beads in the ordinary drum.
  for (const char* dispersity : {"mono", "bi"}) {
    const json ordinary = {
        {"kind", "drum"}, {"drum", "ordinary"}, {"bed", {{"dispersity", dispersity}}}};
    json c = ordinary;
    c["drum"] = "C";
    const auto jo = resolve(ordinary);
    const auto jc = resolve(c);
    EXPECT_EQ(jc.drum.paddles.size(), 8u);
    EXPECT_DOUBLE_EQ(jc.bed.packing_fraction, jo.bed.packing_fraction);
    EXPECT_LT(jc.bed.counts[0], jo.bed.counts[0]) << dispersity;
    EXPECT_EQ(jc.bed.counts, expected_counts(0.28, 0.14, 0.7, jo.bed.packing_fraction,
                                             jo.bed.diameters, 1.0, study::free_volume(jc.drum)))
        << dispersity;
    // The free volume is smaller with internals, the drum volume is not: 8 plates 4 mm thick,
    // 4 of 100 mm and 4 of 60 mm, and a shaft of 10 mm radius, all 140 mm wide.
    EXPECT_NEAR(study::drum_volume(jc.drum) - study::free_volume(jc.drum),
                0.14 * (0.004 * (4 * 0.1 + 4 * 0.06) + kPi * 0.01 * 0.01), 1e-9);
    EXPECT_DOUBLE_EQ(study::drum_volume(jc.drum), study::drum_volume(jo.drum));
  }
}

TEST(DrumJobCounts, FillCountsUseThePackingFractionAndVolumeRatioOfTheSpec) {
  const auto job = resolve({{"kind", "drum"},
                            {"drum", "ordinary"},
                            {"bed",
                             {{"dispersity", "bi"},
                              {"packing_fraction", 0.62},
                              {"fill_fraction", 0.5},
                              {"volume_ratio", 2.0}}}});
  EXPECT_DOUBLE_EQ(job.bed.packing_fraction, 0.62);
  EXPECT_EQ(job.bed.counts, expected_counts(0.28, 0.14, 0.5, 0.62, {0.01, 0.005}, 2.0));
  EXPECT_EQ(study::fill_counts(job.drum, job.bed), job.bed.counts);
  // Volume ratio 2: species 0 holds twice the solid of species 1, within one large bead.
  const double solid0 = job.bed.counts[0] * sphere_volume(0.01);
  const double solid1 = job.bed.counts[1] * sphere_volume(0.005);
  EXPECT_LT(std::abs(solid0 - 2.0 * solid1), 2.0 * sphere_volume(0.01));
  EXPECT_EQ(job.bed.packing_source, "given");
  // Without packing_fraction the calibrated one applies.
  const auto calibrated = resolve({{"kind", "drum"}, {"drum", "ordinary"}});
  EXPECT_DOUBLE_EQ(calibrated.bed.packing_fraction, table_packing(calibrated));
}

TEST(DrumJobCounts, ExplicitCountsAreKept) {
  const auto job =
      resolve({{"kind", "drum"}, {"drum", "ordinary"}, {"bed", {{"counts", {7, 11}}}}});
  EXPECT_TRUE(job.bed.counts_given);
  EXPECT_EQ(job.bed.counts, (std::array<std::size_t, 2>{7, 11}));
}

TEST(DrumJobCli, BadJobExitsWithTwoNamingFileAndPointer) {
  const fs::path folder = jobtest::fresh_folder("cli-error");
  const fs::path file = folder / "bad.json";
  std::ofstream(file)
      << json{{"kind", "drum"}, {"drum", "ordinary"}, {"rotation", {{"rpm", -8}}}}.dump();
  int status = 0;
  const std::string out =
      run(std::string(DRUMIX_BINARY) + " simulate '" + file.string() + "' --dry-run", status);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 2) << out;  // bad input, as docs/commands.md says
  EXPECT_THAT(out, HasSubstr("drumix: " + file.string() + ": /rotation/rpm: ")) << out;
  fs::remove_all(folder);
}

// --- resolution -----------------------------------------------------------------------------

TEST(DrumJobResolution, DefaultsSpelledOutResolveTheSame) {
  const json bare = {{"kind", "drum"}, {"drum", "ordinary"}};
  const json spelled = {
      {"kind", "drum"},
      {"name", "something-else"},
      {"description", "labels are not part of the job's identity"},
      {"drum",
       {{"diameter", 0.28}, {"width", 0.14}, {"wall_material", "acrylic"}, {"shaft_radius", 0.0}}},
      {"bed",
       {{"dispersity", "mono"},
        {"diameters", {0.01, 0.01}},
        {"volume_ratio", 1.0},
        {"fill_fraction", 0.7},
        {"material", "glass"}}},
      {"contact",
       {{"normal", "hooke"},
        {"tangential", "history"},
        {"rolling_friction", 0.0},
        {"restitution", 0.67},
        {"friction", {{"bead_bead", 0.95}, {"bead_wall", 0.8}}},
        {"characteristic_velocity", 2.0}}},
      {"protocol",
       {{"splitter", "side-by-side"},
        {"fill", "poured"},
        {"fill_time", 1.0},
        {"settle_time", 1.0},
        {"rest_energy", 1e-4}}},
      {"rotation", {{"rpm", 8.0}, {"duration", 75.0}, {"ramp_time", 0.0}}},
      {"time_step", {{"rayleigh_fraction", 0.2}}},
      {"neighbour", {{"skin", 0.002}}},
      {"sampling",
       {{"every", 0.5},
        {"neighbours", 12},
        {"lacey_grids",
         {{{"cartesian", {5, 5, 5}}}, {{"cartesian", {10, 10, 10}}}, {{"cylindrical", {3, 8, 4}}}}},
        {"near_wall_diameters", 2.0},
        {"middle_fraction", 0.2}}},
      {"snapshots", {{"every", 5.0}, {"pictures", true}}},
      {"seed", 1}};
  const auto a = resolve(bare);
  json stated = spelled;
  // The calibrated packing given by hand is the same bed.
  stated["bed"]["packing_fraction"] = a.bed.packing_fraction;
  for (const json& spec : {spelled, stated}) {
    const auto b = resolve(spec);
    EXPECT_EQ(a.resolved, b.resolved) << a.resolved.dump(1) << "\n" << b.resolved.dump(1);
  }
  // The fill method is part of the job.
  json lattice = bare;
  lattice["protocol"] = {{"fill", "lattice"}};
  EXPECT_NE(resolve(lattice).resolved, a.resolved);
  // And a changed value changes it (the comparison above is not vacuous).
  json faster = bare;
  faster["rotation"] = {{"rpm", 9.0}};
  EXPECT_NE(resolve(faster).resolved, a.resolved);
  // The Rayleigh rule: 20 % of pi r sqrt(rho/G) / (0.1631 nu + 0.8766) for r = 5 mm glass.
  const double G = 1e7 / (2.0 * 1.22);
  const double rayleigh = kPi * 0.005 * std::sqrt(2700.0 / G) / (0.1631 * 0.22 + 0.8766);
  // 1e-12 relative: the same formula, evaluated in a different order.
  EXPECT_NEAR(a.time_step, 0.2 * rayleigh, 1e-12 * rayleigh);
  EXPECT_DOUBLE_EQ(a.resolved["time_step"]["value"].get<double>(), a.time_step);
}

TEST(DrumJobResolution, NoRollingFrictionResolvesToNoRollingModel) {
  const json base = {{"kind", "drum"}, {"drum", "ordinary"}};
  json zero = base;
  zero["contact"] = {{"rolling_friction", 0.0}, {"rolling_model", "epsd2"}};
  const auto j0 = resolve(zero);
  EXPECT_EQ(j0.contact.rolling, "none");
  EXPECT_EQ(j0.resolved["contact"]["rolling_model"], "none");
  EXPECT_EQ(j0.resolved, resolve(base).resolved);
  json some = base;
  some["contact"] = {{"rolling_friction", 0.1}};
  EXPECT_EQ(resolve(some).contact.rolling, "cdt");  // the documented default model
  some["contact"]["rolling_model"] = "epsd2";
  EXPECT_EQ(resolve(some).resolved["contact"]["rolling_model"], "epsd2");
}

TEST(DrumJobResolution, NoCohesionKeepsTheJobAndItsId) {
  const json base = {{"kind", "drum"}, {"drum", "ordinary"}};
  const auto plain = resolve(base);
  EXPECT_EQ(plain.contact.cohesion, "off");
  // The hashed text of a job without cohesion has no cohesion keys, so ids made before cohesion
  // existed stay.
  EXPECT_FALSE(plain.resolved["contact"].contains("cohesion"));
  EXPECT_FALSE(plain.resolved["contact"].contains("cohesion_energy_density"));
  json off = base;
  off["contact"] = {{"cohesion", "off"},
                    {"cohesion_energy_density", {{"bead_bead", 0.0}, {"bead_wall", 0.0}}}};
  EXPECT_EQ(resolve(off).resolved, plain.resolved);
  // sjkr with no energy density is no cohesion: the same job.
  json zero = base;
  zero["contact"] = {{"cohesion", "sjkr"}};
  EXPECT_EQ(resolve(zero).contact.cohesion, "off");
  EXPECT_EQ(resolve(zero).resolved, plain.resolved);
  json sticky = base;
  sticky["contact"] = {{"cohesion", "sjkr"}, {"cohesion_energy_density", {{"bead_bead", 2e5}}}};
  const auto cohesive = resolve(sticky);
  EXPECT_EQ(cohesive.contact.cohesion, "sjkr");
  EXPECT_EQ(cohesive.resolved["contact"]["cohesion"], "sjkr");
  EXPECT_EQ(cohesive.resolved["contact"]["cohesion_energy_density"]["bead_bead"], 2e5);
  EXPECT_EQ(cohesive.resolved["contact"]["cohesion_energy_density"]["bead_wall"], 0.0);
  EXPECT_NE(cohesive.resolved, plain.resolved);
}

TEST(DrumJobResolution, ScaledNamedDrumScalesEveryLength) {
  const auto job = resolve({{"kind", "drum"}, {"drum", {{"like", "C"}, {"scale", 0.5}}}});
  EXPECT_EQ(job.drum.name, "C");
  // Exact: a multiplication by 0.5.
  EXPECT_DOUBLE_EQ(job.drum.diameter, 0.14);
  EXPECT_DOUBLE_EQ(job.drum.width, 0.07);
  EXPECT_DOUBLE_EQ(job.drum.shaft_radius, 0.005);
  ASSERT_EQ(job.drum.paddles.size(), 8u);
  EXPECT_DOUBLE_EQ(job.drum.paddles[1].length, 0.05);
  EXPECT_DOUBLE_EQ(job.drum.paddles[1].thickness, 0.002);
  EXPECT_DOUBLE_EQ(job.drum.paddles[1].angle_deg, 67.5);  // angles are not lengths
}

TEST(DrumJobResolution, ShorterAndNarrowerPaddlesWithIdsKeptAtTheDefaults) {
  const auto plain = resolve({{"kind", "drum"}, {"drum", "C"}});
  const auto defaults =
      resolve({{"kind", "drum"},
               {"drum", {{"like", "C"}, {"paddle_length_scale", 1}, {"paddle_span", 1}}}});
  EXPECT_EQ(defaults.resolved, plain.resolved) << "the new keys at their defaults move no id";
  const auto half =
      resolve({{"kind", "drum"}, {"drum", {{"like", "C"}, {"paddle_length_scale", 0.5}}}});
  EXPECT_DOUBLE_EQ(half.drum.paddles[1].length, 0.05);      // 0.1 from the shaft surface, halved
  EXPECT_DOUBLE_EQ(half.drum.paddles[1].thickness, 0.004);  // thickness kept
  const auto middle = resolve({{"kind", "drum"}, {"drum", {{"like", "C"}, {"paddle_span", 0.5}}}});
  EXPECT_DOUBLE_EQ(middle.drum.paddles[0].span, 0.5);
  EXPECT_EQ(middle.resolved["drum"]["paddles"][0]["span"], 0.5);
  EXPECT_FALSE(plain.resolved["drum"]["paddles"][0].contains("span"));
  // Narrower paddles take less of the drum, so the bed gets more beads.
  EXPECT_GT(middle.bed.counts[0], plain.bed.counts[0]);
}

// A drum of jobs/drums/ style with an STL list, beside a job that names it, in a temporary folder.
struct MeshDrumFolder {
  explicit MeshDrumFolder(const std::string& name) {
    dir = fs::temp_directory_path() / ("drumix-stl-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir / "drums");
    std::ofstream(dir / "drums" / "mesh.json")
        << R"({"name": "mesh", "diameter": 0.2, "width": 0.1, "stl": ["baffle.stl"]})";
    write_mesh(0.02);
  }
  ~MeshDrumFolder() { fs::remove_all(dir); }
  void write_mesh(double x) const {
    std::ofstream(dir / "drums" / "baffle.stl")
        << "solid b\nfacet normal 0 0 1\nouter loop\nvertex " << x
        << " 0.01 -0.05\nvertex 0.05 0.01 -0.05\nvertex 0.05 0.09 -0.05\nendloop\nendfacet\n"
           "endsolid b\n";
  }
  study::DrumJob resolve_here() const {
    const json j = {{"kind", "drum"}, {"drum", "mesh"}, {"bed", {{"counts", {10, 10}}}}};
    return study::resolve_drum_job(study::JsonDocument{(dir / "job.json").string(), j}, j);
  }
  fs::path dir;
};

TEST(DrumJobResolution, ADrumFilesStlListIsReadAndHashedByContents) {
  const MeshDrumFolder here("here");
  const auto job = here.resolve_here();
  ASSERT_EQ(job.drum.stl_files.size(), 1u) << "the drum file's stl list is read";
  EXPECT_EQ(fs::path(job.drum.stl_files[0]), here.dir / "drums" / "baffle.stl");
  // The same files in another folder: the same resolved spec, so the same id.
  const MeshDrumFolder there("there");
  EXPECT_EQ(there.resolve_here().resolved, job.resolved);
  EXPECT_EQ(job.resolved.dump().find(here.dir.string()), std::string::npos) << "no path hashed";
  // An edited mesh is another job.
  there.write_mesh(0.03);
  EXPECT_NE(there.resolve_here().resolved, job.resolved);
  // A mesh the drum file names but that is missing: an error at the drum file's /stl/0.
  fs::remove(there.dir / "drums" / "baffle.stl");
  try {
    there.resolve_here();
    ADD_FAILURE() << "no error for a missing STL";
  } catch (const drumix::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("mesh.json: /stl/0: no such file")) << e.what();
  }
}

// Sets DRUMIX_LIBRARY_PATH for one test and puts back what the test run had (CTest gives every
// test the source tree's jobs/, DrumixModule.cmake).
class LibraryPath {
 public:
  explicit LibraryPath(const char* value) {
    if (const char* before = std::getenv(study::kLibraryPathVariable)) saved_ = before;
    if (value != nullptr) {
      ::setenv(study::kLibraryPathVariable, value, 1);
    } else {
      ::unsetenv(study::kLibraryPathVariable);
    }
  }
  ~LibraryPath() {
    if (saved_) {
      ::setenv(study::kLibraryPathVariable, saved_->c_str(), 1);
    } else {
      ::unsetenv(study::kLibraryPathVariable);
    }
  }
  LibraryPath(const LibraryPath&) = delete;
  LibraryPath& operator=(const LibraryPath&) = delete;

 private:
  std::optional<std::string> saved_;
};

TEST(DrumJobResolution, LibraryFoldersAreBesideTheFileThenTheLibraryPath) {
  const std::string jobs = (fs::path(DRUMIX_SOURCE_DIR) / "jobs").string();
  const LibraryPath path(("/first/library::" + jobs + ":/first/library").c_str());
  const auto folders = study::library_folders("/nowhere/at/all/job.json");
  EXPECT_EQ(folders,
            (std::vector<std::string>{"/nowhere/at/all", "/nowhere/at", "/first/library", jobs}));
  // A job anywhere finds the library the path names.
  const json j = {{"kind", "drum"}, {"drum", "A"}};
  EXPECT_EQ(study::resolve_drum_job(study::JsonDocument{"/nowhere/at/all/job.json", j}, j)
                .drum.paddles.size(),
            2u);
}

TEST(DrumJobResolution, WithoutALibraryPathOnlyTheFilesFoldersAreSearched) {
  const LibraryPath none(nullptr);
  EXPECT_EQ(study::library_folders("/nowhere/at/all/job.json"),
            (std::vector<std::string>{"/nowhere/at/all", "/nowhere/at"}));
  const json j = {{"kind", "drum"}, {"drum", "A"}};
  try {
    study::resolve_drum_job(study::JsonDocument{"/nowhere/at/all/job.json", j}, j);
    ADD_FAILURE() << "a drum found with no library";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), "/nowhere/at/all/job.json: /drum");
    EXPECT_EQ(e.message(),
              "no drum named 'A' (looked in /nowhere/at/all/drums, /nowhere/at/drums)");
  }
  // A job in the shipped jobs/ needs no path.
  EXPECT_EQ(study::load_drum_job(std::string(DRUMIX_SOURCE_DIR) + "/jobs/demo-job.json")
                .drum.paddles.size(),
            8u);
}

TEST(DrumJobResolution, ShippedDrumsAreTheFourConfigurations) {
  // job_physics_tests runs each of these; a new file in jobs/drums/ must be added there too.
  std::map<std::string, std::size_t> found;
  for (const auto& entry : fs::directory_iterator(fs::path(DRUMIX_SOURCE_DIR) / "jobs" / "drums")) {
    if (entry.path().extension() != ".json") continue;
    const std::string name = entry.path().stem().string();
    const auto job = resolve({{"kind", "drum"}, {"drum", name}});
    found[name] = job.drum.paddles.size();
    // The study's drum, every one: the paddles are all that differs.
    EXPECT_DOUBLE_EQ(job.drum.diameter, 0.28) << name;
    EXPECT_DOUBLE_EQ(job.drum.width, 0.14) << name;
    // Our own paddle geometry is an assumption, and each file says so.
    EXPECT_FALSE(job.drum.description.empty()) << name;
    for (const auto& p : job.drum.paddles) {
      // Thin plates that leave a gap of at least three 10 mm beads to the wall.
      EXPECT_LT(p.thickness, 0.01) << name;
      EXPECT_LE(job.drum.shaft_radius + p.length, job.drum.radius() - 0.03 + 1e-12) << name;
    }
  }
  EXPECT_EQ(found,
            (std::map<std::string, std::size_t>{{"ordinary", 0}, {"A", 2}, {"B", 4}, {"C", 8}}));
}

TEST(DrumJobResolution, LoadsTheDemoJob) {
  const auto job = study::load_drum_job(std::string(DRUMIX_SOURCE_DIR) + "/jobs/demo-job.json");
  EXPECT_EQ(job.name, "demo-job");
  EXPECT_EQ(job.drum.paddles.size(), 8u);
  EXPECT_GT(job.bed.counts[0], 0u);
  EXPECT_EQ(job.bed.counts[0], job.bed.counts[1]);  // mono 1:1: the same count per species
}

// --- errors name the file and the JSON pointer ------------------------------------------------

// The job `j` fails to resolve with a drumix::Error located at "FILE: pointer".
void expect_error_at(const json& j, const std::string& pointer, const std::string& words = "") {
  SCOPED_TRACE(j.dump());
  try {
    resolve(j);
    ADD_FAILURE() << "no error; expected one at " << pointer;
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), jobtest::inline_path() + ": " + pointer) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(jobtest::inline_path() + ": " + pointer + ": ")) << e.what();
    if (!words.empty()) {
      EXPECT_THAT(e.what(), HasSubstr(words));
    }
  }
}

json with(const std::string& pointer, const json& value) {
  json j = {{"kind", "drum"}, {"drum", "ordinary"}};
  j[json::json_pointer(pointer)] = value;
  return j;
}

TEST(DrumJobErrors, CohesionEnergyDensity) {
  expect_error_at(with("/contact/cohesion_energy_density", {{"bead_bead", -1e5}}),
                  "/contact/cohesion_energy_density/bead_bead");
  expect_error_at(with("/contact/cohesion_energy_density", {{"bead_wall", 1e5}}),
                  "/contact/cohesion_energy_density", "no cohesion model uses it");
  expect_error_at(with("/contact/cohesion", "jkr"), "/contact/cohesion");
}

TEST(DrumJobErrors, UnknownDrumName) {
  expect_error_at({{"kind", "drum"}, {"drum", "nosuchdrum"}}, "/drum", "nosuchdrum");
  expect_error_at({{"kind", "drum"}, {"drum", {{"like", "nosuchdrum"}}}}, "/drum/like",
                  "nosuchdrum");
}

TEST(DrumJobErrors, UnknownMaterial) {
  expect_error_at(with("/bed/material", "unobtainium"), "/bed/material", "unobtainium");
  expect_error_at({{"kind", "drum"},
                   {"drum", {{"diameter", 0.1}, {"width", 0.03}, {"wall_material", "cheese"}}}},
                  "/drum", "cheese");
}

TEST(DrumJobErrors, FillFractionAboveOne) {
  expect_error_at(with("/bed/fill_fraction", 1.2), "/bed/fill_fraction");
}

TEST(DrumJobErrors, NegativeRpm) { expect_error_at(with("/rotation/rpm", -8.0), "/rotation/rpm"); }

TEST(DrumJobErrors, UnknownKeyIsAnError) {
  // A typo must not silently fall back to the default rpm.
  try {
    resolve(with("/rotation/rpmm", 8.0));
    ADD_FAILURE() << "a misspelt key was accepted";
  } catch (const drumix::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(jobtest::inline_path() + ": /rotation")) << e.what();
    EXPECT_THAT(e.what(), HasSubstr("rpmm")) << e.what();
  }
}

TEST(DrumJobErrors, PaddleReachingTheWall) {
  const json drum = {{"diameter", 0.1},
                     {"width", 0.03},
                     {"shaft_radius", 0.005},
                     {"paddles",
                      {{{"angle_deg", 0}, {"length", 0.02}, {"thickness", 0.002}},
                       {{"angle_deg", 90}, {"length", 0.06}, {"thickness", 0.002}}}}};
  expect_error_at({{"kind", "drum"}, {"drum", drum}, {"bed", {{"diameters", {0.005, 0.005}}}}},
                  "/drum/paddles/1/length");
  // Just short of the wall is fine: shaft 5 mm + 44 mm < R = 50 mm.
  json ok = drum;
  ok["paddles"][1]["length"] = 0.044;
  EXPECT_NO_THROW(
      resolve({{"kind", "drum"}, {"drum", ok}, {"bed", {{"diameters", {0.005, 0.005}}}}}));
}

TEST(DrumJobErrors, CountsAndFillFractionBoth) {
  expect_error_at(with("/bed", {{"counts", {10, 10}}, {"fill_fraction", 0.3}}), "/bed/counts");
}

TEST(DrumJobErrors, TimeStepAboveTheRayleighTime) {
  // r = 5 mm glass: Rayleigh time ~ 4.4e-4 s; 1e-3 s is beyond it, 1e-5 s is fine.
  expect_error_at(with("/time_step", {{"value", 1e-3}}), "/time_step/value", "Rayleigh");
  EXPECT_DOUBLE_EQ(resolve(with("/time_step", {{"value", 1e-5}})).time_step, 1e-5);
}

TEST(DrumJobErrors, SamplingLongerThanTheRotation) {
  json j = with("/rotation", {{"duration", 1.0}});
  j["sampling"] = {{"every", 2.0}};
  expect_error_at(j, "/sampling/every");
  j["sampling"]["every"] = 1.0;  // one sample at the end besides the one at 0: fine
  EXPECT_NO_THROW(resolve(j));
}

TEST(DrumJobErrors, SnapshotsEveryStepAndAbsurdSpeedsAreBeyondTheLimits) {
  // 75 s / 1e-9 s: a snapshot written and flushed every step.
  expect_error_at(with("/snapshots", {{"every", 1e-9}}), "/snapshots/every", "10000 snapshots");
  EXPECT_NO_THROW(resolve(with("/snapshots", {{"every", 0.0075}})));  // exactly 10 000
  expect_error_at(with("/rotation/rpm", 1e9), "/rotation/rpm", "limit of 1000 rpm");
  EXPECT_NO_THROW(resolve(with("/rotation/rpm", 1000.0)));
}

// valijson reads integers as signed: 2^64 - 1 was refused as "Expected number >= 0".
TEST(DrumJobResolution, TheLargestSeedIsASeed) {
  const auto job = resolve(with("/seed", std::numeric_limits<std::uint64_t>::max()));
  EXPECT_EQ(job.seed, std::numeric_limits<std::uint64_t>::max());
  expect_error_at(with("/seed", -1), "/seed");
}

TEST(DrumJobErrors, ErrorsInsideAStudyCarryThePointerPrefix) {
  const json j = with("/rotation/rpm", -1.0);
  try {
    study::resolve_drum_job(study::JsonDocument{"study.json", {{"base_job", j}}}, j, "/base_job");
    ADD_FAILURE() << "no error";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), "study.json: /base_job/rotation/rpm");
  }
}

}  // namespace
