#pragma once

#include <string>
#include <vector>

#include "store/results_database.h"

namespace report {

// Writes the report of every study in the database into `out` (default results/<study>/report):
//   cases.{md,csv,json}    per case: mean index over the rotation, final, maximum, time to 90 %
//                          of the final value (the study's report index and region, default
//                          nn over the whole bed), plus every index in cases_all_indices.csv
//   factors.{md,csv,json}  per factor and level: jobs, mean index, and the % change against the
//                          reference level, averaged over groups of jobs that differ in this
//                          factor only (so that other factors do not leak into the effect); for
//                          contact.rolling_friction also the spread (max - min) / mean
//   block_<N>_cases.{md,csv,json}    per case of design block N (1-based): the runs measured
//                          (replicates), the mean index over the rotation, final index and t90 as
//                          mean over replicates ± 95 % interval (Student t; "one run" without)
//   block_<N>_factors.{md,csv,json}  per factor of the block, each level against the reference
//                          level (reference_levels, else the block's first) among cases equal in
//                          the block's other factors: % change ± 95 % interval (delta method,
//                          Welch's degrees of freedom) and whether it stands out of the
//                          run-to-run noise; for contact.rolling_friction the spread of the means
//                          with its 95 % interval (parametric bootstrap, report/spread_interval.h)
//   comparison.{md,csv,json}  each published finding of the study file (the database's
//                          published_findings) beside ours (report/published_comparison.h); says
//                          so when there are none
//   index_vs_time_<factor>.{png,svg}, mean_vs_<factor>.{png,svg}   the study's figures, every
//                          job pooled
//   block_<N>_index_vs_time.{png,svg}   per case of block N its index over time: the mean of its
//                          replicates, their range (min to max) shaded (report/block_figures.h)
//   block_<N>_mean_vs_<factor>.{png,svg}   per factor of block N with two levels or more: each
//                          case's mean (as block_<N>_cases) against its level with 95 % error
//                          bars, a series per group of cases equal in the block's other factors
// With report.average_every the mean index over the rotation is the mean at its multiples
// (report/averaging_window.h), in every table but cases_all_indices.csv.
// `format` "md", "csv" or "json" writes tables in that format only; empty writes all three.
// Returns the files written. The study's results are read from the database once
// (report/study_results.h); the tables, figures and comparison are written from them
// (report/study_tables.h, study_figures.h, study_comparison.h).
std::vector<std::string> write_study_report(const store::ResultsDatabase& database,
                                            const std::string& out, const std::string& format);

}  // namespace report
