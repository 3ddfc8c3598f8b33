#include "study/published_findings.h"

#include <algorithm>

#include "core/printable.h"
#include "study/study_spec.h"

namespace study {

namespace {

using nlohmann::json;

std::string level_list(const std::vector<json>& levels) {
  std::string out;
  for (const auto& level : levels) out += (out.empty() ? "" : ", ") + level.dump();
  return drumix::printable(out, 300);
}

// The block's own spelling of `value` (json compares 60 and 60.0 equal, as the design's job ids
// do), or nullptr.
const json* find_level(const std::vector<json>& levels, const json& value) {
  const auto it = std::find(levels.begin(), levels.end(), value);
  return it == levels.end() ? nullptr : &*it;
}

const std::vector<json>* factor_levels(const DesignBlock& block, const std::string& factor) {
  for (const auto& [path, levels] : block.factors) {
    if (path == factor) return &levels;
  }
  return nullptr;
}

// Which keys each kind takes beside block, factor, kind, index, given, quote and where: a key
// of another kind is a mistake the schema alone does not catch.
const std::vector<std::string>& own_keys(PublishedFinding::Kind kind) {
  static const std::vector<std::string> kChange = {"level", "reference", "value"};
  static const std::vector<std::string> kOptimum = {"level"};
  static const std::vector<std::string> kBound = {"max_percent"};
  switch (kind) {
    case PublishedFinding::Kind::kPercentChange:
      return kChange;
    case PublishedFinding::Kind::kOptimum:
      return kOptimum;
    case PublishedFinding::Kind::kSpreadBound:
      return kBound;
  }
  return kChange;
}

PublishedFinding::Kind kind_of(const std::string& text) {
  if (text == "optimum") return PublishedFinding::Kind::kOptimum;
  if (text == "spread_bound") return PublishedFinding::Kind::kSpreadBound;
  return PublishedFinding::Kind::kPercentChange;
}

}  // namespace

std::string to_string(PublishedFinding::Kind kind) {
  switch (kind) {
    case PublishedFinding::Kind::kPercentChange:
      return "percent_change";
    case PublishedFinding::Kind::kOptimum:
      return "optimum";
    case PublishedFinding::Kind::kSpreadBound:
      return "spread_bound";
  }
  return "percent_change";
}

std::string to_string(Published::Scope scope) {
  return scope == Published::Scope::kNumbers ? "numbers" : "signs_and_rankings";
}

Published read_published(const JsonDocument& document, const std::vector<DesignBlock>& blocks,
                         const std::map<std::string, json>& reference_levels,
                         const std::string& report_index) {
  const json& section = document.root.at("published");
  Published published;
  published.source = section["source"].get<std::string>();
  published.note = section.value("note", "");
  published.scope = section.value("scope", "numbers") == "signs_and_rankings"
                        ? Published::Scope::kSignsAndRankings
                        : Published::Scope::kNumbers;
  const json& findings = section["findings"];
  for (std::size_t k = 0; k < findings.size(); ++k) {
    const json& f = findings[k];
    const std::string n = std::to_string(k);
    const auto at = [&](const std::string& key) {
      return json_pointer({"published", "findings", n, key});
    };
    PublishedFinding finding;
    finding.kind = kind_of(f["kind"].get<std::string>());
    for (const char* key : {"level", "reference", "value", "max_percent"}) {
      const auto& keys = own_keys(finding.kind);
      if (f.contains(key) && std::find(keys.begin(), keys.end(), key) == keys.end()) {
        fail_at(document, at(key),
                std::string("not a field of a ") + to_string(finding.kind) + " finding");
      }
    }
    // The block by its label; an ambiguous label cannot name one.
    const std::string label = f["block"].get<std::string>();
    std::vector<std::size_t> matches;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (blocks[b].label == label) matches.push_back(b);
    }
    if (matches.empty()) {
      std::string labels;
      for (const auto& b : blocks) labels += (labels.empty() ? "\"" : ", \"") + b.label + "\"";
      fail_at(document, at("block"),
              "no design block is labelled \"" + drumix::printable(label, 100) +
                  "\" (the blocks: " + drumix::printable(labels, 300) + ")");
    }
    if (matches.size() > 1) {
      fail_at(document, at("block"),
              "several design blocks are labelled \"" + drumix::printable(label, 100) +
                  "\": give them distinct labels");
    }
    finding.block = matches.front();
    const DesignBlock& block = blocks[finding.block];
    finding.factor = f["factor"].get<std::string>();
    const std::vector<json>* levels = factor_levels(block, finding.factor);
    if (levels == nullptr) {
      std::string names;
      for (const auto& [path, l] : block.factors) names += (names.empty() ? "" : ", ") + path;
      fail_at(document, at("factor"),
              "not a factor of the block \"" + drumix::printable(label, 100) +
                  "\" (its factors: " + names + ")");
    }
    finding.index = f.value("index", report_index);
    const auto level_at = [&](const std::string& key) -> json {
      const json* level = find_level(*levels, f[key]);
      if (level == nullptr) {
        fail_at(document, at(key),
                drumix::printable(f[key].dump(), 100) + " is not a level of " + finding.factor +
                    " in the block \"" + drumix::printable(label, 100) +
                    "\" (its levels: " + level_list(*levels) + ")");
      }
      return *level;
    };
    if (f.contains("level")) finding.level = level_at("level");
    if (finding.kind == PublishedFinding::Kind::kPercentChange) {
      if (f.contains("reference")) {
        finding.reference = level_at("reference");
      } else {
        const auto it = reference_levels.find(finding.factor);
        const json* study_reference =
            it == reference_levels.end() ? nullptr : find_level(*levels, it->second);
        finding.reference = study_reference ? *study_reference : levels->front();
      }
      if (finding.reference == finding.level) {
        fail_at(document, at(f.contains("reference") ? "reference" : "level"),
                "the level is its own reference (" + finding.level.dump() +
                    "): a change needs two levels");
      }
      finding.value = f["value"].get<double>();
    }
    if (finding.kind == PublishedFinding::Kind::kSpreadBound) {
      finding.value = f["max_percent"].get<double>();
    }
    if ((finding.kind != PublishedFinding::Kind::kPercentChange) && levels->size() < 2) {
      fail_at(document, at("factor"),
              finding.factor + " takes one level in the block \"" + drumix::printable(label, 100) +
                  "\": there is nothing to rank or spread");
    }
    // The other factors: each one named in "given" must be the block's, at one of its levels;
    // each one with several levels must be named, so that the finding is about one group.
    const json given = f.value("given", json::object());
    for (const auto& [path, value] : given.items()) {
      const std::string pointer = json_pointer({"published", "findings", n, "given", path});
      if (path == finding.factor) {
        fail_at(document, pointer, "the finding's own factor cannot be held fixed");
      }
      const std::vector<json>* other = factor_levels(block, path);
      if (other == nullptr) {
        fail_at(document, pointer,
                "not a factor of the block \"" + drumix::printable(label, 100) + "\"");
      }
      if (find_level(*other, value) == nullptr) {
        fail_at(document, pointer,
                drumix::printable(value.dump(), 100) + " is not a level of " + path +
                    " in the block \"" + drumix::printable(label, 100) +
                    "\" (its levels: " + level_list(*other) + ")");
      }
    }
    for (const auto& [path, other] : block.factors) {
      if (path == finding.factor) continue;
      if (given.contains(path)) {
        finding.given.emplace_back(path, *find_level(other, given[path]));
      } else if (other.size() > 1) {
        fail_at(document, json_pointer({"published", "findings", n}),
                "the block \"" + drumix::printable(label, 100) + "\" also varies " + path +
                    ": say at which of its levels the finding holds, e.g. \"given\": {\"" + path +
                    "\": " + drumix::printable(other.front().dump(), 100) + "}");
      }
    }
    finding.quote = f.value("quote", "");
    finding.where = f.value("where", "");
    published.findings.push_back(std::move(finding));
  }
  return published;
}

}  // namespace study
