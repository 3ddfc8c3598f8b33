#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "report/replicate_stats.h"
#include "store/results_database.h"

namespace report {

// One job of the study as the report's tables show it, by the study's report index and region.
struct CaseRow {
  std::string job;
  std::string label;
  std::map<std::string, std::string> factors;  // path -> value as text
  double mean = 0.0;  // over the rotation (with report.average_every, at its multiples)
  double final_value = 0.0;
  double max = 0.0;
  std::optional<double> t90;
  bool measured = false;
  // Done, but the database holds fewer sample times than the job's spec asks for (samples lost
  // after the run), or not done yet: shown, flagged, and left out of the factor effects until
  // `drumix run` finishes it. Empty for a whole series.
  std::string incomplete;
};

// The runs (replicates) of a case that count: measured, with a whole series.
using Runs = std::vector<const CaseRow*>;

// A design block's cases in design order, each with its runs that count.
struct BlockCases {
  std::vector<std::string> order;
  std::map<std::string, Runs> runs;
};

// Cases of a block equal in its other factors (those with two levels or more): `with` spells
// those levels ("bed.dispersity=mono"), `others` holds them, `cases` in case order.
struct FactorGroup {
  std::string with;
  std::vector<std::pair<std::string, std::string>> others;  // factor, level text
  std::vector<std::string> cases;
};

// The runs' mean index over the rotation with its 95 % interval; the same of another statistic.
Estimate mean_estimate(const Runs& runs);
Estimate statistic_estimate(const Runs& runs, double CaseRow::*statistic);

// What the report of one study shows, read from the store once: the study's report settings
// (report.index, .region, .average_every, reference_levels), its factors, its cases with their
// summaries and states, its blocks and published findings; and each job's series, read for the
// whole study on first use, once per index.
class StudyResults {
 public:
  StudyResults(const store::ResultsDatabase& database, const store::StudyRecord& study);
  // Its cases are looked up by pointer (by_job_, Runs): not copied.
  StudyResults(const StudyResults&) = delete;
  StudyResults& operator=(const StudyResults&) = delete;

  const std::string& name() const { return study_.name; }
  const std::string& index() const { return index_; }
  const std::string& region() const { return region_; }
  // The reference level of each factor the study names one for (reference_levels).
  const std::map<std::string, std::string>& references() const { return references_; }
  const std::vector<std::string>& factors() const { return factors_; }
  const std::vector<CaseRow>& cases() const { return cases_; }
  const std::vector<store::BlockRecord>& blocks() const { return blocks_; }
  const std::optional<store::PublishedRecord>& published() const { return published_; }
  // Every series of every job, by the job's place in the study, index and region.
  std::vector<store::IndexSummaryRow> index_summaries() const {
    return database_.index_summaries(study_.name);
  }

  // How the mean index over the rotation is taken, for titles: empty, or ", the index averaged
  // every 5 s".
  std::string averaging() const;
  // Each job's mean `index` (the report's region) over the rotation: the mean over every sample,
  // or with report.average_every the mean at its multiples (report/averaging_window.h).
  const std::map<std::string, double>& means_of(const std::string& index) const;
  // A job's report index (its region) over rotation time; empty without samples.
  const store::IndexSeries& series_of(const std::string& job) const;

  // The block's cases in design order, each with its runs that count.
  BlockCases block_cases(const store::BlockRecord& block) const;
  // The level of `factor` at case `label` of the block, as text (empty when it has none).
  std::string level_of(const store::BlockRecord& block, const std::string& label,
                       const std::string& factor) const;
  // The block's cases grouped by their levels of the block's other factors, for `factor`.
  std::vector<FactorGroup> factor_groups(const store::BlockRecord& block,
                                         const std::vector<std::string>& order,
                                         const std::string& factor) const;

 private:
  void read_options();
  void read_cases();
  // Each job's `index` series in the report's region.
  const std::map<std::string, store::IndexSeries>& series_by_job(const std::string& index) const;

  const store::ResultsDatabase& database_;
  store::StudyRecord study_;
  std::string index_ = "nn";
  std::string region_ = "all";
  std::optional<double> average_every_;  // [s] (report.average_every)
  std::map<std::string, std::string> references_;
  std::vector<std::string> factors_;
  std::vector<CaseRow> cases_;
  std::map<std::string, const CaseRow*> by_job_;
  std::vector<store::BlockRecord> blocks_;
  std::optional<store::PublishedRecord> published_;
  mutable std::map<std::string, std::map<std::string, double>> means_;  // index -> job -> mean
  // index -> job -> series
  mutable std::map<std::string, std::map<std::string, store::IndexSeries>> series_;
};

}  // namespace report
