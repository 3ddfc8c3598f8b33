// Filling a drum job's bed: exact counts, species on their side of the splitter, no overlaps
// above 1 % of a radius with beads or walls, and narrow drums that need several waves.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "core/error.h"
#include "dem/engine.h"
#include "job/drum_run.h"
#include "job/drum_scene.h"
#include "job/poured_filler.h"
#include "job_test_support.h"

namespace {

using jobtest::json;
using jobtest::resolve;
using jobtest::Vec3;

// The limit for overlaps at insertion, as a fraction of the bead's radius.
constexpr double kMaxOverlap = 0.01;

// The spec with protocol.fill "lattice": most tests below show the lattice filler, whose first
// wave holds the whole bed of a wide drum.
json lattice(json spec) {
  spec["protocol"]["fill"] = "lattice";
  return spec;
}
study::DrumJob resolve_lattice(const json& spec) { return resolve(lattice(spec)); }

struct Counted {
  std::array<std::size_t, 2> n{0, 0};
};

Counted count(const std::vector<dem::ParticleInit>& beads) {
  Counted c;
  for (const auto& b : beads) ++c.n.at(b.species);
  return c;
}

// Checks every bead of `beads` against every other and against the walls of `job` (mantle, end
// disks, shaft, paddles) and the splitter boxes of `scene`.
void expect_no_overlaps(const study::DrumJob& job, const dem::Scene& scene,
                        const std::vector<dem::ParticleInit>& beads) {
  std::vector<Vec3> x;
  std::vector<double> r;
  for (const auto& b : beads) {
    x.push_back(b.position);
    r.push_back(b.radius);
  }
  EXPECT_LE(jobtest::largest_pair_overlap(x, r), kMaxOverlap);
  const auto splitter = jobtest::splitter_boxes(scene);
  double worst = -1.0;
  std::size_t worst_i = 0;
  for (std::size_t i = 0; i < beads.size(); ++i) {
    const double o = jobtest::wall_overlap(job, x[i], r[i], splitter) / r[i];
    if (o > worst) {
      worst = o;
      worst_i = i;
    }
  }
  EXPECT_LE(worst, kMaxOverlap) << "bead " << worst_i << " at " << x[worst_i].transpose();
}

TEST(DrumFill, OverlapCheckOfTheseTestsSeesEveryWall) {
  // The checks below use this file's own geometry of the drum; here it is shown to see each
  // wall: configuration A at 0.4 scale (R = 56 mm, W = 56 mm, shaft 4 mm, plates at 22.5 and
  // 202.5 deg, 40 and 24 mm long, 1.6 mm thick), beads of r = 3 mm. 1e-12 m: rounding.
  const auto job = resolve({{"kind", "drum"},
                            {"drum", {{"like", "A"}, {"scale", 0.4}}},
                            {"bed", {{"diameters", {0.006, 0.006}}, {"fill_fraction", 0.3}}}});
  const double r = 0.003;
  const auto at_angle = [](double deg, double rho, double y) {
    const double a = deg * jobtest::kPi / 180.0;
    return Vec3(rho * std::cos(a), y, rho * std::sin(a));
  };
  // Mantle: centre 0.03 mm deeper than touching.
  EXPECT_NEAR(jobtest::wall_overlap(job, at_angle(0.0, 0.056 - r + 3e-5, 0.028), r), 3e-5, 1e-12);
  // End disks.
  EXPECT_NEAR(jobtest::wall_overlap(job, at_angle(0.0, 0.03, r - 2e-5), r), 2e-5, 1e-12);
  EXPECT_NEAR(jobtest::wall_overlap(job, at_angle(0.0, 0.03, 0.056 - r + 1e-5), r), 1e-5, 1e-12);
  // Shaft: at right angles to the plates, 0.01 mm into it.
  EXPECT_NEAR(jobtest::wall_overlap(job, at_angle(112.5, 0.004 + r - 1e-5, 0.028), r), 1e-5, 1e-12);
  // A plate face: 15 mm out along the first plate, 0.8 mm (its half thickness) + r - 0.02 mm off
  // its mid-plane.
  const Vec3 along = at_angle(22.5, 0.015, 0.028);
  const Vec3 normal = at_angle(22.5 + 90.0, 1.0, 0.0) - Vec3(0, 0, 0);
  EXPECT_NEAR(jobtest::wall_overlap(job, along + (0.0008 + r - 2e-5) * normal, r), 2e-5, 1e-12);
  // A bead in the middle of the drum's free space is clear of everything.
  EXPECT_LT(jobtest::wall_overlap(job, at_angle(0.0, 0.04, 0.028), r), -1e-3);
  // The splitter of the scene (x = 0 plane, 1 mm half thickness).
  const auto splitter = jobtest::splitter_boxes(job::build_drum_scene(job));
  ASSERT_EQ(splitter.size(), 1u);
  EXPECT_NEAR(jobtest::wall_overlap(job, Vec3(0.001 + r - 1e-5, 0.028, -0.03), r, splitter), 1e-5,
              1e-12);
  // And a pair 1 % of a radius into each other.
  EXPECT_NEAR(jobtest::largest_pair_overlap({Vec3(0, 0, 0), Vec3(2 * r - 0.01 * r, 0, 0)}, {r, r}),
              0.01, 1e-9);
}

// Reduced drums: a wide one takes its bed in the first wave, so build_drum_scene alone shows the
// whole fill (no stepping; milliseconds).

TEST(DrumFill, SideBySideInConfigurationCPlacesExactCountsApartAndWithoutOverlap) {
  // Configuration C at 0.4 scale (112 x 56 mm, 8 paddles of 24/40 mm, 1.6 mm thick, shaft 4 mm)
  // with 6 mm beads at 30 % fill: every internal the fill must avoid, ~850 beads.
  const auto job =
      resolve_lattice({{"kind", "drum"},
                       {"drum", {{"like", "C"}, {"scale", 0.4}}},
                       {"bed", {{"diameters", {0.006, 0.006}}, {"fill_fraction", 0.3}}}});
  ASSERT_EQ(job.drum.paddles.size(), 8u);
  const dem::Scene scene = job::build_drum_scene(job);
  ASSERT_EQ(jobtest::splitter_boxes(scene).size(), 1u);
  EXPECT_EQ(count(scene.particles).n, job.bed.counts);
  for (const auto& b : scene.particles) {
    // Strictly on its side: the centre is at least a radius from the splitter plane x = 0.
    if (b.species == 0) {
      EXPECT_LT(b.position.x(), -b.radius) << b.position.transpose();
    }
    if (b.species == 1) {
      EXPECT_GT(b.position.x(), b.radius) << b.position.transpose();
    }
    EXPECT_DOUBLE_EQ(b.radius, 0.003);
    // At rest: the bed falls from rest.
    EXPECT_EQ(b.velocity.norm(), 0.0);
  }
  expect_no_overlaps(job, scene, scene.particles);
}

TEST(DrumFill, FullSizeStudyDrumsTakeTheirWholeBedInTheFirstWaveWithoutOverlap) {
  // The study's own drums (280 x 140 mm, 70 % fill): ordinary bi-disperse (~30 000 beads) and C
  // mono-disperse (~6 700 beads around 8 paddles). Building the first wave takes ~0.1 s; the
  // overlap check over all pairs about as long.
  for (const json& spec :
       {json{{"kind", "drum"}, {"drum", "ordinary"}, {"bed", {{"dispersity", "bi"}}}},
        json{{"kind", "drum"}, {"drum", "C"}}}) {
    SCOPED_TRACE(spec.dump());
    const auto job = resolve_lattice(spec);
    const dem::Scene scene = job::build_drum_scene(job);
    EXPECT_EQ(count(scene.particles).n, job.bed.counts);
    for (const auto& b : scene.particles) {
      if (b.species == 0) {
        EXPECT_LT(b.position.x(), 0.0);
      } else {
        EXPECT_GT(b.position.x(), 0.0);
      }
    }
    expect_no_overlaps(job, scene, scene.particles);
  }
}

TEST(DrumFill, AxialSplitterKeepsEachSpeciesInItsHalfOfTheWidth) {
  // An ordinary drum 100 x 40 mm, 5 mm beads, 150 + 150: each 20 mm half holds three layers.
  const auto job =
      resolve_lattice({{"kind", "drum"},
                       {"drum", {{"diameter", 0.1}, {"width", 0.04}}},
                       {"bed", {{"diameters", {0.005, 0.005}}, {"counts", {150, 150}}}},
                       {"protocol", {{"splitter", "axial"}}}});
  const dem::Scene scene = job::build_drum_scene(job);
  EXPECT_EQ(count(scene.particles).n, (std::array<std::size_t, 2>{150, 150}));
  const double half = 0.5 * job.drum.width;
  for (const auto& b : scene.particles) {
    if (b.species == 0) {
      EXPECT_LT(b.position.y(), half - b.radius) << b.position.transpose();
    }
    if (b.species == 1) {
      EXPECT_GT(b.position.y(), half + b.radius) << b.position.transpose();
    }
  }
  expect_no_overlaps(job, scene, scene.particles);
}

TEST(DrumFill, BiDisperseBedOfTwoSizesIsClearToo) {
  // 100 x 30 mm ordinary drum, 6 and 3 mm beads at 30 % fill (~110 large, ~880 small).
  const auto job = resolve_lattice(
      {{"kind", "drum"},
       {"drum", {{"diameter", 0.1}, {"width", 0.03}}},
       {"bed", {{"dispersity", "bi"}, {"diameters", {0.006, 0.003}}, {"fill_fraction", 0.3}}}});
  const dem::Scene scene = job::build_drum_scene(job);
  EXPECT_EQ(count(scene.particles).n, job.bed.counts);
  for (const auto& b : scene.particles) {
    EXPECT_DOUBLE_EQ(b.radius, b.species == 0 ? 0.003 : 0.0015);
    if (b.species == 0) {
      EXPECT_LT(b.position.x(), 0.0);
    }
    if (b.species == 1) {
      EXPECT_GT(b.position.x(), 0.0);
    }
  }
  expect_no_overlaps(job, scene, scene.particles);
}

TEST(DrumFill, WithoutSplitterTheSecondSpeciesLiesOnTopOfTheFirst) {
  const auto job = resolve_lattice({{"kind", "drum"},
                                    {"drum", {{"diameter", 0.1}, {"width", 0.03}}},
                                    {"bed", {{"diameters", {0.006, 0.006}}, {"counts", {60, 60}}}},
                                    {"protocol", {{"splitter", "none"}}}});
  const dem::Scene scene = job::build_drum_scene(job);
  EXPECT_TRUE(jobtest::splitter_boxes(scene).empty());
  EXPECT_EQ(count(scene.particles).n, (std::array<std::size_t, 2>{60, 60}));
  double top0 = -1.0;
  double bottom1 = 1.0;
  for (const auto& b : scene.particles) {
    if (b.species == 0) top0 = std::max(top0, b.position.z());
    if (b.species == 1) bottom1 = std::min(bottom1, b.position.z());
  }
  // A full diameter above: species 1's lowest centre is above species 0's highest by >= 2 r.
  EXPECT_GE(bottom1 - top0, 2.0 * 0.003);
  expect_no_overlaps(job, scene, scene.particles);
}

TEST(DrumFill, WavesAreReproducibleAndDependOnTheSeed) {
  const json spec = {{"kind", "drum"},
                     {"drum", {{"diameter", 0.1}, {"width", 0.03}}},
                     {"bed", {{"diameters", {0.006, 0.006}}, {"counts", {80, 80}}}}};
  const auto job = resolve_lattice(spec);
  const auto a = job::prepare_drum(job);
  const auto b = job::prepare_drum(job);
  ASSERT_EQ(a.scene.particles.size(), b.scene.particles.size());
  bool all_same = true;
  for (std::size_t i = 0; i < a.scene.particles.size(); ++i) {
    all_same &= a.scene.particles[i].position == b.scene.particles[i].position;
  }
  EXPECT_TRUE(all_same);
  json reseeded = spec;
  reseeded["seed"] = 7;
  const auto other = resolve_lattice(reseeded);
  const auto c = job::prepare_drum(other);
  ASSERT_EQ(c.scene.particles.size(), a.scene.particles.size());
  // The lattice is jittered from the seed: some position must differ (by more than rounding).
  double largest_shift = 0.0;
  for (std::size_t i = 0; i < a.scene.particles.size(); ++i) {
    largest_shift = std::max(
        largest_shift, (a.scene.particles[i].position - c.scene.particles[i].position).norm());
  }
  EXPECT_GT(largest_shift, 1e-6);
}

// A narrow drum: 100 mm x 14 mm with 6 mm beads at 60 % fill (~340 beads). Its lattice holds
// barely two beads across the width, so the first wave takes only part of the bed.
json narrow_job() {
  return {{"kind", "drum"},
          {"name", "narrow"},
          {"drum", {{"diameter", 0.1}, {"width", 0.014}}},
          {"bed", {{"diameters", {0.006, 0.006}}, {"fill_fraction", 0.6}}},
          // 0.3 s: eight waves 37.5 ms apart, each fallen clear of the next; 0.3 s of settling
          // brings the bed to ~1e-8 J/kg, far below the 1e-4 J/kg of rest.
          {"protocol", {{"fill_time", 0.3}, {"settle_time", 0.3}}},
          {"rotation", {{"rpm", 8}, {"duration", 0.05}}},
          {"sampling", {{"every", 0.05}}},
          {"snapshots", {{"every", 0.05}, {"pictures", false}}}};
}

TEST(DrumFill, NarrowDrumNeedsSeveralWavesThatDoNotOverlapTheBedAlreadyIn) {
  const auto job = resolve_lattice(narrow_job());
  auto setup = job::prepare_drum(job);
  const auto first = count(setup.scene.particles);
  // The first wave is short of the bed: the multi-wave path is really exercised below.
  EXPECT_LT(first.n[0] + first.n[1], job.bed.counts[0] + job.bed.counts[1]);
  EXPECT_GT(first.n[0], 0u);
  EXPECT_GT(first.n[1], 0u);
  EXPECT_FALSE(setup.filler->complete());
  EXPECT_EQ(setup.filler->placed(), first.n);
  // The next wave, offered the first as it stands, keeps clear of it (there may be no room).
  const auto engine = dem::make_engine(setup.scene);
  const auto second = setup.filler->next_wave(&engine->particles());
  std::vector<dem::ParticleInit> both = setup.scene.particles;
  both.insert(both.end(), second.begin(), second.end());
  expect_no_overlaps(job, setup.scene, both);
  const auto placed = setup.filler->placed();
  EXPECT_EQ(placed[0], first.n[0] + count(second).n[0]);
  EXPECT_EQ(placed[1], first.n[1] + count(second).n[1]);
  EXPECT_LE(placed[0], job.bed.counts[0]);
  EXPECT_LE(placed[1], job.bed.counts[1]);
}

TEST(DrumFill, NarrowDrumGetsEveryBeadInOverTheWaves) {
  const auto job = resolve_lattice(narrow_job());
  jobtest::MemorySink sink;
  const job::DrumJobSummary summary = job::run_drum_job(job, sink);
  EXPECT_EQ(summary.counts, job.bed.counts);
  EXPECT_LE(summary.max_initial_overlap, kMaxOverlap);
  EXPECT_LE(summary.rest_energy_at_rotation, job.protocol.rest_energy);
  ASSERT_EQ(sink.frames.size(), 2u);  // rotation time 0 and 0.05 s
  for (const auto& frame : sink.frames) {
    std::array<std::size_t, 2> n{0, 0};
    for (auto s : frame.species) ++n.at(s);
    EXPECT_EQ(n, job.bed.counts) << "at rotation time " << frame.rotation_time;
    // Ids 0..N-1, each once: no bead was inserted twice or lost.
    const std::set<std::uint32_t> ids(frame.ids.begin(), frame.ids.end());
    EXPECT_EQ(ids.size(), frame.ids.size());
    EXPECT_EQ(*ids.rbegin() + 1, frame.ids.size());
  }
  // The settled bed sits in the drum: at rest, overlaps are those of contacts under weight only
  // (a few % of a radius at most for these soft 1e7 Pa beads; 10 % would be a wall let through).
  for (std::size_t i = 0; i < sink.frames[0].positions.size(); ++i) {
    const double o =
        jobtest::wall_overlap(job, sink.frames[0].positions[i], sink.frames[0].radii[i]);
    EXPECT_LT(o / sink.frames[0].radii[i], 0.1) << "bead " << sink.frames[0].ids[i];
  }
}

TEST(DrumFill, DrumTooNarrowForItsBedIsAClearError) {
  // 60 mm x 12 mm, 6 mm beads, 90 % fill: more than eight waves can bring in. (~0.1 s)
  json j = narrow_job();
  j["drum"] = {{"diameter", 0.06}, {"width", 0.012}};
  j["bed"]["fill_fraction"] = 0.9;
  try {
    jobtest::MemorySink sink;
    job::run_drum_job(resolve(j), sink);
    ADD_FAILURE() << "an overfull narrow drum ran";
  } catch (const drumix::Error& e) {
    // Named as the bed's fault, with what was placed.
    EXPECT_EQ(e.where(), jobtest::inline_path() + ": /bed") << e.what();
    EXPECT_THAT(e.what(), ::testing::HasSubstr("insertion waves")) << e.what();
  }
}

// --- the poured fill (the default) ------------------------------------------------------------

// Configuration C at half size (140 x 70 mm, 8 paddles) with 8 mm beads at 70 %, and a stated
// packing so that these tests do not depend on the calibration table: ~1 600 beads.
json poured_c() {
  return {{"kind", "drum"},
          {"drum", {{"like", "C"}, {"scale", 0.5}}},
          {"bed", {{"diameter_scale", 0.8}, {"fill_fraction", 0.7}, {"packing_fraction", 0.58}}}};
}

TEST(PouredFill, IsTheDefaultAndItsFirstBatchRainsFromTheInletsOnEachSide) {
  const auto job = resolve(poured_c());
  EXPECT_EQ(job.protocol.fill, study::FillMethod::kPoured);
  EXPECT_EQ(job.resolved["protocol"]["fill"], "poured");
  const auto setup = job::prepare_drum(job);
  const auto& beads = setup.scene.particles;
  // A steady rate: the first of 35 batches holds 1/35 of each species (rounded up).
  const auto n = count(beads).n;
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(n[s], (job.bed.counts[s] + 34) / 35) << "species " << s;
  }
  const double R = job.drum.radius();
  const double r = 0.004;
  // The inlets: above two large diameters over the flat surface of a 70 % bed.
  const double floor = job::flat_surface_height(R, 0.7) + 2.0 * 0.008;
  std::size_t shadowed = 0;
  for (const auto& b : beads) {
    // Below the inlets' floor only where a paddle shadows the bead from them: the way straight
    // up passes within 1 mm of a wall.
    if (b.position.z() < floor - 1e-12) {
      ++shadowed;
      bool blocked = false;
      for (double z = b.position.z(); z < floor && !blocked; z += 0.001) {
        const Vec3 up(b.position.x(), b.position.y(), z);
        blocked = jobtest::wall_overlap(job, up, 0.001) > 0.0;
      }
      EXPECT_TRUE(blocked) << "bead below the inlets in the open at " << b.position.transpose();
    }
    // On its side of the 2 mm splitter, clear of it.
    if (b.species == 0) {
      EXPECT_LE(b.position.x(), -(0.001 + r));
    } else {
      EXPECT_GE(b.position.x(), 0.001 + r);
    }
    // Falling at 0.3 m/s, give or take 0.05 m/s in each direction.
    EXPECT_NEAR(b.velocity.z(), -0.3, 0.05 + 1e-12);
    EXPECT_LE(std::abs(b.velocity.x()), 0.05);
    EXPECT_LE(std::abs(b.velocity.y()), 0.05);
  }
  // Configuration C shadows a good part of each side: some beads start beneath its paddles.
  EXPECT_GT(shadowed, 0u);
  expect_no_overlaps(job, setup.scene, beads);
  // Without internals every bead starts in the inlets.
  json plain = poured_c();
  plain["drum"]["like"] = "ordinary";
  for (const auto& b : job::prepare_drum(resolve(plain)).scene.particles) {
    EXPECT_GE(b.position.z(), floor - 1e-12);
  }
}

