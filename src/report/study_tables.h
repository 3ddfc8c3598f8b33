#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "report/study_results.h"

namespace report {

// The study's tables (report/study_report.h lists them). `format` "md", "csv" or "json" writes
// that one alone, empty all three; each adds the files it writes to `files`.

// cases.{md,csv,json}: per case its factors, the mean, final and maximum index and t90, and
// whether its series is whole.
void write_case_table(const StudyResults& results, const std::filesystem::path& out,
                      const std::string& format, std::vector<std::string>& files);

// cases_all_indices.csv: every index of every region of every case, as index_summary has it.
void write_all_indices(const StudyResults& results, const std::filesystem::path& out,
                       std::vector<std::string>& files);

// block_<N>_cases and block_<N>_factors of block `b` (from 0; N = b + 1), whose cases are
// `cases`.
void write_block_tables(const StudyResults& results, std::size_t b, const BlockCases& cases,
                        const std::filesystem::path& out, const std::string& format,
                        std::vector<std::string>& files);

}  // namespace report
