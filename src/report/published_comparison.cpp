#include "report/published_comparison.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "report/spread_interval.h"

namespace report {

namespace {

enum Column {
  kFinding,
  kBlock,
  kFactor,
  kWith,
  kKind,
  kLevel,
  kReference,
  kTheirs,
  kOurs,
  kVerdict,
  kSign,
  kRanking,
  kInside,
  kWhere,
  kQuote,
  kColumns
};

const LevelEstimate* level_of(const FindingData& data, const std::optional<std::string>& level) {
  if (!level) return nullptr;
  for (const auto& l : data.levels) {
    if (l.level == *level) return &l;
  }
  return nullptr;
}

// "bed.dispersity=mono, drum=C" from the finding's given_json.
std::string given_text(const std::string& given_json) {
  std::string out;
  try {
    const auto given = nlohmann::ordered_json::parse(given_json);
    for (const auto& [factor, level] : given.items()) {
      out += (out.empty() ? "" : ", ") + factor + "=" +
             (level.is_string() ? level.get<std::string>() : level.dump());
    }
  } catch (const nlohmann::json::exception&) {
    return given_json;
  }
  return out;
}

int sign(double v) { return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0); }

std::vector<const LevelEstimate*> measured(const FindingData& data) {
  std::vector<const LevelEstimate*> out;
  for (const auto& l : data.levels) {
    if (l.estimate.n > 0) out.push_back(&l);
  }
  return out;
}

std::string levels_run(std::size_t run, std::size_t all) {
  return run < all ? fmt::format(" ({} of {} levels run)", run, all) : "";
}

// The headline verdict on a published % change. A published case is one run, so with scope
// "numbers" their value is set against the 95 % prediction interval of one run of each of our
// cases; a scaled study's numbers are not the source's, and only its sign and ranking are read.
std::string change_verdict(const Change& one_run, double theirs, bool numbers) {
  if (!numbers) return "numbers not comparable (scaled study): read sign and ranking";
  const std::string ours = one_run.half_width ? fmt::format("ours {:+.2f} ± {:.2f} % for one run",
                                                            one_run.percent, *one_run.half_width)
                                              : fmt::format("ours {:+.2f} %", one_run.percent);
  if (!one_run.half_width) return fmt::format("no interval (one run each): {}", ours);
  const double difference = theirs - one_run.percent;
  if (std::abs(difference) <= *one_run.half_width) return fmt::format("consistent ({})", ours);
  return fmt::format("differs by {:+.2f} points ({})", difference, ours);
}

void percent_change_row(const FindingData& data, bool numbers, std::vector<std::string>& row,
                        std::optional<double>& ours) {
  const auto& f = data.finding;
  const double theirs = f.value.value_or(0.0);
  row[kTheirs] = fmt::format("{:+.2f} %", theirs);
  const LevelEstimate* level = level_of(data, f.level);
  const LevelEstimate* reference = level_of(data, f.reference);
  if (!level || !reference || level->estimate.n == 0 || reference->estimate.n == 0) {
    row[kOurs] = "not run";
    row[kVerdict] = "not run";
    return;
  }
  const Change c = percent_change(level->estimate, reference->estimate);
  ours = c.percent;
  row[kOurs] = c.half_width ? fmt::format("{:+.2f} ± {:.2f} %", c.percent, *c.half_width)
                            : fmt::format("{:+.2f} % (one run: no interval)", c.percent);
  row[kVerdict] =
      change_verdict(single_run_change(level->estimate, reference->estimate), theirs, numbers);
  row[kSign] = sign(c.percent) == sign(theirs) ? "same sign" : "opposite sign";
  if (c.half_width && !c.distinguishable()) row[kSign] += " (ours within run-to-run noise)";
  if (!c.half_width) {
    row[kInside] = "no interval";
  } else {
    row[kInside] = std::abs(theirs - c.percent) <= *c.half_width ? "inside" : "outside";
  }
}

void optimum_row(const FindingData& data, std::vector<std::string>& row) {
  const auto& f = data.finding;
  row[kTheirs] = f.level.value_or("");
  row[kInside] = "n/a";
  auto run = measured(data);
  if (run.empty()) {
    row[kOurs] = "not run";
    row[kVerdict] = "not run";
    return;
  }
  std::stable_sort(run.begin(), run.end(), [](const LevelEstimate* a, const LevelEstimate* b) {
    return a->estimate.mean > b->estimate.mean;
  });
  const LevelEstimate& best = *run.front();
  row[kOurs] = fmt::format("{} (mean {:.4f})", best.level, best.estimate.mean);
  if (run.size() >= 2) {
    const LevelEstimate& second = *run[1];
    const Change c = percent_change(best.estimate, second.estimate);
    row[kOurs] += fmt::format(
        "; runner-up {}: {}", second.level,
        !c.half_width ? fmt::format("{:+.2f} %, one run: no interval", c.percent)
        : c.distinguishable()
            ? fmt::format("{:+.2f} ± {:.2f} %, distinguishable from it", c.percent, *c.half_width)
            : fmt::format("{:+.2f} ± {:.2f} %, within run-to-run noise", c.percent, *c.half_width));
  }
  row[kOurs] += levels_run(run.size(), data.levels.size());
  if (f.level && best.level == *f.level) {
    row[kRanking] = "same level";
    row[kVerdict] = "same optimum";
  } else {
    row[kVerdict] = fmt::format("different optimum (ours {})", best.level);
    std::string rank = "not run";
    for (std::size_t k = 0; k < run.size(); ++k) {
      if (f.level && run[k]->level == *f.level) rank = fmt::format("{} of {}", k + 1, run.size());
    }
    row[kRanking] = fmt::format("differs (ours {}; theirs ranks {} in ours)", best.level, rank);
  }
}

void spread_bound_row(const FindingData& data, std::vector<std::string>& row) {
  const double bound = data.finding.value.value_or(0.0);
  row[kTheirs] = fmt::format("≤ {:.2f} %", bound);
  const auto run = measured(data);
  if (run.size() < 2) {
    row[kOurs] = "not run (fewer than two levels)";
    row[kVerdict] = "not run";
    return;
  }
  std::vector<Estimate> estimates;
  for (const auto* l : run) estimates.push_back(l->estimate);
  const Spread s = spread_of_means(estimates);
  const double value = 100.0 * s.value;
  const std::string side = value <= bound ? "ours below the bound" : "ours above the bound";
  if (s.low && s.high) {
    const double low = 100.0 * *s.low;
    const double high = 100.0 * *s.high;
    row[kOurs] = fmt::format("{:.2f} % [{:.2f}, {:.2f}]", value, low, high);
    row[kInside] = bound > high  ? "outside: ours below the bound"
                   : bound < low ? "outside: ours above the bound"
                                 : "inside";
    row[kVerdict] = bound > high  ? "consistent: ours below the bound"
                    : bound < low ? "differs: ours above the bound"
                                  : "undecided: the bound lies inside our interval";
  } else {
    row[kOurs] = fmt::format("{:.2f} % (one run: no interval)", value);
    row[kInside] = "no interval (" + side + ")";
    row[kVerdict] = "no interval (" + side + ")";
  }
  row[kOurs] += levels_run(run.size(), data.levels.size());
}

// "16 > 24 > 32": the labels ordered by value, largest first.
std::string order_of(const std::vector<std::string>& labels, const std::vector<double>& values) {
  std::vector<std::size_t> order(labels.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] > values[b]; });
  std::string out;
  for (const auto k : order) out += (out.empty() ? "" : " > ") + labels[k];
  return out;
}

