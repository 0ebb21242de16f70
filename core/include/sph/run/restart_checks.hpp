#pragma once
// What `sph run --restart` and `sph-mpi run --restart` check before a run is continued, written
// once for both programs (their messages name the program). Each check only reads: a refused
// restart leaves the run directory as it was (io::RunDirectory::open_unfinished comes first,
// the run driver resumes the directory after them).
#include <string>

#include "sph/io/checkpoint_writer.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/scene/scene.hpp"

namespace sph {

/// The newest checkpoint of the run in `dir` that reads back (a damaged or truncated newer one
/// is skipped with a warning on stderr, "<program>: warning: ..."). Throws io::RestartRefused
/// when there is none, or none can be read.
io::Checkpoint newest_readable_checkpoint(const std::string& program, const std::string& dir);

/// Throws io::RestartRefused when `scene` (read from `scene_file`) is not the scene the
/// checkpoint was written with: their resolved texts differ (the first differing line is named).
void check_restart_scene(const std::string& program, const std::string& dir, const std::string& scene_file,
                         const Scene& scene, const io::Checkpoint& checkpoint);

/// The engine and real type a run continues in: those of the engine that wrote the checkpoint.
struct RestartEngine {
  bool gpu = false;
  std::string precision;  ///< "float32" or "float64"
};

/// The checkpoint's engine and precision; throws io::RestartRefused for an unknown engine, or for
/// an `engine_given` ("cpu", "gpu"; "" if not given) or a `precision_given` ("" if not given)
/// other than the checkpoint's.
RestartEngine restart_engine(const std::string& program, const std::string& dir, const io::Checkpoint& checkpoint,
                             const std::string& engine_given, const std::string& precision_given);

/// Throws io::RestartRefused when the checkpoint was written by another number of processes
/// than `ranks` (1 for sph; a one-process checkpoint has no "ranks"), naming the command that
/// continues it.
void check_restart_ranks(const std::string& program, const std::string& dir, const io::Checkpoint& checkpoint,
                         int ranks);

}  // namespace sph
