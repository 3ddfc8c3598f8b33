#include "cli/index_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/option_parsing.h"
#include "core/error.h"
#include "core/version.h"
#include "mixing/lacey.h"
#include "mixing/nearest_neighbour.h"
#include "mixing/particle_file.h"

namespace cli {

namespace {

struct IndexOptions {
  std::string file;
  std::string format = "auto";
  std::string method = "all";
  int k = 12;
  std::string k_rule = "fixed";
  std::vector<std::string> grids;
  std::vector<std::string> cylindrical_grids;
  std::string axis = "0,0,0,0,1,0";
  std::string radial_spacing = "width";
  std::vector<std::string> regions;
  int min_per_cell = 10;
  std::string basis = "volume";
  std::string species;
  bool json = false;
  bool csv = false;
};

// Everything measured on one region of one frame.
struct RegionResult {
  std::string name;
  mixing::SpeciesCounts counts;
  std::optional<mixing::NearestNeighbourResult> nearest_neighbour;
  std::vector<mixing::LaceyResult> lacey;
  std::string lacey_skipped;  // why the default grid gave no Lacey index, if it gave none
};

struct FrameResult {
  std::optional<long long> timestep;
  std::vector<RegionResult> regions;
};

// The options, checked and turned into what the mixing functions take.
struct Measurement {
  bool nearest_neighbour = true;
  bool lacey = true;
  mixing::NearestNeighbourOptions nn;
  std::vector<mixing::Grid> grids;
  mixing::LaceyOptions lacey_options;
  std::vector<mixing::Region> regions;
  // No --grid or --cyl-grid: the grid is chosen from each bed's bead count, and a bed it still
  // cannot measure gets no Lacey index (with a warning) rather than an error.
  bool default_grid = false;
};

// The default Cartesian grid for a bed of `beads`: as many cells per axis as leave about three
// times the minimum per cell on average (a drum fills about half its bounding box), from 2 to
// 10 per axis (10 x 10 x 10 for the study's 30 000 beads).
mixing::Grid default_grid_for(std::size_t beads, int min_per_cell) {
  const double per_axis = std::cbrt(static_cast<double>(beads) / (3.0 * min_per_cell));
  const int n = std::clamp(static_cast<int>(std::floor(per_axis)), 2, 10);
  return mixing::CartesianGrid{{n, n, n}, {}};
}

Measurement plan_measurement(const IndexOptions& o) {
  Measurement m;
  if (o.method == "nn") {
    m.lacey = false;
  } else if (o.method == "lacey") {
    m.nearest_neighbour = false;
  } else if (o.method != "all") {
    throw drumix::Error("--method", "unknown method '" + o.method + "' (use nn, lacey or all)");
  }
  if (o.k < 1) throw drumix::Error("--k", "the number of neighbours must be at least 1");
  m.nn.k = o.k;
  if (o.k_rule == "fixed") {
    m.nn.rule = mixing::NeighbourRule::kFixed;
  } else if (o.k_rule == "count-ratio") {
    m.nn.rule = mixing::NeighbourRule::kScaleWithCountRatio;
  } else {
    throw drumix::Error("--k-rule", "unknown rule '" + o.k_rule + "' (use fixed or count-ratio)");
  }
  const mixing::Axis axis = parse_axis(o.axis);
  mixing::RadialSpacing spacing;
  if (o.radial_spacing == "width") {
    spacing = mixing::RadialSpacing::kEqualWidth;
  } else if (o.radial_spacing == "area") {
    spacing = mixing::RadialSpacing::kEqualArea;
  } else {
    throw drumix::Error("--radial-spacing", "use width or area, not '" + o.radial_spacing + "'");
  }
  for (const auto& g : o.grids)
    m.grids.push_back(mixing::CartesianGrid{parse_cells("--grid", g), {}});
  for (const auto& g : o.cylindrical_grids) {
    m.grids.push_back(mixing::CylindricalGrid{parse_cells("--cyl-grid", g), axis, {}, spacing});
  }
  m.default_grid = m.grids.empty();
  if (o.min_per_cell < 2) {
    throw drumix::Error("--min-per-cell", "a cell needs at least 2 particles to count");
  }
  m.lacey_options.min_particles_per_cell = o.min_per_cell;
  if (o.basis == "volume") {
    m.lacey_options.basis = mixing::ConcentrationBasis::kVolume;
  } else if (o.basis == "count") {
    m.lacey_options.basis = mixing::ConcentrationBasis::kCount;
  } else {
    throw drumix::Error("--basis", "use count or volume, not '" + o.basis + "'");
  }
  for (const auto& r : o.regions) m.regions.push_back(parse_region(r, axis));
  return m;
}

RegionResult measure_region(const mixing::ParticleBed& bed, const std::string& name,
                            const mixing::Selection& selection, const Measurement& m) {
  RegionResult result;
  result.name = name;
  result.counts = mixing::count_species(bed, selection);
  if (m.nearest_neighbour) {
    result.nearest_neighbour = mixing::nearest_neighbour_index(bed, selection, m.nn);
  }
  if (!m.lacey) return result;
  if (!m.default_grid) {
    result.lacey = mixing::lacey_indices(bed, selection, m.grids, m.lacey_options);
    return result;
  }
  const std::vector<mixing::Grid> grids{
      default_grid_for(selection.size(), m.lacey_options.min_particles_per_cell)};
  try {
    result.lacey = mixing::lacey_indices(bed, selection, grids, m.lacey_options);
  } catch (const drumix::Error& e) {
    result.lacey_skipped = e.message();
  }
  return result;
}

// Errors of a frame name the file, the line where the frame starts, and the region.
FrameResult measure_frame(const std::string& file, const mixing::ParticleFrame& frame,
                          const Measurement& m) {
  FrameResult result;
  result.timestep = frame.timestep;
  const auto locate = [&](const std::string& region, const drumix::Error& e) {
    const std::string when =
        frame.timestep ? "timestep " + std::to_string(*frame.timestep) + ", " : std::string();
    return drumix::Error::at_line(file, frame.line, when + "region '" + region + "': " + e.what());
  };
  try {
    result.regions.push_back(measure_region(frame.bed, "all", mixing::select_all(frame.bed), m));
  } catch (const drumix::Error& e) {
    throw locate("all", e);
  }
  for (const auto& region : m.regions) {
    try {
      result.regions.push_back(
          measure_region(frame.bed, region.name, mixing::select_region(frame.bed, region), m));
    } catch (const drumix::Error& e) {
      throw locate(region.name, e);
    }
  }
  return result;
}

nlohmann::json to_json(const std::string& file, const FrameResult& frame) {
  nlohmann::json out;
  out["format_version"] = drumix::kIndexJsonVersion;
  out["file"] = file;
  out["timestep"] = frame.timestep ? nlohmann::json(*frame.timestep) : nlohmann::json(nullptr);
  out["regions"] = nlohmann::json::array();
  for (const auto& r : frame.regions) {
    nlohmann::json region;
    region["name"] = r.name;
    region["particles"] = r.counts.total();
    region["species0"] = r.counts.species0;
    region["species1"] = r.counts.species1;
    if (r.nearest_neighbour) {
      region["nearest_neighbour"] = {{"k", r.nearest_neighbour->k_used},
                                     {"index", r.nearest_neighbour->index},
                                     {"normalised", r.nearest_neighbour->normalised}};
    }
    if (!r.lacey.empty()) {
      region["lacey"] = nlohmann::json::array();
      for (const auto& l : r.lacey) {
        region["lacey"].push_back({{"grid", l.grid},
                                   {"index", l.index},
                                   {"p", l.p},
                                   {"variance", l.variance},
                                   {"segregated_variance", l.segregated_variance},
                                   {"random_variance", l.random_variance},
                                   {"mean_particles_per_cell", l.mean_particles_per_cell},
                                   {"cells_total", l.cells_total},
                                   {"cells_used", l.cells_used},
                                   {"cells_excluded", l.cells_excluded},
                                   {"cells_empty", l.cells_empty},
                                   {"particles_excluded", l.particles_excluded},
                                   {"particles_outside", l.particles_outside}});
      }
    }
    out["regions"].push_back(std::move(region));
  }
  return out;
}

void print_table(const std::string& file, const std::vector<FrameResult>& frames) {
  std::cout << fmt::format("{}\n", file);
  std::cout << fmt::format("{:>10}  {:<14} {:>9}  {:<26} {:>8}  {}\n", "timestep", "region",
                           "particles", "index", "value", "detail");
  for (const auto& frame : frames) {
    const std::string step = frame.timestep ? std::to_string(*frame.timestep) : "-";
    for (const auto& r : frame.regions) {
      const auto row = [&](const std::string& index, double value, const std::string& detail) {
        std::cout << fmt::format("{:>10}  {:<14} {:>9}  {:<26} {:>8.4f}  {}\n", step, r.name,
                                 r.counts.total(), index, value, detail);
      };
      if (r.nearest_neighbour) {
        const auto& nn = *r.nearest_neighbour;
        const std::string composition =
            fmt::format("species 0/1: {}/{}", r.counts.species0, r.counts.species1);
        row(fmt::format("nn (k={})", nn.k_used), nn.index, composition);
        row(fmt::format("nn normalised (k={})", nn.k_used), nn.normalised, "1 = random mixture");
      }
      for (const auto& l : r.lacey) {
        std::string detail = fmt::format("{}/{} cells used, {:.1f} per cell", l.cells_used,
                                         l.cells_total, l.mean_particles_per_cell);
        if (l.cells_excluded > 0) {
          detail += fmt::format("; {} cells ({} particles) below the minimum", l.cells_excluded,
                                l.particles_excluded);
        }
        if (l.particles_outside > 0) detail += fmt::format("; {} outside", l.particles_outside);
        row("lacey " + l.grid, l.index, detail);
      }
    }
  }
}

// One row per index: timestep, region, particles, index, value, detail.
void print_csv(const std::vector<FrameResult>& frames) {
  const auto quoted = [](const std::string& text) {
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string out = "\"";
    for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
  };
  std::cout << "timestep,region,particles,index,value,detail\n";
  for (const auto& frame : frames) {
    const std::string step = frame.timestep ? std::to_string(*frame.timestep) : "";
    for (const auto& r : frame.regions) {
      const auto row = [&](const std::string& index, double value, const std::string& detail) {
        std::cout << fmt::format("{},{},{},{},{:.17g},{}\n", step, quoted(r.name), r.counts.total(),
                                 quoted(index), value, quoted(detail));
      };
      if (r.nearest_neighbour) {
        row("nn", r.nearest_neighbour->index, fmt::format("k={}", r.nearest_neighbour->k_used));
        row("nn_normalised", r.nearest_neighbour->normalised, "1 = random mixture");
      }
      for (const auto& l : r.lacey) {
        row("lacey " + l.grid, l.index,
            fmt::format("{}/{} cells used", l.cells_used, l.cells_total));
      }
    }
  }
}

void run_index(const IndexOptions& options) {
  const Measurement measurement = plan_measurement(options);
  const mixing::SpeciesMap species =
      options.species.empty() ? mixing::SpeciesMap() : mixing::SpeciesMap::parse(options.species);
  const auto frames = mixing::read_particle_file(
      options.file, mixing::parse_particle_file_format(options.format), species);
  std::vector<FrameResult> results;
  results.reserve(frames.size());
  for (const auto& frame : frames) {
    results.push_back(measure_frame(options.file, frame, measurement));
  }
  for (const auto& frame : results) {
    for (const auto& r : frame.regions) {
      if (r.lacey_skipped.empty()) continue;
      std::cerr << fmt::format(
          "drumix: warning: {}{}region '{}': no Lacey index: {} (give --grid to choose one)\n",
          options.file,
          frame.timestep ? fmt::format(", timestep {}, ", *frame.timestep) : std::string(", "),
          r.name, r.lacey_skipped);
    }
  }
  if (options.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : results) out.push_back(to_json(options.file, r));
    std::cout << out.dump(2) << "\n";
  } else if (options.csv) {
    print_csv(results);
  } else {
    print_table(options.file, results);
  }
}

}  // namespace

