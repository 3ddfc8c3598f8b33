#include "store/checkpoint_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/safe_file.h"
#include "store/hdf5_support.h"

namespace store {

namespace {

namespace fs = std::filesystem;

using hdf5::checked;
using hdf5::fail;
using hdf5::Handle;
using hdf5::silence_hdf5;
using hdf5::take_error_stack;
using hdf5::write_scalar_attribute;
using hdf5::write_string_attribute;

constexpr const char* kFormatName = "drumix-checkpoint";
constexpr const char* kFileName = "checkpoint.h5";
constexpr const char* kPreviousName = "checkpoint.prev.h5";
constexpr const char* kPartialSuffix = ".partial";

// Fletcher-32 checks a chunk as a whole, so chunk size only trades index size against the size of
// the unit a reader must fetch; 1 MiB keeps the index of a 31 000-bead state to a handful of
// entries and every chunk inside HDF5's default 1 MiB chunk cache.
constexpr hsize_t kChunkBytes = hsize_t{1} << 20;

// Vec3 arrays are written as (N,3) doubles straight from the vector's storage.
static_assert(sizeof(drumix::Vec3) == 3 * sizeof(double));

// The first description that contains `text`, or nullptr.
const std::string* find_description(const std::vector<std::string>& descriptions,
                                    std::string_view text) {
  const auto it = std::find_if(descriptions.begin(), descriptions.end(),
                               [&](const auto& d) { return d.find(text) != std::string::npos; });
  return it == descriptions.end() ? nullptr : &*it;
}

// Reader side: a checkpoint is refused for a reason the job layer records, so the two kinds of
// damage it is built to detect get their own words rather than HDF5's innermost detail. `object`
// names what was being read ("/engine/position", "the superblock").
[[noreturn]] void fail_read(const fs::path& file, const std::string& object,
                            const std::string& what) {
  const std::vector<std::string> descriptions = take_error_stack();
  // Fletcher-32 on raw data reports "data error detected by Fletcher32 checksum"; metadata
  // (superblock, object headers, chunk indexes) "incorrect metadata checksum ...".
  if (find_description(descriptions, "checksum") != nullptr) {
    throw drumix::Error(file.string(), fmt::format("checksum mismatch in {}", object));
  }
  // HDF5 compares the end of file recorded in the superblock with the real one on open:
  // "truncated file: eof = 4924, sblock->base_addr = 0, stored_eof = 9849".
  constexpr std::string_view kTruncated = "truncated file";
  if (const std::string* truncated = find_description(descriptions, kTruncated)) {
    std::string detail = truncated->substr(truncated->find(kTruncated) + kTruncated.size());
    if (detail.rfind(": ", 0) == 0) detail.erase(0, 2);
    throw drumix::Error(file.string(), fmt::format("file is truncated ({})", detail));
  }
  if (find_description(descriptions, "file signature not found") != nullptr) {
    throw drumix::Error(file.string(), "not a drumix checkpoint (not an HDF5 file)");
  }
  std::string message = what;
  if (!descriptions.empty()) message += ": " + descriptions.back();
  throw drumix::Error(file.string(), message);
}

Handle checked_read(hid_t id, Handle::Closer closer, const fs::path& file,
                    const std::string& object, const std::string& what) {
  if (id < 0) fail_read(file, object, what);
  return Handle(id, closer);
}

// The HDF5 1.10 format, pinned at both ends: it checksums all metadata (superblock version 3,
// version 2 object headers holding the attributes, fixed-array and single-chunk indexes), and a
// newer library writes the same format, so a checkpoint stays readable by the 1.10 of Debian 12.
// File locking is off: checkpoint.h5 only ever appears by rename of a closed file, and locking
// fails outright on shared filesystems without flock (some NFS and Lustre mounts of a cluster).
Handle file_access(const fs::path& file) {
  Handle fapl =
      checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, file, "cannot make file access properties");
  if (H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110) < 0) {
    fail(file, "cannot select the HDF5 1.10 file format");
  }
  if (H5Pset_file_locking(fapl.get(), false, true) < 0) fail(file, "cannot turn off file locking");
  return fapl;
}

