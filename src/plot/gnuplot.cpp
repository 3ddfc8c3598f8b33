#include "plot/gnuplot.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

#include "core/error.h"
#include "core/safe_file.h"

extern char** environ;

namespace plot {

namespace {

namespace fs = std::filesystem;

// Removes a temporary file on every way out of render().
class TemporaryFile {
 public:
  explicit TemporaryFile(fs::path path) : path_(std::move(path)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    std::error_code ignored;
    fs::remove(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// Runs `gnuplot script` with stdout and stdin on /dev/null and stderr into `log`; returns the
// exit status, or -1 with errno-style `spawn_error` when gnuplot could not be started.
int run_gnuplot(const fs::path& script, const fs::path& log, int& spawn_error) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::string program = "gnuplot";
  std::string argument = script.string();
  char* argv[] = {program.data(), argument.data(), nullptr};
  pid_t pid = 0;
  // posix_spawnp rather than std::system: no shell to quote paths for, and a missing gnuplot is
  // ENOENT here instead of a shell's exit status 127 that gnuplot itself could also return.
  spawn_error = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      spawn_error = errno;
      return -1;
    }
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// gnuplot-nox is built with cairo on Debian; a gnuplot without it still has libgd's png. Asked
// once per process (gnuplot exits non-zero on an unknown terminal), but not remembered while
// gnuplot cannot be started at all: installing it must not leave this process on libgd.
bool has_pngcairo() {
  static std::mutex mutex;
  static std::optional<bool> answer;
  const std::lock_guard lock(mutex);
  if (!answer) {
    const std::string stem = fmt::format("drumix-gnuplot-{}", getpid());
    const TemporaryFile log(fs::temp_directory_path() / (stem + ".log"));
    const TemporaryFile script(fs::temp_directory_path() / (stem + ".gp"));
    std::ofstream(script.path()) << "set terminal pngcairo\n";
    int spawn_error = 0;
    const int status = run_gnuplot(script.path(), log.path(), spawn_error);
    if (status < 0) return false;
    answer = status == 0;
  }
  return *answer;
}

std::string terminal(Format format, Size size) {
  switch (format) {
    case Format::kPng:
      if (has_pngcairo()) {
        return fmt::format("set terminal pngcairo noenhanced size {},{} font 'sans,12'\n",
                           size.width, size.height);
      }
      return fmt::format("set terminal png noenhanced size {},{}\n", size.width, size.height);
    case Format::kSvg:
      return fmt::format("set terminal svg noenhanced size {},{} font 'sans,12'\n", size.width,
                         size.height);
  }
  return {};
}

const char* with_clause(Style style) {
  switch (style) {
    case Style::kLines:
      return "lines lw 2";
    case Style::kPoints:
      return "points pt 7 ps 1.2";
    case Style::kLinesPoints:
      return "linespoints lw 2 pt 7 ps 1.2";
  }
  return "lines";
}

}  // namespace

std::string quoted(const std::string& raw) {
  // gnuplot's SVG terminal writes titles into <title> elements without escaping "]]>", which
  // XML does not allow there: a space keeps the look and the file valid.
  std::string text = raw;
  for (auto at = text.find("]]>"); at != std::string::npos; at = text.find("]]>", at + 4)) {
    text.replace(at, 3, "]] >");
  }
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') out += '\'';
    // A newline would end the command, and single quotes have no escape for it: the literal is
    // closed and joined to a double-quoted "\n" (gnuplot's string concatenation, `.`).
    out += c == '\n' ? std::string("'.\"\\n\".'") : std::string(1, c);
  }
  return out + "'";
}

void render(const std::string& commands, const fs::path& output, Format format, Size size) {
  const std::string where = output.string();
  const fs::path folder = output.has_parent_path() ? output.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw drumix::Error(where, fmt::format("folder {} does not exist", folder.string()));
  }
  // Names beside the output (same file system, so the rename is atomic), unique per process so
  // concurrent jobs writing pictures into one folder do not collide.
  const std::string stem = fmt::format(".{}.{}", output.filename().string(), getpid());
  const TemporaryFile script(folder / (stem + ".gp"));
  const TemporaryFile log(folder / (stem + ".log"));
  const TemporaryFile picture(folder / (stem + ".tmp"));

