#pragma once

#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "dem/particle_arrays.h"

namespace bench {

// A bed in the layout of the LIGGGHTS anchors' settled dumps (id type x y z radius; ids and types
// from 1), which engine_drum_bench --from-dump reads: so a bed drumix settled can be rotated by
// several builds, as LIGGGHTS' own is.
inline void write_bed_dump(const std::string& file, const dem::ParticleArrays& p) {
  std::FILE* out = std::fopen(file.c_str(), "w");
  if (!out) throw std::runtime_error("cannot write " + file);
  std::fprintf(out, "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n%zu\n", p.position.size());
  std::fprintf(out, "ITEM: BOX BOUNDS ff ff ff\n-0.15 0.15\n-0.01 0.15\n-0.15 0.15\n");
  std::fprintf(out, "ITEM: ATOMS id type x y z radius\n");
  for (std::size_t i = 0; i < p.position.size(); ++i) {
    std::fprintf(out, "%zu %d %.17g %.17g %.17g %.17g\n", static_cast<std::size_t>(p.id[i]) + 1,
                 p.species[i] + 1, p.position[i].x(), p.position[i].y(), p.position[i].z(),
                 p.radius[i]);
  }
  if (std::fclose(out) != 0) throw std::runtime_error("cannot write " + file);
}

}  // namespace bench
