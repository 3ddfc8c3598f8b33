#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "contact/cohesion_off.h"
#include "contact/cohesion_sjkr.h"
#include "contact/normal_hertz.h"
#include "contact/normal_hooke.h"
#include "contact/rolling_cdt.h"
#include "contact/rolling_epsd.h"
#include "contact/rolling_epsd2.h"
#include "contact/rolling_none.h"
#include "contact/tangential_history.h"
#include "contact/tangential_no_history.h"
#include "core/error.h"

namespace contact {

// The one table of contact models. Each part of a contact (normal, tangential, rolling, cohesion)
// has an enum and a type list of rows, one row per model: its enum value and its struct, whose
// kName is its LIGGGHTS name. The names, the parsers (model_names.h), the engine's dispatch, the
// contact time that bounds the time step and the test that the schemas' enums equal these names all
// read the rows, so a model with no row cannot be named, run or silently replaced by another: a
// dispatch that meets an enum value with no row throws an internal error.
//
// Adding a model (docs/architecture.md, "Recipes"): its header, its enum value and row here, its
// section in docs/contact-models.md, its test, and its name in the schemas' enums.

template <auto kValue, class Model>
struct Row {
  static constexpr auto value = kValue;
  using Type = Model;
};

template <class... Models>
struct TypeList {};

template <class Enum, class... Rows>
struct ModelTable {
  using EnumType = Enum;
  using Models = TypeList<typename Rows::Type...>;
  static constexpr std::size_t kSize = sizeof...(Rows);
  static constexpr std::array<std::string_view, kSize> kNames{Rows::Type::kName...};

  // Calls f.template operator()<Model>() for the row of `value` and returns what it returns.
  template <class F>
  static decltype(auto) visit(Enum value, F&& f) {
    return visit_from<Rows...>(value, std::forward<F>(f));
  }

  // Calls f.template operator()<Model>() for every row, in order.
  template <class F>
  static void for_each(F&& f) {
    (f.template operator()<typename Rows::Type>(), ...);
  }

  // The rows are in the enum's order, from 0 and without gaps, so that the n-th name is the n-th
  // enum value.
  static constexpr bool in_enum_order() {
    std::size_t i = 0;
    return ((static_cast<std::size_t>(Rows::value) == i++) && ...);
  }

 private:
  template <class First, class... Rest, class F>
  static decltype(auto) visit_from(Enum value, F&& f) {
    if (value == First::value) return f.template operator()<typename First::Type>();
    if constexpr (sizeof...(Rest) > 0) {
      return visit_from<Rest...>(value, std::forward<F>(f));
    } else {
      throw drumix::Error("", "contact: a model enum value has no row in contact/model_table.h",
                          drumix::Error::Kind::kInternal);
    }
  }
};

enum class NormalModel { kHooke, kHertz };
using NormalModels =
    ModelTable<NormalModel,  //
               Row<NormalModel::kHooke, NormalHooke>, Row<NormalModel::kHertz, NormalHertz>>;

enum class TangentialModel { kHistory, kNoHistory };
using TangentialModels = ModelTable<TangentialModel,  //
                                    Row<TangentialModel::kHistory, TangentialHistory>,
                                    Row<TangentialModel::kNoHistory, TangentialNoHistory>>;

enum class RollingModel { kNone, kCdt, kEpsd, kEpsd2 };
using RollingModels =
    ModelTable<RollingModel,  //
               Row<RollingModel::kNone, RollingNone>, Row<RollingModel::kCdt, RollingCdt>,
               Row<RollingModel::kEpsd, RollingEpsd>, Row<RollingModel::kEpsd2, RollingEpsd2>>;

enum class CohesionModel { kOff, kSjkr };
using CohesionModels =
    ModelTable<CohesionModel,  //
               Row<CohesionModel::kOff, CohesionOff>, Row<CohesionModel::kSjkr, CohesionSjkr>>;

static_assert(NormalModels::in_enum_order() && TangentialModels::in_enum_order() &&
              RollingModels::in_enum_order() && CohesionModels::in_enum_order());

// The Params of every model of every table, each default-initialised; an engine takes those of the
// models it runs. Built from the tables, so a new row brings its Params along.
template <class List>
class ParamsOf;

template <class... Models>
class ParamsOf<TypeList<Models...>> {
 public:
  template <class Model>
  typename Model::Params& of() {
    return std::get<typename Model::Params>(params_);
  }
  template <class Model>
  const typename Model::Params& of() const {
    return std::get<typename Model::Params>(params_);
  }

  // Calls f(name, value) for every key of every model (kParamKeys, contact/param_key.h), value a
  // reference to that model's member, in table order; a key several models share comes once per
  // model.
  template <class F>
  void for_each_key(F&& f) {
    (visit_keys<Models>(f), ...);
  }

  // Sets `key` to `value` in every model that has it; returns how many did. A key of another type
  // than T is an internal error.
  template <class T>
  int set(std::string_view key, T value) {
    int count = 0;
    for_each_key([&](std::string_view name, auto& member) {
      if (name != key) return;
      if constexpr (std::is_same_v<std::remove_reference_t<decltype(member)>, T>) {
        member = value;
        ++count;
      } else {
        throw drumix::Error("",
                            "contact: model parameter '" + std::string(key) + "' has another type",
                            drumix::Error::Kind::kInternal);
      }
    });
    return count;
  }

 private:
  template <class Model, class F>
  void visit_keys(F& f) {
    if constexpr (requires { Model::kParamKeys; }) {
      auto& params = of<Model>();
      std::apply([&](const auto&... key) { (f(key.name, params.*(key.member)), ...); },
                 Model::kParamKeys);
    }
  }

  std::tuple<typename Models::Params...> params_;
};

template <class... Lists>
struct Concat;
template <class... A>
struct Concat<TypeList<A...>> {
  using Type = TypeList<A...>;
};
template <class... A, class... B, class... Rest>
struct Concat<TypeList<A...>, TypeList<B...>, Rest...> {
  using Type = typename Concat<TypeList<A..., B...>, Rest...>::Type;
};

using ModelParams = ParamsOf<typename Concat<NormalModels::Models, TangentialModels::Models,
                                             RollingModels::Models, CohesionModels::Models>::Type>;

// Whether a rolling model may be combined with a tangential model: one that keeps its spring
// torque in the contact history (kNeedsTangentialHistory) needs tangential history.
template <class Tangential, class Rolling>
constexpr bool combines() {
  if constexpr (requires { Rolling::kNeedsTangentialHistory; }) {
    return !Rolling::kNeedsTangentialHistory || std::is_same_v<Tangential, TangentialHistory>;
  } else {
    return true;
  }
}

}  // namespace contact
