#include "dem/drum.h"

#include <cmath>
#include <numbers>

namespace dem {

namespace {

using drumix::Vec3;

geometry::WallMotion drum_motion(const DrumShape& drum) {
  geometry::WallMotion motion;
  motion.origin = Vec3::Zero();
  motion.axis = Vec3::UnitY();
  motion.spin = drum.spin;
  return motion;
}

}  // namespace

std::vector<Wall> drum_walls(const DrumShape& drum) {
  Wall shell;
  shell.name = "drum";
  shell.material = drum.material;
  shell.motion = drum_motion(drum);
  shell.elements = {
      geometry::InnerCylinder{Vec3::Zero(), Vec3::UnitY(), drum.radius, 0.0, drum.width},
      geometry::Disk{Vec3::Zero(), Vec3::UnitY(), drum.radius},
      geometry::Disk{Vec3(0.0, drum.width, 0.0), -Vec3::UnitY(), drum.radius}};
  std::vector<Wall> walls{shell};
  if (drum.shaft_radius <= 0.0 && drum.paddles.empty()) return walls;

  Wall internals;
  internals.name = "paddles";
  internals.material = drum.material;
  internals.motion = drum_motion(drum);
  if (drum.shaft_radius > 0.0) {
    internals.elements.push_back(
        geometry::OuterCylinder{Vec3::Zero(), Vec3::UnitY(), drum.shaft_radius, 0.0, drum.width});
  }
  for (const Paddle& paddle : drum.paddles) {
    const double angle = paddle.angle_deg * std::numbers::pi / 180.0;
    const Vec3 radial(std::cos(angle), 0.0, std::sin(angle));
    // The plate's root is sunk half into the shaft so that no seam is left between them.
    const double root = 0.5 * drum.shaft_radius;
    const double tip = drum.shaft_radius + paddle.length;
    geometry::OrientedBox box;
    box.center = 0.5 * (root + tip) * radial + Vec3(0.0, 0.5 * drum.width, 0.0);
    box.half_extents =
        Vec3(0.5 * (tip - root), 0.5 * paddle.span * drum.width, 0.5 * paddle.thickness);
    box.axes.col(0) = radial;
    box.axes.col(1) = Vec3::UnitY();
    box.axes.col(2) = radial.cross(Vec3::UnitY());
    internals.elements.push_back(box);
  }
  walls.push_back(std::move(internals));
  return walls;
}

Wall splitter_wall(const DrumShape& drum, SplitterPlane plane, double thickness,
                   double removal_time) {
  Wall splitter;
  splitter.name = "splitter";
  splitter.material = drum.material;
  splitter.removal_time = removal_time;
  geometry::OrientedBox box;
  box.center = Vec3(0.0, 0.5 * drum.width, 0.0);
  // It spans the drum with a margin; what lies outside the drum is never touched.
  if (plane == SplitterPlane::kVertical) {
    box.half_extents = Vec3(0.5 * thickness, 0.5 * drum.width, drum.radius);
  } else {
    box.half_extents = Vec3(drum.radius, 0.5 * thickness, drum.radius);
  }
  splitter.elements = {box};
  return splitter;
}

bool clear_of_walls(const std::vector<Wall>& walls, const Vec3& centre, double radius,
                    double clearance) {
  const double reach = radius + clearance;
  for (const Wall& wall : walls) {
    for (const auto& element : wall.elements) {
      const auto contact = geometry::closest_point(element, centre, reach);
      if (contact && (contact->inside || contact->distance < reach)) return false;
    }
  }
  return true;
}

}  // namespace dem
