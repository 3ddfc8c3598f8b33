#include "mixing/region.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"

namespace mixing {

using drumix::Vec3;

Selection select_all(const ParticleBed& bed) {
  Selection all(bed.size());
  std::iota(all.begin(), all.end(), 0u);
  return all;
}

SpeciesCounts count_species(const ParticleBed& bed, const Selection& selection) {
  SpeciesCounts counts;
  for (auto i : selection) {
    if (bed.species[i] == 0) {
      ++counts.species0;
    } else {
      ++counts.species1;
    }
  }
  return counts;
}

namespace {

Vec3 unit_direction(const Axis& axis) { return axis.direction.normalized(); }

template <class Inside>
Selection select_if(const ParticleBed& bed, Inside inside) {
  Selection selected;
  for (std::uint32_t i = 0; i < bed.size(); ++i) {
    if (inside(i)) selected.push_back(i);
  }
  return selected;
}

}  // namespace

double axial_coordinate(const Axis& axis, const Vec3& point) {
  return (point - axis.origin).dot(unit_direction(axis));
}

double radial_distance(const Axis& axis, const Vec3& point) {
  const Vec3 u = unit_direction(axis);
  const Vec3 d = point - axis.origin;
  return (d - d.dot(u) * u).norm();
}

void validate_region(const Region& region) {
  auto fail = [&](const std::string& what) {
    throw drumix::Error("region '" + region.name + "'", what);
  };
  if (!(region.axis.direction.norm() > 0.0) || !region.axis.direction.allFinite() ||
      !region.axis.origin.allFinite()) {
    fail("the axis needs a finite origin and a non-zero direction");
  }
  std::visit(
      [&](const auto& shape) {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, RadialShell>) {
          if (!(shape.r_min >= 0.0 && shape.r_max > shape.r_min)) {
            fail("a radial shell needs 0 <= r_min < r_max");
          }
        } else if constexpr (std::is_same_v<T, NearWall>) {
          if (!(shape.depth > 0.0)) fail("the depth from the wall must be positive");
        } else if constexpr (std::is_same_v<T, AxialSlab>) {
          if (!(shape.s_max > shape.s_min)) fail("an axial slab needs s_min < s_max");
        } else if constexpr (std::is_same_v<T, MiddleSlab>) {
          if (!(shape.fraction > 0.0 && shape.fraction <= 1.0)) {
            fail("the middle-slab fraction must lie in (0, 1]");
          }
        } else if constexpr (std::is_same_v<T, Box>) {
          if (!(shape.lower.array() < shape.upper.array()).all()) {
            fail("a box needs lower < upper in x, y and z");
          }
        }
      },
      region.shape);
}

Selection select_region(const ParticleBed& bed, const Region& region) {
  validate_region(region);
  const Axis& axis = region.axis;
  return std::visit(
      [&](const auto& shape) -> Selection {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, RadialShell>) {
          return select_if(bed, [&](std::uint32_t i) {
            const double r = radial_distance(axis, bed.positions[i]);
            return r >= shape.r_min && r <= shape.r_max;
          });
        } else if constexpr (std::is_same_v<T, NearWall>) {
          double wall = 0.0;
          for (std::size_t i = 0; i < bed.size(); ++i) {
            wall = std::max(wall, radial_distance(axis, bed.positions[i]) + bed.radii[i]);
          }
          return select_if(bed, [&](std::uint32_t i) {
            return wall - radial_distance(axis, bed.positions[i]) <= shape.depth;
          });
        } else if constexpr (std::is_same_v<T, AxialSlab>) {
          return select_if(bed, [&](std::uint32_t i) {
            const double s = axial_coordinate(axis, bed.positions[i]);
            return s >= shape.s_min && s <= shape.s_max;
          });
        } else if constexpr (std::is_same_v<T, MiddleSlab>) {
          double lo = std::numeric_limits<double>::infinity();
          double hi = -lo;
          for (const auto& p : bed.positions) {
            const double s = axial_coordinate(axis, p);
            lo = std::min(lo, s);
            hi = std::max(hi, s);
          }
          const double middle = 0.5 * (lo + hi);
          const double half = 0.5 * shape.fraction * (hi - lo);
          return select_if(bed, [&](std::uint32_t i) {
            return std::abs(axial_coordinate(axis, bed.positions[i]) - middle) <= half;
          });
        } else {
          return select_if(bed, [&](std::uint32_t i) {
            const auto& p = bed.positions[i];
            return (p.array() >= shape.lower.array()).all() &&
                   (p.array() <= shape.upper.array()).all();
          });
        }
      },
      region.shape);
}

}  // namespace mixing
