#pragma once

#include <string>
#include <vector>

#include "report/replicate_stats.h"
#include "store/results_database.h"

namespace report {

// A published finding beside the study's own measurement of it (comparison.md): one row per
// finding, docs/comparison.md describes the columns.

// One level of the finding's factor: its text (as block_factors spells it) and the block's mean
// index over its runs among the cases the finding holds at (n = 0: not run yet).
struct LevelEstimate {
  std::string level;
  Estimate estimate;
};

struct FindingData {
  store::PublishedFindingRecord finding;
  std::vector<LevelEstimate> levels;  // every level of the factor in the block, in block order
};

struct ComparisonTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

// The rows: theirs, ours with its 95 % interval, the verdict (with scope "numbers", a published
// % change, which is one run, against the 95 % prediction interval of one run of ours:
// "consistent" or "differs by X points"; a scaled study's numbers are not compared) (a % change by
// the delta method with Welch's degrees of freedom as block_N_factors; an optimum with whether it
// stands out of the runner-up; a spread by the parametric bootstrap of report/spread_interval.h),
// whether the sign and the ranking agree, and whether their number lies inside our interval.
// Percent changes of one block, factor, index and "given" that share their level (60 rpm against
// each other speed) or else their reference are ranked together: the order of the other levels by
// the published change against ours, with Spearman's rank correlation.
ComparisonTable compare_with_published(const std::vector<FindingData>& findings,
                                       const std::string& scope);

// Spearman's rank correlation of two equally long lists (ties share their mean rank); NaN when
// either list is constant or shorter than 2.
double spearman(const std::vector<double>& a, const std::vector<double>& b);

// What the comparison's scope ("numbers" or "signs_and_rankings") means for its reader.
std::string scope_note(const std::string& scope);

}  // namespace report
