// A figure's bands and error bars (Series::bounds), its labelled x ticks (Figure::xtics) and text
// of several lines: the gnuplot commands plot_commands() writes for them, and what gnuplot draws
// of them in SVG.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/error.h"
#include "plot/gnuplot.h"

namespace plot {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Two replicated cases as mean curves with their ranges as bands, and a third without a band.
Figure banded() {
  Figure figure;
  figure.title = "bands";
  figure.series.push_back({"case 1",
                           {0, 1, 2},
                           {1, 2, 2.5},
                           Style::kLines,
                           {0.8, 1.5, 2.5},
                           {1.2, 2.4, 2.5},
                           Bounds::kBand});
  figure.series.push_back(
      {"case 2", {0, 1}, {0.5, 1.5}, Style::kLines, {0.4, 1.2}, {0.6, 1.7}, Bounds::kBand});
  figure.series.push_back({"case 3", {0, 1}, {0.2, 0.3}, Style::kLines});
  return figure;
}

TEST(PlotFigure, BandsAreFilledCurvesDrawnFirstInTheirCurvesColour) {
  const std::string commands = plot_commands(banded());
  // x y low high rows for the banded series, x y for the other.
  EXPECT_THAT(commands, HasSubstr("$s0 << EOD\n0 1 0.8 1.2\n1 2 1.5 2.4\n2 2.5 2.5 2.5\nEOD\n"));
  EXPECT_THAT(commands, HasSubstr("$s2 << EOD\n0 0.2\n1 0.3\nEOD\n"));
  EXPECT_THAT(commands, HasSubstr("plot $s0 using 1:3:4 with filledcurves fillcolor lt 1 fillstyle "
                                  "transparent solid 0.25 noborder notitle, $s1 using 1:3:4 with "
                                  "filledcurves fillcolor lt 2"));
  EXPECT_THAT(commands, HasSubstr("$s0 using 1:2 with lines lw 2 lt 1 title 'case 1'"));
  EXPECT_THAT(commands, HasSubstr("$s1 using 1:2 with lines lw 2 lt 2 title 'case 2'"));
  EXPECT_THAT(commands, HasSubstr("$s2 using 1:2 with lines lw 2 lt 3 title 'case 3'"));
  EXPECT_EQ(count(commands, "filledcurves"), 2u);
}

TEST(PlotFigure, ErrorBarsJoinedOrAloneWithRoomAtTheEnds) {
  Figure figure;
  figure.series.push_back({"joined",
                           {16, 48},
                           {0.5, 0.6},
                           Style::kLinesPoints,
                           {0.45, 0.58},
                           {0.55, 0.62},
                           Bounds::kErrorBars});
  figure.series.push_back({"alone", {16}, {0.4}, Style::kPoints, {0.4}, {0.4}, Bounds::kErrorBars});
  const std::string commands = plot_commands(figure);
  EXPECT_THAT(commands, HasSubstr("$s0 << EOD\n16 0.5 0.45 0.55\n48 0.6 0.58 0.62\nEOD\n"));
  EXPECT_THAT(commands, HasSubstr("$s0 using 1:2:3:4 with yerrorlines lw 2 pt 7 ps 1.2 lt 1 "
                                  "title 'joined'"));
  EXPECT_THAT(commands, HasSubstr("$s1 using 1:2:3:4 with yerrorbars pt 7 ps 1.2 lt 2"));
  // Room at the ends: 5 % of the points' span on x, set as a range so that gnuplot does not
  // stretch it to the next tick (a rolling friction of -0.005 on an axis of levels from 0).
  EXPECT_THAT(commands,
              HasSubstr("set offsets 0, 0, graph 0.05, graph 0.05\nset xrange [14.4:49.6]\n"));
  EXPECT_THAT(commands, Not(HasSubstr("filledcurves")));
}

TEST(PlotFigure, LabelledTicksSpanTheCategories) {
  Figure figure;
  figure.xtics = {{1, "ordinary"}, {2, "A"}, {3, "C's"}};
  figure.series.push_back({"mono", {1, 2, 3}, {0.4, 0.5, 0.45}, Style::kPoints});
  const std::string commands = plot_commands(figure);
  EXPECT_THAT(commands, HasSubstr("set xtics ('ordinary' 1, 'A' 2, 'C''s' 3)\n"));
  EXPECT_THAT(commands, HasSubstr("set xrange [0.5:3.5]\n"));
  EXPECT_THAT(commands, Not(HasSubstr("set offsets")));
  EXPECT_THAT(plot_commands(banded()), Not(HasSubstr("set xtics")));
  // With error bars only the values get room: the ticks have theirs.
  figure.series[0].lows = figure.series[0].highs = figure.series[0].ys;
  figure.series[0].bounds = Bounds::kErrorBars;
  EXPECT_THAT(plot_commands(figure), HasSubstr("set offsets 0, 0, graph 0.05, graph 0.05\n"));
}

TEST(PlotFigure, BoundsOfAnotherLengthAreAnInternalErrorNamingTheSeries) {
  Figure figure;
  figure.series.push_back(
      {"short band", {0, 1}, {0, 1}, Style::kLines, {0}, {1, 2}, Bounds::kBand});
  try {
    plot_commands(figure);
    FAIL() << "a band with one lower end for two points";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInternal);
    EXPECT_THAT(e.message(), HasSubstr("'short band' has 2 x values but 1 lower and 2 upper"));
  }
  // Without bounds the ends are not looked at.
  figure.series[0].bounds = Bounds::kNone;
  EXPECT_THAT(plot_commands(figure), HasSubstr("$s0 << EOD\n0 0\n1 1\nEOD\n"));
}

