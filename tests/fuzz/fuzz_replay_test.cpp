// The inputs libFuzzer found (fuzz/regressions/<target>/, one file each) and the seed corpus
// (fuzz/seeds/<target>/), replayed through the readers the fuzz targets drive: every one is
// either read or refused with drumix::Error, the answer a user gets as exit code 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include "core/error.h"
#include "job/scene_job.h"
#include "mixing/particle_file.h"
#include "store/checkpoint_file.h"
#include "study/drum_job.h"
#include "study/study_spec.h"

namespace {

namespace fs = std::filesystem;

struct Reader {
  const char* file_name;  // the input is copied to this name (readers look at extensions)
  std::function<void(const std::string&)> read;
};

// The drum file at `path` (scratch/drums/fuzzed.json), named by a job beside its folder and
// with an STL mesh there for its lists to name, as fuzz/fuzz_drum_loader.cpp reads it.
void load_drum_file(const std::string& path) {
  const fs::path drums = fs::path(path).parent_path();
  std::ofstream(drums / "drum.stl")
      << "solid b\nfacet normal 0 0 1\nouter loop\nvertex 0.02 0.01 -0.05\n"
         "vertex 0.05 0.01 -0.05\nvertex 0.05 0.09 -0.05\nendloop\nendfacet\nendsolid b\n";
  const fs::path job = drums.parent_path() / "job.json";
  std::ofstream(job)
      << R"({"kind": "drum", "name": "fuzzed", "drum": "fuzzed", "bed": {"counts": [10, 10]}})";
  study::load_drum_job(job.string());
}

const std::map<std::string, Reader>& readers() {
  static const std::map<std::string, Reader> all = {
      {"study_loader", {"study.json", [](const std::string& p) { study::load_study(p); }}},
      {"job_loader", {"job.json", [](const std::string& p) { study::load_drum_job(p); }}},
      {"scene_loader", {"scene.json", [](const std::string& p) { job::load_scene_job(p); }}},
      {"drum_loader", {"drums/fuzzed.json", [](const std::string& p) { load_drum_file(p); }}},
      {"particle_csv",
       {"bed.csv",
        [](const std::string& p) {
          mixing::read_particle_file(p, mixing::ParticleFileFormat::kCsv);
        }}},
      {"particle_dump",
       {"bed.dump",
        [](const std::string& p) {
          mixing::read_particle_file(p, mixing::ParticleFileFormat::kLiggghts);
          mixing::read_particle_file(p, mixing::ParticleFileFormat::kAuto);
        }}},
      {"checkpoint_reader",
       {"checkpoint.h5", [](const std::string& p) { store::read_checkpoint(p); }}},
  };
  return all;
}

// Every input of fuzz/<kind>/<target>/, through the target's reader.
int replay(const char* kind) {
  const fs::path root = fs::path(DRUMIX_SOURCE_DIR) / "fuzz" / kind;
  const fs::path scratch =
      fs::temp_directory_path() / ("drumix-fuzz-replay-" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  int inputs = 0;
  for (const auto& [target, reader] : readers()) {
    if (!fs::is_directory(root / target)) continue;
    for (const auto& entry : fs::directory_iterator(root / target)) {
      const fs::path copy = scratch / reader.file_name;
      fs::create_directories(copy.parent_path());
      fs::copy_file(entry.path(), copy, fs::copy_options::overwrite_existing);
      ++inputs;
      try {
        reader.read(copy.string());
      } catch (const drumix::Error&) {
        // bad input's documented answer, exit code 2 for the user
      } catch (const std::exception& e) {
        ADD_FAILURE() << target << ": " << entry.path() << ": not a drumix::Error: " << e.what();
      }
    }
  }
  fs::remove_all(scratch);
  return inputs;
}

// Every file of the folder, counted apart from the replay, so that a reader or a folder the
// replay skips cannot pass unseen.
int files_in(const char* kind) {
  int files = 0;
  for (const auto& entry :
       fs::recursive_directory_iterator(fs::path(DRUMIX_SOURCE_DIR) / "fuzz" / kind)) {
    files += entry.is_regular_file() ? 1 : 0;
  }
  return files;
}

TEST(FuzzReplay, EveryFoundInputIsReadOrRefusedCleanly) {
  // fuzz/regressions/checkpoint_reader/ holds one: a replay that finds no input is broken.
  const int files = files_in("regressions");
  EXPECT_GE(files, 1);
  EXPECT_EQ(replay("regressions"), files) << "every regression input is replayed";
}

TEST(FuzzReplay, TheSeedCorpusIsReadOrRefusedCleanly) {
  const int files = files_in("seeds");
  EXPECT_GE(files, 6);
  EXPECT_EQ(replay("seeds"), files) << "every seed is replayed";
}

}  // namespace
