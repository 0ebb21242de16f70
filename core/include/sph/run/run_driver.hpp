#pragma once
// The run driver: advances an Engine through settling and impact, writes the time series,
// snapshots, checkpoints, resolved scene and summary into a run directory, and reports progress.
// It owns no physics and no time integration (those are the engine's).
//
// Checkpoints (io/checkpoint_writer.hpp) hold the engine's state (Engine::save_state) and the
// driver's trackers (peak axial force, maximum depth, energy references and error, dt range,
// rows and snapshots written so far, wall time, the early stop's windows: stop_criteria.hpp), so that a run continued from one writes the
// same time series, snapshots and summary.json as the run that was never stopped (bit for bit
// on the CPU engine). One is written after the initial outputs (step 0), every
// run.checkpoint_every_steps steps and every run.checkpoint_every_wall_seconds of wall time,
// and when a stop is requested; the newest run.checkpoints_kept are kept, and all are removed
// once the run has completed.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sph/particles/generate.hpp"
#include "sph/run/engine.hpp"
#include "sph/scene/scene.hpp"

namespace sph {

namespace io {
class RunDirectory;
struct Checkpoint;
}  // namespace io

class RunGroup;  // run_group.hpp

struct RunOptions {
  std::string output_directory;
  bool quiet = false;               ///< no progress line
  std::string engine_choice_note;   ///< e.g. "auto: no usable GPU, using the CPU engine"
  /// Continue from this checkpoint of the run in the directory (sph run --restart): the engine
  /// is restored from it, the time series is cut back to its step, later snapshots are deleted.
  /// The caller has checked that it belongs to this scene and engine.
  const io::Checkpoint* resume_from = nullptr;
  /// A decomposed run (distributed/): this process is one rank of `group`, the engine one
  /// subdomain whose diagnostics are global. Rank 0 writes the directory's files (markers, scene,
  /// time series, summary, snapshot index, checkpoints: the engine gathers the whole state to
  /// it); every rank writes its snapshot pieces (io::SnapshotWriter pieces). To continue, every
  /// rank passes the same resume_from. nullptr: one process.
  RunGroup* group = nullptr;
  /// Called (on every rank, collectively) just before summary.json is written: its value goes
  /// into the summary as "distributed" (if not null).
  std::function<nlohmann::json()> summary_extras;
};

enum class RunStatus {
  completed,    ///< summary.json written
  failed,       ///< FAILED (an error: I/O, memory, ...)
  unstable,     ///< FAILED by the watchdog (SimulationUnstable): the last checkpoint is the last good state
  interrupted,  ///< INTERRUPTED after a stop request, with a checkpoint: resumable
  refused,      ///< a continuation that could not set up: nothing was written, the directory is as it was
};

struct RunResult {
  bool completed = false;           ///< status == completed
  RunStatus status = RunStatus::failed;
  std::string message;              ///< why it failed or stopped
  /// What ended the run, one word (docs/OUTPUTS.md): end_time, max_steps, at_rest, free_flight,
  /// at_rest_and_free_flight (completed runs, also summary.json stop_reason; the last three from
  /// run.stop_when, sph/run/stop_criteria.hpp), interrupted, watchdog, failed, directory_lost; ""
  /// if refused.
  std::string stop_reason;
  std::string checkpoint;           ///< the last checkpoint written or resumed from ("" if none)
  nlohmann::json summary;           ///< what summary.json holds (on success)
};

/// Runs the scene on the engine (or continues it, RunOptions::resume_from). Never throws for
/// simulation failures: they are reported in RunResult, and the run directory is marked
/// failed (no summary.json) or, after a stop request, interrupted (a checkpoint is written
/// first; the directory can be continued with sph run --restart). A run whose directory is no
/// longer its own (removed or replaced: io::DirectoryLost) stops with `failed` and writes
/// nothing more there.
///
/// To continue, pass the directory as open_unfinished() left it: the engine is restored and
/// the time series and snapshots on disk are checked against the checkpoint first; only then is
/// the directory resumed and its files brought back to the checkpoint. A continuation that
/// cannot set up returns `refused` with every file as it was (a directory the caller resumed
/// already goes back to INTERRUPTED).
RunResult run_simulation(const Scene& scene, const ParticleCounts& counts, Engine& engine, io::RunDirectory& directory,
                         const RunOptions& options);

/// The same for one rank of a decomposed run (RunOptions::group): `directory` is rank 0's (the
/// other ranks pass nullptr and write into RunOptions::output_directory, which rank 0 created).
RunResult run_simulation(const Scene& scene, const ParticleCounts& counts, Engine& engine, io::RunDirectory* directory,
                         const RunOptions& options);

/// Requests a clean stop of a running simulation (async-signal-safe: a SIGINT/SIGTERM handler
/// calls it). The driver finishes the step, writes a checkpoint and returns `interrupted`.
/// `signal` (e.g. SIGINT) is named in the INTERRUPTED marker; 0 for none.
void request_stop(int signal = 0);
/// Whether a stop was requested (and not cleared since).
bool stop_requested();
/// Forgets an earlier request (for programs and tests that run several simulations).
void clear_stop_request();

}  // namespace sph
