// Study files: JSON, schema, design expansion, every job's resolution.
#include "fuzz_input.h"
#include "study/study_spec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_input(data, size, "study.json");
  return fuzz::run([&] { study::load_study(path); });
}