void write_dataset(hid_t group, const char* name, hid_t file_type, hid_t memory_type,
                   const void* data, hsize_t rows, hsize_t columns, const fs::path& file) {
  const int rank = columns == 0 ? 1 : 2;
  const hsize_t dims[2] = {rows, columns};
  // A chunk dimension must be positive and, for a fixed-size dimension, no larger than it; an
  // empty array therefore gets an unlimited first dimension, which lets its one-row chunk exceed
  // the zero rows. The reader only looks at the current extent.
  const hsize_t max_dims[2] = {rows == 0 ? H5S_UNLIMITED : rows, columns};
  const hsize_t row_bytes = H5Tget_size(file_type) * std::max<hsize_t>(columns, 1);
  const hsize_t chunk_rows = std::clamp<hsize_t>(kChunkBytes / row_bytes, 1, std::max(rows, {1}));
  const hsize_t chunk[2] = {chunk_rows, columns};

  Handle space = checked(H5Screate_simple(rank, dims, max_dims), H5Sclose, file,
                         fmt::format("cannot describe dataset {}", name));
  Handle dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, file,
                        "cannot make dataset creation properties");
  if (H5Pset_chunk(dcpl.get(), rank, chunk) < 0) {
    fail(file, fmt::format("cannot chunk dataset {}", name));
  }
  if (H5Pset_fletcher32(dcpl.get()) < 0) {
    fail(file, fmt::format("cannot add the Fletcher-32 filter to dataset {}", name));
  }
  Handle set =
      checked(H5Dcreate2(group, name, file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
              H5Dclose, file, fmt::format("cannot create dataset {}", name));
  if (rows > 0 && H5Dwrite(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    fail(file, fmt::format("cannot write dataset {}", name));
  }
}

void write_vec3s(hid_t group, const char* name, const std::vector<drumix::Vec3>& values,
                 const fs::path& file) {
  write_dataset(group, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                values.empty() ? nullptr : values.data()->data(), values.size(), 3, file);
}

// A contact history's key as one row of its <prefix>_ids dataset: (id_a, id_b) for a pair,
// (id, wall, group) for a wall contact.
std::array<std::uint32_t, 2> history_key(const dem::EngineState::PairHistory& h) {
  return {h.id_a, h.id_b};
}
std::array<std::uint32_t, 3> history_key(const dem::EngineState::WallHistory& h) {
  return {h.id, h.wall, h.group};
}
void set_history_key(dem::EngineState::PairHistory& h, const std::array<std::uint32_t, 2>& key) {
  h.id_a = key[0];
  h.id_b = key[1];
}
void set_history_key(dem::EngineState::WallHistory& h, const std::array<std::uint32_t, 3>& key) {
  h.id = key[0];
  h.wall = key[1];
  h.group = key[2];
}

// Writes <prefix>_ids (M, key width) u32 and <prefix>_values (M, 6) f64.
template <class History>
void write_histories(hid_t group, const std::string& prefix, const std::vector<History>& histories,
                     const fs::path& file) {
  constexpr std::size_t kKeyWidth = std::tuple_size_v<decltype(history_key(History{}))>;
  std::vector<std::uint32_t> ids;
  std::vector<double> values;
  ids.reserve(kKeyWidth * histories.size());
  values.reserve(6 * histories.size());
  for (const History& h : histories) {
    const auto key = history_key(h);
    ids.insert(ids.end(), key.begin(), key.end());
    values.insert(values.end(), h.values.begin(), h.values.end());
  }
  write_dataset(group, (prefix + "_ids").c_str(), H5T_STD_U32LE, H5T_NATIVE_UINT32, ids.data(),
                histories.size(), kKeyWidth, file);
  write_dataset(group, (prefix + "_values").c_str(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                values.data(), histories.size(), 6, file);
}

// Fixed-length rather than variable-length strings: the bytes of a variable-length string live in
// the global heap, outside the chunk, where Fletcher-32 would not see them.
void write_names(hid_t group, const char* name, const std::vector<std::string>& names,
                 const fs::path& file) {
  std::size_t width = 1;  // the terminator; a string type cannot be 0 bytes wide
  for (const std::string& n : names) width = std::max(width, n.size() + 1);
  std::vector<char> buffer(names.size() * width, '\0');
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::copy(names[i].begin(), names[i].end(), buffer.begin() + i * width);
  }
  Handle type = checked(H5Tcopy(H5T_C_S1), H5Tclose, file, "cannot make string type");
  if (H5Tset_size(type.get(), width) < 0) fail(file, "cannot size string type");
  write_dataset(group, name, type.get(), type.get(), buffer.data(), names.size(), 0, file);
}

void write_double_attribute(hid_t object, const char* name, double value, const fs::path& file) {
  write_scalar_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, file);
}

