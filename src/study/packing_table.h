#pragma once

#include <optional>
#include <string>
#include <vector>

namespace study {

// The packing calibration table (schemas/packing.schema.json, jobs/calibration/packing.json):
// the bulk solid fraction of settled beds as drumix builds them, measured by `drumix calibrate`
// in drums without internals. A job's fill_fraction becomes bead counts through it.

// What a bed's packing depends on besides the drum: the entry's key.
struct PackingKey {
  std::string material;         // name in jobs/materials/
  double size_ratio = 1.0;      // small / large diameter
  double volume_ratio = 1.0;    // solid volume of species 0 / species 1
  std::string fill = "poured";  // protocol.fill
  double friction_bead_bead = 0.95;
  double friction_bead_wall = 0.8;
  bool matches(const PackingKey& other) const;
  std::string describe() const;  // "glass, size ratio 0.5, volume ratio 1, poured, friction ..."
};

struct PackingEntry {
  PackingKey key;
  double bead_to_drum = 0.0;  // large diameter / drum diameter of the calibration run
  double bulk_packing = 0.0;  // solid volume / bulk volume below the free surface
  double interior_packing = 0.0;
  double spread = 0.0;  // standard deviation over the seeds
  int seeds = 1;
  std::string measured;
};

struct PackingTable {
  std::string path;
  std::vector<PackingEntry> entries;
};

// The table drum jobs of `job_file` use: calibration/packing.json in the first of
// library_folders(job_file) (study/library_folders.h) that has one; nullopt when none does.
std::optional<std::string> find_packing_table(const std::string& job_file);

// Reads and validates a table. Throws drumix::Error naming the file and JSON pointer.
PackingTable read_packing_table(const std::string& path);

// Writes the table crash-safely (temporary file, flush, rename). Throws drumix::Error.
void write_packing_table(const PackingTable& table);

// Adds `entry`, replacing one of the same key and bead_to_drum (within 1e-6).
void upsert(PackingTable& table, const PackingEntry& entry);

// The bulk packing of a bed of `key` with large beads `bead_to_drum` of the drum's diameter:
// linear in bead_to_drum between the two nearest entries of the key (the wall's loosening of the
// bed scales with its area over the bed's volume, i.e. with d/D), extrapolated linearly from the
// nearest two beyond them (clamped to within 0.05 of the nearest entry), the one entry's value
// when there is one. nullopt without an entry for the key.
std::optional<double> calibrated_packing(const PackingTable& table, const PackingKey& key,
                                         double bead_to_drum);

}  // namespace study
