#include "study/drum_job.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <numbers>

#include "contact/model_names.h"
#include "contact/rayleigh_time.h"
#include "core/error.h"
#include "study/embedded_schemas.h"
#include "study/job_id.h"
#include "study/job_limits.h"
#include "study/library_folders.h"
#include "study/packing_table.h"
#include "study/safe_name.h"

namespace study {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kPi = std::numbers::pi;

double sphere_volume(double diameter) { return kPi / 6.0 * diameter * diameter * diameter; }

// A library file (drums/NAME.json, materials/NAME.json) found in library_folders(file).
JsonDocument library_document(const JsonDocument& document, const std::string& pointer,
                              const std::string& kind, const std::string& name,
                              const char* schema) {
  std::string looked;
  for (const auto& folder : library_folders(document.path)) {
    const fs::path candidate = fs::path(folder) / kind / (name + ".json");
    if (fs::is_regular_file(candidate)) {
      JsonDocument library = read_json_file(candidate.string());
      validate(library, schema);
      return library;
    }
    looked += (looked.empty() ? "" : ", ") + (fs::path(folder) / kind).string();
  }
  fail_at(
      document, pointer,
      "no " + kind.substr(0, kind.size() - 1) + " named '" + name + "' (looked in " + looked + ")");
}

contact::Material read_material(const JsonDocument& document, const std::string& pointer,
                                const std::string& name) {
  const JsonDocument m =
      library_document(document, pointer, "materials", name, material_schema_text());
  return {m.root["density"].get<double>(), m.root["youngs_modulus"].get<double>(),
          m.root["poisson_ratio"].get<double>()};
}

class DrumJobReader {
 public:
  DrumJobReader(const JsonDocument& document, const json& job, std::string pointer)
      : doc_(document), root_(job), at_(std::move(pointer)) {}

  DrumJob read() {
    validate(JsonDocument{doc_.path, root_}, job_schema_text(), at_);
    DrumJob job;
    job.file = doc_.path;
    // A job of a study is named by its case label; only a job file of its own falls back on its
    // file's name, for the folder `simulate` writes into. A study's file name is no job's name.
    const bool in_study = !at_.empty();
    job.name = root_.value(
        "name", in_study ? std::string("base_job") : fs::path(doc_.path).stem().string());
    if (const std::string problem = name_problem(job.name); !problem.empty()) {
      fail_at(doc_, at_ + "/name",
              root_.contains("name") ? problem
                                     : problem +
                                           " (the job has no \"name\", so its file's name "
                                           "stands in: give one)");
    }
    read_drum(job.drum);
    read_contact(job.contact);
    read_protocol(job);
    read_bed(job);
    read_sampling(job);
    job.seed = root_.value("seed", 1ull);
    job.skin = root_.contains("neighbour") ? root_["neighbour"].value("skin", job.skin) : job.skin;
    read_time_step(job);
    check_limits(job);
    job.resolved = resolved_spec(job);
    return job;
  }

 private:
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    fail_at(doc_, at_ + pointer, message);
  }

