// The packing calibration table: reading, interpolation in the bead-to-drum ratio, matching of
// the bed's key, crash-safe writing, and how drum jobs turn it into counts.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "core/error.h"
#include "study/drum_job.h"
#include "study/json_document.h"
#include "study/packing_table.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

study::PackingEntry entry(double bead_to_drum, double packing, double size_ratio = 1.0) {
  study::PackingEntry e;
  e.key.material = "glass";
  e.key.size_ratio = size_ratio;
  e.bead_to_drum = bead_to_drum;
  e.bulk_packing = packing;
  return e;
}

study::PackingKey glass(double size_ratio = 1.0) {
  study::PackingKey key;
  key.material = "glass";
  key.size_ratio = size_ratio;
  return key;
}

TEST(PackingTable, InterpolatesLinearlyInTheBeadToDrumRatio) {
  study::PackingTable table;
  table.entries = {entry(0.04, 0.58), entry(0.06, 0.56)};
  EXPECT_NEAR(*study::calibrated_packing(table, glass(), 0.05), 0.57, 1e-12);
  EXPECT_NEAR(*study::calibrated_packing(table, glass(), 0.04), 0.58, 1e-12);
  // Beyond the entries: the end segment's line, within 0.05 of the nearest entry.
  EXPECT_NEAR(*study::calibrated_packing(table, glass(), 0.07), 0.55, 1e-12);
  EXPECT_NEAR(*study::calibrated_packing(table, glass(), 0.02), 0.60, 1e-12);
  EXPECT_NEAR(*study::calibrated_packing(table, glass(), 0.2), 0.51, 1e-12);
  // One entry: its value whatever the ratio.
  table.entries = {entry(0.04, 0.58)};
  EXPECT_DOUBLE_EQ(*study::calibrated_packing(table, glass(), 0.1), 0.58);
}

TEST(PackingTable, OnlyEntriesOfTheSameBedCount) {
  study::PackingTable table;
  table.entries = {entry(0.04, 0.58, 1.0), entry(0.04, 0.61, 0.5)};
  EXPECT_DOUBLE_EQ(*study::calibrated_packing(table, glass(0.5), 0.04), 0.61);
  EXPECT_FALSE(study::calibrated_packing(table, glass(0.3), 0.04));
  auto lattice = glass();
  lattice.fill = "lattice";
  EXPECT_FALSE(study::calibrated_packing(table, lattice, 0.04));
  auto slippery = glass();
  slippery.friction_bead_bead = 0.3;
  EXPECT_FALSE(study::calibrated_packing(table, slippery, 0.04));
  auto other = glass();
  other.material = "steel";
  EXPECT_FALSE(study::calibrated_packing(table, other, 0.04));
}

TEST(PackingTable, WritesCrashSafelyAndReadsBackWhatItWrote) {
  const fs::path folder =
      fs::temp_directory_path() / ("drumix-packing-table-test-" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  study::PackingTable table;
  table.path = (folder / "packing.json").string();
  study::upsert(table, entry(0.06, 0.56));
  study::upsert(table, entry(0.04, 0.58));
  // The same key and ratio replaces.
  study::upsert(table, entry(0.04, 0.585));
  ASSERT_EQ(table.entries.size(), 2u);
  study::write_packing_table(table);
  EXPECT_FALSE(fs::exists(table.path + ".tmp"));
  const auto back = study::read_packing_table(table.path);
  ASSERT_EQ(back.entries.size(), 2u);
  EXPECT_DOUBLE_EQ(back.entries[0].bead_to_drum, 0.04);  // sorted by ratio
  EXPECT_DOUBLE_EQ(back.entries[0].bulk_packing, 0.585);
  EXPECT_DOUBLE_EQ(back.entries[1].bulk_packing, 0.56);
  fs::remove_all(folder);
}

TEST(PackingTable, BadTableIsAnErrorNamingFileAndPointer) {
  const fs::path file =
      fs::temp_directory_path() / ("drumix-bad-packing-" + std::to_string(::getpid()) + ".json");
  std::ofstream(file) << R"({"format_version": 1, "entries": [{"material": "glass"}]})";
  try {
    study::read_packing_table(file.string());
    ADD_FAILURE() << "a table without packings was read";
  } catch (const drumix::Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(file.string())) << e.what();
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/entries/0")) << e.what();
  }
  fs::remove(file);
}

study::DrumJob resolve_in(const fs::path& file, const json& spec) {
  return study::resolve_drum_job(study::JsonDocument{file.string(), spec}, spec);
}

TEST(PackingTable, DrumJobsTakeTheirCountsFromTheTableBesideThem) {
  // A job folder with its own calibration/packing.json: its entry wins over the shipped table.
  const fs::path folder =
      fs::temp_directory_path() / ("drumix-packing-job-test-" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder / "calibration");
  study::PackingTable table;
  table.path = (folder / "calibration" / "packing.json").string();
  study::upsert(table, entry(0.01 / 0.28, 0.5));
  study::write_packing_table(table);
  const json spec = {{"kind", "drum"}, {"drum", "ordinary"}};
  const auto job = resolve_in(folder / "job.json", spec);
  EXPECT_DOUBLE_EQ(job.bed.packing_fraction, 0.5);
  EXPECT_EQ(job.bed.packing_source, table.path);
  // 0.7 x 0.5 x pi (0.14 m)^2 x 0.14 m / 2 species / (pi / 6 (0.01 m)^3) = 2881.2 beads each.
  EXPECT_EQ(job.bed.counts, (std::array<std::size_t, 2>{2881, 2881}));
  // A bed the table does not know is an error at the fill fraction that needs it.
  json bi = spec;
  bi["bed"] = {{"dispersity", "bi"}};
  try {
    resolve_in(folder / "job.json", bi);
    ADD_FAILURE() << "a bed without calibration got counts";
  } catch (const drumix::Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/bed/fill_fraction")) << e.what();
    EXPECT_THAT(e.what(), ::testing::HasSubstr("drumix calibrate")) << e.what();
  }
  // ... unless it states its packing, or its counts.
  bi["bed"]["packing_fraction"] = 0.6;
  EXPECT_EQ(resolve_in(folder / "job.json", bi).bed.packing_source, "given");
  bi["bed"] = {{"dispersity", "bi"}, {"counts", {10, 80}}};
  EXPECT_EQ(resolve_in(folder / "job.json", bi).bed.counts, (std::array<std::size_t, 2>{10, 80}));
  fs::remove_all(folder);
}

TEST(PackingTable, ShippedTableCoversTheStudysBeds) {
  // The study's drums at full and half size, mono and bi, for both fills: every one has counts
  // from a measured packing, between the loosest and densest random packings of spheres.
  const auto path = study::find_packing_table(std::string(DRUMIX_SOURCE_DIR) + "/jobs/x.json");
  ASSERT_TRUE(path);
  const auto table = study::read_packing_table(*path);
  for (const char* fill : {"poured", "lattice"}) {
    for (const double size_ratio : {1.0, 0.5}) {
      for (const double bead_to_drum : {0.01 / 0.28, 0.008 / 0.14}) {
        auto key = glass(size_ratio);
        key.fill = fill;
        const auto packing = study::calibrated_packing(table, key, bead_to_drum);
        ASSERT_TRUE(packing) << key.describe();
        EXPECT_GT(*packing, 0.5) << key.describe();
        EXPECT_LT(*packing, 0.66) << key.describe();
      }
    }
  }
}

}  // namespace
