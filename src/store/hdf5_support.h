#pragma once

// HDF5 helpers shared by the store's files (snapshots, checkpoints); internal to the module.

#include <hdf5.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace store::hdf5 {

// HDF5 prints its error stack to stderr by default, which would bury drumix's own message and
// interleave with other jobs' output. The setting is per thread in thread-safe HDF5 builds, so
// every entry point turns it off rather than once per process.
void silence_hdf5();

// Must run right after the failing call: closing any handle clears the error stack. Ordered from
// the API call down to the innermost detail.
std::vector<std::string> take_error_stack();

// Throws drumix::Error(file, "what: <innermost description>"): the innermost description says why
// (for a file: errno and its text). Must run right after the failing call, as take_error_stack.
[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what);

class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, -1)), closer_(other.closer_) {}
  ~Handle() {
    if (id_ >= 0) closer_(id_);
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now and reports failure: closing a file writes what HDF5 still holds (flushes it), so
  // a failed close is a failed write.
  herr_t close() { return closer_(std::exchange(id_, -1)); }

 private:
  hid_t id_;
  Closer closer_;
};

// `id` in a Handle, or fail(file, what) when the call that made it failed.
Handle checked(hid_t id, Handle::Closer closer, const std::filesystem::path& file,
               const std::string& what);

void write_scalar_attribute(hid_t object, const char* name, hid_t file_type, hid_t memory_type,
                            const void* value, const std::filesystem::path& file);

void write_string_attribute(hid_t object, const char* name, const std::string& value,
                            const std::filesystem::path& file);

}  // namespace store::hdf5
