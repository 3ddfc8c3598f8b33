#include "study/design_expansion.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <string_view>

#include "core/error.h"
#include "study/json_document.h"

namespace study {

namespace {

// A factorial of this many cases is a typo (a level list pasted twice, a wrong factor), not a
// study: refuse it before allocating the cases. Every case is resolved (about 1 ms each), so this
// also bounds how long `validate` takes: about 10 s (docs/limits.md).
constexpr std::size_t kMaxCasesPerBlock = 10000;
constexpr std::size_t kMaxCasesPerStudy = 10000;

// "~" and "/" escaped as RFC 6901 says: json_pointer() of one piece, without its leading "/".
std::string escape_pointer_piece(std::string_view piece) {
  return json_pointer({std::string(piece)}).substr(1);
}

struct Location {
  const ExpansionContext& context;

  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    throw drumix::Error(context.file.empty() ? pointer : context.file + ": " + pointer, message);
  }
  std::string where(const std::string& pointer) const {
    return context.file.empty() ? pointer : context.file + ": " + pointer;
  }
};

// A case before resolution: its label, factor settings and the pointer errors are reported at.
struct Case {
  std::string label;
  FactorValues factors;
  std::vector<std::string> factor_pointers;  // one per factor
  std::vector<std::string> level_pointers;   // one per factor: where its value is written
  std::size_t block = 0;
  std::string pointer;
  std::size_t replicates = 0;  // the case's own count; 0: the block's, else the study's
};

std::string describe_value(const nlohmann::json& value) {
  return value.is_string() ? value.get<std::string>() : value.dump();
}

std::string describe_factors(const FactorValues& factors) {
  std::string text;
  for (const auto& [path, value] : factors) {
    if (!text.empty()) text += ", ";
    text += path + "=" + describe_value(value);
  }
  return text;
}

std::string default_label(const std::string& block_label, const FactorValues& factors) {
  const std::string values = describe_factors(factors);
  if (block_label.empty()) return values.empty() ? std::string("base job") : values;
  return values.empty() ? block_label : block_label + " (" + values + ")";
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> pieces;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    pieces.push_back(
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return pieces;
}

// Checks a factor path's spelling and, through the caller's callback, its meaning; and that no two
// paths of one case set the same setting or one inside the other ("rotation" and "rotation.rpm"),
// where the result would depend on the order they are applied in.
void check_factor_paths(const std::vector<std::pair<std::string, std::string>>& paths_and_pointers,
                        const Location& at) {
  for (std::size_t i = 0; i < paths_and_pointers.size(); ++i) {
    const auto& [path, pointer] = paths_and_pointers[i];
    for (const auto& piece : split_path(path)) {
      if (piece.empty()) at.fail(pointer, "not a factor path (dotted names such as rotation.rpm)");
    }
    if (at.context.check_path) {
      if (auto problem = at.context.check_path(path)) at.fail(pointer, *problem);
    }
    for (std::size_t j = 0; j < i; ++j) {
      const std::string& other = paths_and_pointers[j].first;
      const bool same = other == path;
      const bool nested =
          (path.size() > other.size() && path.compare(0, other.size(), other) == 0 &&
           path[other.size()] == '.') ||
          (other.size() > path.size() && other.compare(0, path.size(), path) == 0 &&
           other[path.size()] == '.');
      if (same) at.fail(pointer, "the factor " + path + " is set twice in this block");
      if (nested) at.fail(pointer, "the factors " + other + " and " + path + " overlap");
    }
  }
}

// Labels are printed by plan and status and written into tables and figures: a control
// character (an escape sequence, a carriage return) would rewrite the user's terminal or break
// the file around it.
void check_label_text(const std::string& label, const std::string& pointer, const Location& at) {
  for (const char c : label) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      at.fail(pointer, fmt::format("contains the control character U+{:04X}: labels are printed "
                                   "text",
                                   static_cast<unsigned>(byte)));
    }
  }
}

std::string optional_label(const nlohmann::ordered_json& object, const std::string& pointer,
                           const Location& at) {
  const auto it = object.find("label");
  if (it == object.end()) return {};
  if (!it->is_string() || it->get<std::string>().empty()) {
    at.fail(pointer + "/label", "must be a non-empty string");
  }
  check_label_text(it->get<std::string>(), pointer + "/label", at);
  return it->get<std::string>();
}

void refuse_unknown_keys(const nlohmann::ordered_json& object, const std::string& pointer,
                         std::initializer_list<std::string_view> known, const Location& at) {
  for (const auto& [key, value] : object.items()) {
    bool found = false;
    for (auto name : known) found = found || key == name;
    if (!found) at.fail(pointer + "/" + escape_pointer_piece(key), "unknown key");
  }
}