TEST(PouredFill, FlatSurfaceHeightCutsOffTheRequestedShareOfTheDisk) {
  EXPECT_NEAR(job::flat_surface_height(1.0, 0.5), 0.0, 1e-12);
  // A chord at height h leaves (theta - sin theta) / (2 pi) below it, cos(theta / 2) = -h.
  for (const double f : {0.1, 0.3, 0.7, 0.9}) {
    const double h = job::flat_surface_height(0.14, f) / 0.14;
    const double theta = 2.0 * std::acos(-h);
    EXPECT_NEAR((theta - std::sin(theta)) / (2.0 * jobtest::kPi), f, 1e-12) << f;
  }
}

TEST(PouredFill, AxialSplitterSeparatesTheInletsAlongTheAxis) {
  json spec = poured_c();
  spec["protocol"]["splitter"] = "axial";
  const auto job = resolve(spec);
  const auto setup = job::prepare_drum(job);
  const double half = 0.5 * job.drum.width;
  for (const auto& b : setup.scene.particles) {
    if (b.species == 0) {
      EXPECT_LE(b.position.y(), half - 0.001 - b.radius);
    } else {
      EXPECT_GE(b.position.y(), half + 0.001 + b.radius);
    }
  }
  expect_no_overlaps(job, setup.scene, setup.scene.particles);
}

