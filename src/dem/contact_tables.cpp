#include "dem/contact_tables.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "contact/model_table.h"
#include "core/error.h"

namespace dem {

namespace {

ContactCoefficients make_coefficients(const Scene& scene, const contact::PairMaterial& material,
                                      const contact::PairQuantities& quantities) {
  ContactCoefficients c;
  c.material = material;
  c.quantities = quantities;
  // The normal model's own estimate (contact/model_table.h); the impact speed of hertz's is
  // hooke's characteristic velocity.
  const double impact_velocity =
      scene.contact.params.of<contact::NormalHooke>().characteristic_velocity;
  c.contact_time = contact::NormalModels::visit(scene.contact.models.normal, [&]<class Normal>() {
    return Normal::contact_time(scene.contact.params.of<Normal>(), material, quantities,
                                impact_velocity);
  });
  return c;
}

}  // namespace

ContactTables::ContactTables(const Scene& scene, Particles& particles) {
  const std::size_t n_species = scene.species.size();
  if (n_species == 0) throw drumix::Error("scene", "no species defined");
  if (scene.particle_pairs.size() != n_species) {
    throw drumix::Error("scene", "particle pair coefficients must be a species x species table");
  }
  for (std::size_t s = 0; s < n_species; ++s) {
    const std::string where = "species '" + scene.species[s].name + "'";
    contact::check_material(scene.species[s].material, scene.contact.material_checks, where);
    if (scene.particle_pairs[s].size() != n_species) {
      throw drumix::Error("scene", "particle pair coefficients must be a species x species table");
    }
    if (scene.wall_pairs.size() != n_species ||
        scene.wall_pairs[s].size() != scene.wall_materials.size()) {
      throw drumix::Error("scene",
                          "wall pair coefficients must be a species x wall-material table");
    }
  }

  // Classes in order of (species, radius): deterministic whatever the particle order.
  std::map<std::pair<std::uint8_t, double>, std::uint16_t> classes;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.species[i] >= n_species) {
      throw drumix::Error("particle " + std::to_string(particles.id[i]),
                          "species " + std::to_string(particles.species[i]) + " is not defined");
    }
    if (!(particles.radius[i] > 0.0) || !std::isfinite(particles.radius[i])) {
      throw drumix::Error("particle " + std::to_string(particles.id[i]),
                          "the radius must be positive");
    }
    classes.emplace(std::make_pair(particles.species[i], particles.radius[i]), 0);
  }
  if (classes.size() > kMaxClasses) {
    throw drumix::Error("scene", "more than " + std::to_string(kMaxClasses) +
                                     " distinct (species, radius) combinations");
  }
  // Each class's species and radius, by class index: what its masses and coefficients come from.
  std::vector<std::uint8_t> class_species;
  std::vector<double> class_radius;
  std::uint16_t next = 0;
  for (auto& [key, index] : classes) {
    index = next++;
    class_species.push_back(key.first);
    class_radius.push_back(key.second);
  }
  class_count_ = classes.size();
  wall_material_count_ = scene.wall_materials.size();
  particles.particle_class.resize(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    particles.particle_class[i] = classes.at({particles.species[i], particles.radius[i]});
  }

  const auto mass_of = [&](std::size_t c) {
    return contact::sphere_mass(scene.species[class_species[c]].material.density, class_radius[c]);
  };
  shortest_contact_time_ = std::numeric_limits<double>::infinity();
  pairs_.resize(class_count_ * class_count_);
  for (std::size_t a = 0; a < class_count_; ++a) {
    for (std::size_t b = 0; b < class_count_; ++b) {
      const auto sa = class_species[a];
      const auto sb = class_species[b];
      const std::string where = "pair " + scene.species[sa].name + "-" + scene.species[sb].name;
      const auto material = contact::make_pair_material(
          scene.species[sa].material, scene.species[sb].material, scene.particle_pairs[sa][sb],
          scene.contact.material_checks, where);
      const auto quantities =
          contact::pair_quantities(class_radius[a], mass_of(a), class_radius[b], mass_of(b));
      pairs_[a * class_count_ + b] = make_coefficients(scene, material, quantities);
      shortest_contact_time_ =
          std::min(shortest_contact_time_, pairs_[a * class_count_ + b].contact_time);
    }
  }
  walls_.resize(class_count_ * wall_material_count_);
  for (std::size_t a = 0; a < class_count_; ++a) {
    for (std::size_t w = 0; w < wall_material_count_; ++w) {
      const auto sa = class_species[a];
      const std::string where = "wall material " + std::to_string(w) + "-" + scene.species[sa].name;
      const auto material = contact::make_pair_material(
          scene.species[sa].material, scene.wall_materials[w], scene.wall_pairs[sa][w],
          scene.contact.material_checks, where);
      const auto quantities = contact::wall_quantities(class_radius[a], mass_of(a));
      walls_[a * wall_material_count_ + w] = make_coefficients(scene, material, quantities);
    }
  }
  // Only wall materials that some wall uses bound the time step.
  for (const auto& wall : scene.walls) {
    if (wall.material >= wall_material_count_) {
      throw drumix::Error("wall '" + wall.name + "'", "its material is not defined");
    }
    for (std::size_t a = 0; a < class_count_; ++a) {
      shortest_contact_time_ = std::min(
          shortest_contact_time_, walls_[a * wall_material_count_ + wall.material].contact_time);
    }
  }
}

}  // namespace dem
