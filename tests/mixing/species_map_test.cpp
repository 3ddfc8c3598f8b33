#include "mixing/species_map.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace mixing {
namespace {

TEST(SpeciesMap, DefaultMapsLowestTypeToZero) {
  const auto map = SpeciesMap().resolved_for({5, 2, 5, 2}, "f");
  EXPECT_EQ(map.species_of(2), 0);
  EXPECT_EQ(map.species_of(5), 1);
  EXPECT_EQ(map.species_of(3), -1);
}

TEST(SpeciesMap, DefaultRefusesMoreThanTwoTypes) {
  try {
    SpeciesMap().resolved_for({1, 2, 3}, "bed.csv");
    FAIL() << "three types were accepted";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), "bed.csv");
    EXPECT_NE(e.message().find("--species"), std::string::npos);
  }
}

TEST(SpeciesMap, ExplicitMapMergesTypes) {
  const auto map = SpeciesMap::parse("1=0,2=1,3=1").resolved_for({1, 2, 3}, "f");
  EXPECT_EQ(map.species_of(1), 0);
  EXPECT_EQ(map.species_of(3), 1);
  EXPECT_THROW(SpeciesMap::parse("1=0").resolved_for({1, 2}, "f"), drumix::Error);
}

TEST(SpeciesMap, ParseRejectsBadSyntax) {
  EXPECT_THROW(SpeciesMap::parse("1=2"), drumix::Error);
  EXPECT_THROW(SpeciesMap::parse("1:0"), drumix::Error);
  EXPECT_THROW(SpeciesMap::parse("1=0,1=1"), drumix::Error);
  EXPECT_THROW(SpeciesMap::parse("a=0"), drumix::Error);
}

}  // namespace
}  // namespace mixing
