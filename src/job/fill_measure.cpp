#include "job/fill_measure.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "dem/drum.h"
#include "job/bed_occupancy.h"

namespace job {

namespace {

using drumix::Vec3;

// Depth of the boundary layers left out of the interior, in large bead diameters: the packing
// next to a wall or the surface is looser over about one diameter, ordered for about two.
constexpr double kBoundaryDiameters = 2.0;
// Next to the internals (shaft, paddles) the interior starts after one large diameter, the
// looser first layer: two would leave too little bed in a drum with eight paddles (in the
// half-size configuration C drum about 75 bead volumes, a few grid points across, against
// about 300 with one).
constexpr double kInternalBoundaryDiameters = 1.0;
// The dividing surface is found from this far below the estimated top, in large diameters.
constexpr double kColumnDepthDiameters = 4.0;
// Central share of the surface chord whose columns find the dividing surface.
constexpr double kSurfaceWindow = 0.6;

double median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

std::optional<FillMeasurement> measure_fill(const study::DrumJob& job,
                                            const dem::Particles& particles,
                                            const std::vector<dem::Wall>& internals) {
  const double R = job.drum.radius();
  const double W = job.drum.width;
  const double large = std::max(job.bed.diameters[0], job.bed.diameters[1]);
  const double small = std::min(job.bed.diameters[0], job.bed.diameters[1]);
  const double edge = kBoundaryDiameters * large;
  const double y_lo = edge;
  const double y_hi = W - edge;
  if (particles.size() == 0 || y_hi <= y_lo) return std::nullopt;

  // 1. A first estimate of the top: the median top of the highest bead in columns one large
  // diameter wide, over those whose top bead is not against the mantle (beyond the surface chord
  // the top of a column is the wall).
  const int columns = std::max(1, static_cast<int>(std::ceil(2.0 * R / large)));
  std::vector<double> tops(static_cast<std::size_t>(columns),
                           -std::numeric_limits<double>::infinity());
  std::vector<double> reach(static_cast<std::size_t>(columns), 0.0);
  double solid = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const Vec3& x = particles.position[i];
    const double r = particles.radius[i];
    solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    if (x.y() < y_lo || x.y() > y_hi) continue;
    const int c = std::clamp(static_cast<int>((x.x() + R) / large), 0, columns - 1);
    if (x.z() + r > tops[static_cast<std::size_t>(c)]) {
      tops[static_cast<std::size_t>(c)] = x.z() + r;
      reach[static_cast<std::size_t>(c)] = std::hypot(x.x(), x.z()) + r;
    }
  }
  std::vector<double> surface_tops;
  for (int c = 0; c < columns; ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (std::isfinite(tops[k]) && reach[k] < R - large) surface_tops.push_back(tops[k]);
  }
  if (surface_tops.empty()) return std::nullopt;
  const double top_estimate = median(surface_tops);

  BedOccupancy beads(large);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    beads.add(particles.position[i], particles.radius[i]);
  }
  const auto solid_at = [&](const Vec3& p) { return !beads.clear(p, 0.0, 0.0); };

