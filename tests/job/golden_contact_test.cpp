// Golden data: a small drum job per contact model, its final engine state as a hash and its NN
// and Lacey series, against tests/data/golden/contact_models.json. Every other bit-identity test
// compares two paths of today's code; this one fails when a change moves the numbers of all of
// them alike. A change of physics made on purpose rewrites the file:
//   DRUMIX_WRITE_GOLDEN=1 build/tests/job/job_tests --gtest_filter='GoldenData.*'
// (docs/benchmarks.md, "Golden data"), and says so in its commit.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../../bench/state_hash.h"
#include "job/drum_run.h"
#include "job_test_support.h"

namespace {

namespace fs = std::filesystem;
using jobtest::json;

const fs::path kGolden = fs::path(DRUMIX_SOURCE_DIR) / "tests/data/golden/contact_models.json";

// The sink tests' tiny drum (jobtest::tiny_drum_job) under the given contact models, with one
// snapshot at the end of rotation, whose state is hashed.
json tiny_job(const json& contact) {
  json job = jobtest::tiny_drum_job();
  job["name"] = "golden";
  job["snapshots"] = {{"every", 0.5}};
  job["contact"] = contact;
  return job;
}

// The default models (hooke, history, no rolling resistance, no cohesion) and one change each:
// every normal, tangential, rolling and cohesion model once (sjkr with hertz, as LIGGGHTS advises).
const std::vector<std::pair<std::string, json>>& models() {
  static const std::vector<std::pair<std::string, json>> list = {
      {"hooke/history/none", json::object()},
      {"hertz/history/none", {{"normal", "hertz"}}},
      {"hooke/no_history/none", {{"tangential", "no_history"}}},
      {"hooke/history/cdt", {{"rolling_model", "cdt"}, {"rolling_friction", 0.01}}},
      {"hooke/history/epsd", {{"rolling_model", "epsd"}, {"rolling_friction", 0.01}}},
      {"hooke/history/epsd2", {{"rolling_model", "epsd2"}, {"rolling_friction", 0.01}}},
      {"hertz/history/none/sjkr",
       {{"normal", "hertz"},
        {"cohesion", "sjkr"},
        {"cohesion_energy_density", {{"bead_bead", 1e5}, {"bead_wall", 1e5}}}}},
  };
  return list;
}

class GoldenSink : public jobtest::MemorySink {
 public:
  void snapshot(double, const dem::Engine& engine) override {
    last_hash = bench::state_hash(engine.state());
  }
  std::uint64_t last_hash = 0;
};

// A double as the shortest text that reads back as the same bits.
std::string exact(double v) { return fmt::format("{}", v); }

json run_model(const json& contact) {
  const study::DrumJob job = jobtest::resolve(tiny_job(contact));
  GoldenSink sink;
  job::run_drum_job(job, sink);
  json out = {{"state_hash", fmt::format("{:016x}", sink.last_hash)}};
  for (const char* index : {"nn", "lacey_3x2x3"}) {
    json series = json::array();
    for (const auto& [t, value] : sink.series(index)) series.push_back({exact(t), exact(value)});
    out[index] = series;
  }
  return out;
}

TEST(GoldenData, EveryContactModelKeepsItsStateHashAndSeries) {
  json measured = json::object();
  for (const auto& [name, contact] : models()) measured[name] = run_model(contact);
  if (const char* write = std::getenv("DRUMIX_WRITE_GOLDEN");
      write && std::strcmp(write, "1") == 0) {
    json file = {{"about",
                  "tests/job/golden_contact_test.cpp: per contact model, the final state hash "
                  "and the NN and Lacey series (t, value as exact decimal text) of its tiny drum "
                  "job. Rewritten only on purpose: DRUMIX_WRITE_GOLDEN=1."},
                 {"models", measured}};
    std::ofstream(kGolden) << file.dump(1) << "\n";
    GTEST_SKIP() << "wrote " << kGolden;
  }
  std::ifstream in(kGolden);
  ASSERT_TRUE(in) << kGolden << " is missing: DRUMIX_WRITE_GOLDEN=1 writes it";
  const json golden = json::parse(in)["models"];
  for (const auto& [name, contact] : models()) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(golden.contains(name)) << "no golden data for this model";
    EXPECT_EQ(measured[name]["state_hash"], golden[name]["state_hash"]);
    EXPECT_EQ(measured[name]["nn"], golden[name]["nn"]);
    EXPECT_EQ(measured[name]["lacey_3x2x3"], golden[name]["lacey_3x2x3"]);
    EXPECT_GE(golden[name]["nn"].size(), 5u) << "rotation times 0 to 0.5 s every 0.125 s";
  }
}

}  // namespace
