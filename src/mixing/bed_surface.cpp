#include "mixing/bed_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"

namespace mixing {

namespace {

constexpr const char* kWhere = "bed surface";

// Below ten beads in the slab there is no bed to speak of, and a line through fewer than five
// column tops says more about single beads than about the surface.
constexpr std::size_t kMinSlabBeads = 10;
constexpr std::size_t kMinSurfacePoints = 5;
// A column holding a single bead is a stray (at the toe, or a bead in flight), not the bed's top.
constexpr std::size_t kMinColumnBeads = 2;
// A bed lining at least this share of the wall has no free surface. A bed filled to 95 % of the
// drum still leaves about a fifth of the wall bare, so only a ring (or a full drum) reaches it.
constexpr double kRingCoverage = 0.95;

struct Column {
  std::size_t count = 0;
  double top = -std::numeric_limits<double>::infinity();  // z + r of the highest bead
  double top_x = 0.0;                                     // that bead's centre x
  double top_reach = 0.0;  // that bead's distance from the axis plus its radius
  double bottom = std::numeric_limits<double>::infinity();
};

struct Point {
  double x;
  double z;
};

struct Line {
  double intercept = 0.0;
  double slope = 0.0;
  double rms = 0.0;
};

SurfaceFit failure(SurfaceProblem problem, std::string reason) {
  SurfaceFit fit;
  fit.problem = problem;
  fit.reason = std::move(reason);
  return fit;
}

Line least_squares(const std::vector<Point>& points) {
  // Centred sums: the chord is far from the origin's scale only in pathological inputs, but
  // centring costs nothing and keeps the normal equations well conditioned.
  double mean_x = 0.0;
  double mean_z = 0.0;
  for (const auto& p : points) {
    mean_x += p.x;
    mean_z += p.z;
  }
  const double n = static_cast<double>(points.size());
  mean_x /= n;
  mean_z /= n;
  double sxx = 0.0;
  double sxz = 0.0;
  for (const auto& p : points) {
    sxx += (p.x - mean_x) * (p.x - mean_x);
    sxz += (p.x - mean_x) * (p.z - mean_z);
  }
  Line line;
  line.slope = sxx > 0.0 ? sxz / sxx : 0.0;
  line.intercept = mean_z - line.slope * mean_x;
  double sum_sq = 0.0;
  for (const auto& p : points) {
    const double r = p.z - (line.intercept + line.slope * p.x);
    sum_sq += r * r;
  }
  line.rms = std::sqrt(sum_sq / n);
  return line;
}

double median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The Theil-Sen line: the median of the slopes between all pairs of points (of distinct x) and
// the median intercept under it.
Line theil_sen(const std::vector<Point>& points) {
  std::vector<double> slopes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      const double dx = points[j].x - points[i].x;
      if (dx != 0.0) slopes.push_back((points[j].z - points[i].z) / dx);
    }
  }
  Line line;
  line.slope = slopes.empty() ? 0.0 : median(slopes);
  std::vector<double> intercepts;
  for (const auto& p : points) intercepts.push_back(p.z - line.slope * p.x);
  line.intercept = median(intercepts);
  return line;
}

void check_arguments(const ParticleBed& bed, const Selection& selection, double drum_radius,
                     const SurfaceOptions& options) {
  if (!(drum_radius > 0.0) || !std::isfinite(drum_radius)) {
    throw drumix::Error(kWhere, "the drum radius must be positive and finite");
  }
  if (!(options.slab_half_width >= 0.0) || !std::isfinite(options.slab_half_width)) {
    throw drumix::Error(kWhere, "the slab half width must be >= 0 and finite");
  }
  if (options.columns < 0) throw drumix::Error(kWhere, "the column count must be >= 0");
  if (!(options.trim >= 0.0 && options.trim < 0.5)) {
    throw drumix::Error(kWhere, "the trimmed fraction must lie in [0, 0.5)");
  }
  if (bed.radii.size() != bed.positions.size()) {
    throw drumix::Error(kWhere, "the bed has " + std::to_string(bed.positions.size()) +
                                    " positions but " + std::to_string(bed.radii.size()) +
                                    " radii");
  }
  for (auto i : selection) {
    if (i >= bed.size()) {
      throw drumix::Error(kWhere, "selected particle " + std::to_string(i) +
                                      " is outside the bed of " + std::to_string(bed.size()));
    }
    if (!bed.positions[i].allFinite()) {
      throw drumix::Error(kWhere, "particle " + std::to_string(i) + " has a non-finite centre");
    }
    if (!(bed.radii[i] > 0.0)) {
      throw drumix::Error(kWhere, "particle " + std::to_string(i) + " has a radius <= 0");
    }
  }
}

}  // namespace