TEST(PouredFill, WithoutSplitterTheFirstSpeciesPoursFirst) {
  json spec = poured_c();
  spec["protocol"]["splitter"] = "none";
  const auto job = resolve(spec);
  auto setup = job::prepare_drum(job);
  EXPECT_EQ(count(setup.scene.particles).n[1], 0u);
  EXPECT_GT(count(setup.scene.particles).n[0], 0u);
}

TEST(PouredFill, BatchesAreReproducibleFromTheSeedAndDependOnIt) {
  const auto job = resolve(poured_c());
  auto a = job::prepare_drum(job);
  auto b = job::prepare_drum(job);
  ASSERT_EQ(a.scene.particles.size(), b.scene.particles.size());
  // A later batch, offered the same beads, is the same too.
  const auto engine = dem::make_engine(a.scene);
  const auto second_a = a.filler->next_wave(&engine->particles());
  const auto second_b = b.filler->next_wave(&engine->particles());
  ASSERT_EQ(second_a.size(), second_b.size());
  for (std::size_t i = 0; i < second_a.size(); ++i) {
    EXPECT_EQ(second_a[i].position, second_b[i].position);
    EXPECT_EQ(second_a[i].velocity, second_b[i].velocity);
  }
  json reseeded = poured_c();
  reseeded["seed"] = 7;
  const auto c = job::prepare_drum(resolve(reseeded));
  ASSERT_EQ(c.scene.particles.size(), a.scene.particles.size());
  double largest_shift = 0.0;
  for (std::size_t i = 0; i < a.scene.particles.size(); ++i) {
    largest_shift = std::max(
        largest_shift, (a.scene.particles[i].position - c.scene.particles[i].position).norm());
  }
  EXPECT_GT(largest_shift, 1e-3);
}

