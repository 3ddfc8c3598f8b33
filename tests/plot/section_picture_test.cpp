#include "plot/section_picture.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "plot/gnuplot.h"

namespace plot {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct PngSize {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

// The signature, then the IHDR chunk first: length, "IHDR", width and height big-endian.
std::optional<PngSize> png_size(const std::string& bytes) {
  if (bytes.size() < 24 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 ||
      bytes.compare(12, 4, "IHDR") != 0) {
    return std::nullopt;
  }
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  return PngSize{be32(16), be32(20)};
}

// A drum of radius 0.1 m half filled with two species, segregated left/right (species 0 on the
// side `left_species` says), and one rectangular paddle.
SectionPicture half_filled_drum(std::size_t beads, std::uint8_t left_species, unsigned seed) {
  SectionPicture picture;
  picture.drum_radius = 0.1;
  picture.title = "t = 12.5 s, 8 rpm";
  picture.paddles.push_back({{-0.004, 0.06}, {0.004, 0.06}, {0.004, 0.1}, {-0.004, 0.1}});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  while (picture.beads.size() < beads) {
    const double x = 0.097 * (2.0 * unit(rng) - 1.0);
    const double z = -0.097 * unit(rng);
    if (std::hypot(x, z) > 0.097) continue;
    const auto species = static_cast<std::uint8_t>(x < 0.0 ? left_species : 1 - left_species);
    picture.beads.push_back({x, z, species == 0 ? 0.003 : 0.002, species});
  }
  return picture;
}

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("drumix_plot_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Every file of the test folder: temporaries must not be left behind.
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

TEST_F(PlotTest, SectionPictureIsAPngOfTheAskedSize) {
  write_section_picture(half_filled_drum(300, 0, 1), dir_ / "section.png");
  const auto size = png_size(slurp(dir_ / "section.png"));
  ASSERT_TRUE(size.has_value()) << "not a PNG";
  EXPECT_EQ(size->width, 800u);
  EXPECT_EQ(size->height, 800u);
  EXPECT_THAT(files(), ::testing::ElementsAre("section.png"));

  SectionPicture small = half_filled_drum(300, 0, 1);
  small.size_px = 320;
  write_section_picture(small, dir_ / "small.png");
  const auto small_size = png_size(slurp(dir_ / "small.png"));
  ASSERT_TRUE(small_size.has_value());
  EXPECT_EQ(small_size->width, 320u);
  EXPECT_EQ(small_size->height, 320u);
}

// The same picture gives the same bytes, so a difference means the drawing differs.
TEST_F(PlotTest, SectionPictureFollowsItsInput) {
  write_section_picture(half_filled_drum(300, 0, 1), dir_ / "a.png");
  write_section_picture(half_filled_drum(300, 0, 1), dir_ / "same.png");
  write_section_picture(half_filled_drum(300, 1, 1), dir_ / "swapped.png");
  SectionPicture empty = half_filled_drum(0, 0, 1);
  write_section_picture(empty, dir_ / "empty.png");
  const std::string a = slurp(dir_ / "a.png");
  EXPECT_EQ(a, slurp(dir_ / "same.png"));
  EXPECT_NE(a, slurp(dir_ / "swapped.png"));
  EXPECT_NE(a, slurp(dir_ / "empty.png"));
  EXPECT_TRUE(png_size(slurp(dir_ / "empty.png")).has_value());
}

// Species 0 and 1 as ParaView colours a species array of 0 and 1 by default (Cool to Warm: its
// RGB points (0.231, 0.298, 0.753) and (0.706, 0.016, 0.150), rounded to bytes).
TEST_F(PlotTest, SpeciesColoursAreDistinctAndParaViews) {
  EXPECT_EQ(species_colour(0), 0x3B4CC0u);  // blue
  EXPECT_EQ(species_colour(1), 0xB40426u);  // red
  for (unsigned a = 0; a < 8; ++a) {
    for (unsigned b = a + 1; b < 8; ++b) EXPECT_NE(species_colour(a), species_colour(b));
  }
}

// The legend names each species beside a disc of its colour; without names there is none.
TEST_F(PlotTest, SectionPictureHasASpeciesLegend) {
  SectionPicture picture = half_filled_drum(10, 0, 1);
  EXPECT_THAT(section_picture_commands(picture), ::testing::Not(HasSubstr("set label")));
  picture.species_names = {"large (10 mm)", "small (5 mm)"};
  const std::string commands = section_picture_commands(picture);
  EXPECT_THAT(commands, HasSubstr("set label 1 'large (10 mm)' at graph 0.03, graph 0.97"));
  EXPECT_THAT(commands, HasSubstr("lc rgb '#3B4CC0'"));
  EXPECT_THAT(commands, HasSubstr("set label 2 'small (5 mm)'"));
  EXPECT_THAT(commands, HasSubstr("lc rgb '#B40426'"));
  write_section_picture(picture, dir_ / "legend.png");
  write_section_picture(half_filled_drum(10, 0, 1), dir_ / "plain.png");
  EXPECT_NE(slurp(dir_ / "legend.png"), slurp(dir_ / "plain.png"));
}

TEST_F(PlotTest, PictureIntoAMissingFolderIsAnErrorNamingIt) {
  const fs::path png = dir_ / "no" / "such" / "section.png";
  try {
    write_section_picture(half_filled_drum(10, 0, 1), png);
    FAIL() << "wrote into a missing folder";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), png.string());
    EXPECT_THAT(e.message(), HasSubstr("does not exist"));
  }
}

TEST_F(PlotTest, BadGeometryIsAnInternalError) {
  SectionPicture picture = half_filled_drum(10, 0, 1);
  picture.drum_radius = 0.0;
  try {
    write_section_picture(picture, dir_ / "bad.png");
    FAIL();
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInternal);
  }
  picture = half_filled_drum(10, 0, 1);
  picture.beads[3].radius = -1.0;
  EXPECT_THROW(write_section_picture(picture, dir_ / "bad.png"), drumix::Error);
  EXPECT_TRUE(files().empty());
}

