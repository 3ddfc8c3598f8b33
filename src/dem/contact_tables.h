#pragma once

#include <cstdint>
#include <vector>

#include "contact/normal_force.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"
#include "dem/particles.h"
#include "dem/scene.h"

namespace dem {

// The material and masses of a contact between two kinds of bead (or a bead and a wall
// material), whatever the contact model: the engine derives its model's coefficients from them
// (contact::ContactModel::coefficients), and the time step from the contact time.
struct ContactCoefficients {
  contact::PairMaterial material;
  contact::PairQuantities quantities;  // R*, m*, I_r
  double contact_time = 0.0;           // hooke t_c [s], or the Hertz estimate at V
};

// A particle class is one (species, radius) combination of the bed; mono- and bi-disperse beds
// have two to four. Tables are indexed by class, so polydisperse beds are limited to kMaxClasses.
class ContactTables {
 public:
  static constexpr std::size_t kMaxClasses = 256;

  ContactTables() = default;

  // Checks the scene's materials and coefficients (throws drumix::Error naming species/walls)
  // and assigns particle classes to `particles` (radius and species must be set).
  ContactTables(const Scene& scene, Particles& particles);

  const ContactCoefficients& pair(std::uint16_t class_i, std::uint16_t class_j) const {
    return pairs_[static_cast<std::size_t>(class_i) * class_count_ + class_j];
  }
  const ContactCoefficients& wall(std::uint16_t class_i, std::size_t wall_material) const {
    return walls_[static_cast<std::size_t>(class_i) * wall_material_count_ + wall_material];
  }

  std::size_t class_count() const { return class_count_; }
  std::size_t wall_material_count() const { return wall_material_count_; }
  // The shortest contact time of any pair or wall contact [s].
  double shortest_contact_time() const { return shortest_contact_time_; }

 private:
  std::size_t class_count_ = 0;
  std::size_t wall_material_count_ = 0;
  std::vector<ContactCoefficients> pairs_;
  std::vector<ContactCoefficients> walls_;
  double shortest_contact_time_ = 0.0;
};

}  // namespace dem
