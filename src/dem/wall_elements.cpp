#include "dem/wall_elements.h"

#include <string>
#include <unordered_map>

#include "core/error.h"

namespace dem {

WallElements collect_wall_elements(const std::vector<Wall>& walls) {
  WallElements out;
  for (std::uint32_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    if (!wall.history_groups.empty() && wall.history_groups.size() != wall.elements.size()) {
      throw drumix::Error("wall '" + wall.name + "'", "one history group per element needed");
    }
    // This wall's groups so far, by their number within the wall (a search of out.groups for
    // each element made loading a mesh grow with the square of its triangles).
    std::unordered_map<std::uint32_t, std::uint32_t> group_of_local;
    for (std::uint32_t e = 0; e < wall.elements.size(); ++e) {
      const std::uint32_t local = wall.history_groups.empty() ? e : wall.history_groups[e];
      WallElementRef ref{wall.elements[e], w, 0, geometry::body_bounds(wall.elements[e]),
                         geometry::invariant_under(wall.elements[e], wall.motion)};
      const auto [it, added] =
          group_of_local.try_emplace(local, static_cast<std::uint32_t>(out.groups.size()));
      ref.group = it->second;
      if (added) out.groups.emplace_back(w, local);
      out.elements.push_back(ref);
      out.distance_bounds.push_back(geometry::distance_bound(wall.elements[e]));
      out.wall_of.push_back(w);
    }
  }
  out.moving_bounds.assign(walls.size(), geometry::Aabb::empty());
  for (const auto& e : out.elements) {
    if (!e.invariant) out.moving_bounds[e.wall].expand(e.body_bounds);
  }
  return out;
}

void update_wall_poses(const std::vector<Wall>& walls, double time, std::vector<WallPose>& poses) {
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const auto& wall = walls[w];
    WallPose& pose = poses[w];
    pose.active = time < wall.removal_time;
    pose.moving = !wall.motion.is_static();
    if (pose.moving) {
      pose.rotation = wall.motion.rotation(time);
      pose.angular_speed = wall.motion.spin.angular_speed(time);
    }
  }
}

}  // namespace dem
