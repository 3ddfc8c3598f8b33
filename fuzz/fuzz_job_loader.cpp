// Drum job files: JSON, schema, named drums and materials, bead counts, limits.
#include "fuzz_input.h"
#include "study/drum_job.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_input(data, size, "job.json");
  return fuzz::run([&] { study::load_drum_job(path); });
}
