// Drum jobs that rotate (label physics): segregated start and mixing at 8 rpm, the dynamic angle
// of repose at 8 and 40 rpm, centrifuging above the critical speed, conservation and
// containment, and every paddle set-up of jobs/drums/.
//
// The full study drum (280 x 140 mm, ~6 700 beads, 75 s) takes far too long for a test, so every
// case runs a reduced one: an ordinary drum of 160 x 40 mm holding 10 mm glass beads (D/d = 16,
// four beads across the width, ~450 beads at 50 % fill; the time step of 10 mm beads, 8.8e-5 s,
// runs ~9e6 particle-steps/s, i.e. one simulated second in ~0.6 s). D/d = 16 still leaves the
// free surface wide enough for its fit (more than ten bead columns) and the near-wall region (two
// diameters) a ring of its own. Rotation speeds are those of the issue (8, 40 rpm, 1.3 n_c of
// this drum), not Froude-scaled from the study's drum.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "job/drum_run.h"
#include "job_test_support.h"

namespace {

using jobtest::json;
using jobtest::kPi;
using jobtest::resolve;
using jobtest::Vec3;

constexpr double kD = 0.16;  // the reduced drum's diameter [m]
constexpr double kW = 0.04;  // and width [m]
constexpr double kBead = 0.01;

json reduced_job(double rpm, double duration, double fill = 0.5) {
  return {{"kind", "drum"},
          {"drum", {{"diameter", kD}, {"width", kW}}},
          {"bed", {{"diameters", {kBead, kBead}}, {"fill_fraction", fill}}},
          // 0.4 s of fill and 0.4 s of settling bring this small bed to rest (~5e-6 J/kg against
          // the 1e-4 J/kg threshold); the run would stop with an error otherwise.
          {"protocol", {{"fill_time", 0.4}, {"settle_time", 0.4}}},
          {"rotation", {{"rpm", rpm}, {"duration", duration}}},
          {"sampling", {{"every", 0.5}}},
          {"snapshots", {{"every", 0}}}};
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Median of the repose_angle samples from rotation time t0 on.
double median_repose(const jobtest::MemorySink& sink, double t0, std::size_t& used) {
  std::vector<double> v;
  for (const auto& [t, value] : sink.series("repose_angle")) {
    if (t >= t0 - 1e-9) v.push_back(value);
  }
  used = v.size();
  return median(v);
}

// Every bead of every frame lies inside the drum of `job` (the rest pose is enough for a drum
// without internals); returns the largest overlap with the walls as a fraction of the radius.
double largest_wall_overlap(const study::DrumJob& job, const std::vector<jobtest::Frame>& frames) {
  double worst = -1.0;
  for (const auto& f : frames) {
    for (std::size_t i = 0; i < f.positions.size(); ++i) {
      worst = std::max(worst, jobtest::wall_overlap(job, f.positions[i], f.radii[i]) / f.radii[i]);
    }
  }
  return worst;
}

TEST(DrumPhysics, OrdinaryDrumAt8RpmStartsSegregatedMixesAndKeepsEveryBead) {
  // 10 s at 8 rpm: 1.33 revolutions of the reduced drum (~7 s of wall time).
  json spec = reduced_job(8.0, 10.0);
  spec["snapshots"] = {{"every", 2.5}, {"pictures", false}};
  const auto job = resolve(spec);
  jobtest::MemorySink sink;
  const auto summary = job::run_drum_job(job, sink);

  const auto nn = sink.series("nn");
  ASSERT_EQ(nn.size(), 21u);  // 0, 0.5, ..., 10 s
  EXPECT_EQ(nn.front().first, 0.0);
  // Side by side at the start: only the beads along the splitter's plane have neighbours of the
  // other species. 0.15 is the bound.
  EXPECT_LT(nn.front().second, 0.15);
  // Over the first revolution (7.5 s) the interface is sheared across the surface layer: the
  // index rises well above its start. The margin, 0.1, is about a third of the rise this bed
  // shows (0.08 -> ~0.4) and several times the sample-to-sample scatter of the index (~0.02).
  double late = 0.0;
  for (const auto& [t, v] : nn) {
    if (t >= 7.5) late = std::max(late, v);
  }
  EXPECT_GT(late, nn.front().second + 0.1);
  EXPECT_GT(nn.back().second, nn.front().second + 0.1);

  // Mass and beads conserved: the same ids, count and total mass at every snapshot as the job
  // asked for (1e-12 relative: sums of the same masses in another order).
  EXPECT_EQ(job.bed.material.density, 2700.0);  // glass, Table 1
  const double mass =
      job.bed.material.density * (job.bed.counts[0] * jobtest::sphere_volume(kBead) +
                                  job.bed.counts[1] * jobtest::sphere_volume(kBead));
  ASSERT_EQ(sink.frames.size(), 5u);  // 0, 2.5, 5, 7.5, 10 s
  for (const auto& f : sink.frames) {
    EXPECT_EQ(f.ids.size(), job.bed.counts[0] + job.bed.counts[1]) << f.rotation_time;
    EXPECT_NEAR(f.total_mass, mass, 1e-12 * mass) << f.rotation_time;
    std::vector<std::uint32_t> ids = f.ids;
    std::sort(ids.begin(), ids.end());
    for (std::size_t i = 0; i < ids.size(); ++i) ASSERT_EQ(ids[i], i) << f.rotation_time;
  }
  // No bead outside the drum: overlaps with mantle and end disks stay those of contacts. A 10 mm
  // bead under the bed's weight overlaps the wall by well under 5 % of its radius (the hooke
  // stiffness is set for 2 m/s impacts); one that went through a wall would show > 100 %.
  EXPECT_LT(largest_wall_overlap(job, sink.frames), 0.05);
  EXPECT_EQ(summary.counts, job.bed.counts);
}

TEST(DrumPhysics, ReposeAngleIsInTheRollingRangeAt8RpmAndSteeperAt40Rpm) {
  // Medians of the repose_angle samples after the first revolution: from 7.5 s at 8 rpm (run
  // 10 s), from 1.5 s at 40 rpm (run 4 s), sampled every 0.25 s: single fits of this small bed
  // scatter by +-6 degrees, their median by far less. ~9 s of wall time together.
  json slow_spec = reduced_job(8.0, 10.0);
  slow_spec["sampling"]["every"] = 0.25;
  json fast_spec = reduced_job(40.0, 4.0);
  fast_spec["sampling"]["every"] = 0.25;
  jobtest::MemorySink slow;
  const auto slow_job = resolve(slow_spec);
  job::run_drum_job(slow_job, slow);
  jobtest::MemorySink fast;
  const auto fast_job = resolve(fast_spec);
  job::run_drum_job(fast_job, fast);
  std::size_t n_slow = 0;
  std::size_t n_fast = 0;
  const double angle_slow = median_repose(slow, 7.5, n_slow);
  const double angle_fast = median_repose(fast, 1.5, n_fast);
  // Enough fits to take a median of (11 samples each; a fit fails now and then, more often at
  // 40 rpm where beads fly above the surface).
  EXPECT_GE(n_slow, 8u);
  EXPECT_GE(n_fast, 6u);
  // The range for the rolling regime of glass beads. (The Froude number at 8 rpm,
  // 5.7e-3, is past Mellmann's rolling/cascading boundary, so the flow_regime samples say 3,
  // cascading, as they do for the study's own drum at 8 rpm, Fr = 0.01.)
  EXPECT_GT(angle_slow, 20.0);
  EXPECT_LT(angle_slow, 45.0);
  // At 40 rpm the surface steepens (and curves). 3 degrees: above the spread of such medians
  // (~1-2 degrees between neighbouring windows) so that a flat dependence on speed fails.
  EXPECT_GT(angle_fast, angle_slow + 3.0) << "8 rpm " << angle_slow << ", 40 rpm " << angle_fast;
  RecordProperty("repose_8rpm", std::to_string(angle_slow));
  RecordProperty("repose_40rpm", std::to_string(angle_fast));
}

TEST(DrumPhysics, CohesionSjkrSteepensTheReposeAngle) {
  // The reduced drum at 16 rpm under hertz (LIGGGHTS: sjkr was derived for Hertz) with cohesion
  // sjkr, bead-bead and bead-wall alike, at 0, 3e4 and 6e4 J/m³. The largest net pull of a hertz
  // contact, 2π R* k δ*/3 at δ* = (4/9) δ_eq, is at 6e4 J/m³ ~1e-3 N for a pair and ~8e-3 N on the
  // wall (R* twice, δ_eq four times as large), against a bead's weight of 1.4e-2 N. Medians of the
  // robust surface fits (repose_angle_robust) from 1.5 s to 6 s, every 0.25 s: 19 samples each;
  // ~20 s of wall time together. Measured 41.0, 43.8 and 45.2 degrees. (From ~1e5 J/m³ on, beads
  // coat the wall of this drum and the bed turns in clumps: most fits find no free surface, so the
  // test stays below.)
  std::vector<double> angles;
  for (const double k : {0.0, 3e4, 6e4}) {
    json spec = reduced_job(16.0, 6.0);
    spec["sampling"]["every"] = 0.25;
    spec["contact"] = {{"normal", "hertz"}};
    if (k > 0.0) {
      spec["contact"]["cohesion"] = "sjkr";
      spec["contact"]["cohesion_energy_density"] = {{"bead_bead", k}, {"bead_wall", k}};
    }
    jobtest::MemorySink sink;
    job::run_drum_job(resolve(spec), sink);
    std::vector<double> late;
    for (const auto& [t, value] : sink.series("repose_angle_robust")) {
      if (t >= 1.5 - 1e-9) late.push_back(value);
    }
    EXPECT_GE(late.size(), 15u) << "k = " << k;
    angles.push_back(median(late));
    RecordProperty("repose_k_" + std::to_string(static_cast<int>(k)),
                   std::to_string(angles.back()));
  }
  // Each step by more than 1 degree and the whole rise by more than 3 (the spread of such medians
  // is ~1-2 degrees between neighbouring windows, DrumPhysics.ReposeAngle...): a flat dependence
  // on k, or cohesion that does not act, fails.
  const std::string all = std::to_string(angles[0]) + ", " + std::to_string(angles[1]) + ", " +
                          std::to_string(angles[2]);
  EXPECT_GT(angles[1], angles[0] + 1.0) << all;
  EXPECT_GT(angles[2], angles[1] + 1.0) << all;
  EXPECT_GT(angles[2], angles[0] + 3.0) << all;
}

// The unwrapped angle of each bead about +y, positive the way the drum turns (+z toward +x), at
// every frame from `from` to `to` relative to its angle at `from`: a bead must move less than
// half a turn between frames.
std::map<std::uint32_t, std::vector<double>> angle_paths(const std::vector<jobtest::Frame>& frames,
                                                         std::size_t from, std::size_t to) {
  std::map<std::uint32_t, std::vector<double>> paths;
  std::map<std::uint32_t, double> last;
  for (std::size_t k = from; k <= to; ++k) {
    const auto& f = frames[k];
    for (std::size_t i = 0; i < f.ids.size(); ++i) {
      const double a = std::atan2(f.positions[i].x(), f.positions[i].z());
      auto& path = paths[f.ids[i]];
      const auto it = last.find(f.ids[i]);
      if (it == last.end()) {
        path.push_back(0.0);
      } else {
        double step = a - it->second;
        step -= 2.0 * kPi * std::round(step / (2.0 * kPi));
        path.push_back(path.back() + step);
      }
      last[f.ids[i]] = a;
    }
  }
  return paths;
}

struct Corotation {
  std::size_t near_wall = 0;     // beads within two diameters of the wall at the window's start
  double full_turn_share = 0.0;  // of them, the share that turned >= 0.9 x 360 deg
  double with_wall_share = 0.0;  // the share that also never fell 0.1 turn behind or ahead of
                                 // its place on the wall
  double mean_turn = 0.0;        // their mean turn / the drum's
};

// Runs the reduced drum at `rpm` for `turns` turns and measures the last one: which beads near
// the wall at its start go round with the wall. 24 snapshots per turn: 15 degrees apart, far
// below the half turn the unwrapping needs.
Corotation last_turn(double rpm, int turns, double fill, jobtest::MemorySink& sink) {
  const double period = 60.0 / rpm;
  json spec = reduced_job(rpm, turns * period, fill);
  spec["snapshots"] = {{"every", period / 24.0}, {"pictures", false}};
  spec["sampling"]["every"] = period / 2.0;
  const auto job = resolve(spec);
  job::run_drum_job(job, sink);
  const std::size_t to = sink.frames.size() - 1;
  const std::size_t from = to - 24;
  EXPECT_NEAR(sink.frames[to].rotation_time - sink.frames[from].rotation_time, period, 1e-9);
  const auto paths = angle_paths(sink.frames, from, to);
  const auto& start = sink.frames[from];
  const double R = 0.5 * kD;
  const double omega = rpm * 2.0 * kPi / 60.0;
  Corotation c;
  std::size_t full = 0;
  std::size_t with_wall = 0;
  for (std::size_t i = 0; i < start.ids.size(); ++i) {
    if (std::hypot(start.positions[i].x(), start.positions[i].z()) < R - 2.0 * kBead) continue;
    ++c.near_wall;
    const auto& path = paths.at(start.ids[i]);
    const double turn = path.back() / (2.0 * kPi);
    c.mean_turn += turn;
    if (turn < 0.9) continue;
    ++full;
    double drift = 0.0;
    for (std::size_t k = 0; k < path.size(); ++k) {
      const double wall = omega * (sink.frames[from + k].rotation_time - start.rotation_time);
      drift = std::max(drift, std::abs(path[k] - wall) / (2.0 * kPi));
    }
    if (drift <= 0.1) ++with_wall;
  }
  if (c.near_wall > 0) {
    c.full_turn_share = static_cast<double>(full) / c.near_wall;
    c.with_wall_share = static_cast<double>(with_wall) / c.near_wall;
    c.mean_turn /= c.near_wall;
  }
  return c;
}

TEST(DrumPhysics, AboveCriticalSpeedTheBedCentrifuges) {
  // 1.3 n_c = 1.3 x 42.3 / sqrt(0.16) = 137.5 rpm: three turns to spin the bed up (it starts at
  // rest with a step in speed), the fourth measured. 50 % fill: the ring is ~2.3 diameters
  // thick, so nearly the whole bed lies within two diameters of the wall. ~1.5 s of wall time.
  const double rpm = 1.3 * 42.3 / std::sqrt(kD);
  jobtest::MemorySink sink;
  const Corotation c = last_turn(rpm, 4, 0.5, sink);
  EXPECT_GT(c.near_wall, 250u);
  // The criterion: those beads go round with the wall through a full turn; >= 90 % of
  // them turn >= 0.9 x 360 deg, and stay within 0.1 turn of their place on the wall throughout.
  // (This bed gives 100 % on both; 90 % leaves room for a few beads slipping at the inner face.)
  EXPECT_GE(c.full_turn_share, 0.9) << "mean turn " << c.mean_turn;
  EXPECT_GE(c.with_wall_share, 0.9) << "mean turn " << c.mean_turn;
  // On average a bead turns with the wall: the ring here advances ~2 % per turn ahead of it
  // (beads near the bottom roll ahead of the wall by up to 10 %), so 5 % either way.
  EXPECT_NEAR(c.mean_turn, 1.0, 0.05);
  // The sampled flow regime agrees over the measured turn (code 5: centrifuging).
  const double period = 60.0 / rpm;
  std::size_t samples = 0;
  for (const auto& [t, code] : sink.series("flow_regime")) {
    if (t < 3.0 * period - 1e-9) continue;
    EXPECT_EQ(code, 5.0) << "t = " << t;
    ++samples;
  }
  EXPECT_EQ(samples, 3u);  // at 3, 3.5 and 4 turns
}

TEST(DrumPhysics, BelowCriticalSpeedWallBeadsDoNotGoRoundWithTheWall) {
  // The control of the test above, so that its criterion is shown to tell the regimes apart: at
  // 0.5 n_c (52.9 rpm, cataracting) beads rise with the wall and fall back over the surface.
  // (At 50 % fill the bed circulates around the drum's axis, so most wall beads still gain a
  // full turn of angle in one turn of the drum; what they do not do is keep their place on the
  // wall.) Three turns, the third measured; ~2 s.
  const double rpm = 0.5 * 42.3 / std::sqrt(kD);
  jobtest::MemorySink sink;
  const Corotation c = last_turn(rpm, 3, 0.5, sink);
  EXPECT_GT(c.near_wall, 100u);
  // This bed gives 0; 0.3 is far below the 0.9 of a centrifuged bed.
  EXPECT_LT(c.with_wall_share, 0.3) << "mean turn " << c.mean_turn;
  for (const auto& [t, code] : sink.series("flow_regime")) {
    EXPECT_NE(code, 5.0) << "t = " << t;
  }
}

// Every paddle set-up shipped in jobs/drums/ runs a short job: scaled by 0.5 (140 x 70 mm,
// shaft 5 mm, plates 30 / 50 mm long and 2 mm thick), 10 mm beads at 40 % fill (~480 beads),
// 1 s at 16 rpm: the plates sweep ~100 degrees through the bed. ~1.5 s each.
class PaddleSetUp : public ::testing::TestWithParam<const char*> {};

TEST_P(PaddleSetUp, RunsAShortJobWithEveryBeadOutsideThePaddles) {
  const json spec = {{"kind", "drum"},
                     {"drum", {{"like", GetParam()}, {"scale", 0.5}}},
                     {"bed", {{"diameters", {kBead, kBead}}, {"fill_fraction", 0.4}}},
                     {"protocol", {{"fill_time", 0.4}, {"settle_time", 0.8}}},
                     {"rotation", {{"rpm", 16.0}, {"duration", 1.0}}},
                     {"sampling", {{"every", 0.5}}},
                     {"snapshots", {{"every", 0.5}, {"pictures", false}}}};
  const auto job = resolve(spec);
  const std::map<std::string, std::size_t> paddles{{"ordinary", 0}, {"A", 2}, {"B", 4}, {"C", 8}};
  EXPECT_EQ(job.drum.paddles.size(), paddles.at(GetParam()));
  jobtest::MemorySink sink;
  job::DrumJobSummary summary;
  ASSERT_NO_THROW(summary = job::run_drum_job(job, sink));
  EXPECT_EQ(summary.counts, job.bed.counts);
  EXPECT_LE(summary.max_initial_overlap, 0.01);
  ASSERT_EQ(sink.frames.size(), 3u);
  const double omega = 16.0 * 2.0 * kPi / 60.0;
  for (const auto& f : sink.frames) {
    EXPECT_EQ(f.ids.size(), job.bed.counts[0] + job.bed.counts[1]);
    // Into the drum's body frame: undo the turn omega t about +y (+z toward +x).
    const double a = -omega * f.rotation_time;
    double worst = -1.0;
    for (std::size_t i = 0; i < f.positions.size(); ++i) {
      const Vec3& x = f.positions[i];
      const Vec3 body(x.x() * std::cos(a) + x.z() * std::sin(a), x.y(),
                      -x.x() * std::sin(a) + x.z() * std::cos(a));
      worst = std::max(worst, jobtest::wall_overlap(job, body, f.radii[i]) / f.radii[i]);
    }
    // Contacts only (< 10 % of a radius, the plates push harder than the still bed); a bead
    // through a 2 mm plate would overlap by more than its radius.
    EXPECT_LT(worst, 0.1) << GetParam() << " at t = " << f.rotation_time;
  }
  EXPECT_FALSE(sink.series("nn").empty());
}

INSTANTIATE_TEST_SUITE_P(JobsDrums, PaddleSetUp, ::testing::Values("ordinary", "A", "B", "C"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
