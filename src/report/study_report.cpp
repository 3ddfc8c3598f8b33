#include "report/study_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "core/safe_file.h"
#include "plot/gnuplot.h"
#include "report/averaging_window.h"
#include "report/block_figures.h"
#include "report/published_comparison.h"
#include "report/replicate_stats.h"
#include "report/spread_interval.h"

namespace report {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CaseRow {
  std::string job;
  std::string label;
  std::map<std::string, std::string> factors;  // path -> value as text
  double mean = 0.0;
  double final_value = 0.0;
  double max = 0.0;
  std::optional<double> t90;
  bool measured = false;
  // Done, but the database holds fewer sample times than the job's spec asks for (samples lost
  // after the run): shown, flagged, and left out of the factor effects until `drumix run` reruns
  // it.
  std::string incomplete;
};

std::string quote_sql(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

double number(const store::QueryCell& cell) { return cell.is_null() ? 0.0 : std::stod(cell.text); }

// A table as Markdown, CSV or JSON (rows of named columns).
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  std::string markdown() const {
    // A '|' in a cell (a quoted source) would end it. Levels given as JSON objects (a drum
    // defined inline) read by their names; the CSV and JSON keep the exact text.
    const auto cell_text = [](const std::string& text) {
      std::string out;
      for (const char c : with_named_objects(text)) {
        out += c == '|' ? std::string("\\|") : std::string(1, c);
      }
      return out;
    };
    std::string out = "|";
    for (const auto& c : columns) out += " " + cell_text(c) + " |";
    out += "\n|";
    for (std::size_t k = 0; k < columns.size(); ++k) out += "---|";
    out += "\n";
    for (const auto& row : rows) {
      out += "|";
      for (const auto& cell : row) out += " " + cell_text(cell) + " |";
      out += "\n";
    }
    return out;
  }
  std::string csv() const {
    const auto field = csv_field;
    std::string out;
    for (std::size_t k = 0; k < columns.size(); ++k) out += (k ? "," : "") + field(columns[k]);
    out += "\n";
    for (const auto& row : rows) {
      for (std::size_t k = 0; k < row.size(); ++k) out += (k ? "," : "") + field(row[k]);
      out += "\n";
    }
    return out;
  }
  json to_json() const {
    // A cell that is a number in full ("4", "0.4207") is a JSON number; anything else
    // ("0.4207 ± 0.0243") stays a string, as do the columns of names and keys, whatever they
    // hold (a job id of hex digits that happen to be decimal ones, a level's exact text).
    static const std::set<std::string> kText = {"job",  "id",     "case",  "level", "reference",
                                                "with", "factor", "label", "block"};
    const auto value = [&](const std::string& column, const std::string& text) -> json {
      if (text.empty() || kText.count(column)) return text;
      long long whole = 0;
      const auto [last, fault] = std::from_chars(text.data(), text.data() + text.size(), whole);
      if (fault == std::errc() && last == text.data() + text.size()) return whole;
      double number = 0.0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), number);
      if (error == std::errc() && end == text.data() + text.size() && std::isfinite(number)) {
        return number;
      }
      return text;
    };
    json out = json::array();
    for (const auto& row : rows) {
      json r = json::object();
      for (std::size_t k = 0; k < row.size(); ++k) r[columns[k]] = value(columns[k], row[k]);
      out.push_back(r);
    }
    return out;
  }
};

std::string fixed(double v) { return fmt::format("{:.4f}", v); }

void write_file(const fs::path& path, const std::string& text, std::vector<std::string>& files) {
  drumix::replace_file(path, text);
  files.push_back(path.string());
}

// `preamble`: Markdown paragraphs between the title and the table (the .md only).
void write_table(const Table& table, const fs::path& stem, const std::string& title,
                 const std::string& format, std::vector<std::string>& files,
                 const std::string& preamble = "") {
  if (format.empty() || format == "md") {
    write_file(
        stem.string() + ".md",
        "# " + title + "\n\n" + (preamble.empty() ? "" : preamble + "\n\n") + table.markdown(),
        files);
  }
  if (format.empty() || format == "csv") write_file(stem.string() + ".csv", table.csv(), files);
  if (format.empty() || format == "json") {
    write_file(stem.string() + ".json", table.to_json().dump(2) + "\n", files);
  }
}