void write_u64_attribute(hid_t object, const char* name, std::uint64_t value,
                         const fs::path& file) {
  write_scalar_attribute(object, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &value, file);
}

void write_i32_attribute(hid_t object, const char* name, std::int32_t value, const fs::path& file) {
  write_scalar_attribute(object, name, H5T_STD_I32LE, H5T_NATIVE_INT32, &value, file);
}

void write_engine(hid_t file_id, const dem::EngineState& engine, const fs::path& file) {
  Handle group = checked(H5Gcreate2(file_id, "engine", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                         H5Gclose, file, "cannot create group /engine");
  const hid_t g = group.get();
  const std::size_t n = engine.id.size();
  // Unequal arrays would be written without complaint and refused only at resume, far from the
  // bug that made them.
  for (const std::size_t size :
       {engine.species.size(), engine.radius.size(), engine.position.size(), engine.velocity.size(),
        engine.angular_velocity.size(), engine.force.size(), engine.torque.size(),
        engine.position_at_build.size()}) {
    if (size != n) {
      throw drumix::Error(
          file.string(),
          fmt::format("engine state arrays differ in length ({} ids, {} entries)", n, size),
          drumix::Error::Kind::kInternal);
    }
  }

  write_i32_attribute(g, "engine_format_version", dem::EngineState::kFormatVersion, file);
  write_u64_attribute(g, "step", engine.step, file);
  write_double_attribute(g, "time", engine.time, file);
  write_double_attribute(g, "time_at_build", engine.time_at_build, file);
  write_u64_attribute(g, "neighbour_builds", engine.neighbour_builds, file);
  write_double_attribute(g, "work_by_walls", engine.work_by_walls, file);
  write_double_attribute(g, "initial_energy", engine.initial_energy, file);

  write_dataset(g, "id", H5T_STD_U32LE, H5T_NATIVE_UINT32, engine.id.data(), n, 0, file);
  write_dataset(g, "species", H5T_STD_U8LE, H5T_NATIVE_UINT8, engine.species.data(), n, 0, file);
  write_dataset(g, "radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, engine.radius.data(), n, 0, file);
  write_vec3s(g, "position", engine.position, file);
  write_vec3s(g, "velocity", engine.velocity, file);
  write_vec3s(g, "angular_velocity", engine.angular_velocity, file);
  write_vec3s(g, "force", engine.force, file);
  write_vec3s(g, "torque", engine.torque, file);
  write_vec3s(g, "position_at_build", engine.position_at_build, file);

  write_histories(g, "pair_history", engine.pair_histories, file);
  write_histories(g, "wall_history", engine.wall_histories, file);

  if (group.close() < 0) fail(file, "cannot close group /engine");
}

template <typename T>
std::vector<std::string> checked_names(const std::map<std::string, T>& entries,
                                       const fs::path& file) {
  std::vector<std::string> names;
  names.reserve(entries.size());
  for (const auto& [name, value] : entries) {
    // A fixed-length, null-terminated string would cut the name there and could merge two entries.
    if (name.find('\0') != std::string::npos) {
      throw drumix::Error(file.string(), "a cursor entry name contains a NUL character",
                          drumix::Error::Kind::kInternal);
    }
    names.push_back(name);
  }
  return names;
}

void write_cursor(hid_t file_id, const Checkpoint& checkpoint, const fs::path& file) {
  Handle group = checked(H5Gcreate2(file_id, "cursor", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                         H5Gclose, file, "cannot create group /cursor");
  const hid_t g = group.get();

  std::vector<std::int64_t> counters;
  for (const auto& [name, value] : checkpoint.counters) counters.push_back(value);
  write_names(g, "counter_names", checked_names(checkpoint.counters, file), file);
  write_dataset(g, "counter_values", H5T_STD_I64LE, H5T_NATIVE_INT64, counters.data(),
                counters.size(), 0, file);

  std::vector<double> values;
  for (const auto& [name, value] : checkpoint.values) values.push_back(value);
  write_names(g, "value_names", checked_names(checkpoint.values, file), file);
  write_dataset(g, "value_values", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(), values.size(),
                0, file);
  if (group.close() < 0) fail(file, "cannot close group /cursor");
}

void write_partial(const fs::path& partial, const Checkpoint& checkpoint) {
  Handle fapl = file_access(partial);
  Handle file = checked(H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()),
                        H5Fclose, partial, "cannot create checkpoint file");
  write_string_attribute(file.get(), "format", kFormatName, partial);
  write_i32_attribute(file.get(), "format_version", kCheckpointFormatVersion, partial);
  write_string_attribute(file.get(), "job_id", checkpoint.job_id, partial);
  write_string_attribute(file.get(), "spec_hash", checkpoint.spec_hash, partial);
  write_string_attribute(file.get(), "model_version", checkpoint.model_version, partial);
  write_engine(file.get(), checkpoint.engine, partial);
  write_cursor(file.get(), checkpoint, partial);
  if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) fail(partial, "cannot flush checkpoint file");
  if (file.close() < 0) fail(partial, "cannot close (flush) checkpoint file");
  // HDF5's sec2 driver never syncs, and closing the file rewrites its superblock last, so the
  // sync comes after the close.
  drumix::sync_path(partial, false);
}

enum class Stored { kF64, kU64, kI64, kI32, kU32, kU8, kString };

const char* stored_name(Stored stored) {
  switch (stored) {
    case Stored::kF64:
      return "f64";
    case Stored::kU64:
      return "u64";
    case Stored::kI64:
      return "i64";
    case Stored::kI32:
      return "i32";
    case Stored::kU32:
      return "u32";
    case Stored::kU8:
      return "u8";
    case Stored::kString:
      return "fixed-length string";
  }
  return "?";
}

// Exact types only: HDF5 would convert an f32 or i16 array on read without a word, and a resumed
// run from converted values would not be bit-identical.
bool has_type(hid_t type, Stored stored) {
  switch (stored) {
    case Stored::kF64:
      return H5Tequal(type, H5T_IEEE_F64LE) > 0;
    case Stored::kU64:
      return H5Tequal(type, H5T_STD_U64LE) > 0;
    case Stored::kI64:
      return H5Tequal(type, H5T_STD_I64LE) > 0;
    case Stored::kI32:
      return H5Tequal(type, H5T_STD_I32LE) > 0;
    case Stored::kU32:
      return H5Tequal(type, H5T_STD_U32LE) > 0;
    case Stored::kU8:
      return H5Tequal(type, H5T_STD_U8LE) > 0;
    case Stored::kString:
      return H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) == 0;
  }
  return false;
}

