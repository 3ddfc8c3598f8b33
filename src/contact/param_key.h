#pragma once

#include <string_view>

namespace contact {

// One setting of a model's Params, by the key that sets it in a scene's `contact` object (the
// LIGGGHTS switch in snake case). A model lists its keys as a tuple, kParamKeys; models that share
// a switch (tangential_damping, limit_force, torsion_torque) list the same key, and one value
// sets all of them (contact::ModelParams::for_each_key).
template <class Params, class T>
struct ParamKey {
  std::string_view name;
  T Params::*member;
};

}  // namespace contact
