#include "study/study_spec.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/version.h"
#include "study/embedded_schemas.h"
#include "study/json_document.h"
#include "study/safe_name.h"

namespace study {

namespace {

using nlohmann::json;

// The schema node of a dotted path, following $ref into the definitions and oneOf branches.
const json* schema_node(const json& schema, const json& node, const std::string& piece) {
  const auto follow = [&](const json& n) -> const json* {
    if (n.contains("$ref")) {
      const std::string ref = n["$ref"].get<std::string>();  // "#/definitions/drum"
      return &schema["definitions"][ref.substr(ref.rfind('/') + 1)];
    }
    return &n;
  };
  const json* here = follow(node);
  if (here->contains("properties") && (*here)["properties"].contains(piece)) {
    return follow((*here)["properties"][piece]);
  }
  if (here->contains("oneOf")) {
    for (const auto& branch : (*here)["oneOf"]) {
      const json* b = follow(branch);
      if (b->contains("properties") && (*b)["properties"].contains(piece)) {
        return follow((*b)["properties"][piece]);
      }
    }
  }
  return nullptr;
}

}  // namespace

bool is_job_setting(const std::string& path) {
  static const json schema = json::parse(job_schema_text());
  const json* node = &schema;
  std::stringstream pieces(path);
  std::string piece;
  bool any = false;
  while (std::getline(pieces, piece, '.')) {
    if (piece.empty()) return false;
    node = schema_node(schema, *node, piece);
    if (!node) return false;
    any = true;
  }
  return any;
}

namespace {

// The blocks of a design the schema has accepted (expand_design checks the rest).
std::vector<DesignBlock> design_blocks(const nlohmann::ordered_json& design,
                                       std::size_t replicates) {
  std::vector<DesignBlock> blocks;
  for (const auto& b : design) {
    DesignBlock block;
    block.label = b.contains("label") ? b["label"].get<std::string>()
                                      : "block " + std::to_string(blocks.size() + 1);
    block.replicates = b.contains("replicates") && b["replicates"].is_number_unsigned()
                           ? b["replicates"].get<std::size_t>()
                           : replicates;
    const auto level_list = [&](const std::string& path) -> std::vector<json>& {
      for (auto& [factor, levels] : block.factors) {
        if (factor == path) return levels;
      }
      return block.factors.emplace_back(path, std::vector<json>{}).second;
    };
    if (b.contains("factors")) {
      block.kind = DesignBlock::Kind::kFactorial;
      for (const auto& [path, levels] : b["factors"].items()) {
        auto& list = level_list(path);
        if (!levels.is_array()) continue;
        for (const auto& level : levels) list.push_back(json::parse(level.dump()));
      }
    } else {
      block.kind = DesignBlock::Kind::kCases;
      for (const auto& c : b.value("cases", nlohmann::ordered_json::array())) {
        if (!c.contains("set")) continue;
        for (const auto& [path, value] : c["set"].items()) {
          auto& list = level_list(path);
          const json level = json::parse(value.dump());
          if (std::find(list.begin(), list.end(), level) == list.end()) list.push_back(level);
        }
      }
    }
    blocks.push_back(std::move(block));
  }
  return blocks;
}

}  // namespace

Study load_study(const std::string& path) {
  JsonDocument document = read_json_file(path);
  validate(document, study_schema_text());
  const json& root = document.root;
  Study study;
  study.file = path;
  study.name = root["name"].get<std::string>();
  if (const std::string problem = name_problem(study.name); !problem.empty()) {
    fail_at(document, "/name", problem);
  }
  study.description = root.value("description", "");
  {
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    study.text = text.str();
  }
  if (root.contains("report")) {
    study.report_index = root["report"].value("index", study.report_index);
    study.report_region = root["report"].value("region", study.report_region);
  }
  json base = root["base_job"];
  if (!base.contains("kind")) base["kind"] = "drum";
  // The base job alone must be a valid job: its errors are reported at /base_job.
  const DrumJob base_resolved = resolve_drum_job(document, base, "/base_job");

  std::map<std::string, DrumJob> resolved_jobs;
  ExpansionContext context;
  context.file = path;
  context.model_version = drumix::kModelVersion;
  context.replicates = root.value("replicates", std::size_t{1});
  context.check_path = [](const std::string& factor) -> std::optional<std::string> {
    if (factor == "kind" || factor == "name" || factor == "description") {
      return "not a factor (a label, not a setting)";
    }
    if (!is_job_setting(factor)) return "no such job setting (see schemas/job.schema.json)";
    return std::nullopt;
  };
  context.resolve = [&](const json& job) {
    DrumJob resolved = resolve_drum_job(document, job, "/base_job");
    const std::string id = compute_job_id(resolved.resolved, drumix::kModelVersion).full;
    const json spec = resolved.resolved;
    resolved_jobs.emplace(id, std::move(resolved));
    return spec;
  };
  // Factors keep the order they are written in.
  const auto ordered_root = nlohmann::ordered_json::parse(study.text);
  study.blocks = design_blocks(ordered_root["design"], context.replicates);
  const auto expanded = expand_design(base, ordered_root["design"], context);
  for (const auto& e : expanded) {
    for (const auto& [factor, value] : e.factors) {
      if (std::find(study.factors.begin(), study.factors.end(), factor) == study.factors.end()) {
        study.factors.push_back(factor);
      }
    }
    StudyJob job{e, resolved_jobs.at(e.id.full), 0.0};
    job.job.name = e.label;
    const double particles = static_cast<double>(job.job.bed.counts[0] + job.job.bed.counts[1]);
    job.estimated_core_hours = particles * static_cast<double>(job.job.total_steps()) /
                               kEstimatedParticleStepsPerSecond / 3600.0;
    study.jobs.push_back(std::move(job));
  }
  // What the report and the findings are about must be something the jobs sample, or the report
  // says "not run" of finished jobs.
  std::set<std::string> indices;
  for (const auto& job : study.jobs) {
    for (const auto& name : job.job.mixing_index_names()) indices.insert(name);
  }
  const auto listed = [](const auto& names) {
    std::string text;
    for (const auto& n : names) text += (text.empty() ? "" : ", ") + std::string(n);
    return text;
  };
  if (!indices.count(study.report_index)) {
    fail_at(document, "/report/index",
            "no job of the study samples '" + study.report_index + "' (they sample " +
                listed(indices) + ")");
  }
  if (std::find(kSampleRegions.begin(), kSampleRegions.end(), study.report_region) ==
      kSampleRegions.end()) {
    fail_at(document, "/report/region",
            "'" + study.report_region + "' is not a region jobs sample (" + listed(kSampleRegions) +
                ")");
  }
  // A drum named as a level replaces a scaled base drum whole: the level "ordinary" of a study
  // whose base drum is {"like": "C", "scale": 0.5} is the full-size drum, with some eight times
  // the beads. Said, since a scaled study that meant to keep its scale gets no error.
  if (base.contains("drum") && base["drum"].is_object() && base["drum"].contains("scale") &&
      base["drum"]["scale"] != 1) {
    std::set<std::string> warned;
    const double base_beads =
        static_cast<double>(base_resolved.bed.counts[0] + base_resolved.bed.counts[1]);
    for (const auto& job : study.jobs) {
      for (const auto& [factor, value] : job.expanded.factors) {
        if (factor != "drum" || !value.is_string() ||
            !warned.insert(value.get<std::string>()).second) {
          continue;
        }
        const double beads = static_cast<double>(job.job.bed.counts[0] + job.job.bed.counts[1]);
        study.warnings.push_back(fmt::format(
            "{}: the drum level \"{}\" is the full-size drum of jobs/drums/, not the base job's "
            "drum scaled by {}: {:.0f} beads against the base job's {:.0f}; give {{\"like\": "
            "\"{}\", \"scale\": {}}} to keep the scale",
            path, value.get<std::string>(), base["drum"]["scale"].dump(), beads, base_beads,
            value.get<std::string>(), base["drum"]["scale"].dump()));
      }
    }
  }
  if (root.contains("reference_levels")) {
    for (const auto& [factor, level] : root["reference_levels"].items()) {
      if (std::find(study.factors.begin(), study.factors.end(), factor) == study.factors.end()) {
        fail_at(document, json_pointer({"reference_levels", factor}), "not a factor of the design");
      }
      bool in_design = false;
      for (const auto& block : study.blocks) {
        for (const auto& [path, levels] : block.factors) {
          if (path != factor) continue;
          for (const auto& l : levels) in_design = in_design || l == level;
        }
      }
      if (!in_design) {
        fail_at(document, json_pointer({"reference_levels", factor}),
                level.dump() + " is not a level of " + factor + " in any block of the design");
      }
      study.reference_levels[factor] = level;
    }
  }
  if (root.contains("published")) {
    study.published =
        read_published(document, study.blocks, study.reference_levels, study.report_index);
    for (std::size_t k = 0; k < study.published->findings.size(); ++k) {
      const std::string& index = study.published->findings[k].index;
      if (!indices.count(index)) {
        fail_at(
            document, "/published/findings/" + std::to_string(k) + "/index",
            "no job of the study samples '" + index + "' (they sample " + listed(indices) + ")");
      }
    }
  }
  return study;
}

}  // namespace study
