#include "report/study_report.h"

#include <filesystem>

#include "core/error.h"
#include "report/study_comparison.h"
#include "report/study_figures.h"
#include "report/study_results.h"
#include "report/study_tables.h"

namespace report {

namespace fs = std::filesystem;

namespace {

// Every analysis is a design block's own (block_<N>_*): tables and figures over all of a study's
// jobs would pool levels across blocks, and for a study of one block they only repeated
// block_1_* less carefully. Those an earlier drumix wrote are removed.
void remove_pooled_files(const StudyResults& results, const fs::path& out) {
  std::vector<fs::path> stale;
  for (const char* ext : {".md", ".csv", ".json"}) {
    stale.push_back(out / ("factors" + std::string(ext)));
  }
  for (const auto& factor : results.factors()) {
    for (const char* stem : {"index_vs_time_", "mean_vs_"}) {
      for (const char* ext : {".png", ".svg"}) {
        stale.push_back(out / (stem + figure_name_of(factor) + ext));
      }
    }
  }
  std::error_code ignored;
  for (const auto& path : stale) fs::remove(path, ignored);
}

std::vector<std::string> write_report(const StudyResults& results, const fs::path& out,
                                      const std::string& format) {
  fs::create_directories(out);
  std::vector<std::string> files;
  write_case_table(results, out, format, files);
  write_all_indices(results, out, files);
  remove_pooled_files(results, out);
  // Per design block: its cases over their replicates and each factor's effect within the block
  // against the reference level, with 95 % intervals (report/replicate_stats.h); then its
  // figures.
  for (std::size_t b = 0; b < results.blocks().size(); ++b) {
    const BlockCases cases = results.block_cases(results.blocks()[b]);
    write_block_tables(results, b, cases, out, format, files);
    write_block_figures(results, b, cases, out / ("block_" + std::to_string(b + 1)), files);
  }
  write_comparison(results, out, format, files);
  return files;
}

}  // namespace

std::vector<std::string> write_study_report(const store::ResultsDatabase& database,
                                            const std::string& out, const std::string& format) {
  std::vector<std::string> files;
  const auto studies = database.studies();
  if (studies.empty()) throw drumix::Error(database.path(), "the database holds no study");
  for (const auto& study : studies) {
    // The study's name becomes a folder: a database written before names were checked may hold
    // one that would put the report outside results/.
    if ((out.empty() || studies.size() > 1) &&
        (study.name.empty() || study.name == "." || study.name == ".." ||
         study.name.find('/') != std::string::npos)) {
      throw drumix::Error(database.path(), "study name '" + study.name +
                                               "' is not a folder name: give --out for its report");
    }
    const fs::path folder = !out.empty()
                                ? (studies.size() == 1 ? fs::path(out) : fs::path(out) / study.name)
                                : fs::path("results") / study.name / "report";
    const StudyResults results(database, study);
    const auto written = write_report(results, folder, format);
    files.insert(files.end(), written.begin(), written.end());
  }
  return files;
}

}  // namespace report