// Labels go through literally: quotes survive, and `_` is not a subscript (noenhanced).
TEST_F(PlotTest, SvgPlotCarriesItsLabels) {
  Figure figure;
  figure.title = "Mixing of the bead's bed";
  figure.xlabel = "t [s]";
  figure.ylabel = "index_nn";
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.5 * i;
    figure.series.resize(2);
    figure.series[0].xs.push_back(t);
    figure.series[0].ys.push_back(1.0 - std::exp(-t / 3.0));
    figure.series[1].xs.push_back(t);
    figure.series[1].ys.push_back(i == 7 ? std::nan("") : 1.0 - std::exp(-t / 5.0));
  }
  figure.series[0].label = "nn index";
  figure.series[1].label = "Lacey (cyl)";
  figure.series[1].style = Style::kLinesPoints;
  write_plot(figure, dir_ / "indices.svg", Format::kSvg, Size{640, 480});
  const std::string svg = slurp(dir_ / "indices.svg");
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_THAT(svg, HasSubstr(R"(width="640")"));
  for (const char* text :
       {"nn index", "Lacey (cyl)", "Mixing of the bead's bed", "index_nn", "t [s]"}) {
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  }
  EXPECT_THAT(files(), ::testing::ElementsAre("indices.svg"));

  write_plot(figure, dir_ / "indices.png", Format::kPng);
  const auto size = png_size(slurp(dir_ / "indices.png"));
  ASSERT_TRUE(size.has_value());
  EXPECT_EQ(size->width, 800u);
  EXPECT_EQ(size->height, 600u);
}

