// The figures of each design block: every case's index over time as the mean of its replicates
// with their range as a band, and each factor's level means with 95 % error bars, one series per
// group of cases equal in the other factors; levels never shown as JSON. First the curves and
// points (report/block_figures.h), then the SVGs `drumix report` writes for a small study.
#include "report/block_figures.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "read_text.h"
#include "report/study_report.h"
#include "store/results_database.h"

namespace report {
namespace {

namespace fs = std::filesystem;
using ::testing::DoubleNear;
using ::testing::ElementsAre;
using ::testing::IsEmpty;

// Replicates share their sample times; one run short of the last time leaves the mean and the
// range there to the others; a run without samples does not count.
TEST(BlockFigures, ReplicatesAreAMeanCurveWithTheirRangeAsBand) {
  const plot::Series curve =
      replicate_curve("case 1", {{{0, 1}, {1, 2}, {2, 3}}, {{0, 3}, {1, 4}}, {{0, 2}, {1, 3}}, {}});
  EXPECT_EQ(curve.label, "case 1");
  EXPECT_EQ(curve.bounds, plot::Bounds::kBand);
  EXPECT_THAT(curve.xs, ElementsAre(0, 1, 2));
  EXPECT_THAT(curve.ys, ElementsAre(2, 3, 3));
  EXPECT_THAT(curve.lows, ElementsAre(1, 2, 3));
  EXPECT_THAT(curve.highs, ElementsAre(3, 4, 3));

  const plot::Series alone = replicate_curve("case 2", {{{0, 0.5}, {1, 0.7}}, {}});
  EXPECT_EQ(alone.bounds, plot::Bounds::kNone) << "one run: no band";
  EXPECT_THAT(alone.ys, ElementsAre(0.5, 0.7));
  EXPECT_THAT(alone.lows, IsEmpty());
}

TEST(BlockFigures, LevelsAreNamedNeverAsJson) {
  EXPECT_EQ(level_name("ordinary", "x"), "ordinary");
  EXPECT_EQ(level_name("16", "x"), "16");
  EXPECT_EQ(level_name(R"({"name":"C2","diameter":0.28})", "x"), "C2");
  EXPECT_EQ(level_name(R"({"like":"C","paddles":[]})", "x"), "like C");
  EXPECT_EQ(level_name(R"({"diameter":0.3})", "wide drum"), "wide drum");
  EXPECT_EQ(level_name("[1, 2]", "level 2"), "level 2");
  EXPECT_EQ(level_name("{not json", "level 3"), "level 3");
  EXPECT_EQ(with_level_names(R"(drums (drum={"diameter":0.3}), again {"diameter":0.3})",
                             {{R"({"diameter":0.3})", "level 3"}, {"16", "16"}}),
            "drums (drum=level 3), again level 3");
}

// The Markdown tables: every JSON object that names a level reads by that name, the rest stays.
TEST(BlockFigures, TablesNameInlineDrumsInTheirText) {
  EXPECT_EQ(with_named_objects(R"(drum={"like":"A","scale":0.5,"width":0.07})"), "drum=like A");
  EXPECT_EQ(with_named_objects(R"({"like":"ordinary","scale":0.5})"), "like ordinary");
  EXPECT_EQ(with_named_objects(R"(a={"name":"x}{","d":1}; b={"diameter":0.3})"),
            R"(a=x}{; b={"diameter":0.3})")
      << "braces inside strings are text; an object without a name stays";
  EXPECT_EQ(with_named_objects(R"({"like":"C","paddles":[{"n":8}]} and {"like":"B"})"),
            "like C and like B")
      << "nested objects, two in one cell";
  EXPECT_EQ(with_named_objects("mu_r 0.005, replicate 2"), "mu_r 0.005, replicate 2");
  EXPECT_EQ(with_named_objects(R"(broken {"like":"A")"), R"(broken {"like":"A")");
}

// Numeric levels: on their numbers, in increasing order, bars from the 95 % interval (none for
// one run), cases not measured left out; several groups a little apart.
TEST(BlockFigures, NumericLevelsStandOnTheirNumbersWithErrorBars) {
  const store::BlockFactor rpm{"rotation.rpm", {{"16", 16.0}, {"48", 48.0}, {"60", 60.0}}};
  const Estimate three = estimate({0.59, 0.60, 0.61});
  const Estimate one = estimate({0.5});
  const plot::Figure figure = level_means_figure(
      rpm, {"16", "48", "60"},
      {{"bed.dispersity=mono", {{"48", three}, {"16", one}, {"60", Estimate{}}}}});
  EXPECT_THAT(figure.xtics, IsEmpty());
  ASSERT_EQ(figure.series.size(), 1u);
  const plot::Series& s = figure.series[0];
  EXPECT_EQ(s.label, "bed.dispersity=mono");
  EXPECT_EQ(s.bounds, plot::Bounds::kErrorBars);
  EXPECT_EQ(s.style, plot::Style::kLinesPoints);
  EXPECT_THAT(s.xs, ElementsAre(16, 48));
  EXPECT_THAT(s.ys, ElementsAre(0.5, three.mean));
  EXPECT_THAT(s.lows, ElementsAre(0.5, three.mean - *three.half_width));
  EXPECT_THAT(s.highs, ElementsAre(0.5, three.mean + *three.half_width));

  // Two groups: each point at its own level's number, not shifted beside it (16 rpm at 16).
  const plot::Figure two = level_means_figure(
      rpm, {"16", "48", "60"}, {{"mono", {{"16", three}, {"60", three}}}, {"bi", {{"16", three}}}});
  ASSERT_EQ(two.series.size(), 2u);
  EXPECT_THAT(two.series[0].xs, ElementsAre(16, 60));
  EXPECT_THAT(two.series[1].xs, ElementsAre(16));
}

// Other levels: categories 1, 2, ... with the names as tick labels, the groups set apart.
TEST(BlockFigures, OtherLevelsAreLabelledCategories) {
  const store::BlockFactor drum{"drum", {{"ordinary", {}}, {"C", {}}}};
  const Estimate e = estimate({0.4, 0.5});
  const plot::Figure figure = level_means_figure(
      drum, {"ordinary", "C"},
      {{"bed.dispersity=mono", {{"ordinary", e}, {"C", e}}}, {"bed.dispersity=bi", {{"C", e}}}});
  ASSERT_EQ(figure.xtics.size(), 2u);
  EXPECT_EQ(figure.xtics[0].x, 1.0);
  EXPECT_EQ(figure.xtics[0].label, "ordinary");
  EXPECT_EQ(figure.xtics[1].label, "C");
  ASSERT_EQ(figure.series.size(), 2u);
  EXPECT_EQ(figure.series[0].style, plot::Style::kPoints);
  EXPECT_THAT(figure.series[0].xs, ElementsAre(0.85, 1.85));
  EXPECT_THAT(figure.series[1].xs, ElementsAre(2.15));
}

// The text between gnuplot's SVG group of plot element `n` (from 1) and the next.
std::string plot_element(const std::string& svg, int n) {
  const std::string start = "<g id=\"gnuplot_plot_" + std::to_string(n) + "\"";
  const auto from = svg.find(start);
  if (from == std::string::npos) return "";
  const auto to = svg.find("<g id=\"gnuplot_plot_", from + start.size());
  return svg.substr(from, to == std::string::npos ? std::string::npos : to - from);
}

// Whether an SVG holds `text` (an assertion on it then names the text, not the whole SVG).
bool has(const std::string& svg, const std::string& text) {
  return svg.find(text) != std::string::npos;
}

// Which of `texts` an SVG does not draw as a text element.
std::vector<std::string> missing(const std::string& svg, const std::vector<std::string>& texts) {
  std::vector<std::string> absent;
  for (const auto& text : texts) {
    if (!has(svg, "<text>" + text + "</text>")) absent.push_back(text);
  }
  return absent;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The moves (M) in the paths of an element: a curve is one, its legend sample one, and each error
// bar three more (the bar and its two caps), and the legend sample of error bars two more.
std::size_t moves(const std::string& element) {
  static const std::regex path(R"(<path[^>]* d='([^']*)')");
  std::size_t n = 0;
  for (std::sregex_iterator it(element.begin(), element.end(), path), end; it != end; ++it) {
    n += count((*it)[1].str(), "M");
  }
  return n;
}

// Block "speeds and beds": rpm 16, 48 x mono, bi; mono cases with three runs, "bi 16" with two,
// "bi 48" with one. Block "drums": one run each on an ordinary drum, a JSON drum with a name and
// one without (whose default label spells its JSON). Block "not yet": one case never run.
class BlockFiguresReport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("drumix-block-figures-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    {
      store::ResultsDatabase db((dir_ / "study.sqlite").string());
      db.register_study("s", "s.json", R"({"report": {"average_every": 2}})",
                        {"rotation.rpm", "bed.dispersity", "drum"});
      std::vector<store::BlockMember> members;
      const auto add = [&](std::size_t block, const std::string& label,
                           const std::vector<store::JobFactor>& factors, int runs, double base) {
        for (int r = 0; r < runs; ++r) {
          store::JobRecord job;
          job.id = label + " r" + std::to_string(r + 1);
          job.label = job.id;
          job.spec_json = "{}";
          job.sample_times = 3;
          job.factors = factors;
          db.upsert_job("s", job);
          db.mark_running(job.id, "w");
          std::vector<store::Sample> samples;
          for (int t = 0; t < 3; ++t)
            samples.push_back({1.0 * t, "nn", "all", base + 0.1 * t + 0.01 * r});
          db.record_samples(job.id, samples);
          db.mark_done(job.id, {});
          members.push_back(
              {block, job.id, job.label, members.size(), label, static_cast<std::size_t>(r)});
        }
      };
      const auto setup = [](double rpm, const std::string& dispersity) {
        return std::vector<store::JobFactor>{
            {"rotation.rpm", std::to_string(static_cast<int>(rpm)), rpm},
            {"bed.dispersity", dispersity, std::nullopt}};
      };
      add(0, "mono 16", setup(16, "mono"), 3, 0.40);
      add(0, "mono 48", setup(48, "mono"), 3, 0.50);
      add(0, "bi 16", setup(16, "bi"), 2, 0.45);
      add(0, "bi 48", setup(48, "bi"), 1, 0.55);
      const auto drum = [](const std::string& text) {
        return std::vector<store::JobFactor>{{"drum", text, std::nullopt}};
      };
      add(1, "ordinary drum", drum("ordinary"), 1, 0.3);
      add(1, "named drum", drum(kNamed), 1, 0.35);
      add(1, std::string("drums (drum=") + kNameless + ")", drum(kNameless), 1, 0.33);
      store::JobRecord pending;  // registered, never run
      pending.id = pending.label = "pending";
      pending.spec_json = "{}";
      pending.sample_times = 3;
      pending.factors = drum("ordinary");
      db.upsert_job("s", pending);
      members.push_back({2, "pending", "pending", members.size(), "pending", 0});
      db.register_blocks(
          "s",
          {{"speeds and beds",
            "factorial",
            {{"rotation.rpm", {{"16", 16.0}, {"48", 48.0}}},
             {"bed.dispersity", {{"mono", std::nullopt}, {"bi", std::nullopt}}}},
            {}},
           {"drums",
            "cases",
            {{"drum",
              {{"ordinary", std::nullopt}, {kNamed, std::nullopt}, {kNameless, std::nullopt}}}},
            {}},
           {"not yet", "cases", {{"drum", {{"ordinary", std::nullopt}}}}, {}}},
          members);
    }
    store::ResultsDatabase db((dir_ / "study.sqlite").string(),
                              store::ResultsDatabase::Mode::kReadOnly);
    files_ = write_study_report(db, (dir_ / "report").string(), "csv");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string svg(const std::string& name) const { return read(dir_ / "report" / name); }
  bool written(const std::string& name) const {
    const std::string path = (dir_ / "report" / name).string();
    return std::find(files_.begin(), files_.end(), path) != files_.end() && fs::exists(path);
  }

  static constexpr const char* kNamed = R"({"name":"C2","diameter":0.28})";
  static constexpr const char* kNameless = R"({"diameter":0.3})";
  fs::path dir_;
  std::vector<std::string> files_;
};

TEST_F(BlockFiguresReport, EveryBlockFigureInPngAndSvg) {
  for (const char* stem :
       {"block_1_index_vs_time", "block_1_mean_vs_rotation_rpm", "block_1_mean_vs_bed_dispersity",
        "block_2_index_vs_time", "block_2_mean_vs_drum"}) {
    EXPECT_TRUE(written(std::string(stem) + ".png")) << stem;
    EXPECT_TRUE(written(std::string(stem) + ".svg")) << stem;
  }
  // A factor of one level in its block has no figure of its own.
  EXPECT_FALSE(fs::exists(dir_ / "report/block_3_mean_vs_drum.svg"));
  // A block not run yet: empty axes that say so.
  EXPECT_THAT(missing(svg("block_3_index_vs_time.svg"), {"no case measured yet"}), IsEmpty());
}

// Each case a curve in the legend by its label; the three replicated cases a translucent band
// each, drawn before the four curves (seven plot elements); "bi 48", one run, none.
TEST_F(BlockFiguresReport, IndexOverTimeHasEachCaseWithItsBand) {
  const std::string figure = svg("block_1_index_vs_time.svg");
  EXPECT_THAT(missing(figure, {"mono 16", "mono 48", "bi 16", "bi 48",
                               "mean of each case's replicates, band: their min to max",
                               "rotation time [s]", "nn index (all) [-]"}),
              IsEmpty());
  EXPECT_EQ(count(figure, "fill-opacity"), 3u);
  for (int n = 1; n <= 3; ++n) EXPECT_TRUE(has(plot_element(figure, n), "<polygon")) << n;
  EXPECT_TRUE(has(plot_element(figure, 7), "<text>bi 48</text>"));
  EXPECT_THAT(plot_element(figure, 8), IsEmpty());
  EXPECT_FALSE(has(figure, "mono 16 r1")) << "cases, not their runs";

  const std::string drums = svg("block_2_index_vs_time.svg");
  // The nameless JSON drum's default label with the level's name in place of its JSON; a case
  // label that does not name its level gets it in brackets ("named drum (C2)").
  EXPECT_THAT(missing(drums, {"one run per case", "ordinary drum", "named drum (C2)",
                              "drums (drum=level 3)"}),
              IsEmpty());
  EXPECT_FALSE(has(drums, "<polygon"));
  EXPECT_FALSE(has(drums, "diameter"));
}

// rpm on a numeric axis (tick numbers, no categories), one series per bed with error bars at
// both speeds but for "bi 48" (one run).
TEST_F(BlockFiguresReport, MeansAgainstNumericLevelsHaveErrorBarsPerGroup) {
  const std::string figure = svg("block_1_mean_vs_rotation_rpm.svg");
  EXPECT_THAT(missing(figure, {"rotation.rpm [rpm]", "mean nn index (all) [-] over the rotation",
                               "mean nn over the rotation, the index averaged every 2 s",
                               "bars: 95 % interval of the mean (Student t); none for a case "
                               "of one run",
                               " 20", " 40"}),
              IsEmpty());
  EXPECT_FALSE(has(figure, "<text>mono</text>"));
  const std::string mono = plot_element(figure, 1);
  const std::string bi = plot_element(figure, 2);
  EXPECT_TRUE(has(mono, "<text>bed.dispersity=mono</text>"));
  EXPECT_TRUE(has(bi, "<text>bed.dispersity=bi</text>"));
  // Legend sample 3, curve 1, a bar with caps 3 per point: two bars for mono, but bi 48's of
  // zero height may be drawn or not (bi 16's is).
  EXPECT_EQ(moves(mono), 3u + 1u + 2u * 3u);
  EXPECT_GE(moves(bi), 3u + 1u + 3u);
}

// Beds and drums as labelled categories; a JSON drum by its name, or by the label of its one case
// when that is not JSON itself, else by its number.
TEST_F(BlockFiguresReport, MeansAgainstOtherLevelsHaveTheirNamesAsTicks) {
  const std::string beds = svg("block_1_mean_vs_bed_dispersity.svg");
  EXPECT_THAT(missing(beds, {"mono", "bi", "rotation.rpm=16", "rotation.rpm=48", "bed.dispersity"}),
              IsEmpty());

  const std::string drums = svg("block_2_mean_vs_drum.svg");
  // One group: no other factor to name it by.
  EXPECT_THAT(missing(drums, {"ordinary", "C2", "level 3", "drum", "mean of the replicates"}),
              IsEmpty());
  EXPECT_FALSE(has(drums, "diameter"));
}

}  // namespace
}  // namespace report
