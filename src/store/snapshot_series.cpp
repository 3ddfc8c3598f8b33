#include "store/snapshot_series.h"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <system_error>
#include <utility>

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
using hdf5::write_scalar_attribute;
using hdf5::write_string_attribute;

constexpr const char* kFormatName = "drumix-snapshots";
constexpr const char* kH5Name = "snapshots.h5";
constexpr const char* kXdmfName = "snapshots.xdmf";
constexpr const char* kWallsXdmfName = "walls.xdmf";

// positions.data() is written as an (N,3) array of doubles without a copy.
static_assert(sizeof(drumix::Vec3) == 3 * sizeof(double));

std::string step_name(std::size_t frame) { return fmt::format("step_{:06d}", frame); }

void write_dataset(hid_t group, const char* name, hid_t file_type, hid_t memory_type,
                   const void* data, hsize_t rows, hsize_t columns, const fs::path& file) {
  const hsize_t dims[2] = {rows, columns};
  Handle space = checked(H5Screate_simple(columns == 0 ? 1 : 2, dims, nullptr), H5Sclose, file,
                         fmt::format("cannot describe dataset {}", name));
  // Contiguous, uncompressed: a frame is written once and read whole, and this keeps a 31 000-bead
  // frame to a few milliseconds.
  Handle set = checked(
      H5Dcreate2(group, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, file, fmt::format("cannot create dataset {}", name));
  if (rows > 0 && H5Dwrite(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    fail(file, fmt::format("cannot write dataset {}", name));
  }
}

std::optional<double> read_double_attribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return std::nullopt;
  Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  double value = 0.0;
  if (!attribute.valid() || H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value) < 0) {
    return std::nullopt;
  }
  return value;
}

std::optional<std::string> read_string_attribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return std::nullopt;
  Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  if (!attribute.valid()) return std::nullopt;
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING) return std::nullopt;
  std::string value(H5Tget_size(type.get()), '\0');
  if (H5Aread(attribute.get(), type.get(), value.data()) < 0) return std::nullopt;
  value.erase(std::find(value.begin(), value.end(), '\0'), value.end());
  return value;
}

// Refuses files that are not drumix snapshots or are newer than this reader (STYLE habit 4).
void check_format(hid_t file, const fs::path& path) {
  if (read_string_attribute(file, "format") != kFormatName) {
    throw drumix::Error(path.string(), "not a drumix snapshot file (no format attribute)");
  }
  const std::optional<double> version = read_double_attribute(file, "format_version");
  if (!version) throw drumix::Error(path.string(), "snapshot file has no format_version");
  if (*version > kSnapshotFormatVersion || *version < 1) {
    throw drumix::Error(path.string(),
                        fmt::format("snapshot format version {} is not supported (this drumix "
                                    "reads version {})",
                                    *version, kSnapshotFormatVersion));
  }
}

// The (rows, columns) of a dataset of rank 1 (columns 0) or 2; nullopt when it cannot be read.
std::optional<std::pair<hsize_t, hsize_t>> dataset_shape(hid_t group, const char* name) {
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0) return std::nullopt;
  Handle set(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (!set.valid()) return std::nullopt;
  Handle space(H5Dget_space(set.get()), H5Sclose);
  if (!space.valid()) return std::nullopt;
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank != 1 && rank != 2) return std::nullopt;
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  return std::pair{dims[0], rank == 2 ? dims[1] : hsize_t{0}};
}

struct FrameSummary {
  double time = 0.0;
  std::size_t count = 0;
  std::size_t wall_points = 0;
  std::size_t wall_triangles = 0;
};

