#include "report/report_table.h"

#include <charconv>
#include <cmath>
#include <set>

#include "core/safe_file.h"
#include "report/block_figures.h"

namespace report {

using nlohmann::json;

std::string Table::markdown() const {
  const auto cell_text = [](const std::string& text) {
    std::string out;
    for (const char c : with_named_objects(text)) {
      out += c == '|' ? std::string("\\|") : std::string(1, c);
    }
    return out;
  };
  std::string out = "|";
  for (const auto& c : columns) out += " " + cell_text(c) + " |";
  out += "\n|";
  for (std::size_t k = 0; k < columns.size(); ++k) out += "---|";
  out += "\n";
  for (const auto& row : rows) {
    out += "|";
    for (const auto& cell : row) out += " " + cell_text(cell) + " |";
    out += "\n";
  }
  return out;
}

std::string Table::csv() const {
  std::string out;
  for (std::size_t k = 0; k < columns.size(); ++k) out += (k ? "," : "") + csv_field(columns[k]);
  out += "\n";
  for (const auto& row : rows) {
    for (std::size_t k = 0; k < row.size(); ++k) out += (k ? "," : "") + csv_field(row[k]);
    out += "\n";
  }
  return out;
}

json Table::to_json() const {
  // The columns of names and keys stay text whatever they hold: a job id of hex digits that
  // happen to be decimal ones, a level's exact text.
  static const std::set<std::string> kText = {"job",  "id",     "case",  "level", "reference",
                                              "with", "factor", "label", "block"};
  const auto value = [&](const std::string& column, const std::string& text) -> json {
    if (text.empty() || kText.count(column)) return text;
    long long whole = 0;
    const auto [last, fault] = std::from_chars(text.data(), text.data() + text.size(), whole);
    if (fault == std::errc() && last == text.data() + text.size()) return whole;
    double number = 0.0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), number);
    if (error == std::errc() && end == text.data() + text.size() && std::isfinite(number)) {
      return number;
    }
    return text;
  };
  json out = json::array();
  for (const auto& row : rows) {
    json r = json::object();
    for (std::size_t k = 0; k < row.size(); ++k) r[columns[k]] = value(columns[k], row[k]);
    out.push_back(r);
  }
  return out;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

void write_file(const std::filesystem::path& path, const std::string& text,
                std::vector<std::string>& files) {
  drumix::replace_file(path, text);
  files.push_back(path.string());
}

void write_table(const Table& table, const std::filesystem::path& stem, const std::string& title,
                 const std::string& format, std::vector<std::string>& files,
                 const std::string& preamble) {
  if (format.empty() || format == "md") {
    write_file(
        stem.string() + ".md",
        "# " + title + "\n\n" + (preamble.empty() ? "" : preamble + "\n\n") + table.markdown(),
        files);
  }
  if (format.empty() || format == "csv") write_file(stem.string() + ".csv", table.csv(), files);
  if (format.empty() || format == "json") {
    write_file(stem.string() + ".json", table.to_json().dump(2) + "\n", files);
  }
}

}  // namespace report
