// The poured fill's settled beds (label physics; the full-size drums are label physics_full):
// every set-up of jobs/drums/, mono- and bi-disperse, poured to 70 % with the counts the packing
// calibration table (jobs/calibration/packing.json) gives. Each bed is filled and settled as a job
// does it and measured at the start of rotation (job/fill_measure.h):
// - its interior solid fraction is a random loose packing, 0.56-0.62 for frictional glass beads;
// - its fill fraction (bulk volume below the free surface over the drum's free volume) is the
//   requested 0.7 within 0.02 (absolute), 0.03 with paddles, between which a bed at rest packs a
//   little looser; that bulk includes the voids beneath beads resting on paddles, which this
//   bound shows to stay small;
// - no two beads overlap by more than 0.1 of the smaller one's radius: the bed holds no
//   compression locked in by the fill (the job refuses to rotate such a bed,
//   protocol.rest_overlap);
// - the species start segregated: nearest-neighbour index below 0.08 in the study's drum. A
//   perfectly side-by-side bed has an index of its own, from the beads at the interface whose
//   twelve nearest neighbours reach across it, and that share grows with the bead-to-drum ratio:
//   in the half-size drum with 0.8-size beads (1.6 times the study's ratio) the bound is 0.1.

#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <string>

#include "job/drum_run.h"
#include "job_test_support.h"

namespace {

using jobtest::json;

struct Bed {
  const char* drum;
  const char* dispersity;
  double drum_scale;  // 0.5: the 140 x 70 mm drum of the scaled study, with 0.8-size beads
};

std::string name_of(const Bed& bed) {
  return std::string(bed.drum) + "_" + bed.dispersity + (bed.drum_scale < 1.0 ? "_half" : "_full");
}

// The values at rotation time 0 of the drum job `spec` (the run stops after that sample).
std::map<std::string, double> at_rotation_start(const json& spec) {
  const auto job = jobtest::resolve(spec);
  jobtest::MemorySink sink;
  sink.stop_after_samples = 1;
  try {
    job::run_drum_job(job, sink);
  } catch (const job::JobStopped&) {
    // Stopped after the first sample, as asked.
  }
  std::map<std::string, double> values;
  for (const auto& s : sink.all) {
    if (s.t == 0.0 && s.region == "all") values[s.index] = s.value;
  }
  return values;
}

std::map<std::string, double> settled_fill(const Bed& bed) {
  json drum =
      bed.drum_scale < 1.0 ? json{{"like", bed.drum}, {"scale", bed.drum_scale}} : json(bed.drum);
  const json spec = {{"kind", "drum"},
                     {"drum", drum},
                     {"bed",
                      {{"dispersity", bed.dispersity},
                       {"diameter_scale", bed.drum_scale < 1.0 ? 0.8 : 1.0},
                       {"fill_fraction", 0.7}}},
                     {"rotation", {{"rpm", 8}, {"duration", 0.5}}},
                     {"snapshots", {{"every", 0}}}};
  return at_rotation_start(spec);
}

class PouredBed : public ::testing::TestWithParam<Bed> {};

TEST_P(PouredBed, IsALooseRandomPackingFilledAsRequestedAndSegregated) {
  const auto values = settled_fill(GetParam());
  ASSERT_TRUE(values.count("fill_fraction")) << "no fill measured";
  const double solid = values.at("fill_solid_fraction");
  const double fill = values.at("fill_fraction");
  EXPECT_GE(solid, 0.56);
  EXPECT_LE(solid, 0.62);
  // Between paddles a bed at rest packs a little looser (the full-size C mono bed 0.586 inside,
  // against 0.598 without paddles), so the same material takes more bulk: 0.725 there.
  const bool paddled = std::string(GetParam().drum) != "ordinary";
  EXPECT_NEAR(fill, 0.7, paddled ? 0.03 : 0.02);
  EXPECT_LT(values.at("nn"), GetParam().drum_scale < 1.0 ? 0.1 : 0.08);
  // At rest: no compression locked in between paddles. The drum without internals, which carries
  // the whole bed's weight, holds its deepest contact at ~0.03 of the smaller radius.
  ASSERT_TRUE(values.count("fill_max_overlap"));
  EXPECT_LT(values.at("fill_max_overlap"), 0.1);
  RecordProperty("fill_fraction", std::to_string(fill));
  RecordProperty("fill_solid_fraction", std::to_string(solid));
  RecordProperty("nn", std::to_string(values.at("nn")));
  RecordProperty("fill_max_overlap", std::to_string(values.at("fill_max_overlap")));
}

std::string bed_name(const ::testing::TestParamInfo<Bed>& info) { return name_of(info.param); }

#ifdef DRUMIX_FULL_SIZE_BEDS
// The study's own drum, 280 x 140 mm: 6 700 (mono) to 30 000 (bi) beads, 0.5-4 minutes each.
INSTANTIATE_TEST_SUITE_P(FullSize, PouredBed,
                         ::testing::Values(Bed{"ordinary", "mono", 1.0}, Bed{"A", "mono", 1.0},
                                           Bed{"B", "mono", 1.0}, Bed{"C", "mono", 1.0},
                                           Bed{"ordinary", "bi", 1.0}, Bed{"A", "bi", 1.0},
                                           Bed{"B", "bi", 1.0}, Bed{"C", "bi", 1.0}),
                         bed_name);
// The half-size bi-disperse beds not in the quick set.
INSTANTIATE_TEST_SUITE_P(HalfSizeRest, PouredBed,
                         ::testing::Values(Bed{"A", "bi", 0.5}, Bed{"B", "bi", 0.5}), bed_name);
#else
// The full-size configuration C poured to 75 %, the fill the reference study also states: its
// paddles keep the bed looser, so it reaches higher than the flat surface the inlets are placed
// over, and the last batches find their inlet crowded. With these seeds (the first is replicate 2
// of jobs/paper-setup.json's "C, fill 75 %") the bed took six top-up batches to go in whole; it
// must go in whole and at rest, never fail the job or leave beads out. ~10 s each.
class PouredBedTopUp : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(PouredBedTopUp, TheFullSizeCBedAt75PercentGoesInWholeAndAtRest) {
  const json spec = {{"kind", "drum"},
                     {"drum", "C"},
                     {"bed", {{"dispersity", "mono"}, {"fill_fraction", 0.75}}},
                     {"rotation", {{"rpm", 8}, {"duration", 0.5}}},
                     {"seed", GetParam()},
                     {"snapshots", {{"every", 0}}}};
  const auto values = at_rotation_start(spec);
  ASSERT_TRUE(values.count("fill_fraction")) << "the bed was not completed";
  EXPECT_NEAR(values.at("fill_fraction"), 0.75, 0.04);
  EXPECT_LT(values.at("fill_max_overlap"), 0.1);
}

INSTANTIATE_TEST_SUITE_P(Seeds, PouredBedTopUp,
                         ::testing::Values(std::uint64_t{2865243701271745}, std::uint64_t{3}));

// The scaled study's drum, 140 x 70 mm: ~1 700 (mono) to ~7 500 (bi) beads, 10-60 s each.
INSTANTIATE_TEST_SUITE_P(HalfSize, PouredBed,
                         ::testing::Values(Bed{"ordinary", "mono", 0.5}, Bed{"A", "mono", 0.5},
                                           Bed{"B", "mono", 0.5}, Bed{"C", "mono", 0.5},
                                           Bed{"ordinary", "bi", 0.5}, Bed{"C", "bi", 0.5}),
                         bed_name);
#endif

}  // namespace
