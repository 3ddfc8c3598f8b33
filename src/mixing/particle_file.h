#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mixing/particle_bed.h"
#include "mixing/species_map.h"

namespace mixing {

enum class ParticleFileFormat {
  kAuto,      // a dump if the first non-blank line starts with "ITEM:", else CSV
  kCsv,       // header naming columns x, y, z, type, radius (any order, extra columns ignored)
  kLiggghts,  // LIGGGHTS/LAMMPS text dump, one or more timesteps
};

// "auto", "csv", "liggghts" (also "lammps", "dump"); throws drumix::Error otherwise.
ParticleFileFormat parse_particle_file_format(const std::string& name);

// One bed read from a file: a CSV file gives one frame, a dump one frame per timestep.
struct ParticleFrame {
  std::optional<long long> timestep;  // dumps only
  std::size_t line = 0;               // 1-based line where the frame starts (for messages)
  ParticleBed bed;
};

// Reads every frame of `path`. Particle types become species through `species` (resolved once
// over all types in the file, so a species means the same in every frame). Throws drumix::Error
// located as "FILE:LINE" for every malformed input: a missing file or column, a field that is not
// a number, a NaN or infinite coordinate, a non-positive radius, a row with the wrong number of
// fields, an empty file, a frame with a single species.
std::vector<ParticleFrame> read_particle_file(const std::string& path, ParticleFileFormat format,
                                              const SpeciesMap& species = {});

}  // namespace mixing
