#include "dem/engine.h"

#include <cmath>
#include <limits>

#include "contact/model_table.h"
#include "contact/rayleigh_time.h"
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

template <class Normal, class Tangential, class Rolling, class Cohesion>
std::unique_ptr<Engine> instantiate(const Scene& scene, const EngineState* state) {
  using Model = contact::ContactModel<Normal, Tangential, Rolling, Cohesion>;
  typename Model::Params params{
      scene.contact.params.of<Normal>(), scene.contact.params.of<Tangential>(),
      scene.contact.params.of<Rolling>(), scene.contact.params.of<Cohesion>()};
  Model::check(params, "contact model");
  if (state) return std::make_unique<Simulation<Model>>(scene, params, *state);
  return std::make_unique<Simulation<Model>>(scene, params);
}

// One instantiation per combination of the table's rows (contact/model_table.h); an enum value
// without a row is an internal error, never another model.
std::unique_ptr<Engine> dispatch(const Scene& scene, const EngineState* state) {
  const contact::ModelSelection& m = scene.contact.models;
  return contact::NormalModels::visit(m.normal, [&]<class Normal>() {
    return contact::TangentialModels::visit(m.tangential, [&]<class Tangential>() {
      return contact::RollingModels::visit(
          m.rolling, [&]<class Rolling>() -> std::unique_ptr<Engine> {
            if constexpr (contact::combines<Tangential, Rolling>()) {
              return contact::CohesionModels::visit(m.cohesion, [&]<class Cohesion>() {
                return instantiate<Normal, Tangential, Rolling, Cohesion>(scene, state);
              });
            } else {
              throw drumix::Error("contact model",
                                  "rolling model '" + std::string(Rolling::kName) +
                                      "' needs tangential history (as in LIGGGHTS)");
            }
          });
    });
  });
}

}  // namespace

std::unique_ptr<Engine> make_engine(const Scene& scene) { return dispatch(scene, nullptr); }

std::unique_ptr<Engine> restore_engine(const Scene& scene, const EngineState& state) {
  return dispatch(scene, &state);
}

}  // namespace dem
