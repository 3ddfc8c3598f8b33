#include "contact/model_names.h"

#include <array>
#include <utility>

#include "core/error.h"

namespace contact {

namespace {

template <class Enum, std::size_t N>
using NameTable = std::array<std::pair<std::string_view, Enum>, N>;

constexpr NameTable<NormalModel, 2> kNormalNames{{
    {"hooke", NormalModel::kHooke},
    {"hertz", NormalModel::kHertz},
}};

constexpr NameTable<TangentialModel, 2> kTangentialNames{{
    {"history", TangentialModel::kHistory},
    {"no_history", TangentialModel::kNoHistory},
}};

constexpr NameTable<RollingModel, 4> kRollingNames{{
    {"none", RollingModel::kNone},
    {"cdt", RollingModel::kCdt},
    {"epsd", RollingModel::kEpsd},
    {"epsd2", RollingModel::kEpsd2},
}};

template <class Enum, std::size_t N>
Enum parse(const NameTable<Enum, N>& table, std::string_view kind, std::string_view name,
           const std::string& where) {
  for (const auto& [known, value] : table) {
    if (known == name) return value;
  }
  std::string message = "contact: unknown ";
  message.append(kind).append(" model '").append(name).append("' (known:");
  for (const auto& entry : table) message.append(" ").append(entry.first);
  message.append(")");
  throw drumix::Error(where, message);
}

template <class Enum, std::size_t N>
std::string_view name_of(const NameTable<Enum, N>& table, Enum value) {
  for (const auto& [known, entry] : table) {
    if (entry == value) return known;
  }
  throw drumix::Error("", "contact: model enum value without a name",
                      drumix::Error::Kind::kInternal);
}

}  // namespace

NormalModel parse_normal_model(std::string_view name, const std::string& where) {
  return parse(kNormalNames, "normal", name, where);
}

TangentialModel parse_tangential_model(std::string_view name, const std::string& where) {
  return parse(kTangentialNames, "tangential", name, where);
}

RollingModel parse_rolling_model(std::string_view name, const std::string& where) {
  return parse(kRollingNames, "rolling", name, where);
}

std::string_view to_string(NormalModel model) { return name_of(kNormalNames, model); }
std::string_view to_string(TangentialModel model) { return name_of(kTangentialNames, model); }
std::string_view to_string(RollingModel model) { return name_of(kRollingNames, model); }

ModelSelection parse_model_selection(std::string_view normal, std::string_view tangential,
                                     std::string_view rolling, const std::string& where) {
  ModelSelection selection;
  selection.normal = parse_normal_model(normal, where);
  selection.tangential = parse_tangential_model(tangential, where);
  selection.rolling = parse_rolling_model(rolling, where);
  const bool needs_history =
      selection.rolling == RollingModel::kEpsd || selection.rolling == RollingModel::kEpsd2;
  if (needs_history && selection.tangential != TangentialModel::kHistory) {
    std::string message = "contact: rolling model '";
    message.append(rolling).append("' needs tangential model 'history', got '");
    message.append(tangential).append("'");
    throw drumix::Error(where, message);
  }
  return selection;
}

}  // namespace contact
