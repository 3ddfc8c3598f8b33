#include "mixing/particle_file.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace mixing {
namespace {

// Writes `text` to a fresh file in the test's temporary folder and returns its path.
std::string write_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("drumix-particle-file-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The "where" of the error reading `text` as `format`.
std::string error_location(const std::string& name, const std::string& text,
                           ParticleFileFormat format = ParticleFileFormat::kAuto) {
  const auto path = write_file(name, text);
  try {
    read_particle_file(path, format);
  } catch (const drumix::Error& e) {
    return e.where().substr(path.size()) + " " + e.message();
  }
  return "no error";
}

TEST(ParticleFile, CsvColumnsInAnyOrderWithExtras) {
  const auto path = write_file("ok.csv",
                               "# a comment\n"
                               "id, radius ,type,z,y,x,vx\n"
                               "1,0.005,2,0.3,0.2,0.1,9\n"
                               "\n"
                               "2,0.0025,1,-1e-3,+2.5,3,9\r\n");
  const auto frames = read_particle_file(path, ParticleFileFormat::kAuto);
  ASSERT_EQ(frames.size(), 1u);
  const auto& bed = frames[0].bed;
  ASSERT_EQ(bed.size(), 2u);
  EXPECT_FALSE(frames[0].timestep);
  EXPECT_EQ(bed.positions[0], drumix::Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(bed.positions[1], drumix::Vec3(3, 2.5, -1e-3));
  EXPECT_EQ(bed.radii[1], 0.0025);
  EXPECT_EQ(bed.species[0], 1);  // type 2 is the higher type
  EXPECT_EQ(bed.species[1], 0);
}

const char* kDump =
    "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff ff\n"
    "-1 1\n0 2\n-1 1\nITEM: ATOMS id type x y z vx radius\n"
    "1 1 0.1 0.2 0.3 0 0.005\n2 2 0.4 0.5 0.6 0 0.005\n3 2 0.7 0.8 0.9 0 0.0025\n"
    "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n"
    "-1 1\n0 2\n-1 1\nITEM: ATOMS id type xs ys zs radius\n"
    "1 1 0.5 0.5 0.5 0.005\n2 2 1 0 0.25 0.005\n";

TEST(ParticleFile, DumpWithSeveralTimestepsAndScaledCoordinates) {
  const auto frames = read_particle_file(write_file("ok.dump", kDump), ParticleFileFormat::kAuto);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].timestep, 100);
  EXPECT_EQ(frames[1].timestep, 200);
  EXPECT_EQ(frames[0].line, 1u);
  EXPECT_EQ(frames[1].line, 13u);
  EXPECT_EQ(frames[0].bed.size(), 3u);
  EXPECT_EQ(frames[0].bed.positions[2], drumix::Vec3(0.7, 0.8, 0.9));
  EXPECT_EQ(frames[1].bed.positions[0], drumix::Vec3(0.0, 1.0, 0.0));
  EXPECT_EQ(frames[1].bed.positions[1], drumix::Vec3(1.0, 0.0, -0.5));
}

TEST(ParticleFile, SpeciesMapAppliesToAllTypes) {
  const std::string dump =
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
      "ITEM: ATOMS id type x y z radius\n1 1 0 0 0 1\n2 2 0 0 0 1\n3 3 0 0 0 1\n";
  const auto path = write_file("three.dump", dump);
  EXPECT_THROW(read_particle_file(path, ParticleFileFormat::kLiggghts), drumix::Error);
  const auto frames =
      read_particle_file(path, ParticleFileFormat::kLiggghts, SpeciesMap::parse("1=0,2=0,3=1"));
  EXPECT_EQ(frames[0].bed.species, (std::vector<std::uint8_t>{0, 0, 1}));
}

TEST(ParticleFile, BadCsvInputNamesLineAndProblem) {
  EXPECT_EQ(error_location("empty.csv", ""),
            ":1 the file is empty (a CSV file needs a header line)");
  EXPECT_EQ(error_location("blank.csv", "\n\n", ParticleFileFormat::kCsv),
            ":1 the file is empty (a CSV file needs a header line)");
  EXPECT_EQ(error_location("nocol.csv", "x,y,z,radius\n1,2,3,1\n"),
            ":1 missing column 'type' (the header has: x, y, z, radius)");
  EXPECT_EQ(error_location("nan.csv", "x,y,z,type,radius\n1,2,3,1,1\n1,nan,3,2,1\n"),
            ":3 column 'y': coordinate is not finite (nan)");
  EXPECT_EQ(error_location("inf.csv", "x,y,z,type,radius\n1,2,3,1,1\n-inf,2,3,2,1\n"),
            ":3 column 'x': coordinate is not finite (-inf)");
  EXPECT_EQ(error_location("text.csv", "x,y,z,type,radius\n1,2,3,1,1\n1,2,abc,2,1\n"),
            ":3 column 'z': 'abc' is not a number");
  EXPECT_EQ(error_location("count.csv", "x,y,z,type,radius\n1,2,3,1,1\n1,2,3,2\n"),
            ":3 expected 5 fields as in the header, found 4");
  EXPECT_EQ(error_location("type.csv", "x,y,z,type,radius\n1,2,3,1.5,1\n"),
            ":2 column 'type': '1.5' is not an integer");
  EXPECT_EQ(error_location("radius.csv", "x,y,z,type,radius\n1,2,3,1,0\n"),
            ":2 column 'radius': the radius must be positive and finite, got 0");
  EXPECT_EQ(error_location("one.csv", "x,y,z,type,radius\n1,2,3,1,1\n1,2,3,1,1\n"),
            ":1 only one species (type 1); mixing indices need particles of two species");
  EXPECT_EQ(error_location("header-only.csv", "x,y,z,type,radius\n"),
            ":1 no particle rows after the header");
}

TEST(ParticleFile, BadDumpInputNamesLineAndProblem) {
  const std::string head =
      "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n";
  EXPECT_EQ(error_location("short.dump", head + "ITEM: ATOMS id type x y z radius\n1 1 0 0 0 1\n"),
            ":10 timestep 5 ends after 1 of 2 atoms");
  EXPECT_EQ(error_location("cols.dump", head + "ITEM: ATOMS id type x y z radius\n1 1 0 0 0 1\n"
                                               "2 2 0 0 0\n"),
            ":11 expected 6 fields as in 'ITEM: ATOMS', found 5");
  EXPECT_EQ(error_location("norad.dump", head + "ITEM: ATOMS id type x y z\n1 1 0 0 0\n"),
            ":9 missing column 'radius' (the header has: id, type, x, y, z)");
  EXPECT_EQ(error_location("single.dump", head + "ITEM: ATOMS id type x y z radius\n1 2 0 0 0 1\n"
                                                 "2 2 0 0 0 1\n"),
            ":1 only one species at timestep 5 (type 2); mixing indices need particles of two "
            "species");
  EXPECT_EQ(error_location("junk.dump", "ITEM: TIMESTEP\nfive\n"),
            ":2 column 'TIMESTEP': 'five' is not an integer");
  EXPECT_EQ(error_location("empty.dump", "", ParticleFileFormat::kLiggghts),
            ":1 the file is empty");
  EXPECT_EQ(error_location("inverted.dump",
                           "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\n"
                           "ITEM: BOX BOUNDS ff ff ff\n0 1\n1 0\n0 1\n"),
            ":7 box bounds of y: the lower bound must be below the upper one, both finite (got 1 "
            "0)");
  // 4294967298 would wrap to type 2 as a 32-bit int and join that species.
  EXPECT_EQ(error_location("wide.dump", head + "ITEM: ATOMS id type x y z radius\n1 1 0 0 0 1\n"
                                               "2 4294967298 0 0 0 1\n"),
            ":11 column 'type': 4294967298 is out of range (at most 2147483647)");
}

TEST(ParticleFile, AByteOrderMarkAndAFolderAreNotWhatTheyWereTakenFor) {
  // A spreadsheet's CSV starts with a UTF-8 BOM: the header is still x, y, z, type, radius.
  const auto bom = write_file("bom.csv", "\xEF\xBB\xBFx,y,z,type,radius\n0,0,0,1,1\n3,0,0,2,1\n");
  const auto frames = read_particle_file(bom, ParticleFileFormat::kAuto);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].bed.size(), 2u);
  const auto folder = std::filesystem::path(write_file("x", "")).parent_path() / "a-folder";
  std::filesystem::create_directories(folder);
  try {
    read_particle_file(folder.string(), ParticleFileFormat::kAuto);
    ADD_FAILURE() << "a folder was read";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.message(), "is a folder, not a particle file: name a file inside it");
  }
}

TEST(ParticleFile, MissingFileIsAnError) {
  try {
    read_particle_file("/nonexistent/bed.csv", ParticleFileFormat::kAuto);
    FAIL() << "no error";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), "/nonexistent/bed.csv");
    EXPECT_EQ(e.message(), "cannot open the file (No such file or directory)");
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInput);
  }
}

}  // namespace
}  // namespace mixing
