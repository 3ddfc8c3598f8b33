#include "geometry/stl.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "core/error.h"

namespace geometry {
namespace {

namespace fs = std::filesystem;

// The unit cube [0, 1]³ in mm as 12 facets.
std::vector<std::array<Vec3, 3>> cube_facets() {
  const Vec3 c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                     {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::vector<std::array<Vec3, 3>> out;
  for (const auto& t : f) out.push_back({c[t[0]], c[t[1]], c[t[2]]});
  return out;
}

class StlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("drumix_stl_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  static std::string ascii(const std::vector<std::array<Vec3, 3>>& facets) {
    std::ostringstream s;
    s.precision(17);
    s << "solid cube\n";
    for (const auto& t : facets) {
      s << "  facet normal 0 0 0\n    outer loop\n";
      for (const Vec3& v : t) s << "      vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
      s << "    endloop\n  endfacet\n";
    }
    s << "endsolid cube\n";
    return s.str();
  }

  static void put_u32(std::string& out, std::uint32_t x) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((x >> (8 * i)) & 0xff));
  }

  // A header starting with "solid", as many binary exporters write.
  static std::string binary(const std::vector<std::array<Vec3, 3>>& facets) {
    std::string out = "solid cube, binary";
    out.resize(80, ' ');
    put_u32(out, static_cast<std::uint32_t>(facets.size()));
    for (const auto& t : facets) {
      for (int i = 0; i < 3; ++i) put_u32(out, 0);
      for (const Vec3& v : t) {
        for (int i = 0; i < 3; ++i)
          put_u32(out, std::bit_cast<std::uint32_t>(static_cast<float>(v[i])));
      }
      out.push_back(0);
      out.push_back(0);
    }
    return out;
  }

  static std::string error_of(const std::string& path, double scale = 1.0) {
    try {
      read_stl(path, scale);
    } catch (const drumix::Error& e) {
      return e.what();
    }
    return "no error";
  }

  fs::path dir_;
};

TEST_F(StlTest, AsciiAndBinaryCubeReadIdentically) {
  const auto facets = cube_facets();
  const StlMesh a = read_stl(write("cube_ascii.stl", ascii(facets)), 0.001);
  const StlMesh b = read_stl(write("cube_binary.stl", binary(facets)), 0.001);
  EXPECT_FALSE(a.binary);
  EXPECT_TRUE(b.binary);
  ASSERT_EQ(a.triangles.size(), 12u);
  ASSERT_EQ(b.triangles.size(), 12u);
  EXPECT_EQ(a.skipped_degenerate, 0u);
  for (std::size_t i = 0; i < 12; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(a.triangles[i][k], b.triangles[i][k]);  // 0 and 1 are exact in float32
      EXPECT_EQ(a.triangles[i][k], 0.001 * facets[i][k]);
    }
  }
}

TEST_F(StlTest, AsciiIsCaseInsensitiveAndTakesSeveralSolids) {
  const std::string text =
      "SOLID a\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX +1 0 0\nVERTEX 0 1e0 0\n"
      "ENDLOOP\nENDFACET\nENDSOLID a\nsolid b\nendsolid b\n";
  const StlMesh m = read_stl(write("upper.stl", text));
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.triangles[0][1], Vec3(1, 0, 0));
  EXPECT_EQ(m.triangles[0][2], Vec3(0, 1, 0));
}

TEST_F(StlTest, DegenerateFacetsAreSkippedAndCounted) {
  auto facets = cube_facets();
  facets.push_back({Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)});  // collinear
  facets.push_back({Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 1, 0)});  // repeated vertex
  const StlMesh a = read_stl(write("degenerate.stl", ascii(facets)));
  const StlMesh b = read_stl(write("degenerate.bin.stl", binary(facets)));
  EXPECT_EQ(a.triangles.size(), 12u);
  EXPECT_EQ(a.skipped_degenerate, 2u);
  EXPECT_EQ(b.triangles.size(), 12u);
  EXPECT_EQ(b.skipped_degenerate, 2u);
}

TEST_F(StlTest, ErrorsNameFileAndLineOrByte) {
  const std::string missing = (dir_ / "missing.stl").string();
  EXPECT_EQ(error_of(missing), missing + ": cannot open STL file");

  std::string text = ascii(cube_facets());
  const std::string bad_number = text;
  const std::string bad_path = write(
      "bad_number.stl", bad_number.substr(0, bad_number.find("vertex 0 0 0")) + "vertex 0 abc 0\n");
  // Line 1 solid, 2 facet, 3 outer loop, 4 the vertex.
  EXPECT_EQ(error_of(bad_path), bad_path + ":4: expected a number (vertex coordinate), got 'abc'");

  const std::string cut_path = write("cut.stl", text.substr(0, text.find("endloop")));
  EXPECT_EQ(error_of(cut_path), cut_path + ":7: file ends early: expected endloop");

  const std::string keyword_path = write("keyword.stl", "solid x\nfacet normal 0 0 1\nouter lop\n");
  EXPECT_EQ(error_of(keyword_path), keyword_path + ":3: expected 'loop', got 'lop'");

  const std::string bin = binary(cube_facets());
  const std::string short_path = write("short.stl", bin.substr(0, bin.size() - 7));
  EXPECT_EQ(error_of(short_path),
            short_path + ": byte 634: truncated binary STL: header announces 12 facets (684 " +
                "bytes), file has 677 bytes");
  const std::string tiny_path = write("tiny.stl", std::string(40, '\0'));
  EXPECT_EQ(error_of(tiny_path), tiny_path +
                                     ": byte 40: truncated binary STL: 40 bytes, shorter than "
                                     "the 84-byte header");

  std::string nan_bin = bin;
  const std::uint32_t nan_bits =
      std::bit_cast<std::uint32_t>(std::numeric_limits<float>::quiet_NaN());
  for (int i = 0; i < 4; ++i)
    nan_bin[84 + 50 + 12 + 4 + i] = static_cast<char>((nan_bits >> (8 * i)) & 0xff);
  const std::string nan_path = write("nan.stl", nan_bin);
  EXPECT_EQ(error_of(nan_path), nan_path + ": byte 150: facet 1 has a non-finite coordinate");

  EXPECT_NE(error_of(write("ok.stl", text), 0.0).find("scale must be finite and positive"),
            std::string::npos);
}

}  // namespace
}  // namespace geometry
