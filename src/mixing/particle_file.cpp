#include "mixing/particle_file.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include "core/error.h"
#include "core/printable.h"

namespace mixing {

namespace {

// A frame as read, before types become species.
struct RawFrame {
  std::optional<long long> timestep;
  std::size_t line = 0;
  std::vector<drumix::Vec3> positions;
  std::vector<int> types;
  std::vector<double> radii;
};

// Walks a file's text line by line, counting lines from 1.
class LineReader {
 public:
  LineReader(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {}

  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string::npos ? text_.size() : end;
    line = std::string_view(text_).substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = stop + 1;
    ++line_number_;
    return true;
  }

  std::size_t line_number() const { return line_number_; }
  std::size_t remaining_bytes() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& message) const { fail_at(line_number_, message); }
  [[noreturn]] void fail_at(std::size_t line, const std::string& message) const {
    throw drumix::Error::at_line(path_, line, message);
  }

 private:
  std::string path_;
  std::string text_;
  std::size_t pos_ = 0;
  std::size_t line_number_ = 0;
};

std::string read_whole_file(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw drumix::Error(path, "is a folder, not a particle file: name a file inside it");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw drumix::Error(path, std::string("cannot open the file (") + std::strerror(errno) + ")");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  // A UTF-8 byte-order mark (spreadsheets write one) is not part of the first column's name.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  return text;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool is_blank(std::string_view s) { return trim(s).empty(); }

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

void split(std::string_view line, char separator, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(separator, start);
    fields.push_back(trim(line.substr(start, end == std::string_view::npos ? end : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
}

void split_whitespace(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
}

double parse_number(const LineReader& reader, std::string_view field, const std::string& column) {
  double value = 0.0;
  const char* begin = field.data();
  const char* end = field.data() + field.size();
  if (!field.empty() && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (field.empty() || ec != std::errc() || ptr != end) {
    reader.fail("column '" + column + "': '" + drumix::printable(field) + "' is not a number");
  }
  return value;
}

long long parse_integer(const LineReader& reader, std::string_view field,
                        const std::string& column) {
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (field.empty() || ec != std::errc() || ptr != field.data() + field.size()) {
    reader.fail("column '" + column + "': '" + drumix::printable(field) + "' is not an integer");
  }
  return value;
}

// Column positions of the fields a bed needs.
struct Columns {
  std::size_t x, y, z, type, radius;
};

void append_particle(const LineReader& reader, const std::vector<std::string_view>& fields,
                     const Columns& col, const std::array<std::string, 3>& coordinate_names,
                     RawFrame& frame) {
  drumix::Vec3 p;
  const std::size_t axes[3] = {col.x, col.y, col.z};
  for (int d = 0; d < 3; ++d) {
    p[d] = parse_number(reader, fields[axes[d]], coordinate_names[d]);
    if (!std::isfinite(p[d])) {
      reader.fail("column '" + coordinate_names[d] + "': coordinate is not finite (" +
                  std::string(fields[axes[d]]) + ")");
    }
  }
  const double radius = parse_number(reader, fields[col.radius], "radius");
  if (!std::isfinite(radius) || !(radius > 0.0)) {
    reader.fail("column 'radius': the radius must be positive and finite, got " +
                std::string(fields[col.radius]));
  }
  const long long type = parse_integer(reader, fields[col.type], "type");
  // Types are ints downstream: a larger one would wrap onto another type and move its beads to
  // another species without a word.
  if (type < std::numeric_limits<int>::min() || type > std::numeric_limits<int>::max()) {
    reader.fail("column 'type': " + std::string(fields[col.type]) + " is out of range (at most " +
                std::to_string(std::numeric_limits<int>::max()) + ")");
  }
  frame.positions.push_back(p);
  frame.radii.push_back(radius);
  frame.types.push_back(static_cast<int>(type));
}

std::size_t find_column(const LineReader& reader, const std::vector<std::string>& names,
                        const std::vector<std::string>& candidates, const std::string& wanted) {
  for (const auto& candidate : candidates) {
    const auto it = std::find(names.begin(), names.end(), candidate);
    if (it != names.end()) return static_cast<std::size_t>(it - names.begin());
  }
  std::string header;
  for (const auto& n : names) header += (header.empty() ? "" : ", ") + n;
  reader.fail("missing column '" + drumix::printable(wanted) +
              "' (the header has: " + drumix::printable(header) + ")");
}

std::vector<RawFrame> read_csv(LineReader& reader) {
  std::string_view line;
  bool found_header = false;
  while (reader.next(line)) {
    if (!is_blank(line) && trim(line).front() != '#') {
      found_header = true;
      break;
    }
  }
  if (!found_header) reader.fail_at(1, "the file is empty (a CSV file needs a header line)");

  std::vector<std::string_view> fields;
  split(line, ',', fields);
  std::vector<std::string> names;
  for (auto f : fields) {
    if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
    names.push_back(lower(f));
  }
  const Columns col{find_column(reader, names, {"x"}, "x"), find_column(reader, names, {"y"}, "y"),
                    find_column(reader, names, {"z"}, "z"),
                    find_column(reader, names, {"type"}, "type"),
                    find_column(reader, names, {"radius"}, "radius")};
  const std::array<std::string, 3> coordinate_names{"x", "y", "z"};

  RawFrame frame;
  frame.line = reader.line_number();
  while (reader.next(line)) {
    if (is_blank(line) || trim(line).front() == '#') continue;
    split(line, ',', fields);
    if (fields.size() != names.size()) {
      reader.fail("expected " + std::to_string(names.size()) + " fields as in the header, found " +
                  std::to_string(fields.size()));
    }
    append_particle(reader, fields, col, coordinate_names, frame);
  }
  if (frame.positions.empty()) reader.fail_at(frame.line, "no particle rows after the header");
  return {std::move(frame)};
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// Reads the one value line that follows "ITEM: TIMESTEP" or "ITEM: NUMBER OF ATOMS".
long long read_item_integer(LineReader& reader, const std::string& item) {
  std::string_view line;
  if (!reader.next(line)) reader.fail("the file ends after 'ITEM: " + item + "'");
  return parse_integer(reader, trim(line), item);
}

std::vector<RawFrame> read_dump(LineReader& reader) {
  std::vector<RawFrame> frames;
  std::vector<std::string_view> fields;
  std::string_view line;
  std::optional<long long> timestep;
  long long atom_count = -1;  // -1 until 'ITEM: NUMBER OF ATOMS' of the current timestep
  std::size_t frame_line = 0;
  double box[3][2] = {{0, 1}, {0, 1}, {0, 1}};
  bool have_line = reader.next(line);
  while (have_line) {
    if (is_blank(line)) {
      have_line = reader.next(line);
      continue;
    }
    const std::string_view item = trim(line);
    if (!starts_with(item, "ITEM:")) {
      reader.fail("expected an 'ITEM:' line of a LIGGGHTS/LAMMPS dump, found '" +
                  std::string(item.substr(0, 40)) + "'");
    }
    const std::string_view name = trim(item.substr(5));
    if (name == "TIMESTEP") {
      frame_line = reader.line_number();
      timestep = read_item_integer(reader, "TIMESTEP");
      atom_count = -1;
      have_line = reader.next(line);
    } else if (name == "NUMBER OF ATOMS") {
      atom_count = read_item_integer(reader, "NUMBER OF ATOMS");
      if (atom_count < 0) reader.fail("the number of atoms is negative");
      have_line = reader.next(line);
    } else if (starts_with(name, "BOX BOUNDS")) {
      for (int d = 0; d < 3; ++d) {
        if (!reader.next(line)) reader.fail("the file ends inside 'ITEM: BOX BOUNDS'");
        split_whitespace(line, fields);
        if (fields.size() < 2) reader.fail("a box-bounds line needs a lower and an upper bound");
        box[d][0] = parse_number(reader, fields[0], "box bounds");
        box[d][1] = parse_number(reader, fields[1], "box bounds");
        // Scaled coordinates are mapped into the box: an inverted or unbounded one would mirror
        // or scatter the bed without a word.
        if (!std::isfinite(box[d][0]) || !std::isfinite(box[d][1]) || !(box[d][0] < box[d][1])) {
          reader.fail(std::string("box bounds of ") + "xyz"[d] +
                      ": the lower bound must be below the upper one, both finite (got " +
                      std::string(fields[0]) + " " + std::string(fields[1]) + ")");
        }
      }
      have_line = reader.next(line);
    } else if (starts_with(name, "ATOMS")) {
      if (!timestep) reader.fail("'ITEM: ATOMS' before any 'ITEM: TIMESTEP'");
      if (atom_count < 0) reader.fail("'ITEM: ATOMS' without a preceding 'ITEM: NUMBER OF ATOMS'");
      split_whitespace(name.substr(5), fields);
      std::vector<std::string> names;
      for (auto f : fields) names.push_back(lower(f));
      // Unwrapped or plain coordinates are used as they are; scaled ones are mapped to the box.
      bool scaled = false;
      std::array<std::string, 3> coordinate_names{"x", "y", "z"};
      const bool has_plain = std::find(names.begin(), names.end(), "x") != names.end();
      const bool has_unwrapped = std::find(names.begin(), names.end(), "xu") != names.end();
      const bool has_scaled = std::find(names.begin(), names.end(), "xs") != names.end();
      if (!has_plain && has_unwrapped) {
        coordinate_names = {"xu", "yu", "zu"};
      } else if (!has_plain && has_scaled) {
        coordinate_names = {"xs", "ys", "zs"};
        scaled = true;
      }
      const Columns col{find_column(reader, names, {coordinate_names[0]}, coordinate_names[0]),
                        find_column(reader, names, {coordinate_names[1]}, coordinate_names[1]),
                        find_column(reader, names, {coordinate_names[2]}, coordinate_names[2]),
                        find_column(reader, names, {"type"}, "type"),
                        find_column(reader, names, {"radius"}, "radius")};
      RawFrame frame;
      frame.timestep = timestep;
      frame.line = frame_line;
      // A corrupt header must not allocate beyond what the file can hold (a row is > 10 bytes).
      frame.positions.reserve(
          std::min(static_cast<std::size_t>(atom_count), reader.remaining_bytes() / 10 + 1));
      for (long long a = 0; a < atom_count; ++a) {
        if (!reader.next(line) || starts_with(trim(line), "ITEM:")) {
          reader.fail("timestep " + std::to_string(*timestep) + " ends after " + std::to_string(a) +
                      " of " + std::to_string(atom_count) + " atoms");
        }
        split_whitespace(line, fields);
        if (fields.size() != names.size()) {
          reader.fail("expected " + std::to_string(names.size()) +
                      " fields as in 'ITEM: ATOMS', found " + std::to_string(fields.size()));
        }
        append_particle(reader, fields, col, coordinate_names, frame);
        if (scaled) {
          auto& p = frame.positions.back();
          for (int d = 0; d < 3; ++d) p[d] = box[d][0] + p[d] * (box[d][1] - box[d][0]);
        }
      }
      if (frame.positions.empty()) {
        reader.fail_at(frame_line, "timestep " + std::to_string(*timestep) + " has no atoms");
      }
      frames.push_back(std::move(frame));
      timestep.reset();
      have_line = reader.next(line);
    } else {
      // Sections drumix does not need (UNITS, TIME, ...): skip to the next ITEM line.
      do {
        have_line = reader.next(line);
      } while (have_line && !starts_with(trim(line), "ITEM:"));
    }
  }
  if (frames.empty()) {
    if (reader.line_number() == 0) reader.fail_at(1, "the file is empty");
    reader.fail("no 'ITEM: ATOMS' section with particles in the file");
  }
  return frames;
}

ParticleFileFormat detect(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  return text.compare(i, 5, "ITEM:") == 0 ? ParticleFileFormat::kLiggghts
                                          : ParticleFileFormat::kCsv;
}

}  // namespace

ParticleFileFormat parse_particle_file_format(const std::string& name) {
  if (name == "auto") return ParticleFileFormat::kAuto;
  if (name == "csv") return ParticleFileFormat::kCsv;
  if (name == "liggghts" || name == "lammps" || name == "dump")
    return ParticleFileFormat::kLiggghts;
  throw drumix::Error("--format", "unknown format '" + name + "' (use csv, liggghts or auto)");
}

std::vector<ParticleFrame> read_particle_file(const std::string& path, ParticleFileFormat format,
                                              const SpeciesMap& species) {
  std::string text = read_whole_file(path);
  if (format == ParticleFileFormat::kAuto) format = detect(text);
  LineReader reader(path, std::move(text));
  std::vector<RawFrame> raw =
      format == ParticleFileFormat::kCsv ? read_csv(reader) : read_dump(reader);

  std::set<int> types;
  for (const auto& frame : raw) types.insert(frame.types.begin(), frame.types.end());
  const SpeciesMap resolved =
      species.resolved_for(std::vector<int>(types.begin(), types.end()), path);

  std::vector<ParticleFrame> frames;
  frames.reserve(raw.size());
  for (auto& r : raw) {
    ParticleFrame frame;
    frame.timestep = r.timestep;
    frame.line = r.line;
    frame.bed.positions = std::move(r.positions);
    frame.bed.radii = std::move(r.radii);
    frame.bed.species.reserve(r.types.size());
    bool seen[2] = {false, false};
    for (int type : r.types) {
      const int s = resolved.species_of(type);
      seen[s] = true;
      frame.bed.species.push_back(static_cast<std::uint8_t>(s));
    }
    if (!seen[0] || !seen[1]) {
      const std::string when =
          r.timestep ? " at timestep " + std::to_string(*r.timestep) : std::string();
      const std::set<int> frame_types(r.types.begin(), r.types.end());
      std::string list;
      for (int t : frame_types) list += (list.empty() ? "" : ", ") + std::to_string(t);
      reader.fail_at(r.line, "only one species" + when + " (type" +
                                 (frame_types.size() > 1 ? "s " : " ") + list +
                                 "); mixing indices need particles of two species");
    }
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace mixing
