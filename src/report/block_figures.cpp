#include "report/block_figures.h"

#include <algorithm>
#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>

namespace report {

plot::Series replicate_curve(const std::string& label, const std::vector<TimeSeries>& runs) {
  // Sample times are the database's doubles, identical between replicates of one spec: matched
  // exactly.
  std::map<double, std::vector<double>> at_time;
  std::size_t measured = 0;
  for (const auto& run : runs) {
    if (run.empty()) continue;
    ++measured;
    for (const auto& [t, value] : run) at_time[t].push_back(value);
  }
  plot::Series curve;
  curve.label = label;
  curve.style = plot::Style::kLines;
  if (measured >= 2) curve.bounds = plot::Bounds::kBand;
  for (const auto& [t, values] : at_time) {
    double sum = 0.0;
    for (const double v : values) sum += v;
    curve.xs.push_back(t);
    curve.ys.push_back(sum / static_cast<double>(values.size()));
    if (curve.bounds == plot::Bounds::kBand) {
      const auto [low, high] = std::minmax_element(values.begin(), values.end());
      curve.lows.push_back(*low);
      curve.highs.push_back(*high);
    }
  }
  return curve;
}

std::string level_name(const std::string& text, const std::string& fallback) {
  const auto first = text.find_first_not_of(" \t\n");
  if (first == std::string::npos || (text[first] != '{' && text[first] != '[')) return text;
  const nlohmann::json level = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (level.is_object()) {
    if (level.contains("name") && level.at("name").is_string()) {
      return level.at("name").get<std::string>();
    }
    if (level.contains("like") && level.at("like").is_string()) {
      return "like " + level.at("like").get<std::string>();
    }
  }
  return fallback;
}

std::string with_named_objects(const std::string& text) {
  std::string out;
  std::size_t done = 0;
  for (std::size_t open = text.find('{'); open != std::string::npos; open = text.find('{', done)) {
    // The matching brace, skipping braces inside JSON strings.
    int depth = 0;
    bool in_string = false;
    std::size_t close = std::string::npos;
    for (std::size_t k = open; k < text.size(); ++k) {
      const char c = text[k];
      if (in_string) {
        if (c == '\\')
          ++k;
        else if (c == '"')
          in_string = false;
      } else if (c == '"') {
        in_string = true;
      } else if (c == '{') {
        ++depth;
      } else if (c == '}' && --depth == 0) {
        close = k;
        break;
      }
    }
    if (close == std::string::npos) break;
    const std::string object = text.substr(open, close - open + 1);
    out += text.substr(done, open - done) + level_name(object, object);
    done = close + 1;
  }
  return out + text.substr(done);
}

std::string with_level_names(std::string label,
                             const std::vector<std::pair<std::string, std::string>>& names) {
  for (const auto& [text, name] : names) {
    if (text.empty() || text == name) continue;
    for (auto at = label.find(text); at != std::string::npos; at = label.find(text, at)) {
      label.replace(at, text.size(), name);
      at += name.size();
    }
  }
  return label;
}

plot::Figure level_means_figure(const store::BlockFactor& factor,
                                const std::vector<std::string>& names,
                                const std::vector<LevelGroup>& groups) {
  const bool numeric = std::all_of(factor.levels.begin(), factor.levels.end(),
                                   [](const store::BlockLevel& level) { return level.number; });
  plot::Figure figure;
  if (!numeric) {
    for (std::size_t k = 0; k < factor.levels.size(); ++k) {
      figure.xtics.push_back({static_cast<double>(k + 1), k < names.size() ? names[k] : ""});
    }
  }
  // How far apart the groups' points at one level spread: 0.3 of a category, so that their bars
  // do not hide each other. On a numeric axis every point stands at its own number (16 rpm at
  // 16, not beside it); the groups' lines tell them apart.
  const double spread = numeric ? 0.0 : 0.3;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double shift =
        groups.size() < 2
            ? 0.0
            : spread * (static_cast<double>(g) / static_cast<double>(groups.size() - 1) - 0.5);
    std::vector<std::pair<double, Estimate>> points;
    for (const auto& point : groups[g].points) {
      if (point.mean.n == 0) continue;
      const auto level =
          std::find_if(factor.levels.begin(), factor.levels.end(),
                       [&](const store::BlockLevel& l) { return l.text == point.level; });
      if (level == factor.levels.end()) continue;
      const double x =
          (numeric ? *level->number : static_cast<double>(level - factor.levels.begin() + 1)) +
          shift;
      points.emplace_back(x, point.mean);
    }
    std::stable_sort(points.begin(), points.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    plot::Series series;
    series.label = groups[g].label;
    series.style = numeric ? plot::Style::kLinesPoints : plot::Style::kPoints;
    series.bounds = plot::Bounds::kErrorBars;
    for (const auto& [x, mean] : points) {
      const double half = mean.half_width.value_or(0.0);
      series.xs.push_back(x);
      series.ys.push_back(mean.mean);
      series.lows.push_back(mean.mean - half);
      series.highs.push_back(mean.mean + half);
    }
    figure.series.push_back(std::move(series));
  }
  return figure;
}

}  // namespace report
