#include "job/packing_calibration.h"

#include <cmath>
#include <ctime>
#include <optional>

#include <fmt/format.h>

#include "core/error.h"
#include "job/drum_run.h"
#include "study/drum_job.h"

namespace job {

namespace {

using nlohmann::json;

constexpr double kFirstGuessPacking = 0.6;

// Keeps the fill measured at rotation time 0, then asks the run to stop.
class FillProbe : public DrumJobSink {
 public:
  void samples(double rotation_time, const std::vector<Sample>& samples) override {
    if (rotation_time != 0.0) return;
    for (const auto& s : samples) {
      if (s.index == "fill_fraction") fill.fill_fraction = s.value;
      if (s.index == "fill_solid_fraction") fill.interior_solid_fraction = s.value;
      if (s.index == "fill_surface_height") fill.surface_height = s.value;
      if (s.index == "fill_bulk_packing") fill.bulk_packing = s.value;
    }
    measured = fill.bulk_packing > 0.0;
    done = true;
  }
  void snapshot(double, const dem::Engine&) override {}
  bool stop_requested() override { return done; }

  FillMeasurement fill;
  bool measured = false;
  bool done = false;
};

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

CalibrationResult calibrate_packing(const study::JsonDocument& document, int seeds,
                                    const std::function<void(const CalibrationRun&)>& progress) {
  if (seeds < 1) throw drumix::Error(document.path, "calibration needs at least one seed");
  // The job as given, to learn its bed and the packing it would use now.
  json plain = document.root;
  if (!plain.is_object()) throw drumix::Error(document.path, "not a drum job");
  const json& drum = plain.value("drum", json("ordinary"));
  json bare = drum.is_string() ? json{{"like", drum}} : drum;
  bare["paddles"] = json::array();
  bare["shaft_radius"] = 0.0;
  bare.erase("stl");
  plain["drum"] = bare;
  json& bed = plain["bed"];
  if (!bed.is_object()) bed = json::object();
  bed.erase("counts");
  // Only the first guess of the counts needs a packing; one that the job states stays.
  if (!bed.contains("packing_fraction")) {
    double guess = kFirstGuessPacking;
    try {
      guess = study::resolve_drum_job(document, plain).bed.packing_fraction;
    } catch (const drumix::Error&) {
      // No calibration yet for this bed: the first guess.
    }
    bed["packing_fraction"] = guess;
  }
  const study::JsonDocument calibration{document.path, plain};
  study::DrumJob job = study::resolve_drum_job(calibration, calibration.root);

  CalibrationResult result;
  result.drum =
      fmt::format("{:g} x {:g} mm drum without internals, {} + {} beads of {:g} / {:g} mm",
                  1e3 * job.drum.diameter, 1e3 * job.drum.width, job.bed.counts[0],
                  job.bed.counts[1], 1e3 * job.bed.diameters[0], 1e3 * job.bed.diameters[1]);
  const std::uint64_t base_seed = job.seed;
  double sum = 0.0;
  double sum_sq = 0.0;
  double interior = 0.0;
  for (int k = 0; k < seeds; ++k) {
    job.seed = base_seed + static_cast<std::uint64_t>(k);
    FillProbe probe;
    const double start = cpu_seconds();
    try {
      run_drum_job(job, probe);
    } catch (const JobStopped&) {
      // The probe stops the run once the fill is measured.
    }
    if (!probe.measured) {
      throw drumix::Error(document.path, "the settled bed is too small to measure its packing");
    }
    CalibrationRun run{job.seed, job.bed.counts, probe.fill, cpu_seconds() - start};
    result.runs.push_back(run);
    if (progress) progress(run);
    sum += run.fill.bulk_packing;
    sum_sq += run.fill.bulk_packing * run.fill.bulk_packing;
    interior += run.fill.interior_solid_fraction;
  }
  const double n = seeds;
  study::PackingEntry& entry = result.entry;
  const double large = std::max(job.bed.diameters[0], job.bed.diameters[1]);
  const double small = std::min(job.bed.diameters[0], job.bed.diameters[1]);
  entry.key.material = job.bed.material_name;
  entry.key.size_ratio = small / large;
  entry.key.volume_ratio = job.bed.volume_ratio;
  entry.key.fill = job.protocol.fill == study::FillMethod::kLattice ? "lattice" : "poured";
  entry.key.friction_bead_bead = job.contact.friction_bead_bead;
  entry.key.friction_bead_wall = job.contact.friction_bead_wall;
  entry.bead_to_drum = large / job.drum.diameter;
  entry.bulk_packing = sum / n;
  entry.interior_packing = interior / n;
  entry.spread = seeds > 1 ? std::sqrt(std::max(0.0, (sum_sq - sum * sum / n) / (n - 1.0))) : 0.0;
  entry.seeds = seeds;
  return result;
}

}  // namespace job