// Groups of percent changes of one block, factor, index and "given" that share their level (60
// rpm against each other speed: the references are ranked) or, failing that, their reference
// (each level against one: the levels are ranked), in the order of their first finding.
std::vector<std::vector<std::size_t>> change_groups(const std::vector<FindingData>& findings) {
  std::vector<std::vector<std::size_t>> out;
  std::vector<bool> grouped(findings.size(), false);
  for (const bool by_level : {true, false}) {
    std::map<std::string, std::vector<std::size_t>> groups;
    std::vector<std::string> order;
    for (std::size_t k = 0; k < findings.size(); ++k) {
      const auto& f = findings[k].finding;
      if (f.kind != "percent_change" || grouped[k]) continue;
      const std::string key =
          fmt::format("{}\n{}\n{}\n{}\n{}", f.block, f.factor, f.index_name, f.given_json,
                      (by_level ? f.level : f.reference).value_or(""));
      if (!groups.count(key)) order.push_back(key);
      groups[key].push_back(k);
    }
    for (const auto& key : order) {
      if (groups[key].size() < 2) continue;
      for (const auto k : groups[key]) grouped[k] = true;
      out.push_back(groups[key]);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The ranking cell of each group of percent changes: theirs against ours.
void rank_percent_changes(const std::vector<FindingData>& findings,
                          const std::vector<std::optional<double>>& ours,
                          std::vector<std::vector<std::string>>& rows) {
  for (const auto& members : change_groups(findings)) {
    // Each finding named by what differs between them: the reference or the level.
    const bool same_level =
        findings[members[0]].finding.level == findings[members[1]].finding.level;
    std::vector<std::string> labels;
    std::vector<double> theirs;
    std::vector<double> mine;
    for (const auto k : members) {
      if (!ours[k]) continue;
      const auto& f = findings[k].finding;
      labels.push_back((same_level ? f.reference : f.level).value_or(""));
      theirs.push_back(f.value.value_or(0.0));
      mine.push_back(*ours[k]);
    }
    std::string cell;
    if (labels.size() < 2) {
      cell = "fewer than two of these changes measured";
    } else {
      const double rho = spearman(theirs, mine);
      const std::string r = std::isnan(rho) ? "n/a" : fmt::format("{:.2f}", rho);
      cell = fmt::format("ours: {}; theirs: {}; Spearman rho {}", order_of(labels, mine),
                         order_of(labels, theirs), r);
      if (labels.size() < members.size()) {
        cell += fmt::format(" ({} of {} measured)", labels.size(), members.size());
      }
    }
    for (const auto k : members) rows[k][kRanking] = cell;
  }
}

std::vector<double> ranks(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> rank(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    const double mean_rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = mean_rank;
    i = j + 1;
  }
  return rank;
}

}  // namespace

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (a.size() != b.size() || a.size() < 2) return nan;
  // Pearson's correlation of the ranks: exact with ties, where 1 - 6 Σd² / (n (n² - 1)) is not.
  const auto ra = ranks(a);
  const auto rb = ranks(b);
  const double mean = 0.5 * static_cast<double>(a.size() + 1);
  double sab = 0.0;
  double saa = 0.0;
  double sbb = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    sab += (ra[k] - mean) * (rb[k] - mean);
    saa += (ra[k] - mean) * (ra[k] - mean);
    sbb += (rb[k] - mean) * (rb[k] - mean);
  }
  if (saa == 0.0 || sbb == 0.0) return nan;
  return sab / std::sqrt(saa * sbb);
}

