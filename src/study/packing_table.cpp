#include "study/packing_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/safe_file.h"
#include "study/embedded_schemas.h"
#include "study/json_document.h"
#include "study/library_folders.h"

namespace study {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

bool near(double a, double b, double tolerance) { return std::abs(a - b) <= tolerance; }

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

bool PackingKey::matches(const PackingKey& other) const {
  return material == other.material && near(size_ratio, other.size_ratio, 1e-3) &&
         near(volume_ratio, other.volume_ratio, 1e-3) && fill == other.fill &&
         near(friction_bead_bead, other.friction_bead_bead, 1e-9) &&
         near(friction_bead_wall, other.friction_bead_wall, 1e-9);
}

std::string PackingKey::describe() const {
  return material + " beads, size ratio " + number(size_ratio) + ", volume ratio " +
         number(volume_ratio) + ", " + fill + " fill, friction " + number(friction_bead_bead) +
         " bead-bead / " + number(friction_bead_wall) + " bead-wall";
}

std::optional<std::string> find_packing_table(const std::string& job_file) {
  for (const auto& folder : library_folders(job_file)) {
    const fs::path candidate = fs::path(folder) / "calibration" / "packing.json";
    if (fs::is_regular_file(candidate)) return candidate.string();
  }
  return std::nullopt;
}

PackingTable read_packing_table(const std::string& path) {
  const JsonDocument document = read_json_file(path);
  validate(document, packing_schema_text());
  PackingTable table;
  table.path = path;
  for (const auto& e : document.root["entries"]) {
    PackingEntry entry;
    entry.key.material = e["material"].get<std::string>();
    entry.key.size_ratio = e["size_ratio"].get<double>();
    entry.key.volume_ratio = e["volume_ratio"].get<double>();
    entry.key.fill = e["fill"].get<std::string>();
    entry.key.friction_bead_bead = e["friction_bead_bead"].get<double>();
    entry.key.friction_bead_wall = e["friction_bead_wall"].get<double>();
    entry.bead_to_drum = e["bead_to_drum"].get<double>();
    entry.bulk_packing = e["bulk_packing"].get<double>();
    entry.interior_packing = e.value("interior_packing", 0.0);
    entry.spread = e.value("spread", 0.0);
    entry.seeds = e.value("seeds", 1);
    entry.measured = e.value("measured", "");
    table.entries.push_back(entry);
  }
  return table;
}

void write_packing_table(const PackingTable& table) {
  json entries = json::array();
  for (const auto& e : table.entries) {
    entries.push_back({{"material", e.key.material},
                       {"size_ratio", e.key.size_ratio},
                       {"volume_ratio", e.key.volume_ratio},
                       {"fill", e.key.fill},
                       {"friction_bead_bead", e.key.friction_bead_bead},
                       {"friction_bead_wall", e.key.friction_bead_wall},
                       {"bead_to_drum", e.bead_to_drum},
                       {"bulk_packing", e.bulk_packing},
                       {"spread", e.spread},
                       {"seeds", e.seeds},
                       {"measured", e.measured}});
    // Optional: not every entry measured its interior.
    if (e.interior_packing > 0.0) entries.back()["interior_packing"] = e.interior_packing;
  }
  const json root = {
      {"$schema", "../../schemas/packing.schema.json"},
      {"description",
       "Bulk solid fractions of settled beds as drumix builds them, measured by `drumix "
       "calibrate` in drums without internals (docs/fill.md). Drum jobs turn fill_fraction into "
       "bead counts with these; rerun `drumix calibrate` when the fill or the contact model "
       "changes."},
      {"format_version", 1},
      {"entries", entries}};
  drumix::replace_file(table.path, root.dump(2) + '\n');
}

void upsert(PackingTable& table, const PackingEntry& entry) {
  const auto same = [&](const PackingEntry& e) {
    return e.key.matches(entry.key) && near(e.bead_to_drum, entry.bead_to_drum, 1e-6);
  };
  const auto it = std::find_if(table.entries.begin(), table.entries.end(), same);
  if (it != table.entries.end()) {
    *it = entry;
  } else {
    table.entries.push_back(entry);
  }
  std::stable_sort(table.entries.begin(), table.entries.end(),
                   [](const PackingEntry& a, const PackingEntry& b) {
                     if (a.key.material != b.key.material) return a.key.material < b.key.material;
                     if (a.key.fill != b.key.fill) return a.key.fill < b.key.fill;
                     if (a.key.size_ratio != b.key.size_ratio) {
                       return a.key.size_ratio > b.key.size_ratio;
                     }
                     return a.bead_to_drum < b.bead_to_drum;
                   });
}

std::optional<double> calibrated_packing(const PackingTable& table, const PackingKey& key,
                                         double bead_to_drum) {
  std::vector<std::pair<double, double>> points;  // (bead_to_drum, bulk packing), rising
  for (const auto& e : table.entries) {
    if (e.key.matches(key)) points.emplace_back(e.bead_to_drum, e.bulk_packing);
  }
  if (points.empty()) return std::nullopt;
  std::sort(points.begin(), points.end());
  if (points.size() == 1) return points.front().second;
  // The segment that holds the ratio, or the end segment nearest it.
  std::size_t k = 0;
  while (k + 2 < points.size() && bead_to_drum > points[k + 1].first) ++k;
  const auto& [x0, y0] = points[k];
  const auto& [x1, y1] = points[k + 1];
  const double value = y0 + (y1 - y0) * (bead_to_drum - x0) / (x1 - x0);
  const double nearest = bead_to_drum < x0 ? y0 : bead_to_drum > x1 ? y1 : value;
  return std::clamp(value, nearest - 0.05, nearest + 0.05);
}

}  // namespace study