SurfaceFit fit_free_surface(const ParticleBed& bed, const Selection& selection, double drum_radius,
                            const SurfaceOptions& options) {
  check_arguments(bed, selection, drum_radius, options);
  if (selection.empty()) return failure(SurfaceProblem::kTooFewBeads, "no bead selected");

  double r_max = 0.0;
  double y_min = std::numeric_limits<double>::infinity();
  double y_max = -std::numeric_limits<double>::infinity();
  for (auto i : selection) {
    r_max = std::max(r_max, bed.radii[i]);
    y_min = std::min(y_min, bed.positions[i].y());
    y_max = std::max(y_max, bed.positions[i].y());
  }
  const double diameter = 2.0 * r_max;
  const double y_mid = 0.5 * (y_min + y_max);
  const double half_width =
      options.slab_half_width > 0.0 ? options.slab_half_width : 2.0 * diameter;

  Selection slab;
  for (auto i : selection) {
    if (std::abs(bed.positions[i].y() - y_mid) <= half_width) slab.push_back(i);
  }
  if (slab.size() < kMinSlabBeads) {
    return failure(SurfaceProblem::kTooFewBeads, std::to_string(slab.size()) +
                                                     " beads in the mid slab, fewer than " +
                                                     std::to_string(kMinSlabBeads));
  }

  // A centrifuged bed is a ring on the wall: its top follows the wall all round and a line through
  // it means nothing. A bed with a free surface leaves the wall above the surface bare, so the
  // test is how much of the wall's circumference has a bead next to it. Sectors are about two
  // diameters of arc so that a ring of touching beads fills every one of them.
  const double ring_radius = std::max(drum_radius - r_max, r_max);
  const int sectors =
      std::clamp(static_cast<int>(2.0 * std::numbers::pi * ring_radius / (2.0 * diameter)), 8, 360);
  std::vector<char> lined(static_cast<std::size_t>(sectors), 0);
  for (auto i : slab) {
    const auto& p = bed.positions[i];
    const double rho = std::hypot(p.x(), p.z());
    if (drum_radius - rho > 2.0 * diameter || rho == 0.0) continue;
    const double phi = std::atan2(p.z(), p.x()) + std::numbers::pi;  // [0, 2 pi]
    const int s = std::min(static_cast<int>(phi / (2.0 * std::numbers::pi) * sectors), sectors - 1);
    lined[static_cast<std::size_t>(s)] = 1;
  }
  const double coverage =
      static_cast<double>(std::count(lined.begin(), lined.end(), 1)) / static_cast<double>(sectors);
  if (coverage >= kRingCoverage) {
    return failure(SurfaceProblem::kNoFreeSurface,
                   "beads line " + std::to_string(static_cast<int>(std::round(coverage * 100))) +
                       " % of the wall: a centrifuged (or full) bed has no free surface");
  }

  double x_lo = std::numeric_limits<double>::infinity();
  double x_hi = -std::numeric_limits<double>::infinity();
  for (auto i : slab) {
    x_lo = std::min(x_lo, bed.positions[i].x());
    x_hi = std::max(x_hi, bed.positions[i].x());
  }
  const int column_count = options.columns > 0
                               ? options.columns
                               : std::max(1, static_cast<int>(std::ceil((x_hi - x_lo) / diameter)));
  const double column_width = (x_hi - x_lo) / column_count;
  std::vector<Column> columns(static_cast<std::size_t>(column_count));
  for (auto i : slab) {
    const auto& p = bed.positions[i];
    const double r = bed.radii[i];
    const int c = column_width > 0.0 ? std::clamp(static_cast<int>((p.x() - x_lo) / column_width),
                                                  0, column_count - 1)
                                     : 0;
    auto& column = columns[static_cast<std::size_t>(c)];
    ++column.count;
    column.bottom = std::min(column.bottom, p.z() - r);
    const double top = p.z() + r;
    // Ties go to the smaller x so that the result does not depend on the beads' order.
    if (top > column.top || (top == column.top && p.x() < column.top_x)) {
      column.top = top;
      column.top_x = p.x();
      column.top_reach = std::hypot(p.x(), p.z()) + r;
    }
  }

  std::vector<double> depths;
  for (const auto& column : columns) {
    if (column.count >= kMinColumnBeads) depths.push_back(column.top - column.bottom);
  }
  if (depths.empty() || median(depths) < 2.0 * diameter) {
    return failure(SurfaceProblem::kTooThin,
                   "the bed is less than two bead diameters deep: its top is the wall's shape");
  }

  // Beyond the ends of the surface chord the top of a column is the wall itself (in a bed filled
  // above the axis the bed is wider than its surface), so tops against the wall are not surface.
  std::vector<Point> points;
  for (const auto& column : columns) {
    if (column.count < kMinColumnBeads) continue;
    if (column.top_reach >= drum_radius - diameter) continue;
    points.push_back({column.top_x, column.top});
  }
  if (!points.empty()) {
    const auto [lo, hi] = std::minmax_element(
        points.begin(), points.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    const double chord = hi->x - lo->x;
    const double keep_lo = lo->x + options.trim * chord;
    const double keep_hi = hi->x - options.trim * chord;
    std::erase_if(points, [&](const Point& p) { return p.x < keep_lo || p.x > keep_hi; });
  }
  if (points.size() < kMinSurfacePoints) {
    return failure(SurfaceProblem::kTooFewBeads,
                   std::to_string(points.size()) + " surface columns after trimming, fewer than " +
                       std::to_string(kMinSurfacePoints));
  }

  // Beads thrown off a cascading or cataracting surface top their columns from well above the
  // bed, and a least-squares line leans toward them far enough to keep them within any multiple
  // of its own residual. So the outliers are judged against a Theil-Sen line (median of pairwise
  // slopes, which a quarter of the points in flight do not move), on a robust scale (the median
  // absolute residual) floored at one diameter, the roughness of a surface of beads at rest; the
  // least-squares line is then fitted to the points that remain.
  const Line robust = theil_sen(points);
  std::vector<double> residuals;
  for (const auto& p : points) {
    residuals.push_back(std::abs(p.z - (robust.intercept + robust.slope * p.x)));
  }
  const double limit = std::max(3.0 * 1.4826 * median(residuals), diameter);
  std::vector<Point> inliers;
  for (const auto& p : points) {
    if (std::abs(p.z - (robust.intercept + robust.slope * p.x)) <= limit) inliers.push_back(p);
  }
  if (inliers.size() >= kMinSurfacePoints) points = std::move(inliers);
  const Line line = least_squares(points);

  SurfaceFit fit;
  fit.signed_slope = line.slope;
  fit.intercept = line.intercept;
  fit.angle_deg = std::atan(std::abs(line.slope)) * 180.0 / std::numbers::pi;
  fit.residual_rms = line.rms;
  fit.surface_points = points.size();
  fit.bead_diameter = diameter;
  fit.valid = true;
  fit.problem = SurfaceProblem::kNone;
  return fit;
}

std::string to_string(FlowRegime regime) {
  switch (regime) {
    case FlowRegime::kSlipping:
      return "slipping";
    case FlowRegime::kSlumping:
      return "slumping";
    case FlowRegime::kRolling:
      return "rolling";
    case FlowRegime::kCascading:
      return "cascading";
    case FlowRegime::kCataracting:
      return "cataracting";
    case FlowRegime::kCentrifuging:
      return "centrifuging";
  }
  throw drumix::Error(kWhere, "unknown flow regime", drumix::Error::Kind::kInternal);
}

double froude_number(double omega, double drum_radius, double gravity) {
  if (!std::isfinite(omega)) throw drumix::Error(kWhere, "omega must be finite");
  if (!(drum_radius > 0.0) || !std::isfinite(drum_radius)) {
    throw drumix::Error(kWhere, "the drum radius must be positive and finite");
  }
  if (!(gravity > 0.0) || !std::isfinite(gravity)) {
    throw drumix::Error(kWhere, "gravity must be positive and finite");
  }
  return omega * omega * drum_radius / gravity;
}

double critical_speed_rpm(double drum_diameter) {
  if (!(drum_diameter > 0.0) || !std::isfinite(drum_diameter)) {
    throw drumix::Error(kWhere, "the drum diameter must be positive and finite");
  }
  // Fr = 1 at the wall: omega_c = sqrt(2 g / D), i.e. (60 / 2 pi) sqrt(2 g) / sqrt(D) rpm =
  // 42.30 / sqrt(D) for g = 9.81. The study quotes the rounded 42.3, so use it to match it.
  return 42.3 / std::sqrt(drum_diameter);
}

FlowRegime regime_from_froude(double froude) {
  if (!(froude >= 0.0) || !std::isfinite(froude)) {
    throw drumix::Error(kWhere, "the Froude number must be >= 0 and finite");
  }
  // Mellmann, "The transverse motion of solids in rotating cylinders - forms of motion and
  // transition behavior", Powder Technology 118 (2001) 251-270, gives overlapping Fr ranges
  // (slumping 1e-5..1e-3, rolling 1e-4..1e-2, cascading 1e-3..1e-1, cataracting 0.1..1,
  // centrifuging >= 1) because fill and wall friction move the transitions. The cut points are
  // the geometric middles of the overlaps on his log scale; cascading and cataracting meet at
  // 0.1 without overlap. A drum at rest (Fr = 0) holds a static bed, which is the slumping
  // regime's resting phase.
  if (froude < 3.16e-4) return FlowRegime::kSlumping;
  if (froude < 3.16e-3) return FlowRegime::kRolling;
  if (froude < 0.1) return FlowRegime::kCascading;
  if (froude < 1.0) return FlowRegime::kCataracting;
  return FlowRegime::kCentrifuging;
}

FlowRegime classify_flow(double froude, const SurfaceFit& fit,
                         std::optional<double> wall_corotation_fraction) {
  const FlowRegime predicted = regime_from_froude(froude);
  if (wall_corotation_fraction &&
      !(*wall_corotation_fraction >= 0.0 && *wall_corotation_fraction <= 1.0)) {
    throw drumix::Error(kWhere, "the wall corotation fraction must lie in [0, 1]");
  }
  // Corotation alone does not mean a ring: below the surface a slumping or rolling bed turns with
  // the wall as a solid body, so nearly all its wall beads corotate too. What a ring adds is that
  // it lines the whole wall, which the surface fit detects.
  // The threshold allows for the beads of a ring nearest the axis, which lead the wall by up to
  // ~10 % (measured on centrifuged drum beds: fractions of 0.85-0.89 within 10 % of omega).
  // Well below the critical speed gravity pulls any bead at the top of the wall off it, so no
  // ring can hold there: a full-looking wall at Fr < kMinRingFroude is a high fill, or beads
  // thrown against the upper wall, not a ring.
  if (wall_corotation_fraction && *wall_corotation_fraction >= 0.8 &&
      fit.problem == SurfaceProblem::kNoFreeSurface && froude >= kMinRingFroude) {
    return FlowRegime::kCentrifuging;
  }
  if (predicted == FlowRegime::kCentrifuging && fit.valid) return FlowRegime::kCataracting;
  // Mellmann's rolling and cascading ranges overlap over a decade of Fr (1e-4..1e-2 and
  // 1e-3..1e-1): the surface's shape, not Fr, tells them apart there.
  const bool rolling_or_cascading =
      predicted == FlowRegime::kRolling || predicted == FlowRegime::kCascading;
  if (rolling_or_cascading && fit.valid && fit.bead_diameter > 0.0 &&
      !(wall_corotation_fraction && *wall_corotation_fraction < 0.1)) {
    return fit.residual_rms <= kFlatSurfaceDiameters * fit.bead_diameter ? FlowRegime::kRolling
                                                                         : FlowRegime::kCascading;
  }
  // Above the critical speed, a bed whose wall beads mostly do not turn with the wall has not
  // formed its ring yet (or cannot): it is thrown, not held.
  if (predicted == FlowRegime::kCentrifuging && wall_corotation_fraction &&
      *wall_corotation_fraction < 0.5) {
    return FlowRegime::kCataracting;
  }
  // A bed that keeps its surface but whose wall beads do not follow the wall is sliding on it.
  // Above cataracting speeds beads leave the wall in flight, so a low fraction means nothing there.
  if (wall_corotation_fraction && *wall_corotation_fraction < 0.1 && fit.valid &&
      predicted < FlowRegime::kCataracting) {
    return FlowRegime::kSlipping;
  }
  return predicted;
}

ReposeMeasure conventional_repose_angle(const ParticleBed& bed, const Selection& selection,
                                        const ReposeOptions& options) {
  if (!(options.window > 0.0 && options.window <= 1.0)) {
    throw drumix::Error(kWhere, "the repose window must lie in (0, 1]");
  }
  if (!(options.bin_width >= 0.0) || !std::isfinite(options.bin_width)) {
    throw drumix::Error(kWhere, "the bin width must be >= 0 and finite");
  }
  SurfaceOptions checked;
  checked.slab_half_width = options.slab_half_width;
  check_arguments(bed, selection, 1.0, checked);
  ReposeMeasure measure;
  if (selection.empty()) {
    measure.reason = "no bead selected";
    return measure;
  }
  double r_max = 0.0;
  double y_min = std::numeric_limits<double>::infinity();
  double y_max = -std::numeric_limits<double>::infinity();
  for (auto i : selection) {
    r_max = std::max(r_max, bed.radii[i]);
    y_min = std::min(y_min, bed.positions[i].y());
    y_max = std::max(y_max, bed.positions[i].y());
  }
  const double diameter = 2.0 * r_max;
  const double y_mid = 0.5 * (y_min + y_max);
  const double half_width =
      options.slab_half_width > 0.0 ? options.slab_half_width : 2.0 * diameter;
  double x_lo = std::numeric_limits<double>::infinity();
  double x_hi = -std::numeric_limits<double>::infinity();
  Selection slab;
  for (auto i : selection) {
    if (std::abs(bed.positions[i].y() - y_mid) > half_width) continue;
    slab.push_back(i);
    x_lo = std::min(x_lo, bed.positions[i].x());
    x_hi = std::max(x_hi, bed.positions[i].x());
  }
  const double extent = x_hi - x_lo;
  if (slab.empty() || !(extent > 0.0)) {
    measure.reason = "the mid slab holds no horizontal extent of beads";
    return measure;
  }
  const double window_lo = x_lo + 0.5 * (1.0 - options.window) * extent;
  const double window = options.window * extent;
  const double wanted = options.bin_width > 0.0 ? options.bin_width : diameter;
  const int bins = std::max(1, static_cast<int>(std::lround(window / wanted)));
  const double bin = window / bins;
  std::vector<double> highest(static_cast<std::size_t>(bins),
                              -std::numeric_limits<double>::infinity());
  std::vector<double> highest_x(static_cast<std::size_t>(bins), 0.0);
  for (auto i : slab) {
    const auto& p = bed.positions[i];
    const double offset = p.x() - window_lo;
    if (offset < 0.0 || offset > window) continue;
    const auto b =
        static_cast<std::size_t>(std::clamp(static_cast<int>(offset / bin), 0, bins - 1));
    // Ties go to the smaller x, so that the result does not depend on the beads' order.
    if (p.z() > highest[b] || (p.z() == highest[b] && p.x() < highest_x[b])) {
      highest[b] = p.z();
      highest_x[b] = p.x();
    }
  }
  std::vector<Point> points;
  for (std::size_t b = 0; b < highest.size(); ++b) {
    if (std::isfinite(highest[b])) points.push_back({highest_x[b], highest[b]});
  }
  if (points.size() < 3) {
    measure.reason = std::to_string(points.size()) + " bins with a bead, fewer than 3";
    return measure;
  }
  const Line line = least_squares(points);
  measure.valid = true;
  measure.signed_slope = line.slope;
  measure.intercept = line.intercept;
  measure.angle_deg = std::atan(std::abs(line.slope)) * 180.0 / std::numbers::pi;
  measure.bins = points.size();
  return measure;
}

namespace {

// The share of the beads whose centre lies within `depth` of the wall for which
// `with_wall(tangential speed, distance from the axis)` holds, after the checks both corotation
// measures make. A bead on the axis has no tangential direction; only a depth >= R reaches it.
template <class WithWall>
double near_wall_share(const ParticleBed& bed, const std::vector<drumix::Vec3>& velocities,
                       double drum_radius, double depth, double omega, WithWall with_wall) {
  if (velocities.size() != bed.size()) {
    throw drumix::Error(kWhere, "the bed has " + std::to_string(bed.size()) + " beads but " +
                                    std::to_string(velocities.size()) + " velocities");
  }
  if (!(drum_radius > 0.0) || !std::isfinite(drum_radius)) {
    throw drumix::Error(kWhere, "the drum radius must be positive and finite");
  }
  if (!(depth > 0.0) || !std::isfinite(depth)) {
    throw drumix::Error(kWhere, "the wall depth must be positive and finite");
  }
  // Moving with a still wall would mean exactly at rest: the question has no useful answer.
  if (omega == 0.0 || !std::isfinite(omega)) {
    throw drumix::Error(kWhere, "omega must be non-zero and finite");
  }
  std::size_t near_wall = 0;
  std::size_t moving_with_it = 0;
  for (std::size_t i = 0; i < bed.size(); ++i) {
    const auto& p = bed.positions[i];
    const double rho = std::hypot(p.x(), p.z());
    if (drum_radius - rho > depth || rho == 0.0) continue;
    ++near_wall;
    // (r x v) . y / |r| for r = (x, 0, z): positive the way a positive omega turns.
    const auto& v = velocities[i];
    if (with_wall((p.z() * v.x() - p.x() * v.z()) / rho, rho)) ++moving_with_it;
  }
  return near_wall == 0 ? 0.0
                        : static_cast<double>(moving_with_it) / static_cast<double>(near_wall);
}

}  // namespace

double corotation_fraction(const ParticleBed& bed, const std::vector<drumix::Vec3>& velocities,
                           double drum_radius, double depth, double omega, double tolerance) {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    throw drumix::Error(kWhere, "the tolerance must be positive and finite");
  }
  const double wall_speed = omega * drum_radius;
  return near_wall_share(
      bed, velocities, drum_radius, depth, omega, [&](double tangential, double) {
        return std::abs(tangential - wall_speed) <= tolerance * std::abs(wall_speed);
      });
}

double wall_corotation_fraction(const ParticleBed& bed, const std::vector<drumix::Vec3>& velocities,
                                double drum_radius, double depth, double omega) {
  // A bead turning with v = omega y x r has the angular velocity omega exactly.
  return near_wall_share(bed, velocities, drum_radius, depth, omega,
                         [&](double tangential, double rho) {
                           return std::abs(tangential / rho - omega) <= 0.1 * std::abs(omega);
                         });
}

}  // namespace mixing
