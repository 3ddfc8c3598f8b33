// Particle files as LIGGGHTS/LAMMPS text dumps, and the format detection of --format auto.
#include "fuzz_input.h"
#include "mixing/particle_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_input(data, size, "bed.dump");
  const auto format = size > 0 && data[0] % 2 ? mixing::ParticleFileFormat::kAuto
                                              : mixing::ParticleFileFormat::kLiggghts;
  return fuzz::run([&] { mixing::read_particle_file(path, format); });
}
