#include "sched/job_checkpoint.h"

#include "core/version.h"
#include "study/job_id.h"

namespace sched {

std::string spec_hash(const study::StudyJob& job) {
  return study::sha256_hex(study::canonical_numbers(job.expanded.spec).dump());
}

store::Checkpoint to_checkpoint(const study::StudyJob& job, const job::JobResumeState& state) {
  store::Checkpoint c;
  c.job_id = job.expanded.id.full;
  c.spec_hash = spec_hash(job);
  c.model_version = drumix::kModelVersion;
  c.engine = state.engine;
  c.counters["next_sample"] = static_cast<std::int64_t>(state.next_sample);
  c.counters["next_snapshot"] = static_cast<std::int64_t>(state.next_snapshot);
  c.counters["next_wave"] = static_cast<std::int64_t>(state.next_wave);
  c.counters["placed_0"] = static_cast<std::int64_t>(state.placed[0]);
  c.counters["placed_1"] = static_cast<std::int64_t>(state.placed[1]);
  c.counters["filler_waves"] = state.filler_waves;
  c.counters["checked_rest"] = state.checked_rest ? 1 : 0;
  c.counters["settle_extensions"] = state.settle_extensions;
  c.values["rest_energy_at_rotation"] = state.rest_energy_at_rotation;
  c.values["max_initial_overlap"] = state.max_initial_overlap;
  c.values["step_seconds"] = state.step_seconds;
  c.values["sample_seconds"] = state.sample_seconds;
  c.values["snapshot_seconds"] = state.snapshot_seconds;
  return c;
}

namespace {

// The job's cursor as a checkpoint keeps it (every field of the resume state but the engine's);
// a name a checkpoint lacks reads as 0.
job::JobResumeState from_cursor(const std::map<std::string, std::int64_t>& counters,
                                const std::map<std::string, double>& values) {
  const auto counter = [&](const char* name) {
    const auto it = counters.find(name);
    return it == counters.end() ? std::int64_t{0} : it->second;
  };
  const auto value = [&](const char* name) {
    const auto it = values.find(name);
    return it == values.end() ? 0.0 : it->second;
  };
  job::JobResumeState s;
  s.next_sample = static_cast<std::uint64_t>(counter("next_sample"));
  s.next_snapshot = static_cast<std::uint64_t>(counter("next_snapshot"));
  s.next_wave = static_cast<std::uint64_t>(counter("next_wave"));
  s.placed = {static_cast<std::size_t>(counter("placed_0")),
              static_cast<std::size_t>(counter("placed_1"))};
  s.filler_waves = static_cast<int>(counter("filler_waves"));
  s.checked_rest = counter("checked_rest") != 0;
  s.settle_extensions = static_cast<int>(counter("settle_extensions"));
  s.rest_energy_at_rotation = value("rest_energy_at_rotation");
  s.max_initial_overlap = value("max_initial_overlap");
  s.step_seconds = value("step_seconds");
  s.sample_seconds = value("sample_seconds");
  s.snapshot_seconds = value("snapshot_seconds");
  return s;
}

}  // namespace

job::JobResumeState from_checkpoint(const store::Checkpoint& c) {
  job::JobResumeState s = from_cursor(c.counters, c.values);
  s.engine = c.engine;
  return s;
}

ResumePoint find_resume_point(const study::StudyJob& job, const std::filesystem::path& folder) {
  ResumePoint point;
  const auto load = store::load_newest_checkpoint(folder, job.expanded.id.full, spec_hash(job));
  point.problems = load.problems;
  if (load.checkpoint) point.state = from_checkpoint(*load.checkpoint);
  return point;
}

std::optional<job::JobResumeState> find_resume_cursor(const study::StudyJob& job,
                                                      const std::filesystem::path& folder) {
  const auto load =
      store::load_newest_checkpoint_cursor(folder, job.expanded.id.full, spec_hash(job));
  if (!load.cursor) return std::nullopt;
  return from_cursor(load.cursor->counters, load.cursor->values);
}

}  // namespace sched
