#include "store/results_database.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "store/sqlite_connection.h"

namespace store {

namespace {

// Blocks and replicates are stored from 1 (schema 6), as the case labels and the report's
// block_<N>_* files count them; the records count them from 0.
constexpr std::int64_t kStoredNumberBase = 1;

}  // namespace

void ResultsDatabase::register_blocks(const std::string& study,
                                      const std::vector<BlockRecord>& blocks,
                                      const std::vector<BlockMember>& members) {
  Transaction transaction(*this);
  // The design may have changed since the last registration: its blocks are written anew.
  connection_->prepare("DELETE FROM study_blocks WHERE study = ?1").bind(1, study).run();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const BlockRecord& block = blocks[b];
    connection_
        ->prepare("INSERT INTO study_blocks (study, block, label, kind) VALUES (?1, ?2, ?3, ?4)")
        .bind(1, study)
        .bind(2, static_cast<std::int64_t>(b) + kStoredNumberBase)
        .bind(3, block.label)
        .bind(4, block.kind)
        .run();
    for (std::size_t f = 0; f < block.factors.size(); ++f) {
      const BlockFactor& factor = block.factors[f];
      for (std::size_t l = 0; l < factor.levels.size(); ++l) {
        connection_
            ->prepare(
                "INSERT INTO block_factors (study, block, factor, factor_position, "
                "level_position, level_text, level_num) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)")
            .bind(1, study)
            .bind(2, static_cast<std::int64_t>(b) + kStoredNumberBase)
            .bind(3, factor.factor)
            .bind(4, static_cast<std::int64_t>(f))
            .bind(5, static_cast<std::int64_t>(l))
            .bind(6, factor.levels[l].text)
            .bind(7, factor.levels[l].number)
            .run();
      }
    }
  }
  for (const BlockMember& member : members) {
    // A job twice in one block (two cases resolving to the same spec) keeps its first case.
    connection_
        ->prepare(
            "INSERT INTO block_jobs (study, block, job, label, case_label, replicate, position) "
            "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7) ON CONFLICT (study, block, job) DO NOTHING")
        .bind(1, study)
        .bind(2, static_cast<std::int64_t>(member.block) + kStoredNumberBase)
        .bind(3, member.job)
        .bind(4, member.label)
        .bind(5, member.case_label.empty() ? member.label : member.case_label)
        .bind(6, static_cast<std::int64_t>(member.replicate) + kStoredNumberBase)
        .bind(7, static_cast<std::int64_t>(member.position))
        .run();
  }
  transaction.commit();
}

std::vector<BlockRecord> ResultsDatabase::blocks(const std::string& study) const {
  std::vector<BlockRecord> blocks;
  // A stored number as an index into `blocks`; a number out of range is a damaged database.
  const auto block_index = [&](std::int64_t number) {
    if (number < kStoredNumberBase ||
        number - kStoredNumberBase >= static_cast<std::int64_t>(blocks.size())) {
      throw drumix::Error(path(),
                          fmt::format("block {} of study '{}' is not one of its {} "
                                      "blocks",
                                      number, study, blocks.size()),
                          drumix::Error::Kind::kInput);
    }
    return static_cast<std::size_t>(number - kStoredNumberBase);
  };
  Statement statement =
      connection_->prepare("SELECT label, kind FROM study_blocks WHERE study = ?1 ORDER BY block");
  statement.bind(1, study);
  while (statement.step()) blocks.push_back({statement.text(0), statement.text(1), {}, {}});
  Statement factors = connection_->prepare(
      "SELECT block, factor, level_text, level_num FROM block_factors WHERE study = ?1 ORDER BY "
      "block, factor_position, level_position");
  factors.bind(1, study);
  while (factors.step()) {
    auto& block = blocks[block_index(factors.integer(0))];
    const std::string name = factors.text(1);
    if (block.factors.empty() || block.factors.back().factor != name) {
      block.factors.push_back({name, {}});
    }
    block.factors.back().levels.push_back({factors.text(2), factors.optional_real(3)});
  }
  Statement jobs = connection_->prepare(
      "SELECT block, job, label, case_label, replicate FROM block_jobs WHERE study = ?1 ORDER BY "
      "block, position");
  jobs.bind(1, study);
  while (jobs.step()) {
    const std::int64_t replicate = jobs.integer(4) - kStoredNumberBase;
    blocks[block_index(jobs.integer(0))].jobs.push_back(
        {jobs.text(1), jobs.text(2), jobs.text(3),
         static_cast<std::size_t>(std::max<std::int64_t>(replicate, 0))});
  }
  return blocks;
}

void ResultsDatabase::register_published(const std::string& study,
                                         const std::optional<PublishedRecord>& record) {
  Transaction transaction(*this);
  connection_->prepare("DELETE FROM study_published WHERE study = ?1").bind(1, study).run();
  if (record) {
    connection_
        ->prepare(
            "INSERT INTO study_published (study, source, note, scope) VALUES (?1, ?2, ?3, ?4)")
        .bind(1, study)
        .bind(2, record->source)
        .bind(3, record->note)
        .bind(4, record->scope)
        .run();
    for (std::size_t k = 0; k < record->findings.size(); ++k) {
      const PublishedFindingRecord& f = record->findings[k];
      connection_
          ->prepare(
              "INSERT INTO published_findings (study, position, block, block_label, factor, "
              "kind, index_name, level_text, reference_text, given_json, value, quote, "
              "where_text) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)")
          .bind(1, study)
          .bind(2, static_cast<std::int64_t>(k))
          .bind(3, static_cast<std::int64_t>(f.block) + kStoredNumberBase)
          .bind(4, f.block_label)
          .bind(5, f.factor)
          .bind(6, f.kind)
          .bind(7, f.index_name)
          .bind(8, f.level)
          .bind(9, f.reference)
          .bind(10, f.given_json)
          .bind(11, f.value)
          .bind(12, f.quote)
          .bind(13, f.where)
          .run();
    }
  }
  transaction.commit();
}

std::optional<PublishedRecord> ResultsDatabase::published(const std::string& study) const {
  std::optional<PublishedRecord> record;
  {
    Statement statement =
        connection_->prepare("SELECT source, note, scope FROM study_published WHERE study = ?1");
    statement.bind(1, study);
    if (!statement.step()) return std::nullopt;
    record = PublishedRecord{statement.text(0), statement.text(1), statement.text(2), {}};
  }
  Statement findings = connection_->prepare(
      "SELECT block, block_label, factor, kind, index_name, level_text, reference_text, "
      "given_json, value, quote, where_text FROM published_findings WHERE study = ?1 ORDER BY "
      "position");
  findings.bind(1, study);
  while (findings.step()) {
    const auto optional_text = [&](int column) {
      return findings.is_null(column) ? std::nullopt
                                      : std::optional<std::string>(findings.text(column));
    };
    record->findings.push_back({static_cast<std::size_t>(std::max<std::int64_t>(
                                    findings.integer(0) - kStoredNumberBase, 0)),
                                findings.text(1), findings.text(2), findings.text(3),
                                findings.text(4), optional_text(5), optional_text(6),
                                findings.text(7), findings.optional_real(8), findings.text(9),
                                findings.text(10)});
  }
  return record;
}

}  // namespace store