  void read_drum(DrumSpec& drum) {
    const json& given = root_["drum"];
    json spec = json::object();
    JsonDocument drum_file;  // the jobs/drums/ file the drum comes from, if any
    double scale = 1.0;
    if (given.is_string()) {
      drum.name = given.get<std::string>();
      drum_file = library_document(doc_, at_ + "/drum", "drums", drum.name, drum_schema_text());
      spec = drum_file.root;
    } else {
      drum.name = "custom";
      if (given.contains("like")) {
        drum.name = given["like"].get<std::string>();
        drum_file =
            library_document(doc_, at_ + "/drum/like", "drums", drum.name, drum_schema_text());
        spec = drum_file.root;
        scale = given.value("scale", 1.0);
      } else if (given.contains("scale")) {
        fail("/drum/scale", "scale applies to a named drum: give `like` too");
      }
      if (!given.contains("like") && !(given.contains("diameter") && given.contains("width"))) {
        fail("/drum", "give diameter and width, or `like` a drum of jobs/drums/");
      }
    }
    drum.description = spec.value("description", "");
    drum.diameter = scale * spec.value("diameter", 0.0);
    drum.width = scale * spec.value("width", 0.0);
    drum.shaft_radius = scale * spec.value("shaft_radius", 0.0);
    // Angles are not lengths: a scaled drum keeps its paddles' directions.
    const auto read_paddles = [&drum](const json& list, double length_scale) {
      drum.paddles.clear();
      for (const auto& p : list) {
        drum.paddles.push_back({p["angle_deg"].get<double>(),
                                length_scale * p["length"].get<double>(),
                                length_scale * p["thickness"].get<double>()});
      }
    };
    read_paddles(spec.value("paddles", json::array()), scale);
    drum.wall_material_name = spec.value("wall_material", "acrylic");
    if (given.is_object()) {
      if (given.contains("description")) drum.description = given["description"];
      if (given.contains("diameter")) drum.diameter = given["diameter"];
      if (given.contains("width")) drum.width = given["width"];
      if (given.contains("shaft_radius")) drum.shaft_radius = given["shaft_radius"];
      if (given.contains("wall_material")) drum.wall_material_name = given["wall_material"];
      if (given.contains("paddles")) read_paddles(given["paddles"], 1.0);
    }
    // Shorter or narrower paddles than the drum file's, as a factor of a study can ask for. Folded
    // into each paddle, so a drum at the defaults resolves, and hashes, as before these keys.
    const auto drum_value = [&](const char* key) {
      return given.is_object() && given.contains(key) ? given[key].get<double>()
                                                      : spec.value(key, 1.0);
    };
    const double length_scale = drum_value("paddle_length_scale");
    const double span = drum_value("paddle_span");
    for (auto& p : drum.paddles) {
      p.length *= length_scale;
      p.span = span;
    }
    // STL internals: the job's own list, else the drum file's, each relative to its file.
    const auto read_stl =
        [&](const json& list, const std::string& base_file,
            const std::function<void(const std::string&, const std::string&)>& refuse) {
          drum.stl_files.clear();
          drum.stl_digests.clear();
          const fs::path base = fs::path(base_file).parent_path();
          for (std::size_t k = 0; k < list.size(); ++k) {
            fs::path file = list[k].get<std::string>();
            if (file.is_relative()) file = base / file;
            const std::string at = "/stl/" + std::to_string(k);
            if (!fs::is_regular_file(file)) refuse(at, "no such file: " + file.string());
            std::ifstream in(file, std::ios::binary);
            const std::string bytes((std::istreambuf_iterator<char>(in)), {});
            if (!in.good() && !in.eof()) refuse(at, "cannot read " + file.string());
            drum.stl_files.push_back(fs::absolute(file).lexically_normal().string());
            drum.stl_digests.push_back(sha256_hex(bytes));
          }
        };
    if (given.is_object() && given.contains("stl")) {
      read_stl(given["stl"], doc_.path,
               [&](const std::string& at, const std::string& what) { fail("/drum" + at, what); });
    } else if (spec.contains("stl")) {
      read_stl(spec["stl"], drum_file.path, [&](const std::string& at, const std::string& what) {
        fail_at(drum_file, at, what);
      });
    }
    drum.wall_material = read_material(doc_, at_ + "/drum", drum.wall_material_name);
    const double reach = drum.shaft_radius;
    for (std::size_t k = 0; k < drum.paddles.size(); ++k) {
      const PaddleSpec& p = drum.paddles[k];
      if (reach + p.length >= drum.radius()) {
        fail("/drum/paddles/" + std::to_string(k) + "/length",
             "the paddle reaches the drum wall (shaft radius + length >= drum radius " +
                 std::to_string(drum.radius()) + " m)");
      }
      if (p.thickness >= 0.5 * drum.width) {
        fail("/drum/paddles/" + std::to_string(k) + "/thickness", "thicker than half the width");
      }
    }
    if (drum.shaft_radius >= 0.5 * drum.radius()) {
      fail("/drum/shaft_radius", "the shaft takes more than half the drum radius");
    }
  }