// The report of one study.
class StudyReport {
 public:
  StudyReport(store::ResultsDatabase& database, const store::StudyRecord& study)
      : db_(database), study_(study) {
    try {
      const json spec = json::parse(study.spec_json);
      if (spec.contains("report")) {
        index_ = spec["report"].value("index", index_);
        region_ = spec["report"].value("region", region_);
        if (spec["report"].contains("average_every") &&
            spec["report"]["average_every"].is_number()) {
          average_every_ = spec["report"]["average_every"].get<double>();
        }
      }
      if (spec.contains("reference_levels")) {
        for (const auto& [factor, level] : spec["reference_levels"].items()) {
          references_[factor] = level.is_string() ? level.get<std::string>() : level.dump();
        }
      }
    } catch (const json::exception&) {
      // A study registered from something else than a study file: the defaults apply.
    }
    factors_ = db_.study_factors(study.name);
    load_cases();
  }

  std::vector<std::string> write(const fs::path& out, const std::string& format) {
    fs::create_directories(out);
    std::vector<std::string> files;
    write_table(case_table(), out / "cases",
                fmt::format("{}: {} ({}) per case", study_.name, index_, region_), format, files);
    write_all_indices(out, files);
    // Every analysis is a design block's own (block_<N>_*): tables and figures over all of a
    // study's jobs would pool levels across blocks, and for a study of one block they only
    // repeated block_1_* less carefully. Those an earlier drumix wrote are removed.
    remove_pooled_files(out);
    write_blocks(out, format, files);
    write_comparison(out, format, files);
    return files;
  }

 private:
  void load_cases() {
    const auto summary = db_.query(fmt::format(
        "SELECT sj.job, sj.label, s.mean_value, s.final_value, s.max_value, s.t90 "
        "FROM study_jobs sj LEFT JOIN index_summary s ON s.job = sj.job AND s.index_name = {} "
        "AND s.region = {} WHERE sj.study = {} ORDER BY sj.position",
        quote_sql(index_), quote_sql(region_), quote_sql(study_.name)));
    for (const auto& row : summary.rows) {
      CaseRow c;
      c.job = row[0].text;
      c.label = row[1].text;
      c.measured = !row[2].is_null();
      c.mean = number(row[2]);
      c.final_value = number(row[3]);
      c.max = number(row[4]);
      if (!row[5].is_null()) c.t90 = number(row[5]);
      cases_.push_back(c);
    }
    if (average_every_) {
      const auto& means = means_of(index_);
      for (auto& c : cases_) {
        if (c.measured && means.count(c.job)) c.mean = means.at(c.job);
      }
    }
    const auto factors = db_.query(fmt::format(
        "SELECT jf.job, jf.factor, jf.value_text FROM job_factors jf JOIN study_jobs sj "
        "ON sj.job = jf.job WHERE sj.study = {}",
        quote_sql(study_.name)));
    std::map<std::string, std::map<std::string, std::string>> by_job;
    for (const auto& row : factors.rows) by_job[row[0].text][row[1].text] = row[2].text;
    for (auto& c : cases_) c.factors = by_job[c.job];
    std::map<std::string, std::string> incomplete;
    for (const auto& record : db_.jobs(study_.name)) {
      if (record.incomplete_series()) {
        incomplete[record.id] =
            fmt::format("INCOMPLETE: {} (rerun: drumix run)", record.series_shortfall());
      } else if (record.state != store::JobState::kDone) {
        // A job still running, interrupted or failed has a series that stops short: shown as
        // far as it goes, never averaged with the finished runs of its case.
        incomplete[record.id] = fmt::format(
            "NOT DONE ({}): {} sample times so far{}", store::to_string(record.state),
            record.recorded_times,
            record.sample_times ? fmt::format(" of {}", *record.sample_times) : std::string());
      }
    }
    for (auto& c : cases_) {
      if (incomplete.count(c.job)) c.incomplete = incomplete[c.job];
    }
  }