// A count of replicates written at `pointer`: a whole number from 1 to kMaxReplicates.
std::size_t replicate_count(const nlohmann::ordered_json& value, const std::string& pointer,
                            const Location& at) {
  if (!value.is_number_integer() || value.get<std::int64_t>() < 1 ||
      value.get<std::int64_t>() > static_cast<std::int64_t>(kMaxReplicates)) {
    at.fail(pointer, "must be a whole number from 1 to " + std::to_string(kMaxReplicates));
  }
  return value.get<std::size_t>();
}

// The replicates a block asks for ("replicates": N), else the study's.
std::size_t replicates_of(const nlohmann::ordered_json& block, const std::string& pointer,
                          std::size_t study_replicates, const Location& at) {
  const auto it = block.find("replicates");
  if (it == block.end()) return study_replicates;
  return replicate_count(*it, pointer + "/replicates", at);
}

std::vector<Case> factorial_cases(const nlohmann::ordered_json& block, std::size_t index,
                                  const std::string& pointer, const Location& at) {
  refuse_unknown_keys(block, pointer,
                      {"label", "factors", "case_labels", "replicates", "case_replicates"}, at);
  const std::string block_label = optional_label(block, pointer, at);
  const auto& factors = block.at("factors");
  const std::string factors_pointer = pointer + "/factors";
  if (!factors.is_object() || factors.empty()) {
    at.fail(factors_pointer, "must be a non-empty object of factor path → levels");
  }

  std::vector<std::pair<std::string, std::string>> paths;
  std::vector<std::vector<nlohmann::json>> levels;
  std::size_t count = 1;
  for (const auto& [path, values] : factors.items()) {
    const std::string factor_pointer = factors_pointer + "/" + escape_pointer_piece(path);
    if (!values.is_array() || values.empty()) {
      at.fail(factor_pointer, "levels must be a non-empty array");
    }
    paths.emplace_back(path, factor_pointer);
    levels.emplace_back(values.begin(), values.end());
    count *= values.size();
    if (count > kMaxCasesPerBlock) {
      at.fail(factors_pointer,
              "more than " + std::to_string(kMaxCasesPerBlock) + " cases (docs/limits.md)");
    }
  }
  check_factor_paths(paths, at);

  std::vector<std::string> case_labels;
  if (const auto it = block.find("case_labels"); it != block.end()) {
    const std::string labels_pointer = pointer + "/case_labels";
    if (!it->is_array()) at.fail(labels_pointer, "must be an array of labels");
    if (it->size() != count) {
      at.fail(labels_pointer, "has " + std::to_string(it->size()) + " labels for " +
                                  std::to_string(count) + " cases (one per case, row-major)");
    }
    for (std::size_t i = 0; i < it->size(); ++i) {
      if (!(*it)[i].is_string() || (*it)[i].get<std::string>().empty()) {
        at.fail(labels_pointer + "/" + std::to_string(i), "must be a non-empty string");
      }
      check_label_text((*it)[i].get<std::string>(), labels_pointer + "/" + std::to_string(i), at);
      case_labels.push_back((*it)[i].get<std::string>());
    }
  }

  // Row-major: the last factor varies fastest, as in a table written out by hand.
  std::vector<Case> cases;
  cases.reserve(count);
  std::vector<std::size_t> digit(levels.size(), 0);
  for (std::size_t n = 0; n < count; ++n) {
    Case c;
    c.block = index;
    c.pointer = pointer;
    for (std::size_t f = 0; f < levels.size(); ++f) {
      c.factors.emplace_back(paths[f].first, levels[f][digit[f]]);
      c.factor_pointers.push_back(paths[f].second);
      c.level_pointers.push_back(paths[f].second + "/" + std::to_string(digit[f]));
    }
    c.label = case_labels.empty() ? default_label(block_label, c.factors) : case_labels[n];
    cases.push_back(std::move(c));
    for (std::size_t f = levels.size(); f-- > 0;) {
      if (++digit[f] < levels[f].size()) break;
      digit[f] = 0;
    }
  }

  // "case_replicates": {label: N}: more runs of some cases than of the rest of the block (the
  // cases a finding rests on), each named by its label.
  if (const auto it = block.find("case_replicates"); it != block.end()) {
    const std::string counts_pointer = pointer + "/case_replicates";
    if (!it->is_object()) at.fail(counts_pointer, "must be an object of case label → replicates");
    for (const auto& item : it->items()) {
      // Names, not a structured binding: clang 14 (the fuzz build) lets no lambda capture one.
      const std::string& label = item.key();
      const auto& count = item.value();
      const std::string count_pointer = counts_pointer + "/" + escape_pointer_piece(label);
      const auto match =
          std::find_if(cases.begin(), cases.end(), [&](const Case& c) { return c.label == label; });
      if (match == cases.end()) {
        std::string known;
        for (const auto& c : cases) known += (known.empty() ? "'" : ", '") + c.label + "'";
        at.fail(count_pointer,
                "'" + label + "' is not a case of this block (its cases: " + known + ")");
      }
      match->replicates = replicate_count(count, count_pointer, at);
    }
  }
  return cases;
}

