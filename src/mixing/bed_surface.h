#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/vec3.h"
#include "mixing/particle_bed.h"

namespace mixing {

// The bed's free surface and flow regime in a rotating drum.
//
// Frame: the drum's axis is +y through x = z = 0, gravity is -z. The drum turns about +y with
// angular velocity `omega` [rad/s]: a positive omega is a right-handed turn about +y, which carries
// +z toward +x (the top of the wall moves toward +x, the bottom toward -x). A bed turning with a
// positive omega is therefore lifted on the -x side and its free surface falls toward +x:
// dz/dx < 0.

// How fit_free_surface samples the bed.
struct SurfaceOptions {
  // [m] half width of the slab across the axis, centred on the middle of the measured centres'
  // axial extent, whose beads are measured (the end walls bend the surface); 0 = two of the
  // largest bead diameters.
  double slab_half_width = 0.0;
  // Number of equal columns across the x extent of the slab's centres; 0 = one column per largest
  // bead diameter.
  int columns = 0;
  // Fraction of the surface chord, in [0, 0.5), excluded at each end: the curved toe and shoulder.
  double trim = 0.15;
};

// Why a fit found no free surface.
enum class SurfaceProblem {
  kNone,           // the fit is valid
  kNotFitted,      // a default-constructed SurfaceFit: nothing was measured
  kTooFewBeads,    // too few beads in the slab, or too few surface columns to fit a line
  kTooThin,        // the bed is about one bead deep: its top is the wall's shape, not a surface
  kNoFreeSurface,  // beads line the whole wall: a centrifuged (or full) bed
};

// A straight line z = intercept + signed_slope * x fitted to the top of the bed in the x-z plane.
struct SurfaceFit {
  double angle_deg = 0.0;          // dynamic angle of repose: atan(|signed_slope|), in [0, 90)
  double signed_slope = 0.0;       // dz/dx; negative for a bed lifted by a positive omega
  double intercept = 0.0;          // [m] height of the line at the axis, x = 0
  double residual_rms = 0.0;       // [m] rms vertical distance of the surface points from the line
  std::size_t surface_points = 0;  // columns the line was fitted to
  double bead_diameter = 0.0;      // [m] of the largest selected bead
  bool valid = false;
  SurfaceProblem problem = SurfaceProblem::kNotFitted;
  std::string reason;  // for an invalid fit, what was wrong, in words
};

// Fits the free surface of the beads of `selection` (usually select_all(bed)) in a drum of radius
// `drum_radius` [m] about the frame's axis.
//
// Beads in the mid slab are projected onto x-z and binned along x into columns; the top of each
// column is the top (z + radius) of its highest bead, taken at that bead's x. Columns of fewer
// than two beads, columns whose top bead touches the wall (within one diameter: beyond the
// surface chord of a bed filled above the axis, the top of a column is the wall) and the trimmed
// ends of the chord are dropped. Points far from a robust (Theil-Sen) line through the rest, more
// than three robust deviations and at least one diameter off (beads in flight above a cascading or
// cataracting bed), are dropped too, and a least-squares line is fitted to what remains.
//
// Physical cases without a surface give valid = false with a problem and reason: fewer than ten
// beads in the slab or fewer than five surface columns, a bed whose median column is less than
// two diameters deep, and a bed lining the whole wall (at least 95 % of the sectors around the
// axis, each about two diameters of arc, hold a bead within two diameters of the wall). Throws
// drumix::Error for bad arguments: drum_radius <= 0, options out of range, a selected index
// outside the bed, a selected bead with radius <= 0 or a non-finite centre, or radii and positions
// of different sizes.
SurfaceFit fit_free_surface(const ParticleBed& bed, const Selection& selection, double drum_radius,
                            const SurfaceOptions& options = {});

// The dynamic angle of repose as the field measures it: in the mid-width slab (centred on the
// middle of the selected centres' axial extent), the highest bead centre in each of equal bins
// about one bead diameter wide across the central `window` share of the slab's horizontal extent
// (its centres' x range), a least-squares line z = intercept + slope x through those centres,
// angle = atan|slope|.
struct ReposeOptions {
  double slab_half_width = 0.0;  // [m]; 0 = two of the largest bead diameters
  double bin_width = 0.0;        // [m]; 0 = one largest bead diameter (rounded to equal bins)
  double window = 0.6;           // central share of the horizontal extent, in (0, 1]
};

struct ReposeMeasure {
  bool valid = false;
  std::string reason;  // why not, when not valid
  double angle_deg = 0.0;
  double signed_slope = 0.0;  // dz/dx
  double intercept = 0.0;     // [m] at x = 0
  std::size_t bins = 0;       // bins with a bead, the points of the line
};

// Not valid with fewer than three bins holding a bead. Throws drumix::Error for bad arguments
// (as fit_free_surface, and a window outside (0, 1] or a negative bin width).
ReposeMeasure conventional_repose_angle(const ParticleBed& bed, const Selection& selection,
                                        const ReposeOptions& options = {});

enum class FlowRegime { kSlipping, kSlumping, kRolling, kCascading, kCataracting, kCentrifuging };

// "slipping", "slumping", "rolling", "cascading", "cataracting", "centrifuging".
std::string to_string(FlowRegime regime);

// Froude number Fr = omega^2 R / g: centripetal over gravitational acceleration at the wall.
// omega [rad/s] of either sign, drum_radius R [m] > 0, gravity g [m/s^2] > 0 (its magnitude);
// throws drumix::Error otherwise.
double froude_number(double omega, double drum_radius, double gravity = 9.81);

// Critical speed n_c = 42.3 / sqrt(D) [rpm] of a drum of inner diameter D [m] > 0: the speed at
// which Fr = 1 and a bead at the wall's top is held against it. Throws drumix::Error for D <= 0.
double critical_speed_rpm(double drum_diameter);

// The regime that the Froude number alone predicts (Mellmann 2001): slumping below Fr = 3.16e-4,
// rolling below 3.16e-3, cascading below 0.1, cataracting below 1, centrifuging from 1. Slipping
// depends on wall friction, not on Fr, and is never predicted. Throws drumix::Error for a negative
// or non-finite Fr.
FlowRegime regime_from_froude(double froude);

// A free surface is flat (the rolling regime's straight surface) when its rms distance from the
// fitted line is at most this many bead diameters; a cascading surface bends (kidney shape).
inline constexpr double kFlatSurfaceDiameters = 0.5;

// Below this Froude number no bed centrifuges, whatever the fill: gravity at the top of the wall
// exceeds the centripetal pull more than threefold (rings form near Fr = 1, from about 0.5 in
// highly filled, frictional beds).
inline constexpr double kMinRingFroude = 0.3;

// The regime from the Froude number, refined by what was measured:
// - rolling or cascading, where Fr predicts either (3.16e-4 <= Fr < 0.1, where Mellmann's ranges
//   overlap), by the shape of the valid surface fit: flat (residual rms at most
//   kFlatSurfaceDiameters of the fit's bead diameter) is rolling, bent is cascading;
// - centrifuging when the wall corotation fraction is >= 0.8 and the fit found beads lining the
//   whole wall (kNoFreeSurface), at Fr >= kMinRingFroude;
// - cataracting instead of centrifuging when Fr >= 1 but the fit found a free surface, or fewer
//   than half the wall beads turn with the wall: the bed has not formed a ring (it slips on the
//   wall, or fill and friction shift the critical speed);
// - slipping when the corotation fraction is < 0.1, the fit found a free surface and Fr predicts
//   less than cataracting: the bed keeps its place while the wall slides under it.
// `wall_corotation_fraction` is in [0, 1] (see wall_corotation_fraction()); leave it empty when no
// velocities were measured. Throws drumix::Error for a fraction outside [0, 1] or a bad Fr.
FlowRegime classify_flow(double froude, const SurfaceFit& fit,
                         std::optional<double> wall_corotation_fraction);

// Wall corotation as the field measures it: among the beads whose centre lies within `depth` [m]
// > 0 of the shell (drum_radius minus distance from the axis <= depth), the share whose
// tangential speed about +y, (z v_x - x v_z) / sqrt(x^2 + z^2) (positive the way a positive omega
// turns), is within `tolerance` x |omega| R of the wall speed omega R. 0 if no bead lies that
// near the wall. Throws drumix::Error for bad arguments (omega zero or non-finite, depth or
// tolerance <= 0, velocities not one per bead).
double corotation_fraction(const ParticleBed& bed, const std::vector<drumix::Vec3>& velocities,
                           double drum_radius, double depth, double omega, double tolerance = 0.2);

// The angular variant (sample "corotation_angular"): among the beads whose centre lies within
// `depth` [m] > 0 of the wall (drum_radius minus distance from the axis <= depth), the fraction
// turning with the wall: angular velocity about +y,
// (z v_x - x v_z) / (x^2 + z^2), within 10 % of `omega` [rad/s], which must be non-zero.
// `velocities` [m/s] are one per bead. 0 if no bead lies that near the wall. Throws drumix::Error
// for bad arguments.
double wall_corotation_fraction(const ParticleBed& bed, const std::vector<drumix::Vec3>& velocities,
                                double drum_radius, double depth, double omega);

}  // namespace mixing
