#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dem/engine_state.h"

namespace store {

inline constexpr int kCheckpointFormatVersion = 1;

// Everything a job needs to continue bit-identically after an interruption.
struct Checkpoint {
  std::string job_id;         // the job's id (hex)
  std::string spec_hash;      // hash of the job's resolved spec
  std::string model_version;  // drumix::kModelVersion when written
  dem::EngineState engine;
  // The job's own cursor beside the engine (next sample index, next snapshot index, insertion
  // waves done, flags, accumulated timings...), as named integers and reals, so the job layer can
  // add entries without a format change. Names must not contain a '\0'.
  std::map<std::string, std::int64_t> counters;
  std::map<std::string, double> values;
};

// <folder>/checkpoint.h5 (format version kCheckpointFormatVersion), HDF5 1.10 file format:
//   root attributes   format = "drumix-checkpoint", format_version (i32), job_id, spec_hash,
//                     model_version (strings)
//   /engine           attributes engine_format_version (i32, dem::EngineState::kFormatVersion),
//                     step (u64), time [s], time_at_build [s], neighbour_builds (u64),
//                     work_by_walls [J], initial_energy [J] (f64);
//                     datasets id (N) u32, species (N) u8, radius (N) f64 [m],
//                     position (N,3) [m], velocity (N,3) [m/s], angular_velocity (N,3) [rad/s],
//                     force (N,3) [N], torque (N,3) [N m], position_at_build (N,3) [m] (f64),
//                     pair_history_ids (M,2) u32 (id_a, id_b), pair_history_values (M,6) f64,
//                     wall_history_ids (K,3) u32 (id, wall, group), wall_history_values (K,6) f64;
//                     engine state version 1 also holds random (4) u64, which is not read
//   /cursor           counter_names (C) fixed-length strings, counter_values (C) i64,
//                     value_names (V) fixed-length strings, value_values (V) f64
// Every dataset is chunked with the Fletcher-32 filter, and the 1.10 format checksums all
// metadata (superblock, object headers with their attributes, chunk indexes), so any damaged byte
// that matters is detected on read. Values are stored in their native IEEE/integer formats: a
// round trip is bit-exact (-0.0, denormals, NaN payloads included).

// Writes `checkpoint` as <folder>/checkpoint.h5 (the folder is created if missing): first to
// <folder>/checkpoint.h5.partial, flushed, fsync'ed and closed; then the current checkpoint.h5 (if
// any) is renamed to checkpoint.prev.h5, the new file renamed into place and the folder
// fsync'ed, so at every instant a complete checkpoint exists under one of the two names. Throws
// drumix::Error naming the file (or the folder) that could not be written; per-particle arrays of
// unequal length or a cursor name holding a '\0' are kInternal errors.
void write_checkpoint(const std::filesystem::path& folder, const Checkpoint& checkpoint);

// Reads one checkpoint file. Throws drumix::Error naming the file and saying why it cannot be
// trusted: not a drumix checkpoint, truncated, checksum mismatch (naming the dataset), format
// version newer than this program's, missing or malformed dataset or attribute.
Checkpoint read_checkpoint(const std::filesystem::path& file);

// A checkpoint's identity and cursor without its engine state: what the coordinator checks
// against the database before a job resumes, read without loading every bead.
struct CheckpointCursor {
  std::string job_id;
  std::string spec_hash;
  std::string model_version;
  std::map<std::string, std::int64_t> counters;
  std::map<std::string, double> values;
};

// Reads one checkpoint file's identity and cursor with the checks read_checkpoint makes of them,
// and not /engine: damage inside the engine's datasets goes unnoticed here. The worker's full read
// finds it and falls back to checkpoint.prev.h5, an earlier point of the same run.
CheckpointCursor read_checkpoint_cursor(const std::filesystem::path& file);

// What load_newest_checkpoint found.
struct CheckpointLoad {
  std::optional<Checkpoint> checkpoint;  // the newest valid one matching the job, if any
  std::filesystem::path file;            // where it came from (empty without a checkpoint)
  // Why files were passed over, one line each, e.g. "checkpoint.h5: checksum mismatch in
  // /engine/position; fell back to checkpoint.prev.h5".
  std::vector<std::string> problems;
};

// Tries checkpoint.h5, then checkpoint.prev.h5 in `folder`. A file that cannot be read (see
// read_checkpoint), or whose job_id or spec_hash differs from the expected ones, is passed over
// with its reason in `problems`. A missing file is passed over silently: no file at all gives an
// empty result without problems. Never throws for a bad file.
CheckpointLoad load_newest_checkpoint(const std::filesystem::path& folder,
                                      const std::string& job_id, const std::string& spec_hash);

// What load_newest_checkpoint_cursor found: as CheckpointLoad, the cursor alone.
struct CursorLoad {
  std::optional<CheckpointCursor> cursor;
  std::filesystem::path file;
  std::vector<std::string> problems;
};

// As load_newest_checkpoint, reading each file's identity and cursor alone
// (read_checkpoint_cursor).
CursorLoad load_newest_checkpoint_cursor(const std::filesystem::path& folder,
                                         const std::string& job_id, const std::string& spec_hash);

// Removes every checkpoint file of `folder` (checkpoint.h5, checkpoint.prev.h5 and a leftover
// checkpoint.h5.partial), so that the job's next run starts from t = 0. Files that do not exist
// or cannot be removed are passed over.
void remove_checkpoints(const std::filesystem::path& folder);

}  // namespace store
