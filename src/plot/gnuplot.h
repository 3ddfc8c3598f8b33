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

// One curve: points (xs[i], ys[i]); a point with a NaN is not drawn. Series without points are left
// out.
struct Series {
  std::string label;  // legend text; empty: no legend entry
  std::vector<double> xs;
  std::vector<double> ys;
  Style style = Style::kLines;
};

// An x–y chart, e.g. a mixing index against time, or a mean against factor levels.
struct Figure {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  std::vector<Series> series;
};

// Series whose xs and ys differ in length are drumix::Error::Kind::kInternal errors; a figure
// with no points at all is drawn as empty axes.
void write_plot(const Figure& figure, const std::filesystem::path& output, Format format,
                Size size = {});

// `text` as a gnuplot string literal (single-quoted: no escape sequences but the doubled quote).
std::string quoted(const std::string& text);

}  // namespace plot
