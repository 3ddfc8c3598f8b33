#include "dem/particles.h"

namespace dem {

namespace {
template <class T>
void permute_array(std::vector<T>& values, const std::vector<std::uint32_t>& order,
                   std::vector<T>& scratch) {
  scratch.resize(values.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = values[order[k]];
  values.swap(scratch);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order) {
  {
    std::vector<std::uint32_t> s;
    permute_array(id, order, s);
  }
  {
    std::vector<std::uint8_t> s;
    permute_array(species, order, s);
  }
  {
    std::vector<std::uint16_t> s;
    permute_array(particle_class, order, s);
  }
  std::vector<double> d;
  for (auto* a : {&radius, &mass, &inverse_mass, &inverse_inertia}) permute_array(*a, order, d);
  std::vector<drumix::Vec3> v;
  for (auto* a : {&position, &velocity, &angular_velocity, &force, &torque, &position_at_build}) {
    permute_array(*a, order, v);
  }
}

std::size_t Particles::memory_bytes() const {
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(id) + bytes(species) + bytes(particle_class) + bytes(radius) + bytes(mass) +
         bytes(inverse_mass) + bytes(inverse_inertia) + bytes(position) + bytes(velocity) +
         bytes(angular_velocity) + bytes(force) + bytes(torque) + bytes(position_at_build);
}

}  // namespace dem