  // Each job's mean `index` (the report's region) over the rotation: the mean over every sample,
  // or with report.average_every the mean at its multiples (report/averaging_window.h).
  const std::map<std::string, double>& means_of(const std::string& index) const {
    const auto cached = means_.find(index);
    if (cached != means_.end()) return cached->second;
    std::map<std::string, double>& means = means_[index];
    if (!average_every_) {
      const auto rows = db_.query(fmt::format(
          "SELECT s.job, s.mean_value FROM index_summary s JOIN study_jobs sj ON sj.job = s.job "
          "WHERE sj.study = {} AND s.index_name = {} AND s.region = {}",
          quote_sql(study_.name), quote_sql(index), quote_sql(region_)));
      for (const auto& row : rows.rows) means[row[0].text] = number(row[1]);
      return means;
    }
    const auto rows = db_.query(fmt::format(
        "SELECT s.job, s.t, s.value FROM samples s JOIN study_jobs sj ON sj.job = s.job WHERE "
        "sj.study = {} AND s.index_name = {} AND s.region = {} ORDER BY s.job, s.t",
        quote_sql(study_.name), quote_sql(index), quote_sql(region_)));
    std::map<std::string, std::vector<std::pair<double, double>>> series;
    for (const auto& row : rows.rows) {
      series[row[0].text].emplace_back(number(row[1]), number(row[2]));
    }
    for (const auto& [job, values] : series) {
      if (const auto mean = mean_every(values, *average_every_)) means[job] = *mean;
    }
    return means;
  }

  // How the mean index over the rotation is taken, for table titles.
  std::string averaging() const {
    return average_every_ ? fmt::format(", the index averaged every {:g} s", *average_every_) : "";
  }

