#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/design_expansion.h"
#include "study/drum_job.h"
#include "study/published_findings.h"

namespace study {

// A job of a study: where it came from in the design and the drum job it runs.
struct StudyJob {
  ExpandedJob expanded;
  DrumJob job;
  double estimated_core_hours = 0.0;
  std::string id() const { return expanded.id.short_id(); }
};

// One block of a study's design, as written: a full factorial or a list of cases, with the
// levels each factor takes in it (a factorial's levels as listed; a case list's, the distinct
// values its cases set, in case order).
struct DesignBlock {
  std::string label;  // as given, else "block N" (1-based)
  enum class Kind { kFactorial, kCases } kind = Kind::kFactorial;
  std::vector<std::pair<std::string, std::vector<nlohmann::json>>> factors;  // path -> levels
  std::size_t replicates = 1;  // runs of each case (its own, else the study's "replicates")
};

// A study file (schemas/study.schema.json), validated and expanded.
struct Study {
  std::string file;
  std::string name;
  std::string description;
  std::string text;                  // the file's content, kept in the database
  std::vector<std::string> factors;  // every factor path of the design, first appearance order
  std::map<std::string, nlohmann::json> reference_levels;
  std::string report_index = "nn";
  std::string report_region = "all";
  std::vector<DesignBlock> blocks;     // in design order; StudyJob::expanded.blocks index them
  std::vector<StudyJob> jobs;          // distinct jobs, in design order
  std::optional<Published> published;  // what a source reports about the design
  // What validate and plan say, though the study is valid: a choice that is likely a mistake.
  std::vector<std::string> warnings;
  std::string results_folder() const { return "results/" + name; }
};

// The engine's throughput the plan's estimates assume [particle-steps per second and core]: the
// whole protocol (fill, settle, rotation, sampling) of the study's largest bed, bi-disperse
// configuration C, by bench/drum_protocol_vs_liggghts.sh on one core of a 2-core AMD EPYC VM,
// 2026-12-24: 1.42e7 (mono plain 1.52e7), rounded down (docs/cluster.md, docs/benchmarks.md).
inline constexpr double kEstimatedParticleStepsPerSecond = 1.4e7;

// Reads, validates (schema; then the base job and every case as a drum job; factor paths against
// the job schema) and expands a study. Throws drumix::Error "FILE: /json/pointer: problem".
Study load_study(const std::string& path);

// Whether a dotted job path ("rotation.rpm") names a setting of schemas/job.schema.json.
bool is_job_setting(const std::string& path);

}  // namespace study
