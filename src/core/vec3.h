#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace drumix {

// Positions, velocities and directions in metres, m/s, or unitless (directions).
using Vec3 = Eigen::Vector3d;

}  // namespace drumix