  void read_bed(DrumJob& job) {
    BedSpec& bed = job.bed;
    const DrumSpec& drum = job.drum;
    const json b = root_.value("bed", json::object());
    bed.dispersity = b.value("dispersity", "mono") == "bi" ? Dispersity::kBi : Dispersity::kMono;
    bed.diameters = bed.dispersity == Dispersity::kBi ? std::array<double, 2>{0.01, 0.005}
                                                      : std::array<double, 2>{0.01, 0.01};
    if (b.contains("diameter_scale")) {
      if (b.contains("diameters")) fail("/bed/diameter_scale", "give diameters or diameter_scale");
      const double scale = b["diameter_scale"].get<double>();
      bed.diameters = {scale * bed.diameters[0], scale * bed.diameters[1]};
    }
    if (b.contains("diameters")) bed.diameters = {b["diameters"][0], b["diameters"][1]};
    if (bed.dispersity == Dispersity::kMono && bed.diameters[0] != bed.diameters[1]) {
      fail("/bed/diameters", "a mono-disperse bed has one diameter for both species");
    }
    if (bed.dispersity == Dispersity::kBi && bed.diameters[0] == bed.diameters[1]) {
      fail("/bed/diameters", "a bi-disperse bed needs two different diameters");
    }
    const double largest = std::max(bed.diameters[0], bed.diameters[1]);
    if (4.0 * largest > std::min(drum.diameter, 2.0 * drum.width)) {
      fail("/bed/diameters",
           "beads too large for the drum (a diameter above a quarter of the "
           "drum's diameter or half its width)");
    }
    bed.volume_ratio = b.value("volume_ratio", 1.0);
    bed.fill_fraction = b.value("fill_fraction", 0.7);
    bed.material_name = b.value("material", "glass");
    bed.material = read_material(doc_, at_ + "/bed/material", bed.material_name);
    if (b.contains("packing_fraction")) {
      bed.packing_fraction = b["packing_fraction"].get<double>();
      bed.packing_source = "given";
    } else {
      read_calibrated_packing(job, b.contains("counts"));
    }
    if (b.contains("counts")) {
      bed.counts = {b["counts"][0].get<std::size_t>(), b["counts"][1].get<std::size_t>()};
      bed.counts_given = true;
      if (b.contains("fill_fraction")) {
        fail("/bed/counts", "give either counts or fill_fraction, not both");
      }
    } else {
      bed.counts = fill_counts(drum, bed);
      if (bed.counts[0] < 1 || bed.counts[1] < 1) {
        fail("/bed/fill_fraction", "the fill gives no bead of one species");
      }
    }
    // The bed must fit in the drum at the packing it will settle to.
    const double solid = bed.counts[0] * sphere_volume(bed.diameters[0]) +
                         bed.counts[1] * sphere_volume(bed.diameters[1]);
    if (solid / bed.packing_fraction > 0.95 * free_volume(drum)) {
      fail(b.contains("counts") ? "/bed/counts" : "/bed/fill_fraction",
           "the bed does not fit in the drum at packing fraction " +
               std::to_string(bed.packing_fraction));
    }
  }

  // The packing drumix measured for this bed (study/packing_table.h). A bed of given counts needs
  // it only for the check that it fits, so a missing entry falls back to the densest random
  // packing there.
  void read_calibrated_packing(DrumJob& job, bool counts_given) {
    BedSpec& bed = job.bed;
    const double large = std::max(bed.diameters[0], bed.diameters[1]);
    const double small = std::min(bed.diameters[0], bed.diameters[1]);
    PackingKey key;
    key.material = bed.material_name;
    key.size_ratio = small / large;
    key.volume_ratio = bed.volume_ratio;
    key.fill = job.protocol.fill == FillMethod::kLattice ? "lattice" : "poured";
    key.friction_bead_bead = job.contact.friction_bead_bead;
    key.friction_bead_wall = job.contact.friction_bead_wall;
    const auto path = find_packing_table(doc_.path);
    std::optional<double> packing;
    if (path)
      packing = calibrated_packing(read_packing_table(*path), key, large / job.drum.diameter);
    if (packing) {
      bed.packing_fraction = *packing;
      bed.packing_source = *path;
      return;
    }
    if (counts_given) {
      bed.packing_fraction = 0.64;
      bed.packing_source = "random close packing (no calibration needed for given counts)";
      return;
    }
    fail("/bed/fill_fraction",
         "no calibrated packing for " + key.describe() +
             (path ? " in " + *path : std::string(" (no calibration/packing.json found)")) +
             ": measure it with `drumix calibrate JOB.json`, or give bed.packing_fraction");
  }

