#pragma once
// Checkpoints: the whole state of a run between two steps, one HDF5 file each, from which
// `sph run --restart DIR` continues the run (run_driver.hpp, docs/OUTPUTS.md).
//
// <run_dir>/checkpoints/checkpoint_SSSSSSSSSSSS.h5 (S: the step, 12 digits) holds
//   root attributes  format ("footpad-sph checkpoint"), format_version (int64,
//                    kCheckpointFormatVersion), step (int64), time_s, engine, precision,
//                    particle_count (int64), written_utc, build_commit, scene_hash (FNV-1a 64 of
//                    scene_yaml, 16 hex digits) and scene_yaml (the resolved scene text; a restart
//                    with a scene whose resolved text differs is refused)
//   /engine          the engine state's common part (EngineState::common_record): step, time,
//                    dt, settling, accumulated energy terms, wall force and impulses as
//                    attributes; the bodies' pose, velocities, motion, force, torque and drive
//                    work as datasets
//   /engine_data     the engine's own part (EngineState::data), arrays in the engine's storage
//                    order and number type (the CPU engine: float64 arrays; the GPU engine in
//                    float32: N x 4 float32 packed vectors, uint32 tags and cell keys)
//   /driver          the run driver's trackers (peak force, maximum depth, energy references,
//                    time-series rows and snapshots written so far, wall time, restarts)
// In each group, reals, integers and texts are attributes (float64, int64, UTF-8 string) and
// arrays are datasets of their own type (1-D for one column, else rows x columns).
//
// Checksums (format version 2): every dataset carries checksum_fnv1a64, the checksum of its raw
// bytes and shape, and the root and every group carry one of their attributes (names and values
// in name order); 64-bit FNV-1a over words (io/checksum.hpp), 16 hex digits. read_checkpoint
// verifies all of them, so one flipped byte anywhere in the data or the attributes makes the file
// "damaged" and a restart falls back to the checkpoint before it, with a warning. Version 1 files
// (no checksums) are still read.
//
// Atomic: a checkpoint is written as `<name>.tmp`, closed, fsync'ed and renamed, and the
// directory is fsync'ed, so a checkpoint under its final name is always complete, even after a
// SIGKILL or a power loss in the middle of writing one. After each new checkpoint only the
// newest `keep` remain (the older ones are deleted once the new one is durable).
#include <cstdint>
#include <string>
#include <vector>

#include "sph/run/engine_state.hpp"

namespace sph::io {

inline constexpr const char* kCheckpointFormat = "footpad-sph checkpoint";
inline constexpr std::int64_t kCheckpointFormatVersion = 2;

struct Checkpoint {
  std::string scene_yaml;       ///< resolved_scene_yaml() of the run's scene
  EngineState engine;
  StateRecord driver;
  // Filled in by read_checkpoint:
  std::string path;
  std::string written_utc, build_commit, scene_hash;
};

/// "checkpoints/checkpoint_000000001234.h5", relative to the run directory.
std::string checkpoint_name(std::int64_t step);

/// Writes `c` as checkpoint_name(c.engine.step) in `run_dir` atomically, then deletes all but
/// the newest `keep` checkpoints. Returns the file's path. Throws std::runtime_error naming the
/// file and the failed step (the older checkpoints are then left as they were).
std::string write_checkpoint(const std::string& run_dir, const Checkpoint& c, int keep);

/// Reads a checkpoint file. Throws std::runtime_error naming the file and what is wrong: not a
/// checkpoint, another format version, a missing entry, a checksum that does not match ("is
/// damaged"), an HDF5 error (e.g. a truncated file).
Checkpoint read_checkpoint(const std::string& path);

/// The checkpoint files of a run directory, oldest (lowest step) first; temporary files and
/// other names are left out.
std::vector<std::string> list_checkpoints(const std::string& run_dir);

/// FNV-1a 64-bit hash of `text` as 16 hex digits (names the scene in messages).
std::string text_hash(const std::string& text);

}  // namespace sph::io
