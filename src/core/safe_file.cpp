#include "core/safe_file.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.h"

namespace drumix {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kDiskFull = "no space left on device while writing ";

[[noreturn]] void fail(int error, const fs::path& path) {
  // The message names the file; a full disk is a kind of its own, for the executors to stop on.
  throw Error("", write_failure(error, path),
              error == ENOSPC || error == EDQUOT ? Error::Kind::kDiskFull : Error::Kind::kInput);
}

}  // namespace

std::string write_failure(int error, const fs::path& path) {
  if (error == ENOSPC || error == EDQUOT) return std::string(kDiskFull) + path.string();
  return "cannot write " + path.string() + ": " + std::strerror(error);
}

bool is_disk_full(const Error& error) {
  return error.kind() == Error::Kind::kDiskFull || is_disk_full(std::string_view(error.what()));
}

bool is_disk_full(std::string_view message) {
  return message.find(kDiskFull) != std::string_view::npos ||
         message.find("No space left on device") != std::string_view::npos ||
         message.find("database or disk is full") != std::string_view::npos;
}

bool no_space_left(const fs::path& folder) {
  struct statvfs info {};
  if (::statvfs(folder.c_str(), &info) != 0) return false;
  return static_cast<unsigned long long>(info.f_bavail) * info.f_frsize < (1ull << 20);
}

fs::path temporary_name(const fs::path& path) {
  return path.string() + ".partial." + std::to_string(::getpid());
}

void sync_path(const fs::path& path, bool folder) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (folder ? O_DIRECTORY : 0));
  if (fd < 0) fail(errno, path);
  const int result = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  // Some filesystems cannot sync a folder (EINVAL): the rename is as safe as they make it.
  if (result != 0 && !(folder && error == EINVAL)) fail(error, path);
}

void replace_file(const fs::path& path, std::string_view content) {
  const fs::path temporary = temporary_name(path);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(errno, path);
  const char* data = content.data();
  std::size_t left = content.size();
  int error = 0;
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    fail(error, path);
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary, ec);
    fail(ec.value(), path);
  }
  sync_path(path.parent_path().empty() ? fs::path(".") : path.parent_path(), true);
}

void commit_file(const fs::path& temporary, const fs::path& path) {
  sync_path(temporary, false);
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) fail(ec.value(), path);
  sync_path(path.parent_path().empty() ? fs::path(".") : path.parent_path(), true);
}

}  // namespace drumix