TEST(PouredFill, SmallDrumGetsEveryBeadInAndSettles) {
  // 100 x 30 mm, 6 mm beads at 50 %: ~250 beads poured over 0.3 s, settled 0.3 s (~1 s).
  const json spec = {
      {"kind", "drum"},
      {"drum", {{"diameter", 0.1}, {"width", 0.03}}},
      {"bed", {{"diameters", {0.006, 0.006}}, {"fill_fraction", 0.5}, {"packing_fraction", 0.58}}},
      {"protocol", {{"fill_time", 0.3}, {"settle_time", 0.3}}},
      {"rotation", {{"rpm", 8}, {"duration", 0.05}}},
      {"sampling", {{"every", 0.05}}},
      {"snapshots", {{"every", 0.05}, {"pictures", false}}}};
  const auto job = resolve(spec);
  jobtest::MemorySink sink;
  const auto summary = job::run_drum_job(job, sink);
  EXPECT_EQ(summary.counts, job.bed.counts);
  EXPECT_LE(summary.max_initial_overlap, kMaxOverlap);
  EXPECT_LE(summary.rest_energy_at_rotation, job.protocol.rest_energy);
  ASSERT_FALSE(sink.frames.empty());
  std::array<std::size_t, 2> n{0, 0};
  for (auto s : sink.frames[0].species) ++n.at(s);
  EXPECT_EQ(n, job.bed.counts);
  // The bed is still segregated side by side when rotation starts.
  const auto nn = sink.series("nn");
  ASSERT_FALSE(nn.empty());
  EXPECT_LT(nn.front().second, 0.1);
}