// A frame is complete when every dataset has the frame's bead count and the time attribute,
// written last, is there. Anything else was cut short by a crash.
std::optional<FrameSummary> summarize_frame(hid_t file, const std::string& name) {
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) return std::nullopt;
  Handle group(H5Gopen2(file, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!group.valid()) return std::nullopt;
  const auto positions = dataset_shape(group.get(), "positions");
  if (!positions || positions->second != 3) return std::nullopt;
  const hsize_t n = positions->first;
  const auto velocities = dataset_shape(group.get(), "velocities");
  if (!velocities || velocities->first != n || velocities->second != 3) return std::nullopt;
  for (const char* vector_name : {"radius", "species", "id", "connectivity"}) {
    const auto shape = dataset_shape(group.get(), vector_name);
    if (!shape || shape->first != n || shape->second != 0) return std::nullopt;
  }
  // The walls are optional (a scene job has none drawn; version 1 has none), but all or nothing.
  const auto wall_points = dataset_shape(group.get(), "wall_points");
  const auto wall_triangles = dataset_shape(group.get(), "wall_triangles");
  const auto wall_part = dataset_shape(group.get(), "wall_part");
  const bool walls = wall_points.has_value();
  if (wall_triangles.has_value() != walls || wall_part.has_value() != walls) return std::nullopt;
  if (walls && (wall_points->second != 3 || wall_triangles->second != 3 ||
                wall_part->first != wall_triangles->first || wall_part->second != 0)) {
    return std::nullopt;
  }
  const std::optional<double> time = read_double_attribute(group.get(), "time");
  if (!time) return std::nullopt;
  return FrameSummary{*time, static_cast<std::size_t>(n),
                      walls ? static_cast<std::size_t>(wall_points->first) : 0,
                      walls ? static_cast<std::size_t>(wall_triangles->first) : 0};
}

// Frame groups' indices are parsed back from their names rather than assumed consecutive: a crash
// may leave a group without its predecessor's being complete.
std::vector<std::pair<std::size_t, std::string>> step_groups(hid_t file, const fs::path& path) {
  H5G_info_t info;
  if (H5Gget_info(file, &info) < 0) fail(path, "cannot list frames");
  std::vector<std::pair<std::size_t, std::string>> steps;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size =
        H5Lget_name_by_idx(file, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (size < 0) fail(path, "cannot list frames");
    std::string name(static_cast<std::size_t>(size) + 1, '\0');
    H5Lget_name_by_idx(file, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(size));
    if (name.rfind("step_", 0) != 0) continue;
    std::size_t index = 0;
    const char* digits = name.data() + 5;
    const auto [end, ec] = std::from_chars(digits, name.data() + name.size(), index);
    if (ec == std::errc() && end == name.data() + name.size()) steps.emplace_back(index, name);
  }
  std::sort(steps.begin(), steps.end());
  return steps;
}

Handle create_file(const fs::path& path) {
  Handle file = checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                        path, "cannot create snapshot file");
  write_string_attribute(file.get(), "format", kFormatName, path);
  const int version = kSnapshotFormatVersion;
  write_scalar_attribute(file.get(), "format_version", H5T_STD_I32LE, H5T_NATIVE_INT, &version,
                         path);
  return file;
}

void close_file(Handle& file, const fs::path& path) {
  if (file.close() < 0) fail(path, "cannot close (flush) snapshot file");
}

void create_folder(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw drumix::Error(folder.string(), "cannot create snapshot folder: " + ec.message());
}

void append_grid(std::string& out, std::size_t frame, double time, std::size_t n) {
  const std::string h5 = fmt::format("{}:/{}", kH5Name, step_name(frame));
  // fmt prints the shortest text that reads back as the same double.
  fmt::format_to(std::back_inserter(out),
                 R"(      <Grid Name="{step}" GridType="Uniform">
        <Time Value="{time}"/>
        <Topology TopologyType="Polyvertex" NumberOfElements="{n}" NodesPerElement="1">
          <DataItem Dimensions="{n}" NumberType="Int" Precision="4" Format="HDF">{h5}/connectivity</DataItem>
        </Topology>
        <Geometry GeometryType="XYZ">
          <DataItem Dimensions="{n} 3" NumberType="Float" Precision="8" Format="HDF">{h5}/positions</DataItem>
        </Geometry>
        <Attribute Name="velocity" AttributeType="Vector" Center="Node">
          <DataItem Dimensions="{n} 3" NumberType="Float" Precision="8" Format="HDF">{h5}/velocities</DataItem>
        </Attribute>
        <Attribute Name="radius" AttributeType="Scalar" Center="Node">
          <DataItem Dimensions="{n}" NumberType="Float" Precision="8" Format="HDF">{h5}/radius</DataItem>
        </Attribute>
        <Attribute Name="species" AttributeType="Scalar" Center="Node">
          <DataItem Dimensions="{n}" NumberType="Int" Precision="4" Format="HDF">{h5}/species</DataItem>
        </Attribute>
        <Attribute Name="id" AttributeType="Scalar" Center="Node">
          <DataItem Dimensions="{n}" NumberType="UInt" Precision="4" Format="HDF">{h5}/id</DataItem>
        </Attribute>
      </Grid>
)",
                 fmt::arg("step", step_name(frame)), fmt::arg("time", time), fmt::arg("n", n),
                 fmt::arg("h5", h5));
}