  void read_contact(ContactSpec& c) {
    const json j = root_.value("contact", json::object());
    c.normal = j.value("normal", c.normal);
    c.tangential = j.value("tangential", c.tangential);
    c.rolling_friction = j.value("rolling_friction", 0.0);
    c.rolling_viscous_damping = j.value("rolling_viscous_damping", 0.0);
    // With no rolling friction every rolling model is the same physics: resolve to none, so the
    // μr = 0 case of a sensitivity block is the same job as a run without rolling friction.
    c.rolling = c.rolling_friction > 0.0 ? j.value("rolling_model", "cdt") : "none";
    if (c.rolling == "none") c.rolling_viscous_damping = 0.0;
    if (j.contains("rolling_viscous_damping") && c.rolling != "epsd" &&
        j["rolling_viscous_damping"].get<double>() > 0.0) {
      fail("/contact/rolling_viscous_damping", "only the epsd rolling model uses it");
    }
    c.restitution = j.value("restitution", c.restitution);
    if (j.contains("friction")) {
      c.friction_bead_bead = j["friction"].value("bead_bead", c.friction_bead_bead);
      c.friction_bead_wall = j["friction"].value("bead_wall", c.friction_bead_wall);
    }
    c.characteristic_velocity = j.value("characteristic_velocity", c.characteristic_velocity);
    c.cohesion = j.value("cohesion", c.cohesion);
    try {
      contact::parse_cohesion_model(c.cohesion);
    } catch (const drumix::Error& e) {
      fail("/contact/cohesion", e.message());
    }
    if (j.contains("cohesion_energy_density")) {
      const json& k = j["cohesion_energy_density"];
      c.cohesion_bead_bead = k.value("bead_bead", 0.0);
      c.cohesion_bead_wall = k.value("bead_wall", 0.0);
    }
    const bool cohesive = c.cohesion_bead_bead > 0.0 || c.cohesion_bead_wall > 0.0;
    if (cohesive && c.cohesion == "off") {
      fail("/contact/cohesion_energy_density", "no cohesion model uses it: set contact.cohesion");
    }
    // With no energy density every cohesion model is no cohesion: resolve to off, so the k = 0
    // case of a sensitivity block is the same job, with the same id, as a run without cohesion.
    if (!cohesive) c.cohesion = "off";
  }

  void read_protocol(DrumJob& job) {
    const json p = root_.value("protocol", json::object());
    const std::string splitter = p.value("splitter", "side-by-side");
    job.protocol.splitter = splitter == "axial"  ? Splitter::kAxial
                            : splitter == "none" ? Splitter::kNone
                                                 : Splitter::kSideBySide;
    job.protocol.fill_time = p.value("fill_time", 1.0);
    job.protocol.settle_time = p.value("settle_time", 1.0);
    job.protocol.rest_energy = p.value("rest_energy", 1e-4);
    job.protocol.rest_overlap = p.value("rest_overlap", job.protocol.rest_overlap);
    job.protocol.fill =
        p.value("fill", "poured") == "lattice" ? FillMethod::kLattice : FillMethod::kPoured;
    const json r = root_.value("rotation", json::object());
    job.rotation.rpm = r.value("rpm", 8.0);
    job.rotation.duration = r.value("duration", 75.0);
    job.rotation.ramp_time = r.value("ramp_time", 0.0);
    if (job.rotation.ramp_time > job.rotation.duration) {
      fail("/rotation/ramp_time", "longer than the rotation itself");
    }
  }

