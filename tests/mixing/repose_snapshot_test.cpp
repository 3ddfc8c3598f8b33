// The conventional dynamic angle of repose (mixing::conventional_repose_angle) on stored beds of
// the study's full-size drum at 8 and 40 rpm (tests/data/repose/, made by make_snapshots.sh),
// against this file's own implementation of the field's method: in the mid-width slab (two
// large diameters either side of the middle of the beds' axial extent), the highest bead centre
// in each of equal bins about a bead diameter wide across the central 60 % of the slab's
// horizontal extent, a least-squares line through them, angle = atan|slope|. The two are
// written differently on purpose (bins found by their edges here, a QR solve of the normal
// equations instead of centred sums) and must agree within 0.1 degrees.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "mixing/bed_surface.h"
#include "mixing/particle_file.h"
#include "mixing/region.h"

namespace {

namespace fs = std::filesystem;

double reference_repose_angle(const mixing::ParticleBed& bed) {
  double largest = 0.0;
  double y_lo = std::numeric_limits<double>::max();
  double y_hi = std::numeric_limits<double>::lowest();
  for (std::size_t i = 0; i < bed.size(); ++i) {
    largest = std::max(largest, 2.0 * bed.radii[i]);
    y_lo = std::min(y_lo, bed.positions[i].y());
    y_hi = std::max(y_hi, bed.positions[i].y());
  }
  const double middle = 0.5 * (y_lo + y_hi);
  std::vector<drumix::Vec3> slab;
  for (const auto& p : bed.positions) {
    if (std::abs(p.y() - middle) <= 2.0 * largest) slab.push_back(p);
  }
  const auto [lo, hi] = std::minmax_element(
      slab.begin(), slab.end(), [](const auto& a, const auto& b) { return a.x() < b.x(); });
  const double extent = hi->x() - lo->x();
  const double start = lo->x() + 0.2 * extent;
  const double width = 0.6 * extent;
  const int bins = std::max(1, static_cast<int>(std::lround(width / largest)));
  std::vector<double> xs;
  std::vector<double> zs;
  for (int b = 0; b < bins; ++b) {
    const double left = start + width * b / bins;
    const double right = b + 1 == bins ? start + width : start + width * (b + 1) / bins;
    const drumix::Vec3* top = nullptr;
    for (const auto& p : slab) {
      const bool in = p.x() >= left && (p.x() < right || (b + 1 == bins && p.x() <= right));
      if (in && (top == nullptr || p.z() > top->z())) top = &p;
    }
    if (top) {
      xs.push_back(top->x());
      zs.push_back(top->z());
    }
  }
  Eigen::MatrixXd a(static_cast<Eigen::Index>(xs.size()), 2);
  Eigen::VectorXd z(static_cast<Eigen::Index>(xs.size()));
  for (std::size_t k = 0; k < xs.size(); ++k) {
    a(static_cast<Eigen::Index>(k), 0) = 1.0;
    a(static_cast<Eigen::Index>(k), 1) = xs[k];
    z(static_cast<Eigen::Index>(k)) = zs[k];
  }
  const Eigen::Vector2d line = a.householderQr().solve(z);
  return std::atan(std::abs(line(1))) * 180.0 / std::numbers::pi;
}

mixing::ParticleBed stored_bed(const std::string& name) {
  const fs::path file = fs::path(DRUMIX_TEST_DATA_DIR) / "repose" / name;
  const auto frames = mixing::read_particle_file(file.string(), mixing::ParticleFileFormat::kCsv);
  EXPECT_EQ(frames.size(), 1u);
  return frames.front().bed;
}

struct Stored {
  const char* file;
  double rpm;
};

class StoredSnapshot : public ::testing::TestWithParam<Stored> {};

TEST_P(StoredSnapshot, ConventionalReposeAngleAgreesWithAnIndependentImplementation) {
  const auto bed = stored_bed(GetParam().file);
  ASSERT_GT(bed.size(), 6000u);  // the study's mono bed
  const auto measured = mixing::conventional_repose_angle(bed, mixing::select_all(bed));
  ASSERT_TRUE(measured.valid) << measured.reason;
  const double reference = reference_repose_angle(bed);
  EXPECT_NEAR(measured.angle_deg, reference, 0.1);
  // A flowing bed of frictional glass beads: the rolling regime's range.
  EXPECT_GT(measured.angle_deg, 20.0);
  EXPECT_LT(measured.angle_deg, 45.0);
  RecordProperty("repose_angle", std::to_string(measured.angle_deg));
}

INSTANTIATE_TEST_SUITE_P(
    FullSizeDrum, StoredSnapshot,
    ::testing::Values(Stored{"bed-8rpm-t2.5.csv", 8}, Stored{"bed-8rpm-t5.csv", 8},
                      Stored{"bed-40rpm-t2.5.csv", 40}, Stored{"bed-40rpm-t5.csv", 40}),
    [](const ::testing::TestParamInfo<Stored>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.size() - 4);  // without ".csv"
      std::replace_if(
          name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
      return name;
    });

}  // namespace