void append_wall_grid(std::string& out, std::size_t frame, double time, std::size_t points,
                      std::size_t triangles) {
  const std::string h5 = fmt::format("{}:/{}", kH5Name, step_name(frame));
  fmt::format_to(std::back_inserter(out),
                 R"(      <Grid Name="{step}" GridType="Uniform">
        <Time Value="{time}"/>
        <Topology TopologyType="Triangle" NumberOfElements="{k}" NodesPerElement="3">
          <DataItem Dimensions="{k} 3" NumberType="Int" Precision="4" Format="HDF">{h5}/wall_triangles</DataItem>
        </Topology>
        <Geometry GeometryType="XYZ">
          <DataItem Dimensions="{m} 3" NumberType="Float" Precision="8" Format="HDF">{h5}/wall_points</DataItem>
        </Geometry>
        <Attribute Name="wall" AttributeType="Scalar" Center="Cell">
          <DataItem Dimensions="{k}" NumberType="Int" Precision="4" Format="HDF">{h5}/wall_part</DataItem>
        </Attribute>
      </Grid>
)",
                 fmt::arg("step", step_name(frame)), fmt::arg("time", time),
                 fmt::arg("k", triangles), fmt::arg("m", points), fmt::arg("h5", h5));
}

template <typename T>
std::vector<T> read_vector(hid_t group, const char* name, hid_t memory_type, std::size_t values,
                           const fs::path& path) {
  std::vector<T> out(values);
  Handle set = checked(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose, path,
                       fmt::format("cannot open dataset {}", name));
  if (values > 0 &&
      H5Dread(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    fail(path, fmt::format("cannot read dataset {}", name));
  }
  return out;
}

std::vector<drumix::Vec3> read_vec3s(hid_t group, const char* name, std::size_t n,
                                     const fs::path& path) {
  std::vector<drumix::Vec3> out(n);
  Handle set = checked(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose, path,
                       fmt::format("cannot open dataset {}", name));
  if (n > 0 && H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                       out.data()->data()) < 0) {
    fail(path, fmt::format("cannot read dataset {}", name));
  }
  return out;
}

}  // namespace

SnapshotSeries::SnapshotSeries(fs::path folder, ResumeTag)
    : folder_(std::move(folder)),
      h5_path_(folder_ / kH5Name),
      xdmf_path_(folder_ / kXdmfName),
      walls_xdmf_path_(folder_ / kWallsXdmfName) {
  silence_hdf5();
  create_folder(folder_);
}

SnapshotSeries::SnapshotSeries(fs::path folder) : SnapshotSeries(std::move(folder), ResumeTag{}) {
  Handle file = create_file(h5_path_);
  close_file(file, h5_path_);
  // An empty collection rather than no file: a stale snapshots.xdmf of the truncated series would
  // point at groups that are gone.
  write_xdmf();
  write_walls_xdmf();
}

SnapshotSeries SnapshotSeries::resume(fs::path folder, double checkpoint_time) {
  SnapshotSeries series(std::move(folder), ResumeTag{});
  const fs::path& path = series.h5_path_;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    Handle file = create_file(path);
    close_file(file, path);
    series.write_xdmf();
    series.write_walls_xdmf();
    return series;
  }
  Handle file = checked(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, path,
                        "cannot open snapshot file to resume");
  check_format(file.get(), path);
  for (const auto& [index, name] : step_groups(file.get(), path)) {
    const std::size_t kept = series.times_.size();
    std::optional<FrameSummary> summary;
    // Only a consecutive run of complete, time-ordered frames up to the checkpoint is kept;
    // everything after the first gap or late frame is replayed by the resumed run.
    if (index == kept) summary = summarize_frame(file.get(), name);
    if (summary && summary->time <= checkpoint_time &&
        (kept == 0 || summary->time > series.times_.back())) {
      series.times_.push_back(summary->time);
      series.counts_.push_back(summary->count);
      series.wall_counts_.push_back({summary->wall_points, summary->wall_triangles});
      continue;
    }
    // The space of dropped frames stays in the file (HDF5 does not reclaim it without h5repack);
    // only frames after a checkpoint are dropped, so the waste is bounded by one checkpoint
    // interval.
    if (H5Ldelete(file.get(), name.c_str(), H5P_DEFAULT) < 0) {
      fail(path, fmt::format("cannot drop frame {}", name));
    }
  }
  close_file(file, path);
  series.write_xdmf();
  series.write_walls_xdmf();
  return series;
}