void add_index_command(CLI::App& app) {
  auto options = std::make_shared<IndexOptions>();
  CLI::App* cmd = app.add_subcommand(
      "index", "Mixing indices of a particle file (CSV or LIGGGHTS/LAMMPS dump), per timestep");
  cmd->add_option("FILE", options->file, "Particle file")->required();
  cmd->add_option("--format", options->format, "csv, liggghts or auto (default: auto)");
  cmd->add_option("--method", options->method, "nn, lacey or all (default: all)");
  cmd->add_option("--k", options->k, "Neighbours per particle for the nn index (default: 12)");
  cmd->add_option("--k-rule", options->k_rule,
                  "fixed, or count-ratio: k times the bed's count ratio of the species");
  cmd->add_option("--grid", options->grids,
                  "Cartesian Lacey grid NX,NY,NZ over the bounding box; repeatable (default: "
                  "N,N,N from the bead count, 2 to 10, about 3 x --min-per-cell beads a cell; "
                  "a bed it cannot measure gets nn only, with a warning)");
  cmd->add_option("--cyl-grid", options->cylindrical_grids,
                  "Cylindrical Lacey grid NR,NTHETA,NZ about --axis; repeatable");
  cmd->add_option("--axis", options->axis,
                  "Drum axis OX,OY,OZ,DX,DY,DZ for cylindrical grids and regions "
                  "(default: 0,0,0,0,1,0)");
  cmd->add_option("--radial-spacing", options->radial_spacing,
                  "Rings of cylindrical grids: width (equal width) or area (equal area)");
  cmd->add_option("--region", options->regions,
                  "[NAME=]shell:RMIN,RMAX | wall:DEPTH | slab:S0,S1 | middle:FRACTION | "
                  "box:X0,Y0,Z0,X1,Y1,Z1; repeatable, each measured besides the whole bed");
  cmd->add_option("--min-per-cell", options->min_per_cell,
                  "Lacey cells with fewer particles are left out (default: 10)");
  cmd->add_option("--basis", options->basis, "Lacey concentration by volume (default) or count");
  cmd->add_option("--species", options->species,
                  "Type-to-species map, e.g. 1=0,2=1,3=1 (default: lowest type 0, next 1)");
  cmd->add_flag("--json", options->json, "JSON output: an array, one object per timestep");
  cmd->add_flag("--csv", options->csv,
                "CSV output: timestep,region,particles,index,value,detail, a row per index");
  cmd->callback([options] { run_index(*options); });
}

}  // namespace cli
