#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "report/study_results.h"

namespace report {

// comparison.{md,csv,json}: the study file's published findings beside ours
// (report/published_comparison.h). Written for every study, saying so when it has none, so that
// no comparison of an earlier report is left standing beside the new tables. `format` "md", "csv"
// or "json" writes that one alone, empty all three; adds the files to `files`.
void write_comparison(const StudyResults& results, const std::filesystem::path& out,
                      const std::string& format, std::vector<std::string>& files);

}  // namespace report
