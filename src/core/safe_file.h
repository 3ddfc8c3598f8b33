#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "core/error.h"

namespace drumix {

// Crash-safe replacement of files, for every writer of drumix's outputs (checkpoints, snapshots'
// XDMF, CSV, reports, pictures, calibration tables). A reader, or a run killed at any moment,
// sees either the old file or the new one, never a part of one: the new content goes to a
// temporary name beside the target (same filesystem, so the rename is atomic), is fsync'ed, is
// renamed over the target, and the folder is fsync'ed so that the rename itself survives a power
// cut. Failures throw drumix::Error naming the file; a full disk is said in plain words ("no space
// left on device while writing FILE") and is recognisable by is_disk_full().

// Writes `content` to `path` as described above.
void replace_file(const std::filesystem::path& path, std::string_view content);

// For files another library writes (HDF5, gnuplot): `temporary`, complete and closed, is
// fsync'ed and renamed over `path`, and the folder fsync'ed.
void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& path);

// fsync of a file or a folder through a descriptor of its own.
void sync_path(const std::filesystem::path& path, bool folder);

// The temporary name replace_file uses for `path`: unique per process.
std::filesystem::path temporary_name(const std::filesystem::path& path);

// The message of an I/O failure `error` (an errno) while writing `path`: "no space left on
// device while writing PATH" for ENOSPC and EDQUOT, else "cannot write PATH: strerror".
std::string write_failure(int error, const std::filesystem::path& path);

// Whether the filesystem holding `folder` has (next to) no room left: under 1 MiB for us.
bool no_space_left(const std::filesystem::path& folder);

// Whether an error is a full disk: of kind kDiskFull, as drumix throws where it meets ENOSPC,
// EDQUOT or SQLITE_FULL, or (from a library that words it its own way) saying so.
bool is_disk_full(const Error& error);

// Whether a message says the disk (or the quota) was full: for text that crossed a process
// boundary (a worker's Failed line) or came from a library.
bool is_disk_full(std::string_view message);

}  // namespace drumix
