#include "sched/protocol.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/printable.h"

namespace sched::protocol {

namespace {

[[noreturn]] void malformed(std::string_view line, const std::string& why) {
  throw drumix::Error("worker protocol", "malformed line '" + drumix::printable(line) + "': " + why,
                      drumix::Error::Kind::kInternal);
}

// A name field: one token of printable characters.
std::string checked_name(const std::string& name, const char* what) {
  if (name.empty()) {
    throw drumix::Error("worker protocol", std::string("empty ") + what,
                        drumix::Error::Kind::kInternal);
  }
  for (const char c : name) {
    if (static_cast<unsigned char>(c) <= 0x20 || c == 0x7f) {
      throw drumix::Error(
          "worker protocol",
          std::string(what) + " '" + drumix::printable(name) + "' is not a single token",
          drumix::Error::Kind::kInternal);
    }
  }
  return name;
}

double checked_time(double t, const char* what) {
  if (!std::isfinite(t)) {
    throw drumix::Error("worker protocol", std::string("non-finite ") + what,
                        drumix::Error::Kind::kInternal);
  }
  return t;
}

// A text field: line breaks and other control characters become spaces.
std::string one_line(std::string text) {
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return text;
}

std::vector<std::string_view> split(std::string_view rest) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (start <= rest.size()) {
    const std::size_t end = rest.find(' ', start);
    fields.push_back(
        rest.substr(start, end == std::string_view::npos ? rest.size() - start : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return fields;
}

class Fields {
 public:
  Fields(std::string_view line, std::size_t count) : line_(line) {
    if (line.size() < 3 || line[1] != ' ') malformed(line_, "no fields after the tag");
    fields_ = split(line.substr(2));
    if (fields_.size() != count) {
      malformed(line_, fmt::format("{} fields, {} expected", fields_.size(), count));
    }
    for (const auto& f : fields_) {
      if (f.empty()) malformed(line_, "an empty field (two spaces in a row?)");
    }
  }

  double real(std::size_t k, bool non_negative) const {
    double value = 0.0;
    const auto f = fields_[k];
    const auto [end, error] = std::from_chars(f.data(), f.data() + f.size(), value);
    if (error != std::errc() || end != f.data() + f.size()) {
      malformed(line_, fmt::format("field {} is not a number", k + 1));
    }
    if (!std::isfinite(value)) malformed(line_, fmt::format("field {} is not finite", k + 1));
    if (non_negative && value < 0.0) {
      malformed(line_, fmt::format("field {} is negative", k + 1));
    }
    return value;
  }

  std::uint64_t count(std::size_t k) const {
    std::uint64_t value = 0;
    const auto f = fields_[k];
    const auto [end, error] = std::from_chars(f.data(), f.data() + f.size(), value);
    if (error != std::errc() || end != f.data() + f.size()) {
      malformed(line_, fmt::format("field {} is not a whole number", k + 1));
    }
    return value;
  }

  std::string text(std::size_t k) const { return std::string(fields_[k]); }

 private:
  std::string_view line_;
  std::vector<std::string_view> fields_;
};

std::string text_after_tag(std::string_view line) {
  if (line.size() < 2 || line[1] != ' ') malformed(line, "no text after the tag");
  return std::string(line.substr(2));
}

struct Formatter {
  std::string operator()(const Sample& s) const {
    return fmt::format("S {:.17g} {} {} {:.17g}\n", checked_time(s.t, "sample time"),
                       checked_name(s.index, "index name"), checked_name(s.region, "region name"),
                       checked_time(s.value, "sample value"));
  }
  std::string operator()(const SampleTimeDone& m) const {
    return fmt::format("T {:.17g}\n", checked_time(m.t, "sample time"));
  }
  std::string operator()(const Progress& m) const {
    return fmt::format("P {:.17g} {:.17g} {:.17g}\n", checked_time(m.time, "time"),
                       checked_time(m.end_time, "end time"),
                       checked_time(m.particle_steps_per_second, "rate"));
  }
  std::string operator()(const Done& m) const {
    return fmt::format("D {} {} {:.17g} {:.17g}\n", m.particles, m.steps,
                       checked_time(m.time_step, "time step"),
                       checked_time(m.wall_seconds, "wall time"));
  }
  std::string operator()(const Failed& m) const { return "E " + one_line(m.message) + "\n"; }
  std::string operator()(const Resumed& m) const {
    return fmt::format("R {:.17g}\n", checked_time(m.t, "resume time"));
  }
  std::string operator()(const Remark& m) const {
    return "W " + checked_name(m.event, "event name") + " " + one_line(m.text) + "\n";
  }
  std::string operator()(const Checkpointed& m) const {
    return fmt::format("C {:.17g}\n", checked_time(m.seconds, "checkpoint time"));
  }
};

}  // namespace

std::string format(const Message& message) { return std::visit(Formatter{}, message); }

Message parse(std::string_view line) {
  if (line.empty()) malformed(line, "an empty line");
  switch (line[0]) {
    case 'S': {
      const Fields f(line, 4);
      return Sample{f.real(0, true), f.text(1), f.text(2), f.real(3, false)};
    }
    case 'T':
      return SampleTimeDone{Fields(line, 1).real(0, true)};
    case 'P': {
      const Fields f(line, 3);
      return Progress{f.real(0, true), f.real(1, true), f.real(2, true)};
    }
    case 'D': {
      const Fields f(line, 4);
      return Done{f.count(0), f.count(1), f.real(2, true), f.real(3, true)};
    }
    case 'E':
      return Failed{text_after_tag(line)};
    case 'R':
      return Resumed{Fields(line, 1).real(0, true)};
    case 'W': {
      const std::string rest = text_after_tag(line);
      const auto space = rest.find(' ');
      if (space == 0 || space == std::string::npos) malformed(line, "no event name and text");
      return Remark{rest.substr(0, space), rest.substr(space + 1)};
    }
    case 'C':
      return Checkpointed{Fields(line, 1).real(0, true)};
    default:
      malformed(line, "unknown tag");
  }
}

}  // namespace sched::protocol
