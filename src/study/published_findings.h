#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/json_document.h"

namespace study {

struct DesignBlock;

// One result a published source reports about a block of the study's design, for `drumix
// report` to set beside its own (comparison.md, docs/comparison.md).
struct PublishedFinding {
  enum class Kind {
    kPercentChange,  // the % change of the block's mean index at `level` against `reference`
    kOptimum,        // `level` gives the highest mean index
    kSpreadBound,    // (max - min) / mean of the level means is at most `value` %
  };
  Kind kind = Kind::kPercentChange;
  std::size_t block = 0;  // index into Study::blocks
  std::string factor;
  std::string index;  // the index it is about (default the study's report index)
  // Levels as the block lists them (the design's spelling, so 60.0 in a finding is the block's
  // 60): `level` for percent_change and optimum, `reference` for percent_change.
  nlohmann::json level;
  nlohmann::json reference;
  // The levels of the block's other factors the finding holds at, in block order: every other
  // factor with several levels is named, so the comparison is within one group of cases.
  std::vector<std::pair<std::string, nlohmann::json>> given;
  double value = 0.0;  // [%]: the change (percent_change) or the bound (spread_bound)
  std::string quote;
  std::string where;  // where the source says it ("abstract", "conclusions", "Table 3")
};

// The study file's "published" section.
struct Published {
  std::string source;  // the citation
  std::string note;
  // Whether the source's numbers can be compared with this study's, or only their signs and
  // rankings (a scaled study: its drum, beads or run length are not the source's).
  enum class Scope { kNumbers, kSignsAndRankings } scope = Scope::kNumbers;
  std::vector<PublishedFinding> findings;
};

std::string to_string(PublishedFinding::Kind kind);  // "percent_change", "optimum", ...
std::string to_string(Published::Scope scope);       // "numbers", "signs_and_rankings"

// Reads the "published" section of a study the schema has accepted, checking each finding
// against the design: its block (by label), factor, levels and "given" must exist there. A
// missing reference is the study's reference level for the factor when the block has it, else
// the block's first level (as the report's block tables take it). Throws drumix::Error at the
// finding's JSON pointer ("FILE: /published/findings/3/level: ...").
Published read_published(const JsonDocument& document, const std::vector<DesignBlock>& blocks,
                         const std::map<std::string, nlohmann::json>& reference_levels,
                         const std::string& report_index);

}  // namespace study
