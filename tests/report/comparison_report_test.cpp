// comparison.{md,csv,json}: published findings of every kind beside the study's own results in a
// database made by hand (no DEM run): signs that agree and differ, published numbers inside and
// outside our intervals, optima that agree and differ, rankings, spreads against their bound,
// the scaled study's note; a study without findings.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "read_text.h"
#include "report/published_comparison.h"
#include "report/study_report.h"
#include "store/results_database.h"

namespace report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

class ComparisonReport : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("drumix-comparison-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A done job of `study` whose index is `value` at every sample time (t = 0, 1, 2).
  void add_run(store::ResultsDatabase& db, const std::string& study, const std::string& id,
               const std::vector<store::JobFactor>& factors, double value) {
    store::JobRecord job;
    job.id = id;
    job.label = id;
    job.spec_json = "{}";
    job.sample_times = 3;
    job.factors = factors;
    db.upsert_job(study, job);
    db.mark_running(id, "w");
    db.record_samples(
        id, {{0.0, "nn", "all", value}, {1.0, "nn", "all", value}, {2.0, "nn", "all", value}});
    db.mark_done(id, {});
  }

  // The runs of one case of block `block`: one job per value (its replicates).
  void add_case(store::ResultsDatabase& db, std::vector<store::BlockMember>& members,
                std::size_t block, const std::string& label,
                const std::vector<store::JobFactor>& factors, const std::vector<double>& values) {
    for (std::size_t r = 0; r < values.size(); ++r) {
      const std::string id = label + " r" + std::to_string(r + 1);
      add_run(db, "s", id, factors, values[r]);
      members.push_back({block, id, id, members.size(), label, r});
    }
  }

  static store::PublishedFindingRecord finding(std::size_t block, const std::string& label,
                                               const std::string& factor, const std::string& kind) {
    store::PublishedFindingRecord f;
    f.block = block;
    f.block_label = label;
    f.factor = factor;
    f.kind = kind;
    f.index_name = "nn";
    return f;
  }
  static store::PublishedFindingRecord change(std::size_t block, const std::string& label,
                                              const std::string& factor, const std::string& level,
                                              const std::string& reference, double value,
                                              const std::string& given = "{}") {
    auto f = finding(block, label, factor, "percent_change");
    f.level = level;
    f.reference = reference;
    f.value = value;
    f.given_json = given;
    return f;
  }

  fs::path dir_;
};