// Factor settings of another case of the same job: the first value of each path is kept.
void merge_factors(ExpandedJob& same, const FactorValues& factors) {
  for (const auto& [path, value] : factors) {
    bool known = false;
    for (const auto& existing : same.factors) known = known || existing.first == path;
    if (!known) same.factors.emplace_back(path, value);
  }
}

std::vector<Case> explicit_cases(const nlohmann::ordered_json& block, std::size_t index,
                                 const std::string& pointer, const Location& at) {
  refuse_unknown_keys(block, pointer, {"label", "cases", "replicates"}, at);
  const std::string block_label = optional_label(block, pointer, at);
  const auto& list = block.at("cases");
  if (!list.is_array() || list.empty()) at.fail(pointer + "/cases", "must be a non-empty array");

  std::vector<Case> cases;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string case_pointer = pointer + "/cases/" + std::to_string(i);
    const auto& entry = list[i];
    if (!entry.is_object()) at.fail(case_pointer, "must be an object {label, set}");
    refuse_unknown_keys(entry, case_pointer, {"label", "set", "replicates"}, at);
    const auto set = entry.find("set");
    if (set == entry.end()) at.fail(case_pointer, "has no \"set\" object of factor values");
    if (!set->is_object()) at.fail(case_pointer + "/set", "must be an object of path → value");

    Case c;
    c.block = index;
    c.pointer = case_pointer;
    std::vector<std::pair<std::string, std::string>> paths;
    for (const auto& [path, value] : set->items()) {
      paths.emplace_back(path, case_pointer + "/set/" + escape_pointer_piece(path));
      c.factors.emplace_back(path, nlohmann::json(value));
      c.factor_pointers.push_back(paths.back().second);
      c.level_pointers.push_back(paths.back().second);
    }
    check_factor_paths(paths, at);
    const std::string label = optional_label(entry, case_pointer, at);
    c.label = label.empty() ? default_label(block_label, c.factors) : label;
    if (const auto count = entry.find("replicates"); count != entry.end()) {
      c.replicates = replicate_count(*count, case_pointer + "/replicates", at);
    }
    cases.push_back(std::move(c));
  }
  return cases;
}

}  // namespace

std::uint64_t replicate_seed(std::uint64_t seed, std::size_t replicate) {
  if (replicate == 0) return seed;
  // SplitMix64 of seed + replicate: neighbouring replicates get unrelated seeds. Cut to 53 bits,
  // so the seed is exact wherever the spec goes (JSON readers that use doubles, SQLite REAL).
  std::uint64_t z = seed + static_cast<std::uint64_t>(replicate) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return z & ((1ull << 53) - 1);
}

void set_job_path(nlohmann::json& job, const std::string& path, const nlohmann::json& value,
                  bool create_missing, const std::string& where) {
  const std::vector<std::string> pieces = split_path(path);
  nlohmann::json* node = &job;
  std::string walked;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const std::string& piece = pieces[i];
    if (piece.empty()) throw drumix::Error(where, "not a factor path: " + path);
    const bool last = i + 1 == pieces.size();
    if (node->is_array()) {
      // Nine digits at most, so that the index fits std::stoul on every platform.
      const bool numeric =
          piece.size() <= 9 && piece.find_first_not_of("0123456789") == std::string::npos;
      if (!numeric || std::stoul(piece) >= node->size()) {
        throw drumix::Error(
            where, walked + " is a list in the job; " + piece + " is not one of its indices");
      }
      node = &(*node)[std::stoul(piece)];
    } else if (node->is_object()) {
      const auto it = node->find(piece);
      if (it == node->end() && !last && !create_missing) {
        throw drumix::Error(
            where, "the base job has no " + (walked.empty() ? piece : walked + "." + piece));
      }
      node = &(*node)[piece];
    } else if (node->is_null() && create_missing) {
      *node = nlohmann::json::object();
      node = &(*node)[piece];
    } else {
      throw drumix::Error(where, walked + " is a " + std::string(node->type_name()) +
                                     " in the job, not an object with " + piece);
    }
    walked += (walked.empty() ? "" : ".") + piece;
  }
  *node = value;
}

