#include "job/bed_sample.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "job/bed_overlap.h"
#include "job/drum_scene.h"
#include "job/fill_measure.h"
#include "mixing/bed_surface.h"
#include "mixing/lacey.h"
#include "mixing/nearest_neighbour.h"

namespace job {

namespace {

// The entries of `all` (one per bead) of the beads in `selection`.
void subset(const std::vector<int>& all, const mixing::Selection& selection,
            std::vector<int>& out) {
  out.clear();
  for (auto i : selection) out.push_back(all[i]);
}

}  // namespace

mixing::ParticleBed bed_of(const dem::Particles& particles) {
  mixing::ParticleBed bed;
  bed.positions = particles.position;
  bed.species = particles.species;
  bed.radii = particles.radius;
  return bed;
}

BedSampler::BedSampler(const study::DrumJob& job) : job_(job), internals_(drum_internals(job)) {
  const double large = std::max(job.bed.diameters[0], job.bed.diameters[1]);
  const double R = job.drum.radius();
  const double W = job.drum.width;
  const double f = job.sampling.middle_fraction;
  mixing::Axis axis;  // +y through the origin: the drum's
  regions_ = {
      {"near_wall", mixing::RadialShell{R - job.sampling.near_wall_diameters * large, R}, axis},
      {"middle", mixing::AxialSlab{0.5 * W * (1.0 - f), 0.5 * W * (1.0 + f)}, axis}};
}

std::vector<Sample> BedSampler::sample(double rotation_time, const dem::Engine& engine) const {
  const dem::Particles& p = engine.particles();
  const mixing::ParticleBed bed = bed_of(p);
  std::vector<Sample> out;
  const auto add = [&](const std::string& index, const std::string& region, double value) {
    out.push_back({rotation_time, index, region, value});
  };

  std::vector<std::pair<std::string, mixing::Selection>> selections{
      {"all", mixing::select_all(bed)}};
  for (const auto& region : regions_) {
    selections.emplace_back(region.name, mixing::select_region(bed, region));
  }

  // Neighbour counts once for every bead; each region takes its beads' counts.
  mixing::NearestNeighbourOptions nn;
  nn.k = job_.sampling.neighbours;
  nn.rule = job_.bed.dispersity == study::Dispersity::kBi
                ? mixing::NeighbourRule::kScaleWithCountRatio
                : mixing::NeighbourRule::kFixed;
  const int k = mixing::neighbour_count(bed, nn);
  const auto n_diff = mixing::different_species_neighbours(bed, selections[0].second, k);
  std::vector<int> counts;
  for (const auto& [name, selection] : selections) {
    if (selection.empty()) continue;
    subset(n_diff, selection, counts);
    const auto result = mixing::nearest_neighbour_index_from_counts(bed, selection, counts, k);
    add("nn", name, result.index);
    add("nn_normalised", name, result.normalised);
  }

  std::vector<mixing::Grid> grids;
  for (const auto& g : job_.sampling.lacey) {
    if (g.cylindrical) {
      mixing::CylindricalGrid grid;
      grid.cells = g.cells;
      grid.r_max = job_.drum.radius();
      grid.spacing = mixing::RadialSpacing::kEqualArea;
      grids.emplace_back(grid);
    } else {
      grids.emplace_back(mixing::CartesianGrid{g.cells, std::nullopt});
    }
  }
  for (const auto& [name, selection] : selections) {
    for (std::size_t g = 0; g < grids.size(); ++g) {
      try {
        add(job_.sampling.lacey[g].name(), name,
            mixing::lacey_index(bed, selection, grids[g]).index);
      } catch (const drumix::Error&) {
        // No usable cell (a thin region on a fine grid): no value is better than a made-up one.
      }
    }
  }

  const dem::EnergyBudget energy = engine.energy();
  add("kinetic_energy", "all", energy.translational + energy.rotational);

  const double R = job_.drum.radius();
  const double omega = drum_shape(job_).spin.angular_speed(engine.time());
  const mixing::SurfaceFit fit = mixing::fit_free_surface(bed, selections[0].second, R);
  // The conventional measure wherever the bed has a surface at all (not a ring, not a film).
  if (fit.problem != mixing::SurfaceProblem::kNoFreeSurface &&
      fit.problem != mixing::SurfaceProblem::kTooThin) {
    const mixing::ReposeMeasure repose =
        mixing::conventional_repose_angle(bed, selections[0].second);
    if (repose.valid) add("repose_angle", "all", repose.angle_deg);
  }
  if (fit.valid) add("repose_angle_robust", "all", fit.angle_deg);
  std::optional<double> corotation;
  if (omega != 0.0) {
    const double large = std::max(job_.bed.diameters[0], job_.bed.diameters[1]);
    const double depth = job_.sampling.near_wall_diameters * large;
    add("corotation", "near_wall", mixing::corotation_fraction(bed, p.velocity, R, depth, omega));
    corotation = mixing::wall_corotation_fraction(bed, p.velocity, R, depth, omega);
    add("corotation_angular", "near_wall", *corotation);
  }
  const double froude = mixing::froude_number(omega, R);
  add("froude", "all", froude);
  // At rotation time 0 the bed has not yet felt the drum's speed: no regime to speak of, but the
  // fill it got.
  if (rotation_time > 0.0) {
    add("flow_regime", "all", static_cast<double>(mixing::classify_flow(froude, fit, corotation)));
  } else if (const auto fill = measure_fill(job_, p, internals_)) {
    add("fill_fraction", "all", fill->fill_fraction);
    add("fill_solid_fraction", "all", fill->interior_solid_fraction);
    add("fill_surface_height", "all", fill->surface_height);
    add("fill_bulk_packing", "all", fill->bulk_packing);
  }
  if (rotation_time == 0.0) add("fill_max_overlap", "all", largest_overlap(engine));
  return out;
}

}  // namespace job
