// Files written whole, and the errors a write can meet: a full disk is a kind of its own
// (drumix::Error::Kind::kDiskFull), so that the executors stop a study on it by kind, not wording.
#include "core/safe_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("drumix-safe-file-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(SafeFile, ReplacedFileHoldsTheNewTextAndNoTemporaryIsLeft) {
  const fs::path dir = scratch("replace");
  drumix::replace_file(dir / "a.txt", "old");
  drumix::replace_file(dir / "a.txt", "new text");
  std::ifstream in(dir / "a.txt");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "new text");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
  fs::remove_all(dir);
}

// A 64 kB tmpfs (root and mount rights, else skipped) and a 1 MB file: the write fails with the
// kind and the message the executors read, naming the file, and the old file stays as it was.
TEST(SafeFile, AFullDiskIsAnErrorOfItsOwnKindNamingTheFile) {
  const fs::path dir = scratch("full");
  if (std::system(
          ("mount -t tmpfs -o size=64k tmpfs '" + dir.string() + "' 2>/dev/null").c_str()) != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root and mount rights)";
  }
  drumix::replace_file(dir / "a.txt", "old");
  bool kind_full = false, said_full = false;
  std::string message;
  try {
    drumix::replace_file(dir / "a.txt", std::string(1 << 20, 'x'));
  } catch (const drumix::Error& e) {
    kind_full = e.kind() == drumix::Error::Kind::kDiskFull;
    said_full = drumix::is_disk_full(e);
    message = e.message();
  }
  std::string kept;
  {
    std::ifstream in(dir / "a.txt");
    kept.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::system(("umount '" + dir.string() + "'").c_str());
  fs::remove_all(dir);
  EXPECT_TRUE(kind_full) << message;
  EXPECT_TRUE(said_full);
  EXPECT_EQ(message, "no space left on device while writing " + (dir / "a.txt").string());
  EXPECT_EQ(kept, "old");
}

}  // namespace
