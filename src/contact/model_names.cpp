#include "contact/model_names.h"

#include "core/error.h"

namespace contact {

namespace {

template <class Table>
typename Table::EnumType parse(std::string_view kind, std::string_view name,
                               const std::string& where) {
  for (std::size_t i = 0; i < Table::kSize; ++i) {
    if (Table::kNames[i] == name) return static_cast<typename Table::EnumType>(i);
  }
  std::string message = "contact: unknown ";
  message.append(kind).append(" model '").append(name).append("' (known:");
  for (const auto known : Table::kNames) message.append(" ").append(known);
  message.append(")");
  throw drumix::Error(where, message);
}

// The rows are in enum order (static_assert in model_table.h), so the value is the index.
template <class Table>
std::string_view name_of(typename Table::EnumType value) {
  const auto index = static_cast<std::size_t>(value);
  if (index >= Table::kSize) {
    throw drumix::Error("", "contact: model enum value without a name",
                        drumix::Error::Kind::kInternal);
  }
  return Table::kNames[index];
}

}  // namespace

NormalModel parse_normal_model(std::string_view name, const std::string& where) {
  return parse<NormalModels>("normal", name, where);
}

TangentialModel parse_tangential_model(std::string_view name, const std::string& where) {
  return parse<TangentialModels>("tangential", name, where);
}

RollingModel parse_rolling_model(std::string_view name, const std::string& where) {
  return parse<RollingModels>("rolling", name, where);
}

CohesionModel parse_cohesion_model(std::string_view name, const std::string& where) {
  return parse<CohesionModels>("cohesion", name, where);
}

std::string_view to_string(NormalModel model) { return name_of<NormalModels>(model); }
std::string_view to_string(TangentialModel model) { return name_of<TangentialModels>(model); }
std::string_view to_string(RollingModel model) { return name_of<RollingModels>(model); }
std::string_view to_string(CohesionModel model) { return name_of<CohesionModels>(model); }

ModelSelection parse_model_selection(std::string_view normal, std::string_view tangential,
                                     std::string_view rolling, const std::string& where) {
  ModelSelection selection;
  selection.normal = parse_normal_model(normal, where);
  selection.tangential = parse_tangential_model(tangential, where);
  selection.rolling = parse_rolling_model(rolling, where);
  const bool combine = TangentialModels::visit(selection.tangential, [&]<class Tangential>() {
    return RollingModels::visit(selection.rolling,
                                [&]<class Rolling>() { return combines<Tangential, Rolling>(); });
  });
  if (!combine) {
    std::string message = "contact: rolling model '";
    message.append(rolling).append("' needs tangential model 'history', got '");
    message.append(tangential).append("'");
    throw drumix::Error(where, message);
  }
  return selection;
}

}  // namespace contact