class Reader {
 public:
  Reader(const fs::path& file, std::uintmax_t file_size) : file_(file), file_size_(file_size) {}

  const fs::path& file() const { return file_; }

  [[noreturn]] void refuse(const std::string& message) const {
    throw drumix::Error(file_.string(), message);
  }

  Handle open_group(hid_t parent, const std::string& path) const {
    const htri_t exists = H5Lexists(parent, path.c_str(), H5P_DEFAULT);
    if (exists < 0) fail_read(file_, "the root group", fmt::format("cannot look up {}", path));
    if (exists == 0) refuse(fmt::format("missing group {}", path));
    return checked_read(H5Gopen2(parent, path.c_str(), H5P_DEFAULT), H5Gclose, file_, path,
                        fmt::format("cannot open group {}", path));
  }

  // A scalar attribute of exactly the stored type, opened; its type comes along for strings.
  std::pair<Handle, Handle> open_attribute(hid_t object, const std::string& where, const char* name,
                                           Stored stored) const {
    const htri_t exists = H5Aexists(object, name);
    if (exists < 0) fail_read(file_, where, fmt::format("cannot look up {}", where));
    if (exists == 0) refuse(fmt::format("missing {}", where));
    Handle attribute = checked_read(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, file_, where,
                                    fmt::format("cannot open {}", where));
    Handle type = checked_read(H5Aget_type(attribute.get()), H5Tclose, file_, where,
                               fmt::format("cannot read the type of {}", where));
    Handle space = checked_read(H5Aget_space(attribute.get()), H5Sclose, file_, where,
                                fmt::format("cannot read the shape of {}", where));
    if (!has_type(type.get(), stored) || H5Sget_simple_extent_type(space.get()) != H5S_SCALAR) {
      refuse(fmt::format("{} is not a scalar {}", where, stored_name(stored)));
    }
    return {std::move(attribute), std::move(type)};
  }

