#include "report/study_figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <utility>

#include "plot/gnuplot.h"
#include "report/block_figures.h"

namespace report {

namespace fs = std::filesystem;

namespace {

using LevelNames = std::vector<std::pair<std::string, std::string>>;  // level text, name

void write_figure(const plot::Figure& figure, const fs::path& stem,
                  std::vector<std::string>& files) {
  for (const auto format : {plot::Format::kPng, plot::Format::kSvg}) {
    const fs::path file = stem.string() + (format == plot::Format::kPng ? ".png" : ".svg");
    plot::write_plot(figure, file, format);
    files.push_back(file.string());
  }
}

// How the block's figures name each level of `factor` (in the block's order), never as JSON:
// level_name(), else the label of the one case at that level, else "level k".
std::vector<std::string> level_names(const StudyResults& results, const store::BlockRecord& block,
                                     const store::BlockFactor& factor,
                                     const std::vector<std::string>& order) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < factor.levels.size(); ++k) {
    std::vector<std::string> holders;
    for (const auto& label : order) {
      if (results.level_of(block, label, factor.factor) == factor.levels[k].text) {
        holders.push_back(label);
      }
    }
    const bool by_case = holders.size() == 1 && holders[0].find('{') == std::string::npos;
    names.push_back(
        level_name(factor.levels[k].text, by_case ? holders[0] : fmt::format("level {}", k + 1)));
  }
  return names;
}

// Every level of the block's factors with its figure name (level_names()).
LevelNames block_level_names(const StudyResults& results, const store::BlockRecord& block,
                             const std::vector<std::string>& order) {
  LevelNames names;
  for (const auto& factor : block.factors) {
    const auto spelled = level_names(results, block, factor, order);
    for (std::size_t k = 0; k < spelled.size(); ++k) {
      names.emplace_back(factor.levels[k].text, spelled[k]);
    }
  }
  return names;
}

// A case's legend entry: its label, and the levels of the block's varying factors that the
// label does not already name ("case 4 (C)"), so that nobody has to look the case up.
std::string legend_of(const StudyResults& results, const store::BlockRecord& block,
                      const std::string& label, const LevelNames& names) {
  const std::string named = with_level_names(label, names);
  std::string levels;
  for (const auto& factor : block.factors) {
    if (factor.levels.size() < 2) continue;
    const std::string level =
        with_level_names(results.level_of(block, label, factor.factor), names);
    // "like C" is named by a label that says C.
    const std::string bare = level.rfind("like ", 0) == 0 ? level.substr(5) : level;
    if (level.empty() || named.find(bare) != std::string::npos) continue;
    levels += (levels.empty() ? "" : ", ") + level;
  }
  return levels.empty() ? named : named + " (" + levels + ")";
}

// "nn index (all) [-]": the index, its region and its unit (indices are dimensionless, the
// repose angle in degrees).
std::string index_label(const StudyResults& results) {
  const bool degrees = results.index().find("angle") != std::string::npos;
  return fmt::format("{} index ({}) [{}]", results.index(), results.region(),
                     degrees ? "deg" : "-");
}

// A factor's axis with its unit where the factor has one.
std::string factor_axis(const std::string& factor) {
  static const std::map<std::string, std::string> kUnits = {
      {"rotation.rpm", "rpm"},    {"rotation.duration", "s"}, {"contact.rolling_friction", "-"},
      {"bed.fill_fraction", "-"}, {"contact.friction", "-"},  {"protocol.fill_time", "s"}};
  const auto it = kUnits.find(factor);
  return it == kUnits.end() ? factor : factor + " [" + it->second + "]";
}

}  // namespace

std::string figure_name_of(const std::string& factor) {
  std::string safe = factor;
  std::replace(safe.begin(), safe.end(), '.', '_');
  return safe;
}

void write_block_figures(const StudyResults& results, std::size_t b, const BlockCases& cases,
                         const fs::path& stem, std::vector<std::string>& files) {
  const store::BlockRecord& block = results.blocks()[b];
  const std::string name = fmt::format("{}, block {} \"{}\"", results.name(), b + 1, block.label);
  const auto names = block_level_names(results, block, cases.order);
  plot::Figure curves;
  curves.xlabel = "rotation time [s]";
  curves.ylabel = index_label(results);
  bool banded = false;
  bool measured = false;
  for (const auto& label : cases.order) {
    std::vector<TimeSeries> runs;
    for (const auto* run : cases.runs.at(label)) runs.push_back(results.series_of(run->job));
    curves.series.push_back(replicate_curve(legend_of(results, block, label, names), runs));
    banded = banded || curves.series.back().bounds == plot::Bounds::kBand;
    measured = measured || !curves.series.back().xs.empty();
  }
  curves.title = name + (banded     ? "\nmean of each case's replicates, band: their min to max"
                         : measured ? "\none run per case"
                                    : "\nno case measured yet");
  write_figure(curves, stem.string() + "_index_vs_time", files);

  for (const auto& factor : block.factors) {
    if (factor.levels.size() < 2) continue;
    std::vector<LevelGroup> groups;
    for (const auto& group : results.factor_groups(block, cases.order, factor.factor)) {
      LevelGroup level_group;
      for (const auto& [other, level] : group.others) {
        level_group.label += (level_group.label.empty() ? "" : ", ") + other + "=" + level;
      }
      level_group.label = level_group.label.empty() ? "mean of the replicates"
                                                    : with_level_names(level_group.label, names);
      for (const auto& label : group.cases) {
        level_group.points.push_back(
            {results.level_of(block, label, factor.factor), mean_estimate(cases.runs.at(label))});
      }
      groups.push_back(std::move(level_group));
    }
    plot::Figure means =
        level_means_figure(factor, level_names(results, block, factor, cases.order), groups);
    bool one_run = false;
    for (const auto& group : groups) {
      for (const auto& point : group.points) one_run = one_run || point.mean.n == 1;
    }
    // Lines of 60 characters at most.
    means.title = fmt::format("{}\nmean {} over the rotation{}\n{}", name, results.index(),
                              results.averaging(),
                              one_run ? "bars: 95 % interval of the mean (Student t); none for "
                                        "a case of one run"
                                      : "bars: 95 % interval of the mean (Student t)");
    means.xlabel = factor_axis(factor.factor);
    means.ylabel = "mean " + index_label(results) + " over the rotation";
    write_figure(means, stem.string() + "_mean_vs_" + figure_name_of(factor.factor), files);
  }
}

}  // namespace report