// speeds: rpm 16, 48, 60 with three runs each (means 0.50, 0.60, 0.65, s = 0.01); set-ups:
// dispersity x drum, one run each (mono: ordinary 0.40, C 0.46; bi: ordinary 0.50, C 0.45);
// friction: mu_r 0, 0.01, 0.025 with three runs each (means 1.0, 0.99, 1.005, s = 1e-4).
TEST_F(ComparisonReport, EveryKindOfFindingBesideOurs) {
  {
    store::ResultsDatabase db((dir_ / "study.sqlite").string());
    db.register_study("s", "s.json", "{}",
                      {"rotation.rpm", "bed.dispersity", "drum", "contact.rolling_friction"});
    std::vector<store::BlockMember> members;
    const auto rpm = [](double v) {
      return store::JobFactor{"rotation.rpm", fmt::format("{:g}", v), v};
    };
    add_case(db, members, 0, "rpm 16", {rpm(16)}, {0.49, 0.50, 0.51});
    add_case(db, members, 0, "rpm 48", {rpm(48)}, {0.59, 0.60, 0.61});
    add_case(db, members, 0, "rpm 60", {rpm(60)}, {0.64, 0.65, 0.66});
    const auto setup = [](const std::string& dispersity, const std::string& drum) {
      return std::vector<store::JobFactor>{{"bed.dispersity", dispersity, std::nullopt},
                                           {"drum", drum, std::nullopt}};
    };
    add_case(db, members, 1, "mono ordinary", setup("mono", "ordinary"), {0.40});
    add_case(db, members, 1, "mono C", setup("mono", "C"), {0.46});
    add_case(db, members, 1, "bi ordinary", setup("bi", "ordinary"), {0.50});
    add_case(db, members, 1, "bi C", setup("bi", "C"), {0.45});
    const auto mu = [](const std::string& text, double v) {
      return std::vector<store::JobFactor>{{"contact.rolling_friction", text, v}};
    };
    add_case(db, members, 2, "mu 0", mu("0", 0.0), {0.9999, 1.0, 1.0001});
    add_case(db, members, 2, "mu 0.01", mu("0.01", 0.01), {0.9899, 0.99, 0.9901});
    add_case(db, members, 2, "mu 0.025", mu("0.025", 0.025), {1.0049, 1.005, 1.0051});
    db.register_blocks(
        "s",
        {{"speeds",
          "factorial",
          {{"rotation.rpm", {{"16", 16.0}, {"48", 48.0}, {"60", 60.0}}}},
          {}},
         {"set-ups",
          "factorial",
          {{"bed.dispersity", {{"mono", std::nullopt}, {"bi", std::nullopt}}},
           {"drum", {{"ordinary", std::nullopt}, {"C", std::nullopt}}}},
          {}},
         {"friction",
          "factorial",
          {{"contact.rolling_friction", {{"0", 0.0}, {"0.01", 0.01}, {"0.025", 0.025}}}},
          {}}},
        members);
    store::PublishedRecord published{
        "A. Author, Drums (2020)", "the abstract says 48 rpm", "signs_and_rankings", {}};
    auto& f = published.findings;
    f.push_back(change(0, "speeds", "rotation.rpm", "60", "16", 45.0));
    f.push_back(change(0, "speeds", "rotation.rpm", "60", "48", 5.0));
    f.push_back(
        change(1, "set-ups", "drum", "C", "ordinary", 15.36, R"({"bed.dispersity":"mono"})"));
    f.push_back(change(1, "set-ups", "drum", "C", "ordinary", 13.28, R"({"bed.dispersity":"bi"})"));
    auto best = finding(0, "speeds", "rotation.rpm", "optimum");
    best.level = "60";
    best.where = "conclusions";
    f.push_back(best);
    best.level = "48";
    best.where = "abstract";
    best.quote = "48 rpm | the best";
    f.push_back(best);
    f.push_back(change(2, "friction", "contact.rolling_friction", "0.01", "0", -1.0));
    f.push_back(change(2, "friction", "contact.rolling_friction", "0.025", "0", -2.0));
    auto bound = finding(2, "friction", "contact.rolling_friction", "spread_bound");
    bound.value = 0.85;
    f.push_back(bound);
    bound.value = 2.0;
    f.push_back(bound);
    db.register_published("s", published);
  }
  store::ResultsDatabase db((dir_ / "study.sqlite").string(),
                            store::ResultsDatabase::Mode::kReadOnly);
  write_study_report(db, (dir_ / "report").string(), "");
  const json comparison = json::parse(read(dir_ / "report/comparison.json"));
  EXPECT_EQ(comparison["source"], "A. Author, Drums (2020)");
  EXPECT_EQ(comparison["scope"], "signs_and_rankings");
  const json& rows = comparison["findings"];
  ASSERT_EQ(rows.size(), 10u);
  // 60 vs 16: +30 % against their +45 %: the sign agrees, their number is outside our interval.
  EXPECT_EQ(rows[0]["theirs"], "+45.00 %");
  EXPECT_THAT(rows[0]["ours"].get<std::string>(), HasSubstr("+30.00 ± "));
  EXPECT_EQ(rows[0]["sign"], "same sign");
  EXPECT_EQ(rows[0]["theirs in our interval"], "outside");
  EXPECT_EQ(rows[0]["verdict"], "numbers not comparable (scaled study): read sign and ranking");
  // 60 vs 48: +8.33 ± 3.9 %: their +5 % is inside.
  EXPECT_THAT(rows[1]["ours"].get<std::string>(), HasSubstr("+8.33 ± 3.9"));
  EXPECT_EQ(rows[1]["theirs in our interval"], "inside");
  // The two changes of 60 rpm rank the other speeds alike.
  EXPECT_EQ(rows[0]["ranking"], "ours: 16 > 48; theirs: 16 > 48; Spearman rho 1.00");
  EXPECT_EQ(rows[1]["ranking"], rows[0]["ranking"]);
  // C against the ordinary drum within each dispersity, one run each.
  EXPECT_EQ(rows[2]["with"], "bed.dispersity=mono");
  EXPECT_EQ(rows[2]["ours"], "+15.00 % (one run: no interval)");
  EXPECT_EQ(rows[2]["sign"], "same sign");
  EXPECT_EQ(rows[2]["theirs in our interval"], "no interval");
  EXPECT_EQ(rows[2]["ranking"], "") << "alone in its group";
  EXPECT_EQ(rows[3]["with"], "bed.dispersity=bi");
  EXPECT_EQ(rows[3]["ours"], "-10.00 % (one run: no interval)");
  EXPECT_EQ(rows[3]["sign"], "opposite sign");
  // Optima: 60 rpm is ours too, and stands out of 48 rpm; the abstract's 48 rpm is not.
  EXPECT_EQ(rows[4]["ranking"], "same level");
  EXPECT_THAT(rows[4]["ours"].get<std::string>(),
              HasSubstr("60 (mean 0.6500); runner-up 48: +8.33 ± 3.9"));
  EXPECT_THAT(rows[4]["ours"].get<std::string>(), HasSubstr("distinguishable from it"));
  EXPECT_EQ(rows[4]["where"], "conclusions");
  EXPECT_EQ(rows[5]["ranking"], "differs (ours 60; theirs ranks 2 of 3 in ours)");
  EXPECT_EQ(rows[5]["theirs in our interval"], "n/a");
  // Rolling friction: the levels against mu_r 0 rank the other way round.
  EXPECT_EQ(rows[6]["sign"], "same sign");
  EXPECT_EQ(rows[7]["sign"], "opposite sign");
  EXPECT_EQ(rows[7]["ranking"], "ours: 0.025 > 0.01; theirs: 0.01 > 0.025; Spearman rho -1.00");
  // Spread 0.015 / 0.99833 = 1.50 %, tight: above a 0.85 % bound, below a 2 % one.
  EXPECT_THAT(rows[8]["ours"].get<std::string>(), HasSubstr("1.50 % ["));
  EXPECT_EQ(rows[8]["theirs"], "≤ 0.85 %");
  EXPECT_EQ(rows[8]["theirs in our interval"], "outside: ours above the bound");
  EXPECT_EQ(rows[9]["theirs in our interval"], "outside: ours below the bound");

  const std::string md = read(dir_ / "report/comparison.md");
  EXPECT_THAT(md, HasSubstr("Source: A. Author, Drums (2020)"));
  EXPECT_THAT(md, HasSubstr("Note: the abstract says 48 rpm"));
  EXPECT_THAT(md, HasSubstr("**Only signs and rankings are comparable.**"));
  EXPECT_THAT(md, HasSubstr("48 rpm \\| the best")) << "a '|' in a cell is escaped";
  const std::string csv = read(dir_ / "report/comparison.csv");
  EXPECT_THAT(csv,
              HasSubstr("finding,block,factor,with,kind,level,reference,theirs,ours,verdict,sign"));
  // The rolling-friction block's spread in block_3_factors carries its interval too.
  EXPECT_THAT(read(dir_ / "report/block_3_factors.csv"),
              HasSubstr("spread (max - min) / mean of the level means,,,\"0.0150 [0.01"));
}