  template <typename T>
  T attribute(hid_t object, const std::string& object_path, const char* name, Stored stored,
              hid_t memory) const {
    const std::string where = fmt::format("attribute {} of {}", name, object_path);
    const auto [attribute, type] = open_attribute(object, where, name, stored);
    T value{};
    if (H5Aread(attribute.get(), memory, &value) < 0) {
      fail_read(file_, where, fmt::format("cannot read {}", where));
    }
    return value;
  }

  std::string string_attribute(hid_t object, const std::string& object_path,
                               const char* name) const {
    const std::string where = fmt::format("attribute {} of {}", name, object_path);
    const auto [attribute, type] = open_attribute(object, where, name, Stored::kString);
    std::string value(H5Tget_size(type.get()), '\0');
    if (H5Aread(attribute.get(), type.get(), value.data()) < 0) {
      fail_read(file_, where, fmt::format("cannot read {}", where));
    }
    value.erase(std::find(value.begin(), value.end(), '\0'), value.end());
    return value;
  }

  // Opens dataset `name` of `group`, checks its stored type and that it has `columns` columns
  // (0: rank 1) and, where given, `rows` rows; returns the dataset and its row count.
  std::pair<Handle, hsize_t> open_dataset(hid_t group, const std::string& group_path,
                                          const char* name, Stored stored, hsize_t columns,
                                          std::optional<hsize_t> rows) const {
    const std::string where = group_path + "/" + name;
    const htri_t exists = H5Lexists(group, name, H5P_DEFAULT);
    if (exists < 0) fail_read(file_, group_path, fmt::format("cannot look up {}", where));
    if (exists == 0) refuse(fmt::format("missing dataset {}", where));
    Handle set = checked_read(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose, file_, where,
                              fmt::format("cannot open dataset {}", where));
    Handle type = checked_read(H5Dget_type(set.get()), H5Tclose, file_, where,
                               fmt::format("cannot read the type of {}", where));
    if (!has_type(type.get(), stored)) {
      refuse(fmt::format("dataset {} is not of type {}", where, stored_name(stored)));
    }
    Handle space = checked_read(H5Dget_space(set.get()), H5Sclose, file_, where,
                                fmt::format("cannot read the shape of {}", where));
    const int rank = H5Sget_simple_extent_ndims(space.get());
    hsize_t dims[2] = {0, 0};
    if (rank == (columns == 0 ? 1 : 2)) H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    if (rank != (columns == 0 ? 1 : 2) || (columns != 0 && dims[1] != columns)) {
      refuse(columns == 0 ? fmt::format("dataset {} is not one-dimensional", where)
                          : fmt::format("dataset {} does not have {} columns", where, columns));
    }
    if (rows && dims[0] != *rows) {
      refuse(fmt::format("dataset {} has {} rows, expected {}", where, dims[0], *rows));
    }
    // A bound on the allocation the reader is about to make: a row count no file of this size
    // can hold is damage, not a reason to ask for terabytes.
    const hsize_t row_bytes = H5Tget_size(type.get()) * std::max<hsize_t>(columns, 1);
    if (dims[0] > file_size_ / row_bytes) {
      refuse(fmt::format("dataset {} claims {} rows, more than the file holds", where, dims[0]));
    }
    return {std::move(set), dims[0]};
  }

