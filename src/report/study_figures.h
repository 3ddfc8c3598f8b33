#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "report/study_results.h"

namespace report {

// The figures of design block `b` (from 0; N = b + 1), whose cases are `cases`, as .png and .svg
// beside `stem` ("<out>/block_N"): block_<N>_index_vs_time, each case's index over rotation time,
// the mean of its replicates with their range (min to max) as a band (report/block_figures.h);
// block_<N>_mean_vs_<factor>, for each factor of two levels or more, each case's mean index over
// the rotation (as in block_<N>_cases) with its 95 % interval, one series per group of cases
// equal in the block's other factors (as in block_<N>_factors). Adds the files to `files`.
void write_block_figures(const StudyResults& results, std::size_t b, const BlockCases& cases,
                         const std::filesystem::path& stem, std::vector<std::string>& files);

// A factor as a file name takes it: "rotation.rpm" -> "rotation_rpm".
std::string figure_name_of(const std::string& factor);

}  // namespace report