  void read_sampling(DrumJob& job) {
    const json s = root_.value("sampling", json::object());
    SamplingSpec& sampling = job.sampling;
    sampling.every = s.value("every", 0.5);
    sampling.neighbours = s.value("neighbours", 12);
    sampling.near_wall_diameters = s.value("near_wall_diameters", 2.0);
    sampling.middle_fraction = s.value("middle_fraction", 0.2);
    if (s.contains("lacey_grids")) {
      for (const auto& g : s["lacey_grids"]) {
        const bool cylindrical = g.contains("cylindrical");
        const json& cells = cylindrical ? g["cylindrical"] : g["cartesian"];
        sampling.lacey.push_back({cylindrical, {cells[0], cells[1], cells[2]}});
      }
    } else {
      // Coarse and fine Cartesian grids over the bed and one cylindrical grid: the grid
      // dependence the study shows.
      sampling.lacey = {{false, {5, 5, 5}}, {false, {10, 10, 10}}, {true, {3, 8, 4}}};
    }
    if (sampling.every > job.rotation.duration) {
      fail("/sampling/every",
           "longer than the rotation (" + std::to_string(job.rotation.duration) + " s): no sample");
    }
    const json snap = root_.value("snapshots", json::object());
    job.snapshots.every = snap.value("every", 5.0);
    job.snapshots.pictures = snap.value("pictures", true);
  }

  void read_time_step(DrumJob& job) {
    const json t = root_.value("time_step", json::object());
    if (t.contains("value") && t.contains("rayleigh_fraction")) {
      fail("/time_step", "give either value or rayleigh_fraction, not both");
    }
    job.rayleigh_fraction = t.value("rayleigh_fraction", 0.2);
    const double smallest = 0.5 * std::min(job.bed.diameters[0], job.bed.diameters[1]);
    const double rayleigh = contact::rayleigh_time(job.bed.material, smallest, doc_.path);
    job.time_step =
        t.contains("value") ? t["value"].get<double>() : job.rayleigh_fraction * rayleigh;
    // Beyond the Rayleigh time itself no DEM step is meaningful; the engine's check against the
    // contact duration (job/) catches steps that are unstable for the stiffness.
    if (job.time_step > rayleigh) {
      fail(t.contains("value") ? "/time_step/value" : "/time_step/rayleigh_fraction",
           "time step " + std::to_string(job.time_step) + " s exceeds the Rayleigh time " +
               std::to_string(rayleigh) + " s of the smallest bead: unstable");
    }
    if (job.sampling.every < job.time_step) fail("/sampling/every", "shorter than the time step");
    if (job.time_step < JobLimits::kMinRayleighFraction * rayleigh) {
      fail(t.contains("value") ? "/time_step/value" : "/time_step/rayleigh_fraction",
           fmt::format("time step {:g} s is below {:g} of the smallest bead's Rayleigh time "
                       "({:g} s): a contact would last tens of thousands of steps (limit, see "
                       "docs/limits.md)",
                       job.time_step, JobLimits::kMinRayleighFraction, rayleigh));
    }
  }

