// Generic scene files (drumix simulate SCENE.json): JSON, schema, species, walls, insertion.
#include "fuzz_input.h"
#include "job/scene_job.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_input(data, size, "scene.json");
  return fuzz::run([&] { job::load_scene_job(path); });
}
