#pragma once

#include <string>
#include <vector>

#include "store/results_database.h"
#include "study/study_spec.h"

namespace sched {

// The study's database: `db` if given, else results/<study>/study.sqlite (folder created).
std::string database_path(const study::Study& study, const std::string& db);

// The folder of a study job's files: results/<study>/jobs/<id> (checkpoints, samples.csv, ...).
std::string job_folder(const study::Study& study, const study::StudyJob& job);

// Registers the study and all its jobs (new ones pending; finished ones keep their results), in
// one transaction. Jobs listed under the study by an earlier version of its design are unlisted
// (kept in the database with their results); returns their ids.
std::vector<std::string> register_study(store::ResultsDatabase& database,
                                        const study::Study& study);

// A factor value as the database keeps it: text, and a number when it is one.
store::JobFactor job_factor(const std::string& path, const nlohmann::json& value);

}  // namespace sched