  // The bounds of study/job_limits.h, each reported at the value that breaks it.
  void check_limits(const DrumJob& job) const {
    using L = JobLimits;
    // "a rotation of 1e+12 s is beyond drumix's limit of 3600 s (see docs/limits.md)"
    const auto beyond = [](const char* what, auto value, auto limit, const char* unit) {
      return fmt::format("{} of {:g}{} is beyond drumix's limit of {:g}{} (see docs/limits.md)",
                         what, static_cast<double>(value), unit, static_cast<double>(limit), unit);
    };
    if (job.rotation.duration > L::kMaxRotationSeconds) {
      fail("/rotation/duration",
           beyond("a rotation", job.rotation.duration, L::kMaxRotationSeconds, " s"));
    }
    if (job.protocol.fill_time > L::kMaxProtocolSeconds) {
      fail("/protocol/fill_time",
           beyond("a fill time", job.protocol.fill_time, L::kMaxProtocolSeconds, " s"));
    }
    if (job.protocol.settle_time > L::kMaxProtocolSeconds) {
      fail("/protocol/settle_time",
           beyond("a settling time", job.protocol.settle_time, L::kMaxProtocolSeconds, " s"));
    }
    const std::uint64_t beads = job.bed.counts[0] + job.bed.counts[1];
    if (beads > L::kMaxBeads) {
      fail(job.bed.counts_given ? "/bed/counts" : "/bed/fill_fraction",
           beyond("a bed", beads, L::kMaxBeads, " beads"));
    }
    if (job.end_time() / job.time_step > static_cast<double>(L::kMaxSteps)) {
      fail("/time_step",
           beyond("a run", job.end_time() / job.time_step, L::kMaxSteps, " time steps"));
    }
    if (job.rotation.duration / job.sampling.every > static_cast<double>(L::kMaxSampleTimes)) {
      fail("/sampling/every", beyond("a series", job.rotation.duration / job.sampling.every,
                                     L::kMaxSampleTimes, " sample times"));
    }
    if (job.snapshots.every > 0.0 &&
        job.rotation.duration / job.snapshots.every > static_cast<double>(L::kMaxSnapshots)) {
      fail("/snapshots/every", beyond("a series", job.rotation.duration / job.snapshots.every,
                                      L::kMaxSnapshots, " snapshots"));
    }
    if (job.rotation.rpm > L::kMaxRpm) {
      fail("/rotation/rpm", beyond("a speed", job.rotation.rpm, L::kMaxRpm, " rpm"));
    }
  }

  static json material_json(const contact::Material& m) {
    return {{"density", m.density},
            {"youngs_modulus", m.youngs_modulus},
            {"poisson_ratio", m.poisson_ratio}};
  }

  // Physics and outputs only: names and descriptions are labels, not part of the job's identity.
  static json resolved_spec(const DrumJob& job) {
    json paddles = json::array();
    for (const auto& p : job.drum.paddles) {
      json paddle = {{"angle_deg", p.angle_deg}, {"length", p.length}, {"thickness", p.thickness}};
      // Only a paddle short of the full width says so: full-width paddles keep their job ids.
      if (p.span != 1.0) paddle["span"] = p.span;
      paddles.push_back(paddle);
    }
    json grids = json::array();
    for (const auto& g : job.sampling.lacey) {
      grids.push_back({{g.cylindrical ? "cylindrical" : "cartesian", g.cells}});
    }
    const auto& b = job.bed;
    const auto& c = job.contact;
    json spec = {
        {"kind", "drum"},
        {"drum",
         {{"diameter", job.drum.diameter},
          {"width", job.drum.width},
          {"wall_material", material_json(job.drum.wall_material)},
          {"shaft_radius", job.drum.shaft_radius},
          {"paddles", paddles},
          // The meshes by their contents: a study moved to another folder keeps its ids, and
          // an edited mesh gets new ones.
          {"stl", job.drum.stl_digests}}},
        {"bed",
         {{"dispersity", b.dispersity == Dispersity::kBi ? "bi" : "mono"},
          {"diameters", b.diameters},
          {"counts", b.counts},
          {"material", material_json(b.material)}}},
        {"contact",
         {{"normal", c.normal},
          {"tangential", c.tangential},
          {"rolling_model", c.rolling},
          {"rolling_friction", c.rolling_friction},
          {"rolling_viscous_damping", c.rolling_viscous_damping},
          {"restitution", c.restitution},
          {"friction", {{"bead_bead", c.friction_bead_bead}, {"bead_wall", c.friction_bead_wall}}},
          {"characteristic_velocity", c.characteristic_velocity}}},
        {"protocol",
         {{"splitter", job.protocol.splitter == Splitter::kAxial  ? "axial"
                       : job.protocol.splitter == Splitter::kNone ? "none"
                                                                  : "side-by-side"},
          {"fill", job.protocol.fill == FillMethod::kLattice ? "lattice" : "poured"},
          {"fill_time", job.protocol.fill_time},
          {"settle_time", job.protocol.settle_time},
          {"rest_energy", job.protocol.rest_energy},
          {"rest_overlap", job.protocol.rest_overlap}}},
        {"rotation",
         {{"rpm", job.rotation.rpm},
          {"duration", job.rotation.duration},
          {"ramp_time", job.rotation.ramp_time}}},
        {"time_step", {{"value", job.time_step}}},
        {"neighbour", {{"skin", job.skin}}},
        {"sampling",
         {{"every", job.sampling.every},
          {"neighbours", job.sampling.neighbours},
          {"lacey_grids", grids},
          {"near_wall_diameters", job.sampling.near_wall_diameters},
          {"middle_fraction", job.sampling.middle_fraction}}},
        {"snapshots", {{"every", job.snapshots.every}, {"pictures", job.snapshots.pictures}}},
        {"seed", job.seed}};
    // Only a cohesive job says so: every job without cohesion keeps its id.
    if (c.cohesion != "off") {
      spec["contact"]["cohesion"] = c.cohesion;
      spec["contact"]["cohesion_energy_density"] = {{"bead_bead", c.cohesion_bead_bead},
                                                    {"bead_wall", c.cohesion_bead_wall}};
    }
    return spec;
  }