// The legend goes below the plot, in columns, with labels cut to 40 characters, for few labels
// as for many: the plot keeps its whole width for the curves (beside it, even two short labels
// took a third of the width).
TEST_F(PlotTest, TheLegendGoesBelowThePlotWithShortenedLabels) {
  // The right edge of the plot area: the frame is the closed path M x0,y0 L x0,y1 L x1,y1 L x1,y0
  // L x0,y0 Z that gnuplot draws around it.
  const auto right_edge = [&](const Figure& figure, const std::string& name) {
    write_plot(figure, dir_ / name, Format::kSvg);
    const std::string svg = slurp(dir_ / name);
    static const std::regex frame(
        R"(M([0-9.]+),([0-9.]+) L\1,([0-9.]+) L([0-9.]+),\3 L\4,\2 L\1,\2 Z)");
    std::smatch m;
    EXPECT_TRUE(std::regex_search(svg, m, frame)) << name;
    return std::pair<double, std::string>(m.empty() ? 0.0 : std::stod(m[4].str()), svg);
  };
  Figure few;
  few.series = {{"case 1", {0, 1}, {0, 1}, Style::kLines},
                {"case 2", {0, 1}, {1, 0}, Style::kLines}};
  Figure many;
  for (int k = 0; k < 12; ++k) {
    many.series.push_back({"case " + std::to_string(k) + " with a label far too long to sit beside",
                           {0, 1},
                           {0, 1.0 * k},
                           Style::kLines});
  }
  Figure none;
  none.series = {{"", {0, 1}, {0, 1}, Style::kLines}};
  const auto [few_edge, few_svg] = right_edge(few, "few.svg");
  const auto [many_edge, many_svg] = right_edge(many, "many.svg");
  const auto [bare_edge, bare_svg] = right_edge(none, "none.svg");
  EXPECT_NE(few_svg.find("<text>case 2</text>"), std::string::npos);
  EXPECT_NE(many_svg.find("<text>case 3 with a label far too long to s...</text>"),
            std::string::npos);
  EXPECT_EQ(many_svg.find("sit beside"), std::string::npos);
  // The plot area reaches as far right as with no legend at all: 775 of the 800 pixels.
  EXPECT_NEAR(few_edge, bare_edge, 1.0);
  EXPECT_NEAR(many_edge, bare_edge, 1.0);
  EXPECT_GT(few_edge, 750.0);
}

TEST_F(PlotTest, FigureWithoutPointsDrawsEmptyAxes) {
  Figure figure;
  figure.title = "nothing yet";
  figure.series.push_back({"empty", {}, {}, Style::kPoints});
  write_plot(figure, dir_ / "empty.svg", Format::kSvg);
  EXPECT_THAT(slurp(dir_ / "empty.svg"), HasSubstr("nothing yet"));
}

TEST_F(PlotTest, RaggedSeriesIsAnInternalError) {
  Figure figure;
  figure.series.push_back({"ragged", {0.0, 1.0}, {0.0}, Style::kLines});
  try {
    write_plot(figure, dir_ / "ragged.svg", Format::kSvg);
    FAIL();
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInternal);
    EXPECT_THAT(e.message(), HasSubstr("ragged"));
  }
}

TEST_F(PlotTest, PlotIntoAMissingFolderIsAnErrorNamingIt) {
  const fs::path svg = dir_ / "missing" / "plot.svg";
  Figure figure;
  figure.series.push_back({"a", {0.0, 1.0}, {0.0, 1.0}, Style::kLines});
  try {
    write_plot(figure, svg, Format::kSvg);
    FAIL() << "wrote into a missing folder";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), svg.string());
  }
}

TEST_F(PlotTest, GnuplotErrorIsReportedAndLeavesNoFiles) {
  try {
    render("plot no_such_function(x)", dir_ / "broken.svg", Format::kSvg);
    FAIL() << "gnuplot accepted an undefined function";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), (dir_ / "broken.svg").string());
    EXPECT_THAT(e.message(), HasSubstr("gnuplot failed"));
    EXPECT_THAT(e.message(), HasSubstr("no_such_function"));
  }
  EXPECT_TRUE(files().empty());
}

TEST_F(PlotTest, MissingGnuplotSaysWhatToInstall) {
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path ? old_path : "";
  ::setenv("PATH", dir_.c_str(), 1);
  std::string message;
  try {
    write_section_picture(half_filled_drum(10, 0, 1), dir_ / "section.png");
  } catch (const drumix::Error& e) {
    message = e.message();
  }
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_THAT(message, HasSubstr("install gnuplot-nox"));
  EXPECT_TRUE(files().empty());
  // Once gnuplot is reachable again, pictures work (and are still pngcairo-sized).
  write_section_picture(half_filled_drum(10, 0, 1), dir_ / "section.png");
  EXPECT_TRUE(png_size(slurp(dir_ / "section.png")).has_value());
}

}  // namespace
}  // namespace plot