std::vector<ExpandedJob> expand_design(const nlohmann::json& base_job,
                                       const nlohmann::ordered_json& design,
                                       const ExpansionContext& context) {
  const Location at{context};
  if (!context.resolve) {
    throw drumix::Error("design expansion", "no job resolver given",
                        drumix::Error::Kind::kInternal);
  }
  if (!base_job.is_object()) at.fail("/", "the base job must be an object");
  if (!design.is_array() || design.empty()) {
    at.fail(context.design_pointer, "must be a non-empty array of blocks");
  }

  std::vector<Case> cases;
  for (std::size_t b = 0; b < design.size(); ++b) {
    const std::string pointer = context.design_pointer + "/" + std::to_string(b);
    const auto& block = design[b];
    if (!block.is_object()) at.fail(pointer, "a design block must be an object");
    const bool factorial = block.contains("factors");
    const bool listed = block.contains("cases");
    if (factorial == listed) {
      at.fail(pointer,
              "a design block has either \"factors\" (a full factorial) or \"cases\" "
              "(an explicit list)");
    }
    auto block_cases =
        factorial ? factorial_cases(block, b, pointer, at) : explicit_cases(block, b, pointer, at);
    // The report pools a block's runs by case label: two cases of one label would be read as
    // replicates of one case.
    std::map<std::string, std::size_t> labels;
    for (std::size_t k = 0; k < block_cases.size(); ++k) {
      const auto [first, fresh] = labels.emplace(block_cases[k].label, k);
      if (!fresh) {
        const std::string where =
            factorial ? pointer + "/case_labels/" + std::to_string(k) : block_cases[k].pointer;
        at.fail(where, "the label '" + block_cases[k].label + "' is already case " +
                           std::to_string(first->second + 1) +
                           "'s in this block: each case of a block needs its own label");
      }
    }
    cases.insert(cases.end(), std::make_move_iterator(block_cases.begin()),
                 std::make_move_iterator(block_cases.end()));
    if (cases.size() > kMaxCasesPerStudy) {
      at.fail(pointer, "the design's blocks up to this one have more than " +
                           std::to_string(kMaxCasesPerStudy) + " cases (docs/limits.md)");
    }
  }

  std::vector<ExpandedJob> jobs;
  std::map<std::string, std::size_t> by_id;
  for (const auto& c : cases) {
    nlohmann::json job = base_job;
    for (std::size_t f = 0; f < c.factors.size(); ++f) {
      set_job_path(job, c.factors[f].first, c.factors[f].second,
                   static_cast<bool>(context.check_path), at.where(c.factor_pointers[f]));
    }
    const auto resolve = [&](const nlohmann::json& spec, const std::string& label) {
      try {
        return context.resolve(spec);
      } catch (const drumix::Error& e) {
        // An error at a setting a factor of this case sets is the level's: point at the level
        // in the design (a "32" for rotation.rpm), not at the base job it was written into.
        for (std::size_t f = 0; f < c.factors.size(); ++f) {
          std::string setting = "/base_job/" + c.factors[f].first;
          std::replace(setting.begin() + 10, setting.end(), '.', '/');
          const std::string& where = e.where();
          const std::size_t at_setting = where.find(": " + setting);
          if (at_setting == std::string::npos) continue;
          const std::size_t end = at_setting + 2 + setting.size();
          if (end != where.size() && where[end] != '/') continue;
          throw drumix::Error(at.where(c.level_pointers[f]),
                              "case \"" + label + "\": " + e.message() + " (the level of " +
                                  c.factors[f].first + ")",
                              e.kind());
        }
        throw drumix::Error(at.where(c.pointer), "case \"" + label + "\": " + e.what(), e.kind());
      }
    };
    const nlohmann::json first = resolve(job, c.label);
    const std::size_t replicates =
        c.replicates != 0
            ? c.replicates
            : replicates_of(design[c.block], context.design_pointer + "/" + std::to_string(c.block),
                            context.replicates, at);
    for (std::size_t r = 0; r < replicates; ++r) {
      // Replicate r >= 1: the same case with a seed of its own (replicate_seed), so its own job.
      const std::string label =
          replicates == 1 ? c.label : c.label + ", replicate " + std::to_string(r + 1);
      nlohmann::json resolved = first;
      if (r > 0) {
        nlohmann::json again = job;
        // The resolved spec carries the seed (1 when the job gives none).
        const std::uint64_t seed =
            first.contains("seed") ? first["seed"].get<std::uint64_t>() : std::uint64_t{1};
        again["seed"] = replicate_seed(seed, r);
        resolved = resolve(again, label);
      }
      JobId id = compute_job_id(resolved, context.model_version);
      const auto [it, inserted] = by_id.emplace(id.full, jobs.size());
      if (inserted) {
        jobs.push_back(ExpandedJob{std::move(id),
                                   label,
                                   {label},
                                   {c.block},
                                   {c.label},
                                   {r},
                                   c.factors,
                                   std::move(resolved)});
        continue;
      }
      ExpandedJob& same = jobs[it->second];
      same.labels.push_back(label);
      same.blocks.push_back(c.block);
      same.case_labels.push_back(c.label);
      same.replicates.push_back(r);
      merge_factors(same, c.factors);
    }
  }
  return jobs;
}

}  // namespace study