TEST(PlotFigure, NewlinesBreakTheText) {
  Figure figure = banded();
  figure.title = "block 1\nband: min to max";
  EXPECT_EQ(quoted("it's\nnext"), R"('it''s'."\n".'next')");
  EXPECT_THAT(plot_commands(figure), HasSubstr(R"(set title 'block 1'."\n".'band: min to max')"));
}

// What gnuplot makes of them: a translucent polygon per band, the tick labels as text.
TEST(PlotFigure, SvgHasTheBandsAndTheTickLabels) {
  const fs::path dir =
      fs::temp_directory_path() / ("drumix-plot-figure-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Figure figure = banded();
  figure.title = "two\nlines";
  figure.xtics = {{0, "start"}, {1, "middle"}, {2, "end"}};
  write_plot(figure, dir / "bands.svg", Format::kSvg);
  std::ifstream in(dir / "bands.svg");
  const std::string svg{std::istreambuf_iterator<char>(in), {}};
  // Each band in its curve's colour (drumix's linetypes 1 and 2, #0072B2 and #D55E00); gnuplot
  // may cut a band where it is zero wide (case 1 at t = 2) into more than one polygon.
  EXPECT_THAT(svg, HasSubstr("fill = 'rgb(  0, 114, 178)' fill-opacity = '0.250000'"));
  EXPECT_THAT(svg, HasSubstr("fill = 'rgb(213,  94,   0)' fill-opacity = '0.250000'"));
  EXPECT_THAT(svg, HasSubstr("<path stroke='rgb(  0, 114, 178)'"));
  EXPECT_EQ(count(svg, "fill-opacity"), count(svg, "<polygon")) << "every polygon a band";
  EXPECT_GE(count(svg, "<polygon"), 2u);
  for (const char* text :
       {"<text>two</text>", "<text>lines</text>", "<text>start</text>", "<text>middle</text>",
        "<text>end</text>", "<text>case 1</text>", "<text>case 3</text>"}) {
    EXPECT_THAT(svg, HasSubstr(text));
  }
  fs::remove_all(dir);
}

}  // namespace
// Labels are the user's text: markup characters and "]]>" still give well-formed SVG.
TEST(PlotFigure, MarkupInALabelKeepsTheSvgWellFormed) {
  Figure figure;
  figure.title = "a <b> & c ]]> d";
  figure.series.push_back({"x<y & ]]>", {0, 1}, {0, 1}, Style::kLines});
  const fs::path dir =
      fs::temp_directory_path() / ("drumix-plot-markup-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_plot(figure, dir / "markup.svg", Format::kSvg);
  std::ifstream in(dir / "markup.svg");
  const std::string svg{std::istreambuf_iterator<char>(in), {}};
  EXPECT_EQ(svg.find("]]>"), std::string::npos);
  EXPECT_EQ(svg.find("<b>"), std::string::npos);
  EXPECT_NE(svg.find("x&lt;y"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace plot
