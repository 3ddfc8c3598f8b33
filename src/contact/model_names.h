#pragma once

#include <string>
#include <string_view>

#include "contact/model_table.h"

namespace contact {

// The models of one contact, chosen by their LIGGGHTS names (contact/model_table.h); mapped to a
// ContactModel instantiation once, at job start.
struct ModelSelection {
  NormalModel normal = NormalModel::kHooke;
  TangentialModel tangential = TangentialModel::kHistory;
  RollingModel rolling = RollingModel::kNone;
  CohesionModel cohesion = CohesionModel::kOff;
};

// Name → enum, from the table. Throws drumix::Error naming `where` and listing the known names for
// an unknown one.
NormalModel parse_normal_model(std::string_view name, const std::string& where = "");
TangentialModel parse_tangential_model(std::string_view name, const std::string& where = "");
RollingModel parse_rolling_model(std::string_view name, const std::string& where = "");
CohesionModel parse_cohesion_model(std::string_view name, const std::string& where = "");

// Enum → name (the inverse of the parsers).
std::string_view to_string(NormalModel model);
std::string_view to_string(TangentialModel model);
std::string_view to_string(RollingModel model);
std::string_view to_string(CohesionModel model);

// Parses the normal, tangential and rolling names (cohesion combines with any of them) and checks
// that they combine (contact::combines: epsd and epsd2 keep their spring torque in the contact
// history, which LIGGGHTS has only with tangential history). Throws drumix::Error.
ModelSelection parse_model_selection(std::string_view normal, std::string_view tangential,
                                     std::string_view rolling, const std::string& where = "");

}  // namespace contact
