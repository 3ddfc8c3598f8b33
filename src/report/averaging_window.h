#pragma once

#include <optional>
#include <utility>
#include <vector>

namespace report {

// The mean index over the rotation as the reference study took it, "the indices calculated every
// 5 seconds" averaged (a study's report.average_every): the mean of the index at rotation times
// 0, T, 2T, ... up to the series' last sample. A multiple the series has no sample at takes the
// last sample before it (a job sampled every 2 s, T = 5 s: the samples at 0, 4, 10, 14, ...), so
// every multiple counts once whatever the sampling; a multiple before the first sample is left
// out. A sample within 1e-9 s (relative) of a multiple is at it, so that 0.1 + 0.2 hits 0.3.
// `series` is (t [s], value) in increasing t; nullopt when it is empty.
std::optional<double> mean_every(const std::vector<std::pair<double, double>>& series,
                                 double every);

}  // namespace report
