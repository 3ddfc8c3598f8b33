#include "mixing/region.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "test_beds.h"

namespace mixing {
namespace {

ParticleBed line_of_particles() {
  // Particles at x = 0.0, 0.1, ..., 1.0 on the x axis, radius 0.05; the axis of the tests is z
  // through the origin, so radial distance = x.
  ParticleBed bed;
  for (int i = 0; i <= 10; ++i) {
    bed.positions.emplace_back(0.1 * i, 0.0, 0.05 * i);
    bed.species.push_back(static_cast<std::uint8_t>(i % 2));
    bed.radii.push_back(0.05);
  }
  return bed;
}

const Axis kZAxis{{0, 0, 0}, {0, 0, 2}};  // direction need not be a unit vector

TEST(Region, RadialShellSelectsByDistanceFromAxis) {
  const auto bed = line_of_particles();
  const auto s = select_region(bed, {"shell", RadialShell{0.25, 0.55}, kZAxis});
  EXPECT_EQ(s, (Selection{3, 4, 5}));
}

TEST(Region, NearWallMeasuresFromTheOutermostBeadSurface) {
  const auto bed = line_of_particles();
  // Wall radius = 1.0 + 0.05; within 0.2 of it: r >= 0.85, i.e. x = 0.9 and 1.0.
  const auto s = select_region(bed, {"wall", NearWall{0.2}, kZAxis});
  EXPECT_EQ(s, (Selection{9, 10}));
}

TEST(Region, AxialSlabAndMiddleSlab) {
  const auto bed = line_of_particles();
  EXPECT_EQ(select_region(bed, {"slab", AxialSlab{0.1, 0.2}, kZAxis}), (Selection{2, 3, 4}));
  // Axial extent [0, 0.5]; the middle 21 % is [0.1975, 0.3025]: z = 0.2, 0.25, 0.3.
  EXPECT_EQ(select_region(bed, {"middle", MiddleSlab{0.21}, kZAxis}), (Selection{4, 5, 6}));
}

TEST(Region, BoxIsInclusive) {
  const auto bed = line_of_particles();
  const auto s = select_region(bed, {"box", Box{{0.2, -1, 0}, {0.4, 1, 1}}, kZAxis});
  EXPECT_EQ(s, (Selection{2, 3, 4}));
}

TEST(Region, DegenerateRegionsAreErrors) {
  const auto bed = line_of_particles();
  EXPECT_THROW(select_region(bed, {"r", RadialShell{0.5, 0.2}, kZAxis}), drumix::Error);
  EXPECT_THROW(select_region(bed, {"r", NearWall{0.0}, kZAxis}), drumix::Error);
  EXPECT_THROW(select_region(bed, {"r", AxialSlab{1, 1}, kZAxis}), drumix::Error);
  EXPECT_THROW(select_region(bed, {"r", MiddleSlab{1.5}, kZAxis}), drumix::Error);
  EXPECT_THROW(select_region(bed, {"r", Box{{0, 0, 0}, {1, 0, 1}}, kZAxis}), drumix::Error);
  EXPECT_THROW(select_region(bed, {"r", RadialShell{0, 1}, Axis{{0, 0, 0}, {0, 0, 0}}}),
               drumix::Error);
}

}  // namespace
}  // namespace mixing