// The committed full-size mono block as it stood on 2026-12-17 (results/paper-full-mono, the fill
// before drumix-model-2): mean nn of the ordinary drum 0.4208, 0.4109, 0.4305 and of
// configuration C 0.7001, 0.6945, 0.6989 over three runs each, against the published +15.36 %.
// Ours +65.86 %; one run of each case predicts it within ± t(0.975, 2.13) x 4.534 = ± 18.4
// (each case's variance s² (1 + 1/3), delta method, Welch's df), so the verdict is that the
// published number differs, by -50.5 points, though the signs are the same.
TEST_F(ComparisonReport, APublishedNumberFourTimesOursDiffersThoughItsSignIsTheSame) {
  {
    store::ResultsDatabase db((dir_ / "study.sqlite").string());
    db.register_study("s", "s.json", "{}", {"drum"});
    std::vector<store::BlockMember> members;
    const auto drum = [](const std::string& name) {
      return std::vector<store::JobFactor>{{"drum", name, std::nullopt}};
    };
    add_case(db, members, 0, "case 1", drum("ordinary"), {0.4208, 0.4109, 0.4305});
    add_case(db, members, 0, "case 4", drum("C"), {0.7001, 0.6945, 0.6989});
    db.register_blocks("s",
                       {{"Table 2, cases 1-4",
                         "factorial",
                         {{"drum", {{"ordinary", std::nullopt}, {"C", std::nullopt}}}},
                         {}}},
                       members);
    store::PublishedRecord published{"the study", "", "numbers", {}};
    published.findings.push_back(change(0, "Table 2, cases 1-4", "drum", "C", "ordinary", 15.36));
    db.register_published("s", published);
  }
  store::ResultsDatabase db((dir_ / "study.sqlite").string(),
                            store::ResultsDatabase::Mode::kReadOnly);
  write_study_report(db, (dir_ / "report").string(), "");
  const json rows = json::parse(read(dir_ / "report/comparison.json"))["findings"];
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_THAT(rows[0]["ours"].get<std::string>(), HasSubstr("+65.86 ± "));
  const std::string verdict = rows[0]["verdict"];
  EXPECT_THAT(verdict, HasSubstr("differs by -50.50 points (ours +65.86 ± "));
  const double half_width = t975(2.1315) * 4.5339;
  EXPECT_THAT(verdict, HasSubstr(fmt::format("± {:.1f}", half_width)));
  EXPECT_NEAR(half_width, 18.4, 0.2);
  EXPECT_EQ(rows[0]["sign"], "same sign");
  EXPECT_EQ(rows[0]["theirs in our interval"], "outside");
  EXPECT_THAT(read(dir_ / "report/comparison.md"), ::testing::Not(HasSubstr("agrees")));
}