  const JsonDocument& doc_;
  const json& root_;
  std::string at_;
};

}  // namespace

std::string LaceyGridSpec::name() const {
  return std::string(cylindrical ? "lacey_cyl_" : "lacey_") + std::to_string(cells[0]) + "x" +
         std::to_string(cells[1]) + "x" + std::to_string(cells[2]);
}

std::vector<std::string> DrumJob::mixing_index_names() const {
  std::vector<std::string> names{"nn", "nn_normalised"};
  for (const auto& grid : sampling.lacey) names.push_back(grid.name());
  return names;
}

std::uint64_t DrumJob::total_steps() const {
  // As run_drum_job pins the end: the rotation's start and its duration, each to the nearest step.
  return static_cast<std::uint64_t>(std::llround(rotation_start() / time_step)) +
         static_cast<std::uint64_t>(std::llround(rotation.duration / time_step));
}

std::uint64_t DrumJob::sample_times() const {
  return static_cast<std::uint64_t>(std::floor(rotation.duration / sampling.every + 1e-9)) + 1;
}

double drum_volume(const DrumSpec& drum) {
  return kPi * drum.radius() * drum.radius() * drum.width;
}

double free_volume(const DrumSpec& drum) {
  double volume = drum_volume(drum);
  volume -= kPi * drum.shaft_radius * drum.shaft_radius * drum.width;
  for (const auto& p : drum.paddles) volume -= p.length * p.thickness * p.span * drum.width;
  return volume;
}

std::array<std::size_t, 2> fill_counts(const DrumSpec& drum, const BedSpec& bed) {
  // Of the free volume (paddles and shaft excluded), at the bulk packing of the bed as drumix
  // builds it in a drum without internals: the bed that would fill that share of the drum if the
  // internals left no voids beneath them (docs/fill.md).
  const double solid = bed.fill_fraction * bed.packing_fraction * free_volume(drum);
  const double share0 = bed.volume_ratio / (1.0 + bed.volume_ratio);
  // Rounded down, as the anchors' LIGGGHTS decks do, so a requested fill is never exceeded.
  return {static_cast<std::size_t>(std::floor(share0 * solid / sphere_volume(bed.diameters[0]))),
          static_cast<std::size_t>(
              std::floor((1.0 - share0) * solid / sphere_volume(bed.diameters[1])))};
}

DrumJob resolve_drum_job(const JsonDocument& document, const json& job,
                         const std::string& pointer) {
  return DrumJobReader(document, job, pointer).read();
}

DrumJob load_drum_job(const std::string& path) {
  const JsonDocument document = read_json_file(path);
  return resolve_drum_job(document, document.root);
}

}  // namespace study