void SnapshotSeries::append(const SnapshotFrame& frame) {
  const std::string where = h5_path_.string();
  const auto internal = [&](const std::string& message) {
    return drumix::Error(where, message, drumix::Error::Kind::kInternal);
  };
  if (closed_) throw internal("append to a closed snapshot series");
  const std::size_t n = frame.positions.size();
  if (frame.velocities.size() != n || frame.radii.size() != n || frame.species.size() != n ||
      frame.ids.size() != n) {
    throw internal(fmt::format(
        "snapshot arrays differ in length: positions {}, velocities {}, radii {}, species {}, "
        "ids {}",
        n, frame.velocities.size(), frame.radii.size(), frame.species.size(), frame.ids.size()));
  }
  if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw internal(fmt::format("{} beads do not fit the int32 connectivity", n));
  }
  const std::size_t m = frame.wall_points.size();
  const std::size_t k = frame.wall_triangles.size();
  if (frame.wall_parts.size() != k) {
    throw internal(fmt::format("{} wall triangles but {} wall parts", k, frame.wall_parts.size()));
  }
  for (const auto& triangle : frame.wall_triangles) {
    for (const std::uint32_t corner : triangle) {
      if (corner >= m) {
        throw internal(
            fmt::format("a wall triangle's corner {} is not one of its {} points", corner, m));
      }
    }
  }
  if (m > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw internal(fmt::format("{} wall points do not fit the int32 connectivity", m));
  }
  if (!std::isfinite(frame.time)) throw internal("snapshot time is not finite");
  // ParaView orders a temporal collection by time; an out-of-order frame would play out of place.
  if (!times_.empty() && !(frame.time > times_.back())) {
    throw internal(fmt::format("snapshot time {} s is not after the previous frame's {} s",
                               frame.time, times_.back()));
  }

  silence_hdf5();
  const std::size_t index = times_.size();
  const std::string name = step_name(index);
  {
    Handle file = checked(H5Fopen(h5_path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, h5_path_,
                          "cannot open snapshot file");
    Handle group =
        checked(H5Gcreate2(file.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                H5Gclose, h5_path_, fmt::format("cannot create group {}", name));
    const hid_t g = group.get();
    const hsize_t rows = n;
    write_dataset(g, "positions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                  n ? frame.positions.data()->data() : nullptr, rows, 3, h5_path_);
    write_dataset(g, "velocities", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                  n ? frame.velocities.data()->data() : nullptr, rows, 3, h5_path_);
    write_dataset(g, "radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, frame.radii.data(), rows, 0,
                  h5_path_);
    // int32 rather than uint8: ParaView's XDMF readers treat 1-byte integers as characters.
    const std::vector<std::int32_t> species(frame.species.begin(), frame.species.end());
    write_dataset(g, "species", H5T_STD_I32LE, H5T_NATIVE_INT32, species.data(), rows, 0, h5_path_);
    write_dataset(g, "id", H5T_STD_U32LE, H5T_NATIVE_UINT32, frame.ids.data(), rows, 0, h5_path_);
    // Xdmf3Reader builds no cells from a Polyvertex topology without explicit connectivity.
    std::vector<std::int32_t> connectivity(n);
    std::iota(connectivity.begin(), connectivity.end(), 0);
    write_dataset(g, "connectivity", H5T_STD_I32LE, H5T_NATIVE_INT32, connectivity.data(), rows, 0,
                  h5_path_);
    if (k > 0) {
      static_assert(sizeof(std::array<std::uint32_t, 3>) == 3 * sizeof(std::uint32_t));
      write_dataset(g, "wall_points", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                    frame.wall_points.data()->data(), m, 3, h5_path_);
      // int32 as file type: XDMF's Int, which every ParaView reader takes for connectivity.
      write_dataset(g, "wall_triangles", H5T_STD_I32LE, H5T_NATIVE_UINT32,
                    frame.wall_triangles.data()->data(), k, 3, h5_path_);
      write_dataset(g, "wall_part", H5T_STD_I32LE, H5T_NATIVE_UINT32, frame.wall_parts.data(), k, 0,
                    h5_path_);
    }
    write_scalar_attribute(g, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &frame.time, h5_path_);
    if (group.close() < 0) fail(h5_path_, fmt::format("cannot close group {}", name));
    close_file(file, h5_path_);
  }
  times_.push_back(frame.time);
  counts_.push_back(n);
  wall_counts_.push_back({k > 0 ? m : 0, k});
  write_xdmf();
  if (k > 0) write_walls_xdmf();
}

void SnapshotSeries::write_xdmf() const {
  std::string out =
      "<?xml version=\"1.0\" ?>\n"
      "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
      "  <Domain>\n"
      "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t i = 0; i < times_.size(); ++i) append_grid(out, i, times_[i], counts_[i]);
  out += "    </Grid>\n  </Domain>\n</Xdmf>\n";

  // A reader (ParaView reloading) sees the old list or the new one, never half a file.
  drumix::replace_file(xdmf_path_, out);
}

void SnapshotSeries::write_walls_xdmf() const {
  std::string grids;
  for (std::size_t i = 0; i < times_.size(); ++i) {
    const WallCounts& c = wall_counts_[i];
    if (c.triangles > 0) append_wall_grid(grids, i, times_[i], c.points, c.triangles);
  }
  // No walls drawn: no file (and none left from a series this one replaces).
  if (grids.empty()) {
    std::error_code ec;
    fs::remove(walls_xdmf_path_, ec);
    return;
  }
  const std::string out =
      "<?xml version=\"1.0\" ?>\n"
      "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
      "  <Domain>\n"
      "    <Grid Name=\"walls\" GridType=\"Collection\" "
      "CollectionType=\"Temporal\">\n" +
      grids + "    </Grid>\n  </Domain>\n</Xdmf>\n";
  drumix::replace_file(walls_xdmf_path_, out);
}

SnapshotFrame read_snapshot(const fs::path& h5_file, std::size_t frame) {
  silence_hdf5();
  Handle file = checked(H5Fopen(h5_file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, h5_file,
                        "cannot open snapshot file");
  check_format(file.get(), h5_file);
  const std::string name = step_name(frame);
  const std::optional<FrameSummary> summary = summarize_frame(file.get(), name);
  if (!summary) {
    throw drumix::Error(h5_file.string(), fmt::format("no complete frame {} ({})", frame, name));
  }
  Handle group = checked(H5Gopen2(file.get(), name.c_str(), H5P_DEFAULT), H5Gclose, h5_file,
                         fmt::format("cannot open group {}", name));
  const hid_t g = group.get();
  const std::size_t n = summary->count;

  SnapshotFrame out;
  out.time = summary->time;
  out.positions = read_vec3s(g, "positions", n, h5_file);
  out.velocities = read_vec3s(g, "velocities", n, h5_file);
  out.radii = read_vector<double>(g, "radius", H5T_NATIVE_DOUBLE, n, h5_file);
  const auto species = read_vector<std::int32_t>(g, "species", H5T_NATIVE_INT32, n, h5_file);
  out.species.reserve(n);
  for (const std::int32_t s : species) {
    if (s < 0 || s > std::numeric_limits<std::uint8_t>::max()) {
      throw drumix::Error(h5_file.string(),
                          fmt::format("{}/species holds {}, not a species index", name, s));
    }
    out.species.push_back(static_cast<std::uint8_t>(s));
  }
  out.ids = read_vector<std::uint32_t>(g, "id", H5T_NATIVE_UINT32, n, h5_file);
  if (summary->wall_triangles > 0) {
    out.wall_points = read_vec3s(g, "wall_points", summary->wall_points, h5_file);
    const auto corners = read_vector<std::uint32_t>(g, "wall_triangles", H5T_NATIVE_UINT32,
                                                    3 * summary->wall_triangles, h5_file);
    out.wall_triangles.resize(summary->wall_triangles);
    for (std::size_t t = 0; t < out.wall_triangles.size(); ++t) {
      for (std::size_t c = 0; c < 3; ++c) {
        out.wall_triangles[t][c] = corners[3 * t + c];
        if (corners[3 * t + c] >= out.wall_points.size()) {
          throw drumix::Error(h5_file.string(),
                              fmt::format("{}/wall_triangles: corner {} is not "
                                          "one of the {} wall points",
                                          name, corners[3 * t + c], out.wall_points.size()));
        }
      }
    }
    out.wall_parts = read_vector<std::uint32_t>(g, "wall_part", H5T_NATIVE_UINT32,
                                                summary->wall_triangles, h5_file);
  }
  return out;
}

}  // namespace store
