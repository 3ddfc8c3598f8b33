#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "contact/materials.h"
#include "study/json_document.h"

namespace study {

// A drum mixing job (schemas/job.schema.json, kind "drum"), every default filled in. SI units;
// the drum frame of the anchors: axis +y through x = z = 0, inside y in [0, width], gravity −z.

struct PaddleSpec {
  double angle_deg = 0.0;  // direction from the axis at rest, from +x towards +z [deg]
  double length = 0.0;     // radial length from the shaft surface [m]
  double thickness = 0.0;  // [m]
  double span = 1.0;       // share of the drum's width it spans, centred at mid-width
};

struct DrumSpec {
  std::string name;  // the jobs/drums/ name it came from, or "custom"
  std::string description;
  double diameter = 0.28;
  double width = 0.14;
  std::string wall_material_name = "acrylic";
  contact::Material wall_material;
  double shaft_radius = 0.0;
  std::vector<PaddleSpec> paddles;
  std::vector<std::string> stl_files;    // absolute paths; internals rotating with the drum
  std::vector<std::string> stl_digests;  // SHA-256 of each file's bytes, which the job id hashes
  double radius() const { return 0.5 * diameter; }
};

enum class Dispersity { kMono, kBi };

struct BedSpec {
  Dispersity dispersity = Dispersity::kMono;
  std::array<double, 2> diameters{0.01, 0.01};  // species 0, species 1 [m]
  double volume_ratio = 1.0;                    // solid volume of species 0 / species 1
  double fill_fraction = 0.7;                   // settled bed volume / free drum volume
  double packing_fraction = 0.0;                // bulk solid fraction of the settled bed
  std::string packing_source;                   // "given", or the calibration table it came from
  std::array<std::size_t, 2> counts{0, 0};      // resolved bead counts
  bool counts_given = false;                    // explicit counts instead of the fill rule
  std::string material_name = "glass";
  contact::Material material;
};

struct ContactSpec {
  std::string normal = "hooke";
  std::string tangential = "history";
  std::string rolling = "none";  // resolved: "none" whenever rolling_friction is 0
  double rolling_friction = 0.0;
  double rolling_viscous_damping = 0.0;
  double restitution = 0.67;
  double friction_bead_bead = 0.95;
  double friction_bead_wall = 0.8;
  double characteristic_velocity = 2.0;  // [m/s], hooke stiffness
  std::string cohesion = "off";          // resolved: "off" whenever both energy densities are 0
  double cohesion_bead_bead = 0.0;       // cohesion energy density [J/m³]
  double cohesion_bead_wall = 0.0;       // [J/m³]
};

enum class Splitter { kSideBySide, kAxial, kNone };

// How the bed goes in (job/bed_filler.h): poured from inlets at the top (the study's way, a random
// loose packing) or on a jittered lattice (denser).
enum class FillMethod { kPoured, kLattice };

struct ProtocolSpec {
  Splitter splitter = Splitter::kSideBySide;
  FillMethod fill = FillMethod::kPoured;
  double fill_time = 1.0;     // [s] with the splitter in place
  double settle_time = 1.0;   // [s] after its removal
  double rest_energy = 1e-4;  // [J/kg] kinetic energy per unit bed mass counted as at rest
  // The largest bead-bead overlap a bed at rest may hold, as a fraction of the smaller bead's
  // radius: a poured bed in the drum without internals, which carries the whole bed's weight,
  // holds at most ~0.03; a deeper one is compression locked in by the fill.
  double rest_overlap = 0.1;
};

struct RotationSpec {
  double rpm = 8.0;
  double duration = 75.0;  // [s] of rotation
  double ramp_time = 0.0;  // [s] linear spin-up
};

struct LaceyGridSpec {
  bool cylindrical = false;
  std::array<int, 3> cells{5, 5, 5};  // cartesian nx, ny, nz; cylindrical rings, sectors, slabs
  std::string name() const;           // "lacey_5x5x5", "lacey_cyl_3x8x2"
};

struct SamplingSpec {
  double every = 0.5;  // [s] of rotation
  int neighbours = 12;
  std::vector<LaceyGridSpec> lacey;
  double near_wall_diameters = 2.0;  // the near-wall region's depth in large-bead diameters
  double middle_fraction = 0.2;      // the middle slab's share of the width
};

struct SnapshotSpec {
  double every = 5.0;  // [s] of rotation; 0: none
  bool pictures = true;
};

// The regions every drum job samples its mixing indices in (job/bed_sample.h builds them).
inline const std::vector<std::string> kSampleRegions = {"all", "near_wall", "middle"};

struct DrumJob {
  std::string file;  // where it was read from (messages)
  std::string name;
  DrumSpec drum;
  BedSpec bed;
  ContactSpec contact;
  ProtocolSpec protocol;
  RotationSpec rotation;
  double time_step = 0.0;  // [s], resolved (a given value or the Rayleigh rule)
  double rayleigh_fraction = 0.2;
  double skin = 0.002;  // [m], as the anchors
  SamplingSpec sampling;
  SnapshotSpec snapshots;
  std::uint64_t seed = 1;
  // The spec with every default filled in and named drums and materials inlined, keys sorted:
  // what the job id is computed from.
  nlohmann::json resolved;

  double rotation_start() const { return protocol.fill_time + protocol.settle_time; }
  double end_time() const { return rotation_start() + rotation.duration; }
  std::uint64_t total_steps() const;
  // Index sample times of the run: rotation time 0, every, 2 every, ... up to the duration.
  std::uint64_t sample_times() const;
  // The mixing indices the job samples in every region of kSampleRegions: "nn", "nn_normalised"
  // and one Lacey index per grid (what a report or a published finding can be about).
  std::vector<std::string> mixing_index_names() const;
};

// Validates (schema, then meaning) and resolves a drum job given as `document.root`, found at
// `pointer` of its file ("" for a job file, "/base_job" inside a study). Errors name the file and
// the JSON pointer: "jobs/x.json: /bed/fill_fraction: ...". Throws drumix::Error.
DrumJob resolve_drum_job(const JsonDocument& document, const nlohmann::json& job,
                         const std::string& pointer = "");

// Reads a job file (kind "drum").
DrumJob load_drum_job(const std::string& path);

// Bead counts for a fill fraction: species volumes in the ratio, total solid volume =
// fill_fraction x packing_fraction x the drum's free volume (shaft and paddles excluded), rounded
// down. packing_fraction is the calibrated bulk packing (study/packing_table.h) unless the job
// gives one: in a drum without internals the settled bed's bulk volume is then fill_fraction of
// the drum; with internals the bed holds the material that fill would hold without voids, the
// beads resting on the paddles leaving some beneath them (docs/fill.md).
std::array<std::size_t, 2> fill_counts(const DrumSpec& drum, const BedSpec& bed);

// The cylinder's volume, and what is left of it besides shaft and paddles [m3].
double drum_volume(const DrumSpec& drum);
double free_volume(const DrumSpec& drum);

}  // namespace study
