#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/vec3.h"

namespace geometry {

using drumix::Vec3;

// Triangles read from an STL file, in metres after scaling.
struct StlMesh {
  std::vector<std::array<Vec3, 3>> triangles;
  std::size_t skipped_degenerate = 0;  // zero-area facets left out
  bool binary = false;
};

// Reads an ASCII or binary STL file, multiplying every coordinate by `scale` (e.g. 0.001 for a
// file in mm). A file is binary when its size is exactly 84 + 50·n bytes, n being the count at
// byte 80 (a "solid" header alone proves nothing: many binary exporters write one); otherwise it
// must be ASCII: start with "solid" and hold no NUL byte. Facet normals are ignored; degenerate
// (zero-area) facets are skipped and counted. Throws drumix::Error naming the file and the line
// (ASCII) or byte offset (binary) for a missing or unreadable file, a truncated file, a non-numeric
// or non-finite coordinate, or a bad keyword; and for a scale that is not finite and positive.
StlMesh read_stl(const std::string& path, double scale = 1.0);

}  // namespace geometry
