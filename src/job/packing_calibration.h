#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "job/fill_measure.h"
#include "study/json_document.h"
#include "study/packing_table.h"

namespace job {

// One poured (or lattice) fill of a calibration, settled as a job settles it.
struct CalibrationRun {
  std::uint64_t seed = 0;
  std::array<std::size_t, 2> counts{0, 0};
  FillMeasurement fill;
  double cpu_seconds = 0.0;
};

struct CalibrationResult {
  study::PackingEntry entry;  // the table's new entry: means over the runs
  std::vector<CalibrationRun> runs;
  std::string drum;  // what was filled, in words
};

// Measures the bulk packing of the bed of a drum job (`document.root`, kind "drum") as drumix
// builds it: the job's drum without its internals (shaft, paddles, STL files), the job's bed,
// contact and protocol, filled and settled `seeds` times (seeds seed, seed + 1, ...), each bed
// measured by measure_fill at the start of rotation, which is not run. The fill fraction that
// gives the counts uses bed.packing_fraction when the job gives one, else the calibrated value
// when there is one, else 0.6: the packing barely depends on the fill, so one pass suffices (the
// result says which fill each run got). `progress` hears of each run as it ends. Throws
// drumix::Error for a bad job, a fill that fails, or a bed too small to measure.
CalibrationResult calibrate_packing(
    const study::JsonDocument& document, int seeds,
    const std::function<void(const CalibrationRun&)>& progress = {});

}  // namespace job
