#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace report {

// A table of the report (rows of named columns) and the files it is written as.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  // Markdown: a '|' in a cell is escaped, and levels given as JSON objects (a drum defined
  // inline) read by their names (with_named_objects); the CSV and JSON keep the exact text.
  std::string markdown() const;
  std::string csv() const;
  // An array of rows, each an object keyed by column. A cell that is a number in full ("4",
  // "0.4207") is a JSON number, anything else ("0.4207 ± 0.0243") a string, as is every cell of
  // the columns of names and keys (job, id, case, level, reference, with, factor, label, block).
  nlohmann::json to_json() const;
};

// `text` as one CSV field (RFC 4180): quoted, with doubled quotes, when it holds a comma, a quote
// or a line break.
std::string csv_field(const std::string& text);

// Replaces `path` with `text` (crash-safe) and adds it to `files`.
void write_file(const std::filesystem::path& path, const std::string& text,
                std::vector<std::string>& files);

// `stem`.md (titled `title`, with `preamble`'s Markdown paragraphs before the table), .csv and
// .json; `format` "md", "csv" or "json" writes that one alone, empty all three.
void write_table(const Table& table, const std::filesystem::path& stem, const std::string& title,
                 const std::string& format, std::vector<std::string>& files,
                 const std::string& preamble = "");

}  // namespace report