  // The grid, a third of the small diameter apart. Internals (shaft, paddles) are taken as they are
  // at mid-width, so whether a point is near one is decided once per (x, z). Paddles narrower than
  // the drum (paddle_span < 1) then count over the whole width: the measured fill of such a bed
  // reads low by their share of the cross-section times (1 - span), about 0.02 for configuration
  // C at span 0.5.
  const double h = small / 3.0;
  const int n = static_cast<int>(std::ceil(2.0 * R / h));
  const auto coordinate = [&](int i) { return -R + (i + 0.5) * h; };
  std::vector<char> near_internal(static_cast<std::size_t>(n) * n, 0);
  if (!internals.empty()) {
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < n; ++k) {
        const Vec3 p(coordinate(i), 0.5 * W, coordinate(k));
        near_internal[static_cast<std::size_t>(i) * n + k] =
            !dem::clear_of_walls(internals, p, 0.0, kInternalBoundaryDiameters * large);
      }
    }
  }
  const auto excluded = [&](int i, int k) {
    return near_internal[static_cast<std::size_t>(i) * n + k] != 0;
  };
  std::vector<double> ys;
  for (double y = y_lo + 0.5 * h; y < y_hi; y += h) ys.push_back(y);

  std::vector<char> inside_internal(static_cast<std::size_t>(n) * n, 0);
  if (!internals.empty()) {
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < n; ++k) {
        const Vec3 p(coordinate(i), 0.5 * W, coordinate(k));
        inside_internal[static_cast<std::size_t>(i) * n + k] =
            !dem::clear_of_walls(internals, p, 0.0, 0.0);
      }
    }
  }
  const auto in_internal = [&](int i, int k) {
    return inside_internal[static_cast<std::size_t>(i) * n + k] != 0;
  };
  // 2. Voids inside the bed (beneath beads resting on a paddle): the union of the empty balls of
  // the small beads' radius whose centres lie a large diameter or more below the top bead of
  // their column: holes that could take a small bead, which a packing of small beads never
  // leaves (its pores hold balls of at most ~0.3 of a diameter). Between large beads of a
  // bi-disperse bed a few pores are that large (~1 % of the interior of the large beads' side).
  // They are not bed: the interior leaves them out, the surface columns count them as taken (as
  // internals), and the bulk volume excludes them.
  const int ny = static_cast<int>(ys.size());
  const auto at = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(i) * ny + j) * n + k;
  };
  std::vector<char> hole(static_cast<std::size_t>(n) * ny * n, 0);
  std::size_t hole_count = 0;
  {
    const double ball = 0.5 * small;
    const int reach = static_cast<int>(std::floor(ball / h));
    std::vector<std::array<int, 3>> offsets;
    for (int a = -reach; a <= reach; ++a)
      for (int b = -reach; b <= reach; ++b)
        for (int c = -reach; c <= reach; ++c)
          if ((a * a + b * b + c * c) * h * h <= ball * ball) offsets.push_back({a, b, c});
    for (int i = 0; i < n; ++i) {
      const double x = coordinate(i);
      const int column = std::clamp(static_cast<int>((x + R) / large), 0, columns - 1);
      const double top = tops[static_cast<std::size_t>(column)] - large;
      for (int k = 0; k < n; ++k) {
        const double z = coordinate(k);
        if (z >= top || std::hypot(x, z) > R - ball || in_internal(i, k)) continue;
        for (int j = 0; j < ny; ++j) {
          const Vec3 p(x, ys[static_cast<std::size_t>(j)], z);
          if (!beads.clear(p, ball, 0.0)) continue;
          for (const auto& [a, b, c] : offsets) {
            const int ii = i + a;
            const int jj = j + b;
            const int kk = k + c;
            if (ii < 0 || ii >= n || jj < 0 || jj >= ny || kk < 0 || kk >= n) continue;
            if (in_internal(ii, kk) || hole[at(ii, jj, kk)]) continue;
            hole[at(ii, jj, kk)] = 1;
            ++hole_count;
          }
        }
      }
    }
  }
  const double void_volume = static_cast<double>(hole_count) * h * h * h * W / (y_hi - y_lo);

  // 3. The interior: two large diameters from mantle, end walls, internals and the top. The top
  // is the lowest of the bed's median top and the top beads of the point's column and the two
  // beside it (a column's top bead may stand at its edge): a bed whose surface steps down on one
  // side (beads held up by the paddles on the other) would otherwise count the empty space above
  // its low side as interior.
  std::size_t valid = 0;
  std::size_t occupied = 0;
  for (int i = 0; i < n; ++i) {
    const double x = coordinate(i);
    const int column = std::clamp(static_cast<int>((x + R) / large), 0, columns - 1);
    double top = top_estimate;
    for (int c = std::max(0, column - 1); c <= std::min(columns - 1, column + 1); ++c) {
      top = std::min(top, tops[static_cast<std::size_t>(c)]);
    }
    for (int k = 0; k < n; ++k) {
      const double z = coordinate(k);
      if (z > top - edge || std::hypot(x, z) > R - edge || excluded(i, k)) continue;
      for (int j = 0; j < ny; ++j) {
        if (hole[at(i, j, k)]) continue;
        ++valid;
        if (solid_at(Vec3(x, ys[static_cast<std::size_t>(j)], z))) ++occupied;
      }
    }
  }
  if (valid == 0) return std::nullopt;
  FillMeasurement fill;
  fill.interior_solid_fraction = static_cast<double>(occupied) / static_cast<double>(valid);
  if (fill.interior_solid_fraction <= 0.0) return std::nullopt;

  // 4. The surface profile: in each column of the grid across the drum, a Gibbs dividing surface
  // from a base four large diameters below the column's top bead (or the mantle, if that is
  // higher): base + the column's solid length / the interior fraction. Internals in a column take
  // their length in full, so that a paddle below the surface raises it as beads would, and the
  // volume below counts only free space (a paddle standing out of the bed adds nothing).
  double bulk_area = 0.0;  // of the cross-section below the surface, internals excluded
  double window_height = 0.0;
  std::size_t window_columns = 0;
  const double half_chord = std::sqrt(std::max(0.0, R * R - top_estimate * top_estimate));
  for (int i = 0; i < n; ++i) {
    const double x = coordinate(i);
    if (std::abs(x) >= R) continue;
    const double wall = std::sqrt(R * R - x * x);  // the mantle at -wall and +wall
    const int c = std::clamp(static_cast<int>((x + R) / large), 0, columns - 1);
    const double local_top = tops[static_cast<std::size_t>(c)];
    if (!std::isfinite(local_top)) continue;  // no bead over this column
    const double base = std::max(-wall, local_top - kColumnDepthDiameters * large);
    const double ceiling = std::min(wall, local_top + kColumnDepthDiameters * large);
    double solid_length = 0.0;
    double internal_length = 0.0;
    int first = -1;
    for (int k = 0; k < n; ++k) {
      const double z = coordinate(k);
      if (z < base || z > ceiling) continue;
      if (first < 0) first = k;
      if (in_internal(i, k)) {
        internal_length += h;
        continue;
      }
      // A hole is taken space here, like an internal: the bulk volume leaves it out below.
      double taken = 0.0;
      for (int j = 0; j < ny; ++j) {
        if (hole[at(i, j, k)]) {
          internal_length += h / static_cast<double>(ny);
        } else if (solid_at(Vec3(x, ys[static_cast<std::size_t>(j)], z))) {
          taken += 1.0;
        }
      }
      solid_length += h * taken / static_cast<double>(ny);
    }
    if (first < 0) continue;
    const double lower_face = -R + first * h;
    const double surface =
        std::min(wall, lower_face + solid_length / fill.interior_solid_fraction + internal_length);
    double below = surface + wall;
    for (int k = 0; k < n; ++k) {
      if (coordinate(k) < surface && in_internal(i, k)) below -= h;
    }
    bulk_area += std::max(0.0, below) * h;
    if (std::abs(x) <= kSurfaceWindow * half_chord) {
      window_height += surface;
      ++window_columns;
    }
  }
  if (window_columns == 0) return std::nullopt;
  fill.surface_height = window_height / static_cast<double>(window_columns);
  fill.bulk_volume = W * bulk_area - void_volume;
  fill.fill_fraction = fill.bulk_volume / study::free_volume(job.drum);
  fill.bulk_packing = fill.bulk_volume > 0.0 ? solid / fill.bulk_volume : 0.0;
  return fill;
}

}  // namespace job
