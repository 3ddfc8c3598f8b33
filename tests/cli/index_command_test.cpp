#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "run_drumix.h"

namespace cli {
namespace {

using testing::run_drumix;
using testing::write_temp_file;

// A CSV bed of n random particles in the unit cube; species by x < split (or random if split < 0).
std::string random_csv(int n, double split, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::string text = "id,x,y,z,type,radius\n";
  for (int i = 0; i < n; ++i) {
    const double x = unit(rng), y = unit(rng), z = unit(rng);
    const int type = split < 0 ? (unit(rng) < 0.5 ? 1 : 2) : (x < split ? 1 : 2);
    text += std::to_string(i) + "," + std::to_string(x) + "," + std::to_string(y) + "," +
            std::to_string(z) + "," + std::to_string(type) + ",0.005\n";
  }
  return text;
}

struct BadInput {
  std::string name;
  std::string text;
  std::string expected;  // the message after "drumix: PATH"
};

TEST(IndexCommand, EveryBadInputGivesFileLineAndExitCodeTwo) {
  const std::string header = "x,y,z,type,radius\n";
  const std::vector<BadInput> cases = {
      {"empty.csv", "", ":1: the file is empty (a CSV file needs a header line)"},
      {"missing-column.csv", "x,y,z,radius\n1,2,3,1\n",
       ":1: missing column 'type' (the header has: x, y, z, radius)"},
      {"non-numeric.csv", header + "1,2,3,1,1\n1,two,3,2,1\n",
       ":3: column 'y': 'two' is not a number"},
      {"nan.csv", header + "1,2,3,1,1\nnan,2,3,2,1\n",
       ":3: column 'x': coordinate is not finite (nan)"},
      {"infinite.csv", header + "1,2,3,1,1\n1,2,inf,2,1\n",
       ":3: column 'z': coordinate is not finite (inf)"},
      {"column-count.csv", header + "1,2,3,1,1\n1,2,3,2,1,7\n",
       ":3: expected 5 fields as in the header, found 6"},
      {"single-species.csv", header + "1,2,3,1,1\n2,2,3,1,1\n",
       ":1: only one species (type 1); mixing indices need particles of two species"},
  };
  for (const auto& c : cases) {
    const auto path = write_temp_file(c.name, c.text);
    const auto r = run_drumix("index " + path);
    EXPECT_EQ(r.exit_code, 2) << c.name;
    EXPECT_EQ(r.err, "drumix: " + path + c.expected + "\n") << c.name;
    EXPECT_EQ(r.out, "") << c.name;
  }
}

TEST(IndexCommand, MissingFileIsExitCodeTwo) {
  const auto r = run_drumix("index /nonexistent/bed.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "drumix: /nonexistent/bed.csv: cannot open the file (No such file or directory)\n");
}

TEST(IndexCommand, BadOptionsAreExitCodeTwo) {
  const auto path = write_temp_file("ok.csv", random_csv(500, -1, 1));
  for (const std::string args :
       {"--grid 10,10", "--grid 0,2,2", "--method foo", "--region tube:1", "--region x=shell:2,1",
        "--axis 0,0,0,0,0,0", "--k 0", "--species 1=3", "--no-such-option"}) {
    const auto r = run_drumix("index " + path + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.err.rfind("drumix: ", 0), 0u) << args << ": " << r.err;
  }
  EXPECT_EQ(run_drumix("").exit_code, 2);
}

TEST(IndexCommand, GridWithNoUsableCellIsAClearError) {
  const auto path = write_temp_file("sparse.csv", random_csv(200, -1, 2));
  const auto r = run_drumix("index " + path + " --grid 20,20,20");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("lacey cartesian 20x20x20: no cell holds at least 10 particles"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.rfind("drumix: " + path + ":1: region 'all': ", 0), 0u) << r.err;
}

// Without --grid the grid fits the bed: a 3 000-bead dump, which the 10 x 10 x 10 grid left with
// no usable cell (exit 2), gets 4 x 4 x 4; a bed too sparse for any grid gets nn and a warning.
TEST(IndexCommand, TheDefaultGridFitsTheBedAndNnIsAlwaysPrinted) {
  const auto path = write_temp_file("three-thousand.csv", random_csv(3000, -1, 4));
  const auto r = run_drumix("index " + path + " --csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("timestep,region,particles,index,value,detail\n", 0), 0u) << r.out;
  EXPECT_NE(r.out.find(",all,3000,nn,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(",all,3000,lacey cartesian 4x4x4,"), std::string::npos) << r.out;
  const auto sparse = write_temp_file("sparse-default.csv", random_csv(40, -1, 5));
  const auto s = run_drumix("index " + sparse);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(s.out.find("nn (k="), std::string::npos) << s.out;
  EXPECT_NE(s.err.find("warning: " + sparse + ", region 'all': no Lacey index"), std::string::npos)
      << s.err;
}

TEST(IndexCommand, JsonHasOneObjectPerTimestepWithEveryRegionAndGrid) {
  std::string dump;
  for (int step : {0, 1000}) {
    const std::string csv = random_csv(3000, step == 0 ? 0.5 : -1, 3 + step);
    dump += "ITEM: TIMESTEP\n" + std::to_string(step) +
            "\nITEM: NUMBER OF ATOMS\n3000\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
            "ITEM: ATOMS id x y z type radius\n";
    std::istringstream lines(csv);
    std::string line;
    std::getline(lines, line);  // header
    while (std::getline(lines, line)) {
      for (auto& ch : line) ch = ch == ',' ? ' ' : ch;
      dump += line + "\n";
    }
  }
  const auto path = write_temp_file("two-steps.dump", dump);
  const auto r =
      run_drumix("index " + path +
                 " --json --grid 5,5,5 --grid 2,2,2 --cyl-grid 2,4,2 "
                 "--axis 0.5,0,0.5,0,1,0 --region mid=middle:0.2 --region wall=wall:0.1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  ASSERT_EQ(json.size(), 2u);
  EXPECT_EQ(json[0]["timestep"], 0);
  EXPECT_EQ(json[1]["timestep"], 1000);
  for (const auto& frame : json) {
    ASSERT_EQ(frame["regions"].size(), 3u);
    EXPECT_EQ(frame["regions"][0]["name"], "all");
    EXPECT_EQ(frame["regions"][0]["particles"], 3000);
    EXPECT_EQ(frame["regions"][1]["name"], "mid");
    EXPECT_EQ(frame["regions"][2]["name"], "wall");
    for (const auto& region : frame["regions"]) {
      EXPECT_EQ(region["nearest_neighbour"]["k"], 12);
      ASSERT_EQ(region["lacey"].size(), 3u);
      EXPECT_EQ(region["lacey"][2]["grid"], "cylindrical 2x4x2");
    }
  }
  // Segregated at step 0, random at step 1000.
  EXPECT_LT(json[0]["regions"][0]["nearest_neighbour"]["index"].get<double>(), 0.2);
  EXPECT_NEAR(json[1]["regions"][0]["nearest_neighbour"]["index"].get<double>(), 1.0, 0.05);
  EXPECT_NEAR(json[1]["regions"][0]["lacey"][1]["index"].get<double>(), 1.0, 0.1);
}

TEST(IndexCommand, TableNamesEveryIndex) {
  const auto path = write_temp_file("table.csv", random_csv(2000, 0.5, 9));
  const auto r = run_drumix("index " + path + " --method nn --k 6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("nn (k=6)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nn normalised (k=6)"), std::string::npos);
  EXPECT_EQ(r.out.find("lacey"), std::string::npos);
}

}  // namespace
}  // namespace cli
