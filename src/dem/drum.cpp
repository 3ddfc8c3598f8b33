#include "dem/drum.h"

namespace dem {

std::vector<Wall> drum_walls(const DrumShape& drum) {
  geometry::WallMotion motion;
  motion.origin = drumix::Vec3::Zero();
  motion.axis = drumix::Vec3::UnitY();
  motion.spin = drum.spin;
  Wall shell;
  shell.name = "drum";
  shell.material = drum.material;
  shell.motion = motion;
  shell.elements = {
      geometry::InnerCylinder{drumix::Vec3::Zero(), drumix::Vec3::UnitY(), drum.radius, 0.0,
                              drum.width},
      geometry::Disk{drumix::Vec3::Zero(), drumix::Vec3::UnitY(), drum.radius},
      geometry::Disk{drumix::Vec3(0.0, drum.width, 0.0), -drumix::Vec3::UnitY(), drum.radius}};
  return {shell};
}

}  // namespace dem
