// Drum files of jobs/drums/ style, with their STL lists: the input is the drum file, named by a
// job beside it, and a small STL mesh is there for a list to name (drum.stl), so that the
// reading of meshes (relative paths, missing files, contents hashed into the id) is driven too.
#include "fuzz_input.h"
#include "study/drum_job.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path dir =
        std::filesystem::path(fuzz::write_input(nullptr, 0, "unused")).parent_path() / "drum";
    std::filesystem::create_directories(dir / "drums");
    std::ofstream(dir / "drums" / "drum.stl")
        << "solid b\nfacet normal 0 0 1\nouter loop\nvertex 0.02 0.01 -0.05\n"
           "vertex 0.05 0.01 -0.05\nvertex 0.05 0.09 -0.05\nendloop\nendfacet\nendsolid b\n";
    std::ofstream(dir / "job.json")
        << R"({"kind": "drum", "name": "fuzzed", "drum": "fuzzed", "bed": {"counts": [10, 10]}})";
    return dir;
  }();
  std::ofstream(folder / "drums" / "fuzzed.json", std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return fuzz::run([&] { study::load_drum_job((folder / "job.json").string()); });
}
