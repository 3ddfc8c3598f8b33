#pragma once

#include <numbers>

namespace job {

// The angular speed [rad/s] of `rpm` revolutions per minute: how a drum job's rotation and a
// scene file's wall rotation, both given in rpm, reach the engine.
inline double angular_speed_of_rpm(double rpm) { return rpm * 2.0 * std::numbers::pi / 60.0; }

}  // namespace job
