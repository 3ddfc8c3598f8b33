#pragma once

#include <string>

#include "contact/materials.h"

namespace contact {

// Rayleigh time of a sphere of radius R [m]:
//   t_R = π R √(ρ/G) / (0.1631 ν + 0.8766)  [s],  G = Y / (2(1+ν)).
// The usual DEM time-step guide takes a fraction (e.g. 20 %) of the smallest t_R.
// Throws drumix::Error when R <= 0 or the material fails check_material's basic checks
// (ρ > 0, Y > 0, 0 <= ν <= 0.5; LIGGGHTS' limits on Y are not applied here).
double rayleigh_time(const Material& material, double radius, const std::string& where = "");

}  // namespace contact
