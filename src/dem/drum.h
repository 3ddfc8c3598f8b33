#pragma once

#include <vector>

#include "dem/scene.h"

namespace dem {

// A horizontal drum in the drum frame of the LIGGGHTS anchors: axis +y through x = z = 0, the
// inside spanning y in [0, width], gravity along −z.
struct DrumShape {
  double radius = 0.14;        // inner radius [m]
  double width = 0.14;         // inner axial length [m]
  std::size_t material = 0;    // wall material index
  geometry::SpinProfile spin;  // rotation about +y
};

// The drum's own walls: the inner cylinder and the two end disks, rotating together. Both are
// unchanged by the rotation, so the drum's turning never forces a neighbour rebuild.
std::vector<Wall> drum_walls(const DrumShape& drum);

}  // namespace dem
