#include "store/results_database.h"

#include <algorithm>

#include "core/error.h"
#include "store/sqlite_connection.h"

namespace store {

void ResultsDatabase::register_study(const std::string& name, const std::string& file,
                                     const std::string& spec_json,
                                     const std::vector<std::string>& factors) {
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (std::find(factors.begin(), factors.begin() + static_cast<std::ptrdiff_t>(i), factors[i]) !=
        factors.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw drumix::Error(path(), "study " + name + " lists the factor " + factors[i] + " twice",
                          drumix::Error::Kind::kInternal);
    }
  }
  Transaction transaction(*this);
  connection_
      ->prepare(std::string("INSERT INTO studies (name, file, spec_json, created_at, updated_at) "
                            "VALUES (?1, ?2, ?3, ") +
                kSqlNow + ", " + kSqlNow +
                ") ON CONFLICT (name) DO UPDATE SET file = excluded.file, spec_json = "
                "excluded.spec_json, updated_at = excluded.updated_at")
      .bind(1, name)
      .bind(2, file)
      .bind(3, spec_json)
      .run();
  connection_->prepare("DELETE FROM study_factors WHERE study = ?1").bind(1, name).run();
  for (std::size_t i = 0; i < factors.size(); ++i) {
    connection_->prepare("INSERT INTO study_factors (study, factor, position) VALUES (?1, ?2, ?3)")
        .bind(1, name)
        .bind(2, factors[i])
        .bind(3, static_cast<std::int64_t>(i))
        .run();
  }
  rebuild_jobs_wide(*connection_);
  transaction.commit();
}

namespace {
StudyRecord read_study(const Statement& statement) {
  return StudyRecord{statement.text(0), statement.text(1), statement.text(2), statement.text(3),
                     statement.text(4)};
}
}  // namespace

std::optional<StudyRecord> ResultsDatabase::study(const std::string& name) const {
  Statement statement = connection_->prepare(
      "SELECT name, file, spec_json, created_at, updated_at FROM studies WHERE name = ?1");
  statement.bind(1, name);
  if (!statement.step()) return std::nullopt;
  return read_study(statement);
}

std::vector<StudyRecord> ResultsDatabase::studies() const {
  Statement statement = connection_->prepare(
      "SELECT name, file, spec_json, created_at, updated_at FROM studies ORDER BY rowid");
  std::vector<StudyRecord> out;
  while (statement.step()) out.push_back(read_study(statement));
  return out;
}

std::vector<std::string> ResultsDatabase::study_factors(const std::string& name) const {
  Statement statement =
      connection_->prepare("SELECT factor FROM study_factors WHERE study = ?1 ORDER BY position");
  statement.bind(1, name);
  std::vector<std::string> out;
  while (statement.step()) out.push_back(statement.text(0));
  return out;
}

}  // namespace store