  void read_all(hid_t set, hid_t memory, void* out, hsize_t rows, const std::string& where) const {
    if (rows > 0 && H5Dread(set, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) {
      fail_read(file_, where, fmt::format("cannot read dataset {}", where));
    }
  }

  template <typename T>
  std::vector<T> vector(hid_t group, const std::string& group_path, const char* name, Stored stored,
                        hid_t memory, hsize_t columns, std::optional<hsize_t> rows) const {
    auto [set, n] = open_dataset(group, group_path, name, stored, columns, rows);
    std::vector<T> out(n * std::max<hsize_t>(columns, 1));
    read_all(set.get(), memory, out.data(), n, group_path + "/" + name);
    return out;
  }

  std::vector<drumix::Vec3> vec3s(hid_t group, const std::string& group_path, const char* name,
                                  hsize_t rows) const {
    auto [set, n] = open_dataset(group, group_path, name, Stored::kF64, 3, rows);
    std::vector<drumix::Vec3> out(n);
    read_all(set.get(), H5T_NATIVE_DOUBLE, n ? out.data()->data() : nullptr, n,
             group_path + "/" + name);
    return out;
  }

  std::vector<std::string> names(hid_t group, const std::string& group_path,
                                 const char* name) const {
    auto [set, n] = open_dataset(group, group_path, name, Stored::kString, 0, std::nullopt);
    Handle type = checked_read(H5Dget_type(set.get()), H5Tclose, file_, group_path + "/" + name,
                               "cannot read a string type");
    const std::size_t width = H5Tget_size(type.get());
    std::vector<char> buffer(n * width);
    read_all(set.get(), type.get(), buffer.data(), n, group_path + "/" + name);
    std::vector<std::string> out;
    out.reserve(n);
    for (hsize_t i = 0; i < n; ++i) {
      const char* begin = buffer.data() + i * width;
      out.emplace_back(begin, std::find(begin, begin + width, '\0'));
    }
    return out;
  }

 private:
  const fs::path& file_;
  std::uintmax_t file_size_;
};

template <typename T>
std::map<std::string, T> read_entries(const Reader& reader, hid_t group, const char* names_name,
                                      const char* values_name, Stored stored, hid_t memory) {
  const std::vector<std::string> names = reader.names(group, "/cursor", names_name);
  const std::vector<T> values =
      reader.vector<T>(group, "/cursor", values_name, stored, memory, 0, names.size());
  std::map<std::string, T> out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!out.emplace(names[i], values[i]).second) {
      reader.refuse(fmt::format("/cursor/{} names \"{}\" twice", names_name, names[i]));
    }
  }
  return out;
}

void check_version(const Reader& reader, int version, int supported, const std::string& what) {
  if (version > supported) {
    reader.refuse(fmt::format("{} version {} is newer than this drumix's ({}); use a newer drumix",
                              what, version, supported));
  }
  if (version < 1) reader.refuse(fmt::format("{} version {} is not supported", what, version));
}

// Reads what write_histories wrote.
template <class History>
std::vector<History> read_histories(const Reader& reader, hid_t group, const std::string& path,
                                    const std::string& prefix) {
  using Key = decltype(history_key(History{}));
  constexpr std::size_t kKeyWidth = std::tuple_size_v<Key>;
  const auto ids =
      reader.vector<std::uint32_t>(group, path, (prefix + "_ids").c_str(), Stored::kU32,
                                   H5T_NATIVE_UINT32, kKeyWidth, std::nullopt);
  const std::size_t count = ids.size() / kKeyWidth;
  const auto values = reader.vector<double>(group, path, (prefix + "_values").c_str(), Stored::kF64,
                                            H5T_NATIVE_DOUBLE, 6, count);
  std::vector<History> histories(count);
  for (std::size_t i = 0; i < count; ++i) {
    Key key;
    std::copy_n(ids.begin() + static_cast<std::ptrdiff_t>(kKeyWidth * i), kKeyWidth, key.begin());
    set_history_key(histories[i], key);
    std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(6 * i), 6,
                histories[i].values.begin());
  }
  return histories;
}

