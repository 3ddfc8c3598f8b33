// Settling: a bed still moving at the end of protocol.settle_time settles on, a quarter of
// settle_time at a time, and the drum starts turning later; the run is then the run of the job
// asking for that settling time from the start, bit for bit, and resumes exactly from a
// checkpoint taken before or after the prolongation.

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "job/drum_run.h"
#include "job_test_support.h"

namespace {

using jobtest::json;
using jobtest::resolve;

// 60 + 60 beads of 6 mm poured in 50 ms into a 100 x 30 mm drum: the bed comes to rest (below
// the default 1e-4 J/kg) about 0.22 s after the splitter is lifted, so with 0.1 s of settling
// it is still moving and settles on; rotation 0.1 s, sampled every 0.05 s.
json falling_bed(double settle_time) {
  return {{"kind", "drum"},
          {"drum", {{"diameter", 0.1}, {"width", 0.03}}},
          {"bed", {{"diameters", {0.006, 0.006}}, {"counts", {60, 60}}}},
          {"protocol", {{"fill_time", 0.05}, {"settle_time", settle_time}}},
          {"rotation", {{"rpm", 20}, {"duration", 0.1}}},
          {"sampling", {{"every", 0.05}}},
          {"snapshots", {{"every", 0}}}};
}

// Keeps the remarks and the last checkpoint; stops when `stop` says so.
class SettleSink : public jobtest::MemorySink {
 public:
  void settling_prolonged(const study::DrumJob& as_run, const std::string& remark) override {
    remarks.push_back(remark);
    settle_times.push_back(as_run.protocol.settle_time);
  }
  void checkpoint(const job::JobResumeState& state) override { last = state; }
  bool stop_requested() override { return stop && stop(*this); }

  std::vector<std::string> remarks;
  std::vector<double> settle_times;
  std::optional<job::JobResumeState> last;
  std::function<bool(const SettleSink&)> stop;
};

// Every sample as (t, index, region, value), in order.
std::vector<std::string> exact(const std::vector<job::Sample>& samples) {
  std::vector<std::string> out;
  for (const auto& s : samples) {
    out.push_back(fmt::format("{} {} {} {:a}", s.t, s.index, s.region, s.value));
  }
  return out;
}

TEST(DrumSettling, ABedStillMovingSettlesOnAndTheDrumStartsLater) {
  const auto job = resolve(falling_bed(0.1));
  SettleSink sink;
  const job::DrumJobSummary summary = job::run_drum_job(job, sink);
  // 0.1 s x (1 + 5/4): at rest after the fifth prolongation.
  EXPECT_DOUBLE_EQ(summary.settle_time, 0.225);
  EXPECT_LE(summary.rest_energy_at_rotation, job.protocol.rest_energy);
  ASSERT_EQ(sink.remarks.size(), 5u);
  EXPECT_THAT(sink.remarks[0], ::testing::HasSubstr("not at rest after 0.1 s of settling"));
  EXPECT_THAT(sink.remarks[0], ::testing::HasSubstr("settling on to 0.125 s"));
  EXPECT_DOUBLE_EQ(sink.settle_times.back(), 0.225);
  // Samples at rotation times 0, 0.05 and 0.1: rotation time counts from when the drum starts.
  const auto nn = sink.series("nn");
  ASSERT_EQ(nn.size(), 3u);
  EXPECT_DOUBLE_EQ(nn.back().first, 0.1);

  // The same bits as the job that asks for that settling time (the same double: the drum's start
  // time enters every wall pose) and needs no prolonging.
  SettleSink asked;
  const job::DrumJobSummary direct =
      job::run_drum_job(resolve(falling_bed(summary.settle_time)), asked);
  EXPECT_TRUE(asked.remarks.empty());
  EXPECT_EQ(direct.steps, summary.steps);
  EXPECT_EQ(exact(asked.all), exact(sink.all));
}

TEST(DrumSettling, AJobResumesExactlyFromBeforeAndAfterItsSettlingWasProlonged) {
  const auto job = resolve(falling_bed(0.1));
  SettleSink straight;
  job::run_drum_job(job, straight);

  // Stopped twice: after the second prolongation (still settling), then after the first sample
  // of rotation; each resumed from the checkpoint the stop wrote.
  const std::vector<std::function<bool(const SettleSink&)>> stops = {
      [](const SettleSink& s) { return s.remarks.size() >= 2; },
      [](const SettleSink& s) { return s.batches >= 1; }};
  std::optional<job::JobResumeState> from;
  std::vector<job::Sample> all;
  int stopped = 0;
  for (const auto& stop : stops) {
    SettleSink sink;
    sink.stop = stop;
    job::RunControl control;
    if (from) control.resume = &*from;
    try {
      job::run_drum_job(job, sink, control);
    } catch (const job::JobStopped&) {
      ++stopped;
    }
    ASSERT_TRUE(sink.last);
    from = sink.last;
    all.insert(all.end(), sink.all.begin(), sink.all.end());
  }
  EXPECT_EQ(stopped, 2);
  EXPECT_EQ(from->settle_extensions, 5);
  SettleSink rest;
  job::RunControl control;
  control.resume = &*from;
  job::run_drum_job(job, rest, control);
  EXPECT_TRUE(rest.remarks.empty());  // at rest already when it was stopped
  all.insert(all.end(), rest.all.begin(), rest.all.end());
  EXPECT_EQ(exact(all), exact(straight.all));
}

TEST(DrumResume, ACheckpointOfAFillerWithFewerWavesResumesPastTheWavesItNeverHad) {
  // A checkpoint written after the fill by a drumix whose poured filler had five fewer top-up
  // waves holds a next wave that this filler still lists, at a step long past: the job must go
  // on (it once waited for that step forever) and give the series of an unbroken run.
  json spec = falling_bed(0.225);
  spec["protocol"]["fill"] = "poured";
  const auto job = resolve(spec);
  SettleSink straight;
  job::run_drum_job(job, straight);

  SettleSink first;
  first.stop = [](const SettleSink& s) { return s.batches >= 1; };
  try {
    job::run_drum_job(job, first);
  } catch (const job::JobStopped&) {
  }
  ASSERT_TRUE(first.last);
  job::JobResumeState older = *first.last;
  ASSERT_GE(older.next_wave, 6u);
  older.next_wave -= 5;
  SettleSink rest;
  job::RunControl control;
  control.resume = &older;
  job::run_drum_job(job, rest, control);
  std::vector<job::Sample> all = first.all;
  all.insert(all.end(), rest.all.begin(), rest.all.end());
  EXPECT_EQ(exact(all), exact(straight.all));
}

TEST(DrumSettling, ABedNeverAtRestAfterFourTimesItsSettlingTimeIsAnError) {
  // 50 ms of settling, prolonged to 0.2 s: the bed still moves at 2.7e-4 J/kg.
  SettleSink sink;
  try {
    job::run_drum_job(resolve(falling_bed(0.05)), sink);
    ADD_FAILURE() << "a moving bed was rotated";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), jobtest::inline_path() + ": /protocol/settle_time") << e.what();
    EXPECT_THAT(e.what(), ::testing::HasSubstr("not at rest")) << e.what();
    EXPECT_THAT(e.what(), ::testing::HasSubstr("even after 0.2 s of settling")) << e.what();
  }
  EXPECT_EQ(sink.remarks.size(), static_cast<std::size_t>(job::kMaxSettleExtensions));
  EXPECT_TRUE(sink.all.empty());  // no sample of a bed that never came to rest
}

}  // namespace