  Table case_table() const {
    Table t;
    t.columns = {"case", "job"};
    for (const auto& f : factors_) t.columns.push_back(f);
    for (const char* c : {"mean", "final", "max", "t90 [s]", "series"}) t.columns.push_back(c);
    for (const auto& c : cases_) {
      std::vector<std::string> row{c.label, c.job};
      for (const auto& f : factors_) row.push_back(c.factors.count(f) ? c.factors.at(f) : "");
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
    return t;
  }

  void write_all_indices(const fs::path& out, std::vector<std::string>& files) const {
    const auto all = db_.query(fmt::format(
        "SELECT label, job, index_name, region, samples, mean_value, final_value, max_value, t90 "
        "FROM study_index_summary WHERE study = {} ORDER BY position, index_name, region",
        quote_sql(study_.name)));
    Table t;
    t.columns = all.columns;
    for (const auto& row : all.rows) {
      std::vector<std::string> cells;
      for (const auto& cell : row) cells.push_back(cell.is_null() ? "" : cell.text);
      t.rows.push_back(cells);
    }
    write_file(out / "cases_all_indices.csv", t.csv(), files);
  }

  // A job's report index (its region) over rotation time.
  TimeSeries samples_of(const std::string& job) const {
    const auto rows = db_.query(fmt::format(
        "SELECT t, value FROM samples WHERE job = {} AND index_name = {} AND region = {} "
        "ORDER BY t",
        quote_sql(job), quote_sql(index_), quote_sql(region_)));
    TimeSeries samples;
    for (const auto& row : rows.rows) samples.emplace_back(number(row[0]), number(row[1]));
    return samples;
  }

  static void write_figure(const plot::Figure& figure, const fs::path& stem,
                           std::vector<std::string>& files) {
    for (const auto format : {plot::Format::kPng, plot::Format::kSvg}) {
      const fs::path file = stem.string() + (format == plot::Format::kPng ? ".png" : ".svg");
      plot::write_plot(figure, file, format);
      files.push_back(file.string());
    }
  }

  void remove_pooled_files(const fs::path& out) const {
    std::vector<fs::path> stale;
    for (const char* ext : {".md", ".csv", ".json"})
      stale.push_back(out / ("factors" + std::string(ext)));
    for (const auto& factor : factors_) {
      for (const char* stem : {"index_vs_time_", "mean_vs_"}) {
        for (const char* ext : {".png", ".svg"}) {
          stale.push_back(out / (stem + file_name_of(factor) + ext));
        }
      }
    }
    std::error_code ignored;
    for (const auto& path : stale) fs::remove(path, ignored);
  }

  static std::string file_name_of(const std::string& factor) {
    std::string safe = factor;
    std::replace(safe.begin(), safe.end(), '.', '_');
    return safe;
  }

  // "0.2310 ± 0.0123" (95 % interval), or the mean alone with one run.
  static std::string with_interval(const Estimate& e, int digits) {
    if (e.n == 0) return "";
    if (!e.half_width) return fmt::format("{:.{}f} (one run)", e.mean, digits);
    return fmt::format("{:.{}f} ± {:.{}f}", e.mean, digits, *e.half_width, digits);
  }

  // The block's cases in design order, each with the runs (replicates) that are measured.
  struct BlockCases {
    std::vector<std::string> order;
    std::map<std::string, std::vector<const CaseRow*>> runs;
  };
  BlockCases block_cases(const store::BlockRecord& block,
                         const std::map<std::string, const CaseRow*>& by_job) const {
    BlockCases cases;
    for (const auto& member : block.jobs) {
      if (!cases.runs.count(member.case_label)) cases.order.push_back(member.case_label);
      auto& list = cases.runs[member.case_label];
      const auto it = by_job.find(member.job);
      if (it != by_job.end() && it->second->measured && it->second->incomplete.empty()) {
        list.push_back(it->second);
      }
    }
    return cases;
  }

  std::map<std::string, const CaseRow*> cases_by_job() const {
    std::map<std::string, const CaseRow*> by_job;
    for (const auto& c : cases_) by_job[c.job] = &c;
    return by_job;
  }

  // Per design block: its cases over their replicates, and each factor's effect within the
  // block against the reference level, with 95 % intervals (report/replicate_stats.h); then the
  // block's figures.
  void write_blocks(const fs::path& out, const std::string& format,
                    std::vector<std::string>& files) const {
    const auto by_job = cases_by_job();
    const auto blocks = db_.blocks(study_.name);
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const auto& block = blocks[b];
      BlockCases cases_of_block = block_cases(block, by_job);
      const auto& order = cases_of_block.order;
      auto& runs = cases_of_block.runs;
      const auto measure = [](const std::vector<const CaseRow*>& rows, auto field) {
        std::vector<double> values;
        for (const auto* r : rows) {
          if (const auto v = field(*r)) values.push_back(*v);
        }
        return estimate(values);
      };
      const auto mean_of = [&](const std::vector<const CaseRow*>& rows) {
        return measure(rows, [](const CaseRow& r) { return std::optional<double>(r.mean); });
      };
      Table cases;
      cases.columns = {"case"};
      for (const auto& f : block.factors) cases.columns.push_back(f.factor);
      for (const char* c : {"runs", "mean index", "final index", "t90 [s]"}) {
        cases.columns.push_back(c);
      }
      for (const auto& label : order) {
        const auto& rows = runs[label];
        std::vector<std::string> row{label};
        for (const auto& f : block.factors) row.push_back(level_of(block, label, f.factor, by_job));
        row.push_back(std::to_string(rows.size()));
        row.push_back(with_interval(mean_of(rows), 4));
        row.push_back(with_interval(
            measure(rows, [](const CaseRow& r) { return std::optional<double>(r.final_value); }),
            4));
        row.push_back(with_interval(measure(rows, [](const CaseRow& r) { return r.t90; }), 2));
        cases.rows.push_back(row);
      }
      const std::string stem = fmt::format("block_{}", b + 1);
      write_table(cases, out / (stem + "_cases"),
                  fmt::format("{}, block {} \"{}\": {} ({}) per case, mean over replicates ± 95 % "
                              "interval (Student t){}",
                              study_.name, b + 1, block.label, index_, region_, averaging()),
                  format, files);
      write_table(block_factor_table(block, order, runs, by_job), out / (stem + "_factors"),
                  fmt::format("{}, block {} \"{}\": % change of the mean {} ({}) against the "
                              "reference level, 95 % interval{}",
                              study_.name, b + 1, block.label, index_, region_, averaging()),
                  format, files);
      write_block_figures(out / stem, b, block, cases_of_block, by_job, files);
    }
  }