TEST_F(ComparisonReport, StudyWithoutFindingsSaysSo) {
  {
    store::ResultsDatabase db((dir_ / "study.sqlite").string());
    db.register_study("s", "s.json", "{}", {"rotation.rpm"});
    std::vector<store::BlockMember> members;
    add_case(db, members, 0, "rpm 8", {{"rotation.rpm", "8", 8.0}}, {0.5});
    db.register_blocks("s", {{"one", "cases", {{"rotation.rpm", {{"8", 8.0}}}}, {}}}, members);
  }
  store::ResultsDatabase db((dir_ / "study.sqlite").string(),
                            store::ResultsDatabase::Mode::kReadOnly);
  write_study_report(db, (dir_ / "report").string(), "");
  EXPECT_THAT(read(dir_ / "report/comparison.md"),
              HasSubstr("The study file has no \"published\" section: nothing to compare"));
  EXPECT_TRUE(json::parse(read(dir_ / "report/comparison.json"))["findings"].empty());
  const std::string csv = read(dir_ / "report/comparison.csv");
  EXPECT_EQ(csv.find('\n') + 1, csv.size()) << "the header only";
  // Only the format asked for.
  write_study_report(db, (dir_ / "csv-only").string(), "csv");
  EXPECT_TRUE(fs::exists(dir_ / "csv-only/comparison.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "csv-only/comparison.md"));
  EXPECT_FALSE(fs::exists(dir_ / "csv-only/comparison.json"));
}

TEST(Spearman, RankCorrelationWithTies) {
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3}, {10, 20, 30}), 1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3}, {3, 2, 1}), -1.0);
  // Ranks (1, 2, 3, 4) against (1.5, 1.5, 3, 4): r = 4.5 / sqrt(5 x 4.5) = 0.948683.
  EXPECT_NEAR(spearman({1, 2, 3, 4}, {5, 5, 6, 7}), 0.948683, 1e-6);
  EXPECT_TRUE(std::isnan(spearman({1, 1}, {1, 2})));
  EXPECT_TRUE(std::isnan(spearman({1}, {1})));
}

}  // namespace
}  // namespace report