  {
    std::ofstream out(script.path(), std::ios::binary | std::ios::trunc);
    out << terminal(format, size) << "set output " << quoted(picture.path().string()) << "\n"
        << commands << "\nunset output\n";
    out.close();
    if (!out) {
      throw drumix::Error(where, fmt::format("cannot write gnuplot script {}: {}",
                                             script.path().string(), std::strerror(errno)));
    }
  }
  int spawn_error = 0;
  const int status = run_gnuplot(script.path(), log.path(), spawn_error);
  if (status < 0) {
    if (spawn_error == ENOENT) {
      throw drumix::Error(where,
                          "gnuplot is not installed (not found on PATH): install gnuplot-nox "
                          "(apt-get install gnuplot-nox)");
    }
    throw drumix::Error(where, fmt::format("cannot run gnuplot: {}", std::strerror(spawn_error)));
  }
  if (status != 0) {
    throw drumix::Error(where, fmt::format("gnuplot failed (exit status {}): {}", status,
                                           trimmed(read_text(log.path()))));
  }
  if (!fs::exists(picture.path(), ec) || fs::file_size(picture.path(), ec) == 0) {
    throw drumix::Error(
        where, fmt::format("gnuplot wrote no picture: {}", trimmed(read_text(log.path()))));
  }
  drumix::commit_file(picture.path(), output);
}

namespace {

constexpr std::size_t kMaxLegendLabel = 40;

// A legend entry cut to kMaxLegendLabel characters.
std::string legend_label(const std::string& label) {
  if (label.size() <= kMaxLegendLabel) return label;
  return label.substr(0, kMaxLegendLabel - 3) + "...";
}

}  // namespace

namespace {

// The plot element's style for a series' curve: error bars as gnuplot's yerrorbars (alone) or
// yerrorlines (joined).
std::string curve_clause(const Series& series) {
  if (series.bounds != Bounds::kErrorBars) return with_clause(series.style);
  return series.style == Style::kPoints ? "yerrorbars pt 7 ps 1.2" : "yerrorlines lw 2 pt 7 ps 1.2";
}

void check_lengths(const Series& series, const std::string& where) {
  const auto fail = [&](const std::string& what) {
    throw drumix::Error(where, fmt::format("series '{}' has {}", series.label, what),
                        drumix::Error::Kind::kInternal);
  };
  if (series.xs.size() != series.ys.size()) {
    fail(fmt::format("{} x values and {} y values", series.xs.size(), series.ys.size()));
  }
  if (series.bounds != Bounds::kNone &&
      (series.lows.size() != series.xs.size() || series.highs.size() != series.xs.size())) {
    fail(fmt::format("{} x values but {} lower and {} upper ends", series.xs.size(),
                     series.lows.size(), series.highs.size()));
  }
}

// plot_commands(), its errors naming `where`.
std::string commands_of(const Figure& figure, const std::string& where) {
  std::string commands;
  auto out = std::back_inserter(commands);
  // Bands first, so that no band hides another series' curve.
  std::string bands;
  std::string curves;
  bool error_bars = false;
  // The linetype (colour) of each drawn series, given rather than left to gnuplot, which counts
  // plot elements: a band is one more, and would shift every colour after it.
  int linetype = 0;
  for (std::size_t i = 0; i < figure.series.size(); ++i) {
    const Series& series = figure.series[i];
    check_lengths(series, where);
    if (series.xs.empty()) continue;
    ++linetype;
    const bool bounded = series.bounds != Bounds::kNone;
    fmt::format_to(out, "$s{} << EOD\n", i);
    // Shortest round-trip text; "nan" reads back as NaN, a point gnuplot does not draw.
    for (std::size_t k = 0; k < series.xs.size(); ++k) {
      fmt::format_to(out, "{} {}", series.xs[k], series.ys[k]);
      if (bounded) fmt::format_to(out, " {} {}", series.lows[k], series.highs[k]);
      commands += "\n";
    }
    commands += "EOD\n";
    if (series.bounds == Bounds::kBand) {
      bands += fmt::format(
          "{}$s{} using 1:3:4 with filledcurves fillcolor lt {} fillstyle transparent solid 0.25 "
          "noborder notitle",
          bands.empty() ? "" : ", ", i, linetype);
    }
    error_bars = error_bars || series.bounds == Bounds::kErrorBars;
    curves += fmt::format(
        "{}$s{} using {} with {} lt {} {}", curves.empty() ? "" : ", ", i,
        series.bounds == Bounds::kErrorBars ? "1:2:3:4" : "1:2", curve_clause(series), linetype,
        series.label.empty() ? "notitle" : "title " + quoted(legend_label(series.label)));
  }
  fmt::format_to(out, "set title {}\nset xlabel {}\nset ylabel {}\n", quoted(figure.title),
                 quoted(figure.xlabel), quoted(figure.ylabel));
  commands += "set grid\n";
  // The legend below the plot, in columns: beside it, even four short labels took a third of
  // the width from the curves.
  commands += "set key below maxrows 4\n";
  // Colours that all read on white (gnuplot's fifth is a pale yellow): the Okabe-Ito set, which
  // colour-blind readers tell apart too, less its yellow, then black and grey.
  commands +=
      "set linetype 1 lc rgb '#0072B2'\nset linetype 2 lc rgb '#D55E00'\n"
      "set linetype 3 lc rgb '#009E73'\nset linetype 4 lc rgb '#CC79A7'\n"
      "set linetype 5 lc rgb '#E69F00'\nset linetype 6 lc rgb '#56B4E9'\n"
      "set linetype 7 lc rgb '#000000'\nset linetype 8 lc rgb '#999999'\n"
      "set linetype cycle 8\n";
  if (!figure.xtics.empty()) {
    std::string tics;
    double low = figure.xtics.front().x;
    double high = low;
    for (const auto& tick : figure.xtics) {
      tics += fmt::format("{}{} {}", tics.empty() ? "" : ", ", quoted(tick.label), tick.x);
      low = std::min(low, tick.x);
      high = std::max(high, tick.x);
    }
    fmt::format_to(out, "set xtics ({})\nset xrange [{}:{}]\n", tics, low - 0.5, high + 0.5);
  }
  if (error_bars) {
    // Error bars at the first and last level, or at the highest and lowest value, would sit on
    // the frame (labelled ticks have their room already). On a numeric axis the x range is set
    // to the points with 5 % to spare on either side: left to gnuplot, the spare extends to the
    // next tick, which put a rolling friction of -0.005 on the axis of levels from 0.
    fmt::format_to(out, "set offsets 0, 0, graph 0.05, graph 0.05\n");
    if (figure.xtics.empty()) {
      double low = std::numeric_limits<double>::infinity();
      double high = -low;
      for (const auto& series : figure.series) {
        for (const double x : series.xs) {
          if (!std::isfinite(x)) continue;
          low = std::min(low, x);
          high = std::max(high, x);
        }
      }
      if (low < high) {
        const double spare = 0.05 * (high - low);
        fmt::format_to(out, "set xrange [{}:{}]\n", low - spare, high + spare);
      }
    }
  }
  if (curves.empty()) {
    // gnuplot refuses to autoscale nothing; fixed ranges still draw the titled, empty axes.
    commands += "set xrange [0:1]\nset yrange [0:1]\nplot NaN notitle\n";
  } else {
    commands += "plot " + (bands.empty() ? "" : bands + ", ") + curves + "\n";
  }
  return commands;
}

}  // namespace

std::string plot_commands(const Figure& figure) {
  return commands_of(figure, "plot '" + figure.title + "'");
}

void write_plot(const Figure& figure, const fs::path& output, Format format, Size size) {
  render(commands_of(figure, output.string()), output, format, size);
}

}  // namespace plot