TEST(PouredFill, BedThatCannotBePouredIsAClearErrorBeforeRotation) {
  // 60 x 12 mm, 6 mm beads at 90 %: the bed rises into its inlets long before it is all in.
  const json spec = {
      {"kind", "drum"},
      {"drum", {{"diameter", 0.06}, {"width", 0.012}}},
      {"bed", {{"diameters", {0.006, 0.006}}, {"fill_fraction", 0.9}, {"packing_fraction", 0.6}}},
      {"protocol", {{"fill_time", 0.3}, {"settle_time", 0.3}}},
      {"rotation", {{"rpm", 8}, {"duration", 0.05}}},
      {"sampling", {{"every", 0.05}}},
      {"snapshots", {{"every", 0}}}};
  jobtest::MemorySink sink;
  try {
    job::run_drum_job(resolve(spec), sink);
    ADD_FAILURE() << "an overfull drum was poured";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), jobtest::inline_path() + ": /bed") << e.what();
    EXPECT_THAT(e.what(), ::testing::HasSubstr("before rotation")) << e.what();
  }
  // Nothing was measured: the error came before the first sample.
  EXPECT_TRUE(sink.all.empty());
}

}  // namespace

namespace {

// --- the run refuses what it cannot do well ---------------------------------------------------

TEST(DrumRunErrors, TimeStepUnstableForTheContactStiffnessIsAnErrorBeforeStepping) {
  json j = narrow_job();
  // The Rayleigh rule gives 0.2 of the Rayleigh time, ~11 steps per contact here; 0.6 of it
  // passes the spec's check (below the Rayleigh time) but leaves < 4 steps per contact, below the
  // run's 5.
  const double rayleigh = resolve(j).time_step / 0.2;
  j["time_step"] = {{"value", 0.6 * rayleigh}};
  jobtest::MemorySink sink;
  try {
    job::run_drum_job(resolve(j), sink);
    ADD_FAILURE() << "an unstable time step ran";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), jobtest::inline_path()) << e.what();
    EXPECT_THAT(e.what(), ::testing::HasSubstr("unstable")) << e.what();
  }
  EXPECT_EQ(sink.polls, 0);  // refused before the first chunk of steps
}

}  // namespace