dem::EngineState read_engine(const Reader& reader, hid_t file_id) {
  const std::string path = "/engine";
  Handle group = reader.open_group(file_id, path);
  const hid_t g = group.get();

  check_version(reader,
                reader.attribute<std::int32_t>(g, path, "engine_format_version", Stored::kI32,
                                               H5T_NATIVE_INT32),
                dem::EngineState::kFormatVersion, "engine state format");

  dem::EngineState engine;
  engine.step = reader.attribute<std::uint64_t>(g, path, "step", Stored::kU64, H5T_NATIVE_UINT64);
  engine.time = reader.attribute<double>(g, path, "time", Stored::kF64, H5T_NATIVE_DOUBLE);
  engine.time_at_build =
      reader.attribute<double>(g, path, "time_at_build", Stored::kF64, H5T_NATIVE_DOUBLE);
  engine.neighbour_builds =
      reader.attribute<std::uint64_t>(g, path, "neighbour_builds", Stored::kU64, H5T_NATIVE_UINT64);
  engine.work_by_walls =
      reader.attribute<double>(g, path, "work_by_walls", Stored::kF64, H5T_NATIVE_DOUBLE);
  engine.initial_energy =
      reader.attribute<double>(g, path, "initial_energy", Stored::kF64, H5T_NATIVE_DOUBLE);

  engine.id =
      reader.vector<std::uint32_t>(g, path, "id", Stored::kU32, H5T_NATIVE_UINT32, 0, std::nullopt);
  const hsize_t n = engine.id.size();
  engine.species =
      reader.vector<std::uint8_t>(g, path, "species", Stored::kU8, H5T_NATIVE_UINT8, 0, n);
  engine.radius = reader.vector<double>(g, path, "radius", Stored::kF64, H5T_NATIVE_DOUBLE, 0, n);
  engine.position = reader.vec3s(g, path, "position", n);
  engine.velocity = reader.vec3s(g, path, "velocity", n);
  engine.angular_velocity = reader.vec3s(g, path, "angular_velocity", n);
  engine.force = reader.vec3s(g, path, "force", n);
  engine.torque = reader.vec3s(g, path, "torque", n);
  engine.position_at_build = reader.vec3s(g, path, "position_at_build", n);

  engine.pair_histories =
      read_histories<dem::EngineState::PairHistory>(reader, g, path, "pair_history");
  engine.wall_histories =
      read_histories<dem::EngineState::WallHistory>(reader, g, path, "wall_history");

  return engine;
}

}  // namespace

void write_checkpoint(const fs::path& folder, const Checkpoint& checkpoint) {
  silence_hdf5();
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw drumix::Error(folder.string(), "cannot create checkpoint folder: " + ec.message());

  const fs::path current = folder / kFileName;
  const fs::path previous = folder / kPreviousName;
  const fs::path partial = folder / (std::string(kFileName) + kPartialSuffix);
  try {
    write_partial(partial, checkpoint);
  } catch (const drumix::Error&) {
    const int error = errno;  // what the failed write left, before anything else changes it
    // The handles are closed by now; a half-written partial file is useless to anyone.
    fs::remove(partial, ec);
    // HDF5 words a full disk as its own internals ("bytes actually written = 1844..."): say it.
    if (error == ENOSPC || error == EDQUOT || drumix::no_space_left(folder)) {
      throw drumix::Error("", drumix::write_failure(ENOSPC, current),
                          drumix::Error::Kind::kDiskFull);
    }
    throw;
  }

  // Until the second rename the new checkpoint exists only as the partial file, and the last
  // complete one as checkpoint.prev.h5, which load_newest_checkpoint reads when checkpoint.h5 is
  // missing.
  if (fs::exists(current, ec)) {
    fs::rename(current, previous, ec);
    if (ec) {
      throw drumix::Error(current.string(),
                          fmt::format("cannot rename to {}: {}", kPreviousName, ec.message()));
    }
  }
  fs::rename(partial, current, ec);
  if (ec) {
    throw drumix::Error(partial.string(),
                        fmt::format("cannot rename to {}: {}", kFileName, ec.message()));
  }
  // The renames live in the folder's entries: without this sync a power cut could lose them and
  // leave neither name pointing at the new file.
  drumix::sync_path(folder, true);
}

