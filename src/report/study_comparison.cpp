#include "report/study_comparison.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <utility>

#include "report/published_comparison.h"
#include "report/report_table.h"

namespace report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Each level of the finding's factor in its block, over the runs of the cases that hold the
// other factors at the finding's "given" levels: the mean of the finding's index.
std::vector<LevelEstimate> finding_levels(const StudyResults& results,
                                          const store::PublishedFindingRecord& finding) {
  std::vector<LevelEstimate> levels;
  if (finding.block >= results.blocks().size()) return levels;
  const auto& block = results.blocks()[finding.block];
  std::vector<std::pair<std::string, std::string>> given;
  try {
    const json given_levels = json::parse(finding.given_json);
    for (const auto& [factor, level] : given_levels.items()) {
      given.emplace_back(factor, level.is_string() ? level.get<std::string>() : level.dump());
    }
  } catch (const json::exception&) {
    // given_json is drumix's own (sched/study_database.cpp); were it unreadable, the finding
    // would be read as holding at no particular level, which its row then shows.
  }
  const auto cases = results.block_cases(block);
  const auto value_of = [&](const std::string& label, const std::string& factor) {
    return results.level_of(block, label, factor);
  };
  const auto& means = results.means_of(finding.index_name);
  for (const auto& factor : block.factors) {
    if (factor.factor != finding.factor) continue;
    for (const auto& level : factor.levels) {
      std::vector<double> values;
      for (const auto& label : cases.order) {
        if (value_of(label, finding.factor) != level.text) continue;
        const bool held = std::all_of(given.begin(), given.end(), [&](const auto& g) {
          return value_of(label, g.first) == g.second;
        });
        if (!held) continue;
        for (const auto* run : cases.runs.at(label)) {
          const auto it = means.find(run->job);
          if (it != means.end()) values.push_back(it->second);
        }
      }
      levels.push_back({level.text, estimate(values)});
    }
  }
  return levels;
}

}  // namespace

void write_comparison(const StudyResults& results, const fs::path& out, const std::string& format,
                      std::vector<std::string>& files) {
  const auto& published = results.published();
  std::vector<FindingData> data;
  if (published) {
    for (const auto& finding : published->findings) {
      data.push_back({finding, finding_levels(results, finding)});
    }
  }
  const ComparisonTable comparison =
      compare_with_published(data, published ? published->scope : std::string());
  const Table table{comparison.columns, comparison.rows};
  const std::string title =
      fmt::format("{}: comparison with the published findings", results.name());
  std::string preamble;
  if (!published) {
    preamble =
        "The study file has no \"published\" section: nothing to compare (docs/comparison.md).";
  } else {
    preamble = "Source: " + published->source;
    if (!published->note.empty()) preamble += "\n\nNote: " + published->note;
    preamble += "\n\n" + scope_note(published->scope);
    preamble += fmt::format(
        "\n\nOurs: each level's mean {} ({}) over the rotation{}, over its runs (replicates) "
        "in the finding's block, among the cases at the finding's \"with\" levels; a % change "
        "± the half width of its 95 % interval (delta method, Welch's degrees of freedom, as "
        "block_N_factors); a spread with its 95 % interval [low, high] by a parametric "
        "bootstrap (docs/replicates.md). Verdict: a published case is one run, so with scope "
        "\"numbers\" their % change is set against the 95 % prediction interval of one run of "
        "each of our cases (each case's variance s² (1 + 1/n)): \"consistent\" when it lies "
        "inside, else \"differs by\" their value less ours. Sign: whether the two changes "
        "have the same sign, nothing more. Ranking: a block's changes of one factor ordered "
        "largest first, ours beside theirs, with Spearman's rank correlation.",
        results.index(), results.region(), results.averaging());
  }
  if (format.empty() || format == "md") {
    write_table(table, out / "comparison", title, "md", files, preamble);
  }
  if (format.empty() || format == "csv") write_file(out / "comparison.csv", table.csv(), files);
  if (format.empty() || format == "json") {
    json document = json::object();
    document["study"] = results.name();
    document["source"] = published ? json(published->source) : json(nullptr);
    document["note"] = published ? json(published->note) : json(nullptr);
    document["scope"] = published ? json(published->scope) : json(nullptr);
    document["scope_note"] = published ? json(scope_note(published->scope)) : json(nullptr);
    document["findings"] = table.to_json();
    write_file(out / "comparison.json", document.dump(2) + "\n", files);
  }
}

}  // namespace report
