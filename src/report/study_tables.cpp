#include "report/study_tables.h"

#include <fmt/format.h>

#include "core/shortest_decimal.h"
#include "report/report_table.h"
#include "report/spread_interval.h"

namespace report {

namespace fs = std::filesystem;

namespace {

std::string fixed(double v) { return fmt::format("{:.4f}", v); }

// "0.2310 ± 0.0123" (95 % interval), or the mean alone with one run.
std::string with_interval(const Estimate& e, int digits) {
  if (e.n == 0) return "";
  if (!e.half_width) return fmt::format("{:.{}f} (one run)", e.mean, digits);
  return fmt::format("{:.{}f} ± {:.{}f}", e.mean, digits, *e.half_width, digits);
}

// Each factor of the block with two levels or more: every level against the reference level,
// among cases equal in the block's other factors ("with"). The change's interval comes from
// both cases' replicates by the delta method with Welch's degrees of freedom.
Table block_factor_table(const StudyResults& results, const store::BlockRecord& block,
                         const BlockCases& cases) {
  Table t;
  t.columns = {"factor",
               "level",
               "with",
               "runs",
               "mean " + results.index(),
               "reference",
               "change vs reference [%]",
               "verdict",
               "change of the final value [%]",
               "change of the maximum [%]"};
  const auto value_of = [&](const std::string& label, const std::string& factor) {
    return results.level_of(block, label, factor);
  };
  const auto& runs = cases.runs;
  for (const auto& factor : block.factors) {
    if (factor.levels.size() < 2) continue;
    std::string reference = factor.levels.front().text;
    if (results.references().count(factor.factor)) {
      for (const auto& level : factor.levels) {
        if (level.text == results.references().at(factor.factor)) reference = level.text;
      }
    }
    for (const auto& group : results.factor_groups(block, cases.order, factor.factor)) {
      const std::string& others = group.with;
      std::string reference_case;
      for (const auto& label : group.cases) {
        if (value_of(label, factor.factor) == reference) reference_case = label;
      }
      if (reference_case.empty()) continue;
      const Estimate ref = mean_estimate(runs.at(reference_case));
      std::vector<Estimate> level_means;
      for (const auto& label : group.cases) {
        const Estimate level = mean_estimate(runs.at(label));
        if (level.n > 0) level_means.push_back(level);
        const bool is_reference = label == reference_case;
        std::string change;
        std::string verdict;
        std::string final_change;
        std::string max_change;
        const auto change_text = [](const Change& c) {
          return c.half_width ? fmt::format("{:+.1f} ± {:.1f}", c.percent, *c.half_width)
                              : fmt::format("{:+.1f} (no interval)", c.percent);
        };
        if (!is_reference && level.n > 0 && ref.n > 0) {
          const Change c = percent_change(level, ref);
          change = change_text(c);
          verdict = !c.half_width         ? "one run: no interval"
                    : c.distinguishable() ? "distinguishable from run-to-run noise"
                                          : "within run-to-run noise";
          // The same runs read by the other measures a "% improvement" may mean.
          final_change = change_text(
              percent_change(statistic_estimate(runs.at(label), &CaseRow::final_value),
                             statistic_estimate(runs.at(reference_case), &CaseRow::final_value)));
          max_change = change_text(
              percent_change(statistic_estimate(runs.at(label), &CaseRow::max),
                             statistic_estimate(runs.at(reference_case), &CaseRow::max)));
        }
        t.rows.push_back({factor.factor, value_of(label, factor.factor), others,
                          std::to_string(level.n), with_interval(level, 4),
                          is_reference ? "(reference)" : reference, change, verdict, final_change,
                          max_change});
      }
      if (factor.factor == "contact.rolling_friction" && level_means.size() >= 2) {
        const Spread spread = spread_of_means(level_means);
        const bool interval = spread.low && spread.high;
        t.rows.push_back({factor.factor, "spread (max - min) / mean of the level means", others, "",
                          interval ? fmt::format("{:.4f} [{:.4f}, {:.4f}]", spread.value,
                                                 *spread.low, *spread.high)
                                   : fmt::format("{:.4f}", spread.value),
                          "", "",
                          interval ? "95 % interval: parametric bootstrap of the level means"
                                   : "one run: no interval",
                          "", ""});
      }
    }
  }
  return t;
}

}  // namespace

void write_case_table(const StudyResults& results, const fs::path& out, const std::string& format,
                      std::vector<std::string>& files) {
  Table t;
  t.columns = {"case", "job"};
  for (const auto& f : results.factors()) t.columns.push_back(f);
  for (const char* c : {"mean", "final", "max", "t90 [s]", "series"}) t.columns.push_back(c);
  for (const auto& c : results.cases()) {
    std::vector<std::string> row{c.label, c.job};
    for (const auto& f : results.factors()) {
      row.push_back(c.factors.count(f) ? c.factors.at(f) : "");
    }
    if (c.measured) {
      row.push_back(fixed(c.mean));
      row.push_back(fixed(c.final_value));
      row.push_back(fixed(c.max));
      row.push_back(c.t90 ? fmt::format("{:.2f}", *c.t90) : "");
      row.push_back(c.incomplete.empty() ? "whole" : c.incomplete);
    } else {
      row.insert(row.end(), {"not run", "", "", "", ""});
    }
    t.rows.push_back(row);
  }
  write_table(
      t, out / "cases",
      fmt::format("{}: {} ({}) per case", results.name(), results.index(), results.region()),
      format, files);
}

void write_all_indices(const StudyResults& results, const fs::path& out,
                       std::vector<std::string>& files) {
  // The columns and numbers as index_summary spells them: counts in decimal, reals in their
  // shortest round-trip text.
  Table t;
  t.columns = {"label",      "job",         "index_name", "region", "samples",
               "mean_value", "final_value", "max_value",  "t90"};
  for (const auto& row : results.index_summaries()) {
    const auto& s = row.summary;
    t.rows.push_back({row.label, row.job, row.index_name, row.region, std::to_string(s.samples),
                      drumix::shortest_decimal(s.mean), drumix::shortest_decimal(s.final_value),
                      drumix::shortest_decimal(s.max),
                      s.t90 ? drumix::shortest_decimal(*s.t90) : std::string()});
  }
  write_file(out / "cases_all_indices.csv", t.csv(), files);
}

void write_block_tables(const StudyResults& results, std::size_t b, const BlockCases& cases,
                        const fs::path& out, const std::string& format,
                        std::vector<std::string>& files) {
  const store::BlockRecord& block = results.blocks()[b];
  const auto measure = [](const Runs& rows, auto field) {
    std::vector<double> values;
    for (const auto* r : rows) {
      if (const auto v = field(*r)) values.push_back(*v);
    }
    return estimate(values);
  };
  Table table;
  table.columns = {"case"};
  for (const auto& f : block.factors) table.columns.push_back(f.factor);
  for (const char* c : {"runs", "mean index", "final index", "t90 [s]"}) {
    table.columns.push_back(c);
  }
  for (const auto& label : cases.order) {
    const auto& rows = cases.runs.at(label);
    std::vector<std::string> row{label};
    for (const auto& f : block.factors) row.push_back(results.level_of(block, label, f.factor));
    row.push_back(std::to_string(rows.size()));
    row.push_back(with_interval(
        measure(rows, [](const CaseRow& r) { return std::optional<double>(r.mean); }), 4));
    row.push_back(with_interval(
        measure(rows, [](const CaseRow& r) { return std::optional<double>(r.final_value); }), 4));
    row.push_back(with_interval(measure(rows, [](const CaseRow& r) { return r.t90; }), 2));
    table.rows.push_back(row);
  }
  const std::string stem = fmt::format("block_{}", b + 1);
  write_table(table, out / (stem + "_cases"),
              fmt::format("{}, block {} \"{}\": {} ({}) per case, mean over replicates ± 95 % "
                          "interval (Student t){}",
                          results.name(), b + 1, block.label, results.index(), results.region(),
                          results.averaging()),
              format, files);
  write_table(block_factor_table(results, block, cases), out / (stem + "_factors"),
              fmt::format("{}, block {} \"{}\": % change of the mean {} ({}) against the "
                          "reference level, 95 % interval{}",
                          results.name(), b + 1, block.label, results.index(), results.region(),
                          results.averaging()),
              format, files);
}

}  // namespace report