  // How the block's figures name each level of `factor` (in the block's order), never as JSON:
  // level_name(), else the label of the one case at that level, else "level k".
  static std::vector<std::string> level_names(const store::BlockRecord& block,
                                              const store::BlockFactor& factor,
                                              const std::vector<std::string>& order,
                                              const std::map<std::string, const CaseRow*>& by_job) {
    std::vector<std::string> names;
    for (std::size_t k = 0; k < factor.levels.size(); ++k) {
      std::vector<std::string> holders;
      for (const auto& label : order) {
        if (level_of(block, label, factor.factor, by_job) == factor.levels[k].text) {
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
  static std::vector<std::pair<std::string, std::string>> block_level_names(
      const store::BlockRecord& block, const std::vector<std::string>& order,
      const std::map<std::string, const CaseRow*>& by_job) {
    std::vector<std::pair<std::string, std::string>> names;
    for (const auto& factor : block.factors) {
      const auto spelled = level_names(block, factor, order, by_job);
      for (std::size_t k = 0; k < spelled.size(); ++k) {
        names.emplace_back(factor.levels[k].text, spelled[k]);
      }
    }
    return names;
  }

  // block_<N>_index_vs_time: each case's index over rotation time, the mean of its replicates with
  // their range (min to max) as a band (report/block_figures.h). block_<N>_mean_vs_<factor>, for
  // each factor of two levels or more: each case's mean index over the rotation (as in
  // block_<N>_cases) with its 95 % interval, one series per group of cases equal in the block's
  // other factors (as in block_<N>_factors).
  void write_block_figures(const fs::path& stem, std::size_t b, const store::BlockRecord& block,
                           const BlockCases& cases,
                           const std::map<std::string, const CaseRow*>& by_job,
                           std::vector<std::string>& files) const {
    const std::string name = fmt::format("{}, block {} \"{}\"", study_.name, b + 1, block.label);
    const auto names = block_level_names(block, cases.order, by_job);
    plot::Figure curves;
    curves.xlabel = "rotation time [s]";
    curves.ylabel = index_label();
    bool banded = false;
    bool measured = false;
    for (const auto& label : cases.order) {
      std::vector<TimeSeries> runs;
      for (const auto* run : cases.runs.at(label)) runs.push_back(samples_of(run->job));
      curves.series.push_back(replicate_curve(legend_of(block, label, names, by_job), runs));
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
      for (const auto& group : factor_groups(block, cases.order, factor.factor, by_job)) {
        LevelGroup level_group;
        for (const auto& [other, level] : group.others) {
          level_group.label += (level_group.label.empty() ? "" : ", ") + other + "=" + level;
        }
        level_group.label = level_group.label.empty() ? "mean of the replicates"
                                                      : with_level_names(level_group.label, names);
        for (const auto& label : group.cases) {
          level_group.points.push_back(
              {level_of(block, label, factor.factor, by_job), mean_estimate(cases.runs.at(label))});
        }
        groups.push_back(std::move(level_group));
      }
      plot::Figure means =
          level_means_figure(factor, level_names(block, factor, cases.order, by_job), groups);
      bool one_run = false;
      for (const auto& group : groups) {
        for (const auto& point : group.points) one_run = one_run || point.mean.n == 1;
      }
      // Lines of 60 characters at most.
      means.title = fmt::format("{}\nmean {} over the rotation{}\n{}", name, index_, averaging(),
                                one_run ? "bars: 95 % interval of the mean (Student t); none for "
                                          "a case of one run"
                                        : "bars: 95 % interval of the mean (Student t)");
      means.xlabel = factor_axis(factor.factor);
      means.ylabel = "mean " + index_label() + " over the rotation";
      write_figure(means, stem.string() + "_mean_vs_" + file_name_of(factor.factor), files);
    }
  }

  // A case's legend entry: its label, and the levels of the block's varying factors that the
  // label does not already name ("case 4 (C)"), so that nobody has to look the case up.
  static std::string legend_of(const store::BlockRecord& block, const std::string& label,
                               const std::vector<std::pair<std::string, std::string>>& names,
                               const std::map<std::string, const CaseRow*>& by_job) {
    const std::string named = with_level_names(label, names);
    std::string levels;
    for (const auto& factor : block.factors) {
      if (factor.levels.size() < 2) continue;
      const std::string level =
          with_level_names(level_of(block, label, factor.factor, by_job), names);
      // "like C" is named by a label that says C.
      const std::string bare = level.rfind("like ", 0) == 0 ? level.substr(5) : level;
      if (level.empty() || named.find(bare) != std::string::npos) continue;
      levels += (levels.empty() ? "" : ", ") + level;
    }
    return levels.empty() ? named : named + " (" + levels + ")";
  }

  // "nn index (all) [-]": the index, its region and its unit (indices are dimensionless, the
  // repose angle in degrees).
  std::string index_label() const {
    const bool degrees = index_.find("angle") != std::string::npos;
    return fmt::format("{} index ({}) [{}]", index_, region_, degrees ? "deg" : "-");
  }

  // A factor's axis with its unit where the factor has one.
  static std::string factor_axis(const std::string& factor) {
    static const std::map<std::string, std::string> kUnits = {
        {"rotation.rpm", "rpm"},    {"rotation.duration", "s"}, {"contact.rolling_friction", "-"},
        {"bed.fill_fraction", "-"}, {"contact.friction", "-"},  {"protocol.fill_time", "s"}};
    const auto it = kUnits.find(factor);
    return it == kUnits.end() ? factor : factor + " [" + it->second + "]";
  }

  static std::string block_job_of(const store::BlockRecord& block, const std::string& label) {
    for (const auto& member : block.jobs) {
      if (member.case_label == label) return member.job;
    }
    return "";
  }

  // The level of `factor` at case `label` of the block, as text (empty when it has none).
  static std::string level_of(const store::BlockRecord& block, const std::string& label,
                              const std::string& factor,
                              const std::map<std::string, const CaseRow*>& by_job) {
    const auto it = by_job.find(block_job_of(block, label));
    if (it == by_job.end() || !it->second->factors.count(factor)) return std::string();
    return it->second->factors.at(factor);
  }

  // Cases of a block equal in its other factors (those with two levels or more): `with` spells
  // those levels ("bed.dispersity=mono"), `others` holds them, `cases` in case order.
  struct FactorGroup {
    std::string with;
    std::vector<std::pair<std::string, std::string>> others;  // factor, level text
    std::vector<std::string> cases;
  };
  static std::vector<FactorGroup> factor_groups(
      const store::BlockRecord& block, const std::vector<std::string>& order,
      const std::string& factor, const std::map<std::string, const CaseRow*>& by_job) {
    std::vector<FactorGroup> groups;
    for (const auto& label : order) {
      FactorGroup group;
      for (const auto& f : block.factors) {
        if (f.factor == factor || f.levels.size() < 2) continue;
        const std::string level = level_of(block, label, f.factor, by_job);
        group.with += (group.with.empty() ? "" : ", ") + f.factor + "=" + level;
        group.others.emplace_back(f.factor, level);
      }
      const auto same = std::find_if(groups.begin(), groups.end(),
                                     [&](const FactorGroup& g) { return g.with == group.with; });
      if (same != groups.end()) {
        same->cases.push_back(label);
      } else {
        group.cases.push_back(label);
        groups.push_back(std::move(group));
      }
    }
    return groups;
  }

  // Each factor of the block with two levels or more: every level against the reference level,
  // among cases equal in the block's other factors ("with"). The change's interval comes from
  // both cases' replicates by the delta method with Welch's degrees of freedom.
  Table block_factor_table(const store::BlockRecord& block, const std::vector<std::string>& order,
                           std::map<std::string, std::vector<const CaseRow*>>& runs,
                           const std::map<std::string, const CaseRow*>& by_job) const {
    Table t;
    t.columns = {"factor",
                 "level",
                 "with",
                 "runs",
                 "mean " + index_,
                 "reference",
                 "change vs reference [%]",
                 "verdict",
                 "change of the final value [%]",
                 "change of the maximum [%]"};
    const auto value_of = [&](const std::string& label, const std::string& factor) {
      return level_of(block, label, factor, by_job);
    };
    for (const auto& factor : block.factors) {
      if (factor.levels.size() < 2) continue;
      std::string reference = factor.levels.front().text;
      if (references_.count(factor.factor)) {
        for (const auto& level : factor.levels) {
          if (level.text == references_.at(factor.factor)) reference = level.text;
        }
      }
      for (const auto& group : factor_groups(block, order, factor.factor, by_job)) {
        const std::string& others = group.with;
        std::string reference_case;
        for (const auto& label : group.cases) {
          if (value_of(label, factor.factor) == reference) reference_case = label;
        }
        if (reference_case.empty()) continue;
        const Estimate ref = mean_estimate(runs[reference_case]);
        std::vector<Estimate> level_means;
        for (const auto& label : group.cases) {
          const Estimate level = mean_estimate(runs[label]);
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
                percent_change(statistic_estimate(runs[label], &CaseRow::final_value),
                               statistic_estimate(runs[reference_case], &CaseRow::final_value)));
            max_change = change_text(
                percent_change(statistic_estimate(runs[label], &CaseRow::max),
                               statistic_estimate(runs[reference_case], &CaseRow::max)));
          }
          t.rows.push_back({factor.factor, value_of(label, factor.factor), others,
                            std::to_string(level.n), with_interval(level, 4),
                            is_reference ? "(reference)" : reference, change, verdict, final_change,
                            max_change});
        }
        if (factor.factor == "contact.rolling_friction" && level_means.size() >= 2) {
          const Spread spread = spread_of_means(level_means);
          const bool interval = spread.low && spread.high;
          t.rows.push_back(
              {factor.factor, "spread (max - min) / mean of the level means", others, "",
               interval
                   ? fmt::format("{:.4f} [{:.4f}, {:.4f}]", spread.value, *spread.low, *spread.high)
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

  // Each level of the finding's factor in its block, over the runs of the cases that hold the
  // other factors at the finding's "given" levels: the mean of the finding's index.
  std::vector<LevelEstimate> finding_levels(
      const store::PublishedFindingRecord& finding, const std::vector<store::BlockRecord>& blocks,
      const std::map<std::string, const CaseRow*>& by_job) const {
    std::vector<LevelEstimate> levels;
    if (finding.block >= blocks.size()) return levels;
    const auto& block = blocks[finding.block];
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
    const auto cases = block_cases(block, by_job);
    const auto value_of = [&](const std::string& label, const std::string& factor) {
      return level_of(block, label, factor, by_job);
    };
    const auto& means = means_of(finding.index_name);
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

  // comparison.{md,csv,json}: the study file's published findings beside ours. Written for every
  // study, saying so when it has none, so that no comparison of an earlier report is left
  // standing beside the new tables.
  void write_comparison(const fs::path& out, const std::string& format,
                        std::vector<std::string>& files) const {
    const auto published = db_.published(study_.name);
    const auto blocks = db_.blocks(study_.name);
    const auto by_job = cases_by_job();
    std::vector<FindingData> data;
    if (published) {
      for (const auto& finding : published->findings) {
        data.push_back({finding, finding_levels(finding, blocks, by_job)});
      }
    }
    const ComparisonTable comparison =
        compare_with_published(data, published ? published->scope : std::string());
    const Table table{comparison.columns, comparison.rows};
    const std::string title =
        fmt::format("{}: comparison with the published findings", study_.name);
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
          index_, region_, averaging());
    }
    if (format.empty() || format == "md") {
      write_table(table, out / "comparison", title, "md", files, preamble);
    }
    if (format.empty() || format == "csv") write_file(out / "comparison.csv", table.csv(), files);
    if (format.empty() || format == "json") {
      json document = json::object();
      document["study"] = study_.name;
      document["source"] = published ? json(published->source) : json(nullptr);
      document["note"] = published ? json(published->note) : json(nullptr);
      document["scope"] = published ? json(published->scope) : json(nullptr);
      document["scope_note"] = published ? json(scope_note(published->scope)) : json(nullptr);
      document["findings"] = table.to_json();
      write_file(out / "comparison.json", document.dump(2) + "\n", files);
    }
  }

  static Estimate mean_estimate(const std::vector<const CaseRow*>& rows) {
    return statistic_estimate(rows, &CaseRow::mean);
  }
  static Estimate statistic_estimate(const std::vector<const CaseRow*>& rows,
                                     double CaseRow::*statistic) {
    std::vector<double> values;
    for (const auto* r : rows) values.push_back(r->*statistic);
    return estimate(values);
  }

  store::ResultsDatabase& db_;
  store::StudyRecord study_;
  std::string index_ = "nn";
  std::string region_ = "all";
  std::optional<double> average_every_;  // [s] (report.average_every)
  mutable std::map<std::string, std::map<std::string, double>> means_;  // index -> job -> mean
  std::map<std::string, std::string> references_;
  std::vector<std::string> factors_;
  std::vector<CaseRow> cases_;
};

}  // namespace

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::vector<std::string> write_study_report(store::ResultsDatabase& database,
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
    StudyReport report(database, study);
    const auto written = report.write(folder, format);
    files.insert(files.end(), written.begin(), written.end());
  }
  return files;
}

}  // namespace report
