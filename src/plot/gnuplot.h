#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace plot {

enum class Format {
  kPng,  // pngcairo where gnuplot has it (Debian's gnuplot-nox does), else the libgd png terminal
  kSvg,
};

// Picture size in pixels (SVG: its nominal size).
struct Size {
  int width = 800;
  int height = 600;
};

// Runs gnuplot on `commands`, a script without `set terminal` / `set output` (this function sets
// both, for `format` and `size`, on a temporary name beside `output` that is renamed to `output`
// when gnuplot succeeds: a reader never sees half a picture). Data goes inline, as datablocks
// (`$name << EOD`). Text is drawn literally (the terminal is `noenhanced`: `_` and `^` in labels
// are not sub/superscripts).
//
// Throws drumix::Error naming `output` when its folder does not exist, gnuplot is not installed
// (the message says to install gnuplot-nox), or gnuplot fails (with what gnuplot wrote to stderr).
void render(const std::string& commands, const std::filesystem::path& output, Format format,
            Size size = {});

enum class Style { kLines, kPoints, kLinesPoints };

// How a series' per-point lower and upper ends (Series::lows, Series::highs) are drawn: not at
// all, as a shaded band under its curve (e.g. the replicates' range at each time), or as error
// bars (e.g. a mean's 95 % interval). Error bars with kPoints stand alone, with kLines or
// kLinesPoints their points are joined.
enum class Bounds { kNone, kBand, kErrorBars };

// One curve: points (xs[i], ys[i]); a point with a NaN is not drawn. Series without points are left
// out. A band is drawn in its curve's colour, under every curve.
struct Series {
  std::string label;  // legend text; empty: no legend entry
  std::vector<double> xs;
  std::vector<double> ys;
  Style style = Style::kLines;
  // With bounds other than kNone, one each per point (xs' length). The `= {}` lets a brace list
  // that stops at `style` leave them out without -Wmissing-field-initializers.
  std::vector<double> lows = {};
  std::vector<double> highs = {};
  Bounds bounds = Bounds::kNone;
};

// A labelled x tick, for levels that are not numbers (drum configurations): the category at `x`.
struct Tick {
  double x = 0.0;
  std::string label;
};

// An x–y chart, e.g. a mixing index against time, or a mean against factor levels.
struct Figure {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  std::vector<Series> series;
  // Labelled x ticks in place of gnuplot's numbers (empty: numbers); the x axis then spans the
  // ticks with half a category to spare on either side.
  std::vector<Tick> xtics = {};
};

// The gnuplot commands that draw `figure` (for render(): data inline, no terminal or output).
// Series whose xs and ys differ in length, or whose lows and highs differ from xs in length
// while they have bounds, are drumix::Error::Kind::kInternal errors naming the series; a figure
// with no points at all is drawn as empty axes.
std::string plot_commands(const Figure& figure);

// render(plot_commands(figure), ...); errors of plot_commands() name `output`.
void write_plot(const Figure& figure, const std::filesystem::path& output, Format format,
                Size size = {});

// `text` as a gnuplot string (single-quoted: no escape sequences but the doubled quote), where a
// newline breaks the line: 'a'."\n".'b', a string expression, which every title, label and tick
// label takes. "]]>" becomes "]] >", which the SVG terminal would write unescaped.
std::string quoted(const std::string& text);

}  // namespace plot
