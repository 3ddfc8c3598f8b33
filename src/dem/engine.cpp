#include "dem/engine.h"

#include <cmath>
#include <limits>

#include "contact/rayleigh_time.h"
#include "contact/rolling_cdt.h"
#include "contact/rolling_epsd.h"
#include "contact/rolling_epsd2.h"
#include "contact/tangential_no_history.h"
#include "core/error.h"
#include "dem/simulation.h"

namespace dem {

double scene_time_step(const Scene& scene) {
  if (scene.time_step > 0.0) return scene.time_step;
  if (!(scene.rayleigh_fraction > 0.0)) {
    throw drumix::Error("scene", "give a time step or a positive Rayleigh fraction");
  }
  double shortest = std::numeric_limits<double>::infinity();
  for (const auto& particle : scene.particles) {
    if (particle.species >= scene.species.size()) {
      throw drumix::Error("scene", "a particle has species " + std::to_string(particle.species) +
                                       ", which is not defined");
    }
    const auto& species = scene.species[particle.species];
    shortest = std::min(shortest, contact::rayleigh_time(species.material, particle.radius,
                                                         "species '" + species.name + "'"));
  }
  if (!std::isfinite(shortest)) {
    throw drumix::Error("scene", "no particles, so no Rayleigh time: give the time step");
  }
  return scene.rayleigh_fraction * shortest;
}

namespace {

// Each normal model's parameters, from the scene's.
void take_normal_params(contact::NormalHooke::Params& params, const Scene& scene) {
  params = scene.contact.hooke;
}
void take_normal_params(contact::NormalHertz::Params& params, const Scene& scene) {
  params = scene.contact.hertz;
}

template <class Normal, class Tangential, class Rolling>
std::unique_ptr<Engine> instantiate(const Scene& scene, const EngineState* state) {
  using Model = contact::ContactModel<Normal, Tangential, Rolling>;
  typename Model::Params params{};
  take_normal_params(params.normal, scene);
  if constexpr (requires { params.rolling.torsion_torque; }) {
    params.rolling.torsion_torque = scene.contact.torsion_torque;
  }
  Model::check(params, "contact model");
  if (state) return std::make_unique<Simulation<Model>>(scene, params, *state);
  return std::make_unique<Simulation<Model>>(scene, params);
}

template <class Normal, class Tangential>
std::unique_ptr<Engine> with_rolling(const Scene& scene, const EngineState* state) {
  switch (scene.contact.models.rolling) {
    case contact::RollingModel::kNone:
      return instantiate<Normal, Tangential, contact::RollingNone>(scene, state);
    case contact::RollingModel::kCdt:
      return instantiate<Normal, Tangential, contact::RollingCdt>(scene, state);
    case contact::RollingModel::kEpsd:
    case contact::RollingModel::kEpsd2:
      if constexpr (std::is_same_v<Tangential, contact::TangentialHistory>) {
        if (scene.contact.models.rolling == contact::RollingModel::kEpsd) {
          return instantiate<Normal, Tangential, contact::RollingEpsd>(scene, state);
        }
        return instantiate<Normal, Tangential, contact::RollingEpsd2>(scene, state);
      } else {
        throw drumix::Error("contact model",
                            "rolling epsd and epsd2 need tangential history (as in LIGGGHTS)");
      }
  }
  throw drumix::Error("contact model", "unknown rolling model");
}

template <class Normal>
std::unique_ptr<Engine> with_tangential(const Scene& scene, const EngineState* state) {
  if (scene.contact.models.tangential == contact::TangentialModel::kHistory) {
    return with_rolling<Normal, contact::TangentialHistory>(scene, state);
  }
  return with_rolling<Normal, contact::TangentialNoHistory>(scene, state);
}

std::unique_ptr<Engine> dispatch(const Scene& scene, const EngineState* state) {
  if (scene.contact.models.normal == contact::NormalModel::kHooke) {
    return with_tangential<contact::NormalHooke>(scene, state);
  }
  return with_tangential<contact::NormalHertz>(scene, state);
}

}  // namespace

std::unique_ptr<Engine> make_engine(const Scene& scene) { return dispatch(scene, nullptr); }

std::unique_ptr<Engine> restore_engine(const Scene& scene, const EngineState& state) {
  return dispatch(scene, &state);
}

}  // namespace dem