ComparisonTable compare_with_published(const std::vector<FindingData>& findings,
                                       const std::string& scope) {
  ComparisonTable table;
  table.columns = {"finding",
                   "block",
                   "factor",
                   "with",
                   "kind",
                   "level",
                   "reference",
                   "theirs",
                   "ours",
                   "verdict",
                   "sign",
                   "ranking",
                   "theirs in our interval",
                   "where",
                   "quote"};
  const bool numbers = scope == "numbers";
  std::vector<std::optional<double>> ours(findings.size());
  for (std::size_t k = 0; k < findings.size(); ++k) {
    const auto& data = findings[k];
    const auto& f = data.finding;
    std::vector<std::string> row(kColumns);
    row[kFinding] = std::to_string(k + 1);
    row[kBlock] = f.block_label;
    row[kFactor] = f.factor;
    row[kWith] = given_text(f.given_json);
    row[kKind] = f.kind;
    row[kLevel] = f.level.value_or("");
    row[kReference] = f.reference.value_or("");
    row[kWhere] = f.where;
    row[kQuote] = f.quote;
    if (f.kind == "percent_change") {
      percent_change_row(data, numbers, row, ours[k]);
    } else if (f.kind == "optimum") {
      optimum_row(data, row);
    } else {
      spread_bound_row(data, row);
    }
    table.rows.push_back(std::move(row));
  }
  rank_percent_changes(findings, ours, table.rows);
  return table;
}

std::string scope_note(const std::string& scope) {
  if (scope == "signs_and_rankings") {
    return "**Only signs and rankings are comparable.** This is a scaled study: its drum, beads "
           "and run length are not the source's (the study's description says how), and the "
           "mixing per revolution changes with them, so its numbers are not expected to equal "
           "the published ones. Read the sign and ranking columns; \"theirs in our interval\" "
           "is shown for completeness only.";
  }
  return "The study repeats the source's set-up (scope: numbers), so its numbers are compared "
         "with the published ones directly. Each published case is one run; ours are means "
         "over the replicates with their 95 % intervals.";
}

}  // namespace report