namespace {

// Opens a checkpoint file and reads what every reader of it needs: the format and its version
// (looked at before anything else can complain, so another kind of HDF5 file, a snapshots.h5 put
// in its place, is called what it is), the identity and the cursor. Hands the open file to
// `rest`, for what else the reader wants of it.
template <typename Rest>
CheckpointCursor read_identity_and_cursor(const fs::path& path, Rest&& rest) {
  silence_hdf5();
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw drumix::Error(path.string(), "cannot read checkpoint: " + ec.message());
  const Reader reader(path, size);

  Handle fapl = file_access(path);
  Handle file = checked_read(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose, path,
                             "the superblock", "cannot open checkpoint file");
  const hid_t f = file.get();
  const htri_t has_format = H5Aexists(f, "format");
  if (has_format < 0) fail_read(path, "the root group", "cannot read the root attributes");
  if (has_format == 0 || reader.string_attribute(f, "/", "format") != kFormatName) {
    reader.refuse("not a drumix checkpoint (no format attribute \"drumix-checkpoint\")");
  }
  check_version(
      reader,
      reader.attribute<std::int32_t>(f, "/", "format_version", Stored::kI32, H5T_NATIVE_INT32),
      kCheckpointFormatVersion, "checkpoint format");

  CheckpointCursor cursor;
  cursor.job_id = reader.string_attribute(f, "/", "job_id");
  cursor.spec_hash = reader.string_attribute(f, "/", "spec_hash");
  cursor.model_version = reader.string_attribute(f, "/", "model_version");
  rest(reader, f);

  Handle group = reader.open_group(f, "/cursor");
  cursor.counters = read_entries<std::int64_t>(reader, group.get(), "counter_names",
                                               "counter_values", Stored::kI64, H5T_NATIVE_INT64);
  cursor.values = read_entries<double>(reader, group.get(), "value_names", "value_values",
                                       Stored::kF64, H5T_NATIVE_DOUBLE);
  return cursor;
}

// The newest file of `folder` that `read` reads and that was written for this job and spec
// (checkpoint.h5, then checkpoint.prev.h5), with why the others were passed over.
template <typename Found, typename Slot, typename Read>
Found load_newest(const fs::path& folder, const std::string& job_id, const std::string& spec_hash,
                  Slot Found::*slot, Read&& read) {
  Found load;
  const std::array<const char*, 2> names = {kFileName, kPreviousName};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const fs::path path = folder / names[i];
    std::error_code ec;
    if (!fs::exists(path, ec)) continue;

    std::string reason;
    try {
      auto found = read(path);
      if (found.job_id != job_id) {
        reason = fmt::format("written for job {}, not for this job {}", found.job_id, job_id);
      } else if (found.spec_hash != spec_hash) {
        reason = fmt::format("written for spec hash {}, not for this job's {}", found.spec_hash,
                             spec_hash);
      } else {
        load.*slot = std::move(found);
        load.file = path;
        return load;
      }
    } catch (const drumix::Error& error) {
      reason = error.message();
    }
    // Says where the job goes next, so the line recorded in the database stands on its own.
    const bool previous_left = i + 1 < names.size() && fs::exists(folder / names[i + 1], ec);
    load.problems.push_back(fmt::format(
        "{}: {}; {}", names[i], reason,
        previous_left ? fmt::format("fell back to {}", names[i + 1]) : "no valid checkpoint left"));
  }
  return load;
}

}  // namespace

Checkpoint read_checkpoint(const fs::path& path) {
  dem::EngineState engine;
  CheckpointCursor cursor = read_identity_and_cursor(
      path, [&](const Reader& reader, hid_t file) { engine = read_engine(reader, file); });
  Checkpoint checkpoint;
  checkpoint.job_id = std::move(cursor.job_id);
  checkpoint.spec_hash = std::move(cursor.spec_hash);
  checkpoint.model_version = std::move(cursor.model_version);
  checkpoint.engine = std::move(engine);
  checkpoint.counters = std::move(cursor.counters);
  checkpoint.values = std::move(cursor.values);
  return checkpoint;
}

CheckpointCursor read_checkpoint_cursor(const fs::path& path) {
  return read_identity_and_cursor(path, [](const Reader&, hid_t) {});
}

void remove_checkpoints(const fs::path& folder) {
  for (const std::string& name : {std::string(kFileName), std::string(kPreviousName),
                                  std::string(kFileName) + kPartialSuffix}) {
    std::error_code ignored;
    fs::remove(folder / name, ignored);
  }
}

CheckpointLoad load_newest_checkpoint(const fs::path& folder, const std::string& job_id,
                                      const std::string& spec_hash) {
  return load_newest(folder, job_id, spec_hash, &CheckpointLoad::checkpoint, read_checkpoint);
}

CursorLoad load_newest_checkpoint_cursor(const fs::path& folder, const std::string& job_id,
                                         const std::string& spec_hash) {
  return load_newest(folder, job_id, spec_hash, &CursorLoad::cursor, read_checkpoint_cursor);
}

}  // namespace store
