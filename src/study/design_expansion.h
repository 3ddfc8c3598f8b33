#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/job_id.h"

namespace study {

// One factor setting: a dotted path into the job spec ("bed.dispersity", "rotation.rpm") and a
// JSON value. Kept as a vector, in the order the study file wrote them.
using FactorValues = std::vector<std::pair<std::string, nlohmann::json>>;

// A job of a study after expansion: a resolved spec, its content id, and where it came from.
struct ExpandedJob {
  JobId id;
  std::string label;                // the first label it was given
  std::vector<std::string> labels;  // every label, in design order (the first is `label`)
  std::vector<std::size_t> blocks;  // index of the design block of each entry of `labels`
  // Per entry of `labels`: the case's label without the replicate, and the replicate (0 first).
  std::vector<std::string> case_labels;
  std::vector<std::size_t> replicates;
  // Factor settings of every case merged into this job, first value of each path kept (later
  // ones resolve to the same spec, or the ids would differ), in order of first appearance.
  FactorValues factors;
  nlohmann::json spec;  // the resolved job spec (every default filled in) the id was computed on
};

// What design expansion needs from the job loader, which knows the job schema.
struct ExpansionContext {
  std::string file;                        // the study file, for error messages
  std::string design_pointer = "/design";  // JSON pointer of the design array in the file

  // Checks a factor path against the job schema: std::nullopt if the job has that setting, or
  // the problem ("no such job setting"), reported at the factor's pointer. When given, objects
  // missing on the way to an accepted path are created in the job. When empty, a factor may only
  // set a path whose parent objects all exist in the base job.
  std::function<std::optional<std::string>(const std::string& path)> check_path;

  // Fills every default and canonicalises a job (names resolved, units normalised); throws
  // drumix::Error for an invalid job. Required.
  std::function<nlohmann::json(const nlohmann::json& job)> resolve;

  // The engine's model version, hashed into every job id.
  std::string model_version;

  // Replicates of every case (the study's "replicates"); a block's own "replicates" overrides it.
  std::size_t replicates = 1;
};

inline constexpr std::size_t kMaxReplicates = 100;

// The seed of replicate `replicate` (0-based) of a case whose spec has `seed`: replicate 0 keeps
// it (so a study that asks for more replicates later reuses the jobs it ran), replicate r >= 1
// runs with SplitMix64(seed + r * 0x9E3779B97F4A7C15) cut to its low 53 bits.
std::uint64_t replicate_seed(std::uint64_t seed, std::size_t replicate);

// Expands a study design into its distinct jobs, in design order.
//
// `design` is an array of blocks (nlohmann::ordered_json so that factors keep the order they are
// written in):
//   {"label"?: text, "factors": {PATH: [levels...], ...}, "case_labels"?: [text, ...]}
//     a full factorial, generated row-major with the first factor varying slowest; case_labels,
//     when present, has one entry per generated case.
//   {"label"?: text, "cases": [{"label"?: text, "set": {PATH: value, ...}}, ...]}
//     an explicit list of cases.
// Either may hold "replicates": N (1 to kMaxReplicates; default context.replicates): each case
// then becomes N jobs, replicate r with the seed replicate_seed(seed, r) and the label
// "<case>, replicate <r + 1>" (the case's own label when N is 1). One case's own count overrides
// its block's: "case_replicates": {label: N} in a factorial block, "replicates": N in an entry of
// a case list.
// A case without a label is named from its factor values ("drum=C, rotation.rpm=16"), after the
// block's label when it has one. Each case copies `base_job`, sets its factor paths, is resolved
// and hashed; cases with the same id are one job (see ExpandedJob). Throws drumix::Error located
// at the offending value, e.g. "FILE: /design/1/factors/rotation.rpm: levels must be a non-empty
// array"; an error thrown by `resolve` is reported at the case (an explicit case's pointer, a
// factorial's block) with the case's label: "FILE: /design/1/cases/3: case \"x\": <error>".
std::vector<ExpandedJob> expand_design(const nlohmann::json& base_job,
                                       const nlohmann::ordered_json& design,
                                       const ExpansionContext& context);

// Sets a dotted `path` of `job` to `value`. Intermediate objects that are missing are created when
// `create_missing`; otherwise a missing one is an error. A numeric segment indexes an array that
// exists. Throws drumix::Error(where, ...) naming the part of the path at fault.
void set_job_path(nlohmann::json& job, const std::string& path, const nlohmann::json& value,
                  bool create_missing, const std::string& where);

}  // namespace study
