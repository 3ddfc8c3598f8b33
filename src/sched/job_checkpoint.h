#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "job/drum_run.h"
#include "store/checkpoint_file.h"
#include "study/study_spec.h"

namespace sched {

// A job's resume state as the checkpoint file keeps it, and back.
store::Checkpoint to_checkpoint(const study::StudyJob& job, const job::JobResumeState& state);
job::JobResumeState from_checkpoint(const store::Checkpoint& checkpoint);

// The hash of the job's resolved spec that its checkpoints carry.
std::string spec_hash(const study::StudyJob& job);

// The newest usable checkpoint of the job in `folder`, with the reasons newer files were passed
// over (empty state: start from the beginning).
struct ResumePoint {
  std::optional<job::JobResumeState> state;
  std::vector<std::string> problems;
};
ResumePoint find_resume_point(const study::StudyJob& job, const std::filesystem::path& folder);

// Where the job's newest usable checkpoint in `folder` resumes, read from its cursor alone: the
// resume state without the engine's (empty), for the coordinator to check against the database.
// None without a checkpoint; why files were passed over is the worker's to report.
std::optional<job::JobResumeState> find_resume_cursor(const study::StudyJob& job,
                                                      const std::filesystem::path& folder);

}  // namespace sched
