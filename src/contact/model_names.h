#pragma once

#include <string>
#include <string_view>

namespace contact {

// Sub-model choices by their LIGGGHTS names; mapped to a ContactModel instantiation once, at job
// start.
enum class NormalModel { kHooke, kHertz };               // "hooke", "hertz"
enum class TangentialModel { kHistory, kNoHistory };     // "history", "no_history"
enum class RollingModel { kNone, kCdt, kEpsd, kEpsd2 };  // "none", "cdt", "epsd", "epsd2"

struct ModelSelection {
  NormalModel normal = NormalModel::kHooke;
  TangentialModel tangential = TangentialModel::kHistory;
  RollingModel rolling = RollingModel::kNone;
};

// Name → enum. Throws drumix::Error naming `where` and listing the known names for an unknown one.
NormalModel parse_normal_model(std::string_view name, const std::string& where = "");
TangentialModel parse_tangential_model(std::string_view name, const std::string& where = "");
RollingModel parse_rolling_model(std::string_view name, const std::string& where = "");

// Enum → name (the inverse of the parsers).
std::string_view to_string(NormalModel model);
std::string_view to_string(TangentialModel model);
std::string_view to_string(RollingModel model);

// Parses the three names and checks that they combine: epsd and epsd2 keep their spring torque in
// the contact history, which LIGGGHTS has only with tangential history. Throws drumix::Error.
ModelSelection parse_model_selection(std::string_view normal, std::string_view tangential,
                                     std::string_view rolling, const std::string& where = "");

}  // namespace contact
