#pragma once

#include <string>
#include <variant>

#include "core/vec3.h"
#include "mixing/particle_bed.h"

namespace mixing {

// A straight line: the drum's axis. `direction` need not be normalised.
struct Axis {
  drumix::Vec3 origin = drumix::Vec3::Zero();
  drumix::Vec3 direction = drumix::Vec3::UnitY();
};

// Centres whose distance from the axis lies in [r_min, r_max] [m].
struct RadialShell {
  double r_min = 0.0;
  double r_max = 0.0;
};

// Centres within `depth` [m] of the drum wall, the wall radius being the largest
// (distance from axis + particle radius) over the bed: "within two diameters of the wall".
struct NearWall {
  double depth = 0.0;
};

// Centres whose coordinate along the axis (from its origin) lies in [s_min, s_max] [m].
struct AxialSlab {
  double s_min = 0.0;
  double s_max = 0.0;
};

// The middle `fraction` (0 < fraction <= 1) of the bed's axial extent, e.g. 0.2 for the central
// 20 % of the width. The extent is that of the centres along the axis.
struct MiddleSlab {
  double fraction = 0.2;
};

// Centres inside an axis-aligned box [m].
struct Box {
  drumix::Vec3 lower = drumix::Vec3::Zero();
  drumix::Vec3 upper = drumix::Vec3::Zero();
};

using RegionShape = std::variant<RadialShell, NearWall, AxialSlab, MiddleSlab, Box>;

// A named region of the bed; shapes that refer to an axis use `axis`.
struct Region {
  std::string name;
  RegionShape shape;
  Axis axis;
};

// The particles of `bed` whose centres lie in `region`, in bed order. Throws drumix::Error for a
// degenerate region (zero axis, empty interval).
Selection select_region(const ParticleBed& bed, const Region& region);

// Distance of `point` from the axis, and its coordinate along it.
double radial_distance(const Axis& axis, const drumix::Vec3& point);
double axial_coordinate(const Axis& axis, const drumix::Vec3& point);

// Checks the region's parameters; throws drumix::Error naming the region.
void validate_region(const Region& region);

}  // namespace mixing
