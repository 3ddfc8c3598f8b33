#pragma once

#include <vector>

#include "dem/scene.h"

namespace dem {

// A thin flat plate on the drum's shaft, spanning the drum's width.
struct Paddle {
  double angle_deg = 0.0;  // direction from the axis at rest, from +x towards +z [deg]
  double length = 0.0;     // radial length from the shaft surface [m]
  double thickness = 0.0;  // [m]
  double span = 1.0;       // share of the drum's width it spans, centred at mid-width
};

// A horizontal drum in the drum frame of the LIGGGHTS anchors: axis +y through x = z = 0, the
// inside spanning y in [0, width], gravity along −z.
struct DrumShape {
  double radius = 0.14;        // inner radius [m]
  double width = 0.14;         // inner axial length [m]
  std::size_t material = 0;    // wall material index
  geometry::SpinProfile spin;  // rotation about +y
  double shaft_radius = 0.0;   // central shaft [m]; 0: none
  std::vector<Paddle> paddles;
};

// The drum's own walls: "drum" (the inner cylinder and the two end disks) and, when there are
// internals, "paddles" (the shaft and one box per paddle), all rotating together. The drum
// proper is unchanged by the rotation, so its turning never forces a neighbour rebuild; only the
// paddles do.
std::vector<Wall> drum_walls(const DrumShape& drum);

// Where the two species are kept apart while the drum fills.
enum class SplitterPlane {
  kVertical,  // the vertical plane through the axis (x = 0): side-by-side loading
  kAxial,     // the plane y = width / 2: one species in each half of the drum's length
};

// A thin two-sided plate across the whole drum in that plane, removed at `removal_time`.
Wall splitter_wall(const DrumShape& drum, SplitterPlane plane, double thickness,
                   double removal_time);

// True when a sphere of `radius` at `centre` keeps `clearance` [m] from every element of the
// walls, in their pose at rest (t = 0): where insertion may put a bead.
bool clear_of_walls(const std::vector<Wall>& walls, const drumix::Vec3& centre, double radius,
                    double clearance);

}  // namespace dem
