#include "cli/option_parsing.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <thread>

#include "core/error.h"

namespace cli {

std::vector<double> parse_numbers(const std::string& option, const std::string& text,
                                  std::size_t count) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    double value = 0.0;
    const char* end = item.data() + item.size();
    const auto [ptr, ec] = std::from_chars(item.data(), end, value);
    if (item.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
      throw drumix::Error(option, "'" + item + "' is not a finite number (in '" + text + "')");
    }
    values.push_back(value);
  }
  if (values.size() != count) {
    throw drumix::Error(option, "expected " + std::to_string(count) +
                                    " comma-separated numbers, got '" + text + "'");
  }
  return values;
}

std::array<int, 3> parse_cells(const std::string& option, const std::string& text) {
  const auto values = parse_numbers(option, text, 3);
  std::array<int, 3> cells{};
  for (int d = 0; d < 3; ++d) {
    if (values[d] < 1 || values[d] > 100000 || values[d] != std::floor(values[d])) {
      throw drumix::Error(option,
                          "cell counts must be whole numbers from 1 to 100000, got '" + text + "'");
    }
    cells[d] = static_cast<int>(values[d]);
  }
  return cells;
}

mixing::Axis parse_axis(const std::string& text) {
  const auto v = parse_numbers("--axis", text, 6);
  mixing::Axis axis{drumix::Vec3(v[0], v[1], v[2]), drumix::Vec3(v[3], v[4], v[5])};
  if (!(axis.direction.norm() > 0.0)) {
    throw drumix::Error("--axis", "the direction must not be zero");
  }
  return axis;
}

mixing::Region parse_region(const std::string& text, const mixing::Axis& axis) {
  mixing::Region region;
  region.axis = axis;
  std::string spec = text;
  const auto eq = text.find('=');
  if (eq != std::string::npos) {
    region.name = text.substr(0, eq);
    spec = text.substr(eq + 1);
  } else {
    region.name = text;
  }
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string params = colon == std::string::npos ? "" : spec.substr(colon + 1);
  const std::string option = "--region " + text;
  if (region.name.empty()) throw drumix::Error(option, "the region name is empty");
  if (kind == "shell") {
    const auto v = parse_numbers(option, params, 2);
    region.shape = mixing::RadialShell{v[0], v[1]};
  } else if (kind == "wall") {
    region.shape = mixing::NearWall{parse_numbers(option, params, 1)[0]};
  } else if (kind == "slab") {
    const auto v = parse_numbers(option, params, 2);
    region.shape = mixing::AxialSlab{v[0], v[1]};
  } else if (kind == "middle") {
    region.shape = mixing::MiddleSlab{parse_numbers(option, params, 1)[0]};
  } else if (kind == "box") {
    const auto v = parse_numbers(option, params, 6);
    region.shape = mixing::Box{drumix::Vec3(v[0], v[1], v[2]), drumix::Vec3(v[3], v[4], v[5])};
  } else {
    throw drumix::Error(
        option, "unknown region kind '" + kind + "' (use shell, wall, slab, middle or box)");
  }
  mixing::validate_region(region);
  return region;
}

CLI::Validator thread_count() {
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  const unsigned limit = kMaxThreadsPerHardwareThread * hardware;
  return CLI::Validator(
      [limit, hardware](const std::string& text) -> std::string {
        long long value = -1;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error != std::errc() || end != text.data() + text.size() || value < 0) {
          return "must be a whole number of threads, 0 or more";
        }
        if (value > static_cast<long long>(limit)) {
          return fmt::format(
              "{} threads is more than {} ({} times this machine's {} hardware "
              "threads)",
              value, limit, kMaxThreadsPerHardwareThread, hardware);
        }
        return {};
      },
      fmt::format("0-{}", limit), "thread count");
}

}  // namespace cli
