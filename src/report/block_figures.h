#pragma once

#include <string>
#include <utility>
#include <vector>

#include "plot/gnuplot.h"
#include "report/replicate_stats.h"
#include "store/results_database.h"

namespace report {

// The curves and points of a design block's figures (block_<N>_index_vs_time and
// block_<N>_mean_vs_<factor>), from the runs of its cases; the report gives them titles, axes
// and files.

// One run's index over rotation time, (t, value) in time order.
using TimeSeries = std::vector<std::pair<double, double>>;

// A case's index over rotation time over its replicates: at each sample time the mean over the
// runs that have that time (replicates share their times; a run short of samples leaves the
// others' mean), and with two runs or more a band from their minimum to their maximum there (no
// band with one run). Runs without samples do not count.
plot::Series replicate_curve(const std::string& label, const std::vector<TimeSeries>& runs);

// A level as a figure shows it: its text, unless that is a JSON object (a drum given inline): its
// "name", else "like <drum>" for one `like` a named drum, else `fallback`. Never JSON text.
std::string level_name(const std::string& text, const std::string& fallback);

// `label` with each level text of `names` (text, name) in it spelled by its name: a case's default
// label spells its levels, a drum given inline as JSON.
// `text` with every JSON object in it that level_name() can name ("name", "like <drum>")
// replaced by that name, the rest kept: for the Markdown tables, where a drum defined inline
// would otherwise fill the column with JSON (`drum={"like":"A","scale":0.5}` reads `drum=like A`).
std::string with_named_objects(const std::string& text);

std::string with_level_names(std::string label,
                             const std::vector<std::pair<std::string, std::string>>& names);

// One case of a mean-vs-level figure: its level (as the block spells it) and its mean over its
// replicates.
struct LevelPoint {
  std::string level;
  Estimate mean;
};

// One series: cases equal in the block's other factors, labelled by those factors' levels.
struct LevelGroup {
  std::string label;
  std::vector<LevelPoint> points;
};

// The mean against the levels of `factor`, one series per group, each mean with its 95 %
// interval as error bars (none with one run; a case not measured is left out). Numeric levels
// stand on a numeric axis, joined in level order; other levels are categories 1, 2, ... in the
// block's order, labelled ticks `names` (one per level of `factor`). With several groups their
// points at one level are set a little apart, so that their bars do not hide each other: over
// 0.3 of a category, or a tenth of the closest levels' distance. Title and axis labels are the
// caller's.
plot::Figure level_means_figure(const store::BlockFactor& factor,
                                const std::vector<std::string>& names,
                                const std::vector<LevelGroup>& groups);

}  // namespace report
