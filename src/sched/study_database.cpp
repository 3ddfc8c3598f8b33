#include "sched/study_database.h"

#include <filesystem>
#include <optional>

#include "core/error.h"

namespace sched {

std::string database_path(const study::Study& study, const std::string& db) {
  if (!db.empty()) return db;
  std::filesystem::create_directories(study.results_folder());
  return study.results_folder() + "/study.sqlite";
}

std::string job_folder(const study::Study& study, const study::StudyJob& job) {
  // Names are single path components (study/safe_name.h) and ids hex digits; checked once more
  // here because every job file is written under this folder.
  const std::filesystem::path root =
      std::filesystem::path(study.results_folder()).lexically_normal();
  const std::filesystem::path folder = (root / "jobs" / job.id()).lexically_normal();
  if (folder.parent_path().parent_path() != root || root.parent_path() != "results") {
    throw drumix::Error(
        study.file,
        "the job folder " + folder.string() + " would lie outside the study's results folder",
        drumix::Error::Kind::kInternal);
  }
  return folder.string();
}

store::JobFactor job_factor(const std::string& path, const nlohmann::json& value) {
  store::JobFactor factor;
  factor.factor = path;
  factor.text = value.is_string() ? value.get<std::string>() : value.dump();
  if (value.is_number()) factor.number = value.get<double>();
  return factor;
}

namespace {

// The study file's published findings as the database keeps them: levels spelled as the block's
// levels are (block_factors.level_text), so the report matches them to its cases by text.
std::optional<store::PublishedRecord> published_record(const study::Study& study) {
  if (!study.published) return std::nullopt;
  store::PublishedRecord record{
      study.published->source, study.published->note, study::to_string(study.published->scope), {}};
  for (const auto& f : study.published->findings) {
    store::PublishedFindingRecord finding;
    finding.block = f.block;
    finding.block_label = study.blocks.at(f.block).label;
    finding.factor = f.factor;
    finding.kind = study::to_string(f.kind);
    finding.index_name = f.index;
    if (f.kind != study::PublishedFinding::Kind::kSpreadBound) {
      finding.level = job_factor(f.factor, f.level).text;
    }
    if (f.kind == study::PublishedFinding::Kind::kPercentChange) {
      finding.reference = job_factor(f.factor, f.reference).text;
    }
    nlohmann::ordered_json given = nlohmann::ordered_json::object();
    for (const auto& [path, level] : f.given) given[path] = job_factor(path, level).text;
    finding.given_json = given.dump();
    if (f.kind != study::PublishedFinding::Kind::kOptimum) finding.value = f.value;
    finding.quote = f.quote;
    finding.where = f.where;
    record.findings.push_back(std::move(finding));
  }
  return record;
}

}  // namespace

std::vector<std::string> register_study(store::ResultsDatabase& database,
                                        const study::Study& study) {
  store::ResultsDatabase::Transaction transaction(database);
  database.register_study(study.name, study.file, study.text, study.factors);
  std::vector<std::string> ids;
  for (const auto& job : study.jobs) ids.push_back(job.id());
  const std::vector<std::string> unlisted = database.keep_only_study_jobs(study.name, ids);
  for (const auto& job : study.jobs) {
    store::JobRecord record;
    record.id = job.id();
    record.label = job.expanded.label;
    record.spec_json = job.expanded.spec.dump();
    record.particles = static_cast<std::int64_t>(job.job.bed.counts[0] + job.job.bed.counts[1]);
    record.steps = static_cast<std::int64_t>(job.job.total_steps());
    record.time_step = job.job.time_step;
    record.estimated_core_hours = job.estimated_core_hours;
    record.sample_times = static_cast<std::int64_t>(job.job.sample_times());
    for (const auto& [path, value] : job.expanded.factors) {
      record.factors.push_back(job_factor(path, value));
    }
    database.upsert_job(study.name, record);
  }
  std::vector<store::BlockRecord> blocks;
  for (const auto& block : study.blocks) {
    store::BlockRecord record;
    record.label = block.label;
    record.kind = block.kind == study::DesignBlock::Kind::kFactorial ? "factorial" : "cases";
    for (const auto& [path, levels] : block.factors) {
      store::BlockFactor factor{path, {}};
      for (const auto& level : levels) {
        const store::JobFactor value = job_factor(path, level);
        factor.levels.push_back({value.text, value.number});
      }
      record.factors.push_back(std::move(factor));
    }
    blocks.push_back(std::move(record));
  }
  // Case positions within each block follow the design order of the jobs' labels.
  std::vector<store::BlockMember> members;
  std::vector<std::size_t> next_position(blocks.size(), 0);
  for (const auto& job : study.jobs) {
    for (std::size_t k = 0; k < job.expanded.labels.size(); ++k) {
      const std::size_t block = job.expanded.blocks.at(k);
      members.push_back({block, job.id(), job.expanded.labels[k], next_position.at(block)++,
                         job.expanded.case_labels.at(k), job.expanded.replicates.at(k)});
    }
  }
  database.register_blocks(study.name, blocks, members);
  database.register_published(study.name, published_record(study));
  transaction.commit();
  return unlisted;
}

}  // namespace sched
