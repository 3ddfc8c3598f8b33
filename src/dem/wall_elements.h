#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/vec3.h"
#include "dem/scene.h"
#include "geometry/aabb.h"
#include "geometry/distance_bound.h"
#include "geometry/element.h"

namespace dem {

// A wall element with what the contact loops need to find its wall and its history key.
struct WallElementRef {
  geometry::WallElement element;
  std::uint32_t wall = 0;
  std::uint32_t group = 0;  // index into WallElements::groups
  geometry::Aabb body_bounds;
  bool invariant = false;  // the wall's motion leaves its surface in place
};

// Where a wall is at the current time.
struct WallPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double angular_speed = 0.0;
  bool active = true;
  bool moving = false;

  // World point x in the wall's body frame (its elements' frame), for a wall turning about
  // `origin`: the engine's contacts and the candidate search use the same expression, so both
  // agree on who is within reach.
  // (Each step evaluated on its own: GCC does not inline Eigen's product of a nested
  // expression, and the contact loops call this once per near candidate. The same operations.)
  drumix::Vec3 to_body(const drumix::Vec3& origin, const drumix::Vec3& x) const {
    if (!moving) return x;
    const drumix::Vec3 offset = x - origin;
    const drumix::Vec3 turned = rotation.transpose() * offset;
    return origin + turned;
  }
};

// The elements of all walls in one array, wall by wall, and the contact-history groups they
// form: a particle keeps one history per group it is near, so that a bead sliding from one
// triangle of a flat surface to the next keeps its tangential history.
struct WallElements {
  std::vector<WallElementRef> elements;
  // Per element, a cheap lower bound of a point's distance to it (body frame), apart from the
  // elements so that the contact loops' first test reads 128 bytes instead of the whole element.
  std::vector<geometry::DistanceBound> distance_bounds;
  std::vector<std::uint32_t> wall_of;  // per element, its wall (elements[e].wall, packed)
  // (wall, group within the wall), in the order of their first element.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> groups;
  // Per wall, the body-frame bounds of the elements its motion moves: one displacement bound
  // per wall and step instead of one per element (an STL drum has thousands).
  std::vector<geometry::Aabb> moving_bounds;
};

// Throws drumix::Error when a wall's history groups do not match its elements.
WallElements collect_wall_elements(const std::vector<Wall>& walls);

// Each wall's pose at `time`, into poses (one per wall).
void update_wall_poses(const std::vector<Wall>& walls, double time, std::vector<WallPose>& poses);

}  // namespace dem
