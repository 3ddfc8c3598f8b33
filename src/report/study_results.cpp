#include "report/study_results.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "report/averaging_window.h"

namespace report {

using nlohmann::json;

Estimate mean_estimate(const Runs& runs) { return statistic_estimate(runs, &CaseRow::mean); }

Estimate statistic_estimate(const Runs& runs, double CaseRow::*statistic) {
  std::vector<double> values;
  for (const auto* r : runs) values.push_back(r->*statistic);
  return estimate(values);
}

StudyResults::StudyResults(const store::ResultsDatabase& database, const store::StudyRecord& study)
    : database_(database), study_(study) {
  read_options();
  factors_ = database_.study_factors(study_.name);
  read_cases();
  blocks_ = database_.blocks(study_.name);
  published_ = database_.published(study_.name);
}

void StudyResults::read_options() {
  try {
    const json spec = json::parse(study_.spec_json);
    if (spec.contains("report")) {
      index_ = spec["report"].value("index", index_);
      region_ = spec["report"].value("region", region_);
      if (spec["report"].contains("average_every") && spec["report"]["average_every"].is_number()) {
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
}

void StudyResults::read_cases() {
  const auto summaries = database_.series_summaries(study_.name, index_, region_);
  for (const auto& job : summaries) {
    CaseRow c;
    c.job = job.job;
    c.label = job.label;
    c.measured = job.summary.has_value();
    if (job.summary) {
      c.mean = job.summary->mean;
      c.final_value = job.summary->final_value;
      c.max = job.summary->max;
      c.t90 = job.summary->t90;
    }
    cases_.push_back(c);
  }
  if (!average_every_) {
    // The means over every sample are the summaries' own: kept for means_of(index()).
    auto& means = means_[index_];
    for (const auto& job : summaries) {
      if (job.summary) means[job.job] = job.summary->mean;
    }
  } else {
    const auto& means = means_of(index_);
    for (auto& c : cases_) {
      if (c.measured && means.count(c.job)) c.mean = means.at(c.job);
    }
  }
  std::map<std::string, std::map<std::string, std::string>> factors_by_job;
  std::map<std::string, std::string> incomplete;
  for (const auto& record : database_.jobs(study_.name)) {
    for (const auto& factor : record.factors)
      factors_by_job[record.id][factor.factor] = factor.text;
    if (record.incomplete_series()) {
      incomplete[record.id] =
          fmt::format("INCOMPLETE: {} (rerun: drumix run)", record.series_shortfall());
    } else if (record.state != store::JobState::kDone) {
      // A job still running, interrupted or failed has a series that stops short: shown as far
      // as it goes, never averaged with the finished runs of its case.
      incomplete[record.id] = fmt::format(
          "NOT DONE ({}): {} sample times so far{}", store::to_string(record.state),
          record.recorded_times,
          record.sample_times ? fmt::format(" of {}", *record.sample_times) : std::string());
    }
  }
  for (auto& c : cases_) {
    c.factors = factors_by_job[c.job];
    if (incomplete.count(c.job)) c.incomplete = incomplete[c.job];
  }
  for (const auto& c : cases_) by_job_[c.job] = &c;
}

std::string StudyResults::averaging() const {
  return average_every_ ? fmt::format(", the index averaged every {:g} s", *average_every_) : "";
}

const std::map<std::string, store::IndexSeries>& StudyResults::series_by_job(
    const std::string& index) const {
  const auto cached = series_.find(index);
  if (cached != series_.end()) return cached->second;
  return series_[index] = database_.series(study_.name, index, region_);
}

const std::map<std::string, double>& StudyResults::means_of(const std::string& index) const {
  const auto cached = means_.find(index);
  if (cached != means_.end()) return cached->second;
  std::map<std::string, double>& means = means_[index];
  if (!average_every_) {
    for (const auto& job : database_.series_summaries(study_.name, index, region_)) {
      if (job.summary) means[job.job] = job.summary->mean;
    }
    return means;
  }
  for (const auto& [job, values] : series_by_job(index)) {
    if (const auto mean = mean_every(values, *average_every_)) means[job] = *mean;
  }
  return means;
}

const store::IndexSeries& StudyResults::series_of(const std::string& job) const {
  static const store::IndexSeries kNone;
  const auto& all = series_by_job(index_);
  const auto it = all.find(job);
  return it == all.end() ? kNone : it->second;
}

BlockCases StudyResults::block_cases(const store::BlockRecord& block) const {
  BlockCases cases;
  for (const auto& member : block.jobs) {
    if (!cases.runs.count(member.case_label)) cases.order.push_back(member.case_label);
    auto& list = cases.runs[member.case_label];
    const auto it = by_job_.find(member.job);
    if (it != by_job_.end() && it->second->measured && it->second->incomplete.empty()) {
      list.push_back(it->second);
    }
  }
  return cases;
}

std::string StudyResults::level_of(const store::BlockRecord& block, const std::string& label,
                                   const std::string& factor) const {
  const auto member = std::find_if(block.jobs.begin(), block.jobs.end(),
                                   [&](const auto& m) { return m.case_label == label; });
  const auto it = by_job_.find(member == block.jobs.end() ? std::string() : member->job);
  if (it == by_job_.end() || !it->second->factors.count(factor)) return std::string();
  return it->second->factors.at(factor);
}

std::vector<FactorGroup> StudyResults::factor_groups(const store::BlockRecord& block,
                                                     const std::vector<std::string>& order,
                                                     const std::string& factor) const {
  std::vector<FactorGroup> groups;
  for (const auto& label : order) {
    FactorGroup group;
    for (const auto& f : block.factors) {
      if (f.factor == factor || f.levels.size() < 2) continue;
      const std::string level = level_of(block, label, f.factor);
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

}  // namespace report
