// Particle files as CSV (drumix index FILE --format csv).
#include "fuzz_input.h"
#include "mixing/particle_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_input(data, size, "bed.csv");
  return fuzz::run([&] { mixing::read_particle_file(path, mixing::ParticleFileFormat::kCsv); });
}
