#pragma once
// The directory that one run writes everything into (the app's -o), and the markers that tell
// a reader whether the run is still going, finished, or failed.
//
// Life cycle and what a reader can rely on:
//   create()          the directory is new (or was empty), and holds `RUNNING` (pid, host, start
//                     time). While the RunDirectory lives, its process holds an exclusive lock
//                     (flock) on the directory: the kernel drops it when the process ends, however
//                     it ends (SIGKILL included), so a restart can tell a live run from a dead one.
//                     A space reserve `.space-reserve` (kSpaceReserveBytes) is kept beside the
//                     markers while the run goes: a run that fills its disk frees it to write
//                     FAILED and to close its files.
//   finish_success()  `RUNNING` is removed. The caller writes summary.json before this call:
//                     summary.json exists only for runs that succeeded.
//   finish_failure()  `FAILED` (reason, stop reason, time) is written, `RUNNING` removed, and each
//                     result file a reader could take for a finished result is renamed
//                     `<name>.incomplete` (kIncompleteOnFailure; the snapshot files themselves
//                     keep their names: each was written whole, under a temporary name first).
//   finish_interrupted()  (SIGINT/SIGTERM, after a checkpoint) `INTERRUPTED` (reason, time,
//                     checkpoint) is written and `RUNNING` removed; the result files keep their
//                     names (they are consistent up to the checkpoint) and there is no
//                     summary.json: the run is unfinished and resumable (sph run --restart).
//   neither           (crash, kill): `RUNNING` stays, naming the pid that no longer runs; the run
//                     is resumable from its last checkpoint. A call of exit() during the run (a
//                     library giving up, e.g. libgomp unable to start its threads) marks it FAILED.
//   open_unfinished() + resume()   sph run --restart: an INTERRUPTED run, a RUNNING one whose
//                     process is gone (its lock is free), or a FAILED one with a checkpoint (but not
//                     the watchdog's) runs again. open_unfinished() changes nothing; resume() writes `RUNNING` (this
//                     pid), then removes `INTERRUPTED`, `FAILED` and `summary.json.incomplete`.
//
// The directory is the one create() or open_unfinished() found: its identity (device, inode) is
// kept, and check_still_ours() tells when the path names another directory (the folder was
// removed or moved and another run made one at the same path). From then on this object writes
// nothing under the path, so an orphaned run never touches the new run's files.
#include <sys/types.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "sph/io/atomic_file.hpp"

namespace sph::io {

class RunDirectory {
 public:
  /// Result files renamed to `<name>.incomplete` by finish_failure().
  static constexpr const char* kIncompleteOnFailure[] = {"timeseries.csv", "timeseries.h5",
                                                         "snapshots.xdmf", "summary.json"};
  static constexpr const char* kRunningMarker = "RUNNING";
  static constexpr const char* kFailedMarker = "FAILED";
  static constexpr const char* kInterruptedMarker = "INTERRUPTED";
  static constexpr const char* kSpaceReserve = ".space-reserve";
  /// Enough for FAILED and the renames on a full file system (a page or a block each).
  static constexpr std::size_t kSpaceReserveBytes = std::size_t{64} << 10;

  /// How an unfinished run stopped (open_unfinished()).
  enum class Stopped { interrupted, killed, failed };

  /// Creates the run directory (with parents) and its `RUNNING` marker. The path must not
  /// exist or must be an empty directory, so that no run ever mixes its files with an older
  /// run's; otherwise throws std::runtime_error naming the path and asking for another -o.
  static RunDirectory create(const std::string& path);

  /// Creates a new directory named `base`, or `base-2`, `base-3`, ... (the first free name: each
  /// is made with mkdir, which fails for an existing name, so two runs started at once never
  /// share one). For default output folders. Throws std::runtime_error naming `base`.
  static RunDirectory create_unique(const std::string& base);

  /// Opens an unfinished run for `sph run --restart` and takes its lock; nothing in the
  /// directory changes until resume(). Throws RestartRefused, saying why, for a missing
  /// directory, a completed run (summary.json), one that is still running (its lock is held:
  /// the pid in RUNNING), a failed one without a checkpoint or stopped by the watchdog (it would
  /// stop again), and a directory without RUNNING, INTERRUPTED or FAILED (not a run's).
  static RunDirectory open_unfinished(const std::string& path);

  RunDirectory(RunDirectory&& other) noexcept;
  RunDirectory& operator=(RunDirectory&& other) noexcept;
  RunDirectory(const RunDirectory&) = delete;  // one owner decides how the run ends
  RunDirectory& operator=(const RunDirectory&) = delete;
  /// Deliberately leaves RUNNING (unfinished looks like a crash: resumable); drops the lock.
  ~RunDirectory();

  /// After open_unfinished(): marks the run as running again (RUNNING with this pid, then
  /// INTERRUPTED, FAILED and summary.json.incomplete removed, so that a crash in between still
  /// leaves a resumable directory). Call it once every check of the restart has passed.
  void resume();

  const std::string& path() const { return path_; }
  /// `<path>/<name>` (name may contain subdirectories, e.g. "snapshots/snapshot_000000.h5").
  std::string path_of(const std::string& name) const;
  /// After open_unfinished(): how the run stopped.
  Stopped stopped() const { return stopped_; }

  /// Throws DirectoryLost when the path no longer names the directory this object created or
  /// opened (removed, moved, replaced). Cheap (one stat); the run driver calls it before each
  /// output it writes by path.
  void check_still_ours() const;

  /// Marks the run as finished successfully: removes `RUNNING`. Call it after summary.json is
  /// written. A second call is a no-op; after finish_failure() it throws std::logic_error (a
  /// failed run never becomes a successful one). Throws std::runtime_error if the marker
  /// cannot be removed (the run then still counts as unfinished, so finish_failure() works).
  void finish_success();

  /// Marks the run as failed: writes `FAILED` (reason, stop reason and time), renames the files
  /// in kIncompleteOnFailure that exist, removes `RUNNING`. Meant for catch blocks, so:
  ///  - a second call is a no-op (the first reason stands), which lets nested handlers each
  ///    call it without care;
  ///  - after finish_success() it still marks the run failed (summary.json becomes
  ///    summary.json.incomplete): the caller's word that the run failed wins;
  ///  - it marks the directory through its descriptor, never by path: a directory that was
  ///    moved is marked where it now is, and one made at its old path is not touched (a removed
  ///    one cannot be marked, and that is not reported as an error);
  ///  - it does every step it can, then throws std::runtime_error if any step failed.
  /// `stop_reason` is one word for scripts ("failed", "watchdog", ...; docs/OUTPUTS.md).
  void finish_failure(const std::string& reason, const std::string& stop_reason = "failed");

  /// Marks the run as stopped and resumable (SIGINT/SIGTERM, after the caller wrote a
  /// checkpoint): writes `INTERRUPTED` (reason, stop reason "interrupted", time), removes
  /// `RUNNING`; the result files keep their names. Only from running (std::logic_error
  /// otherwise); std::runtime_error if the marker cannot be written (the run then still looks
  /// unfinished: RUNNING stays); DirectoryLost when the directory is no longer ours.
  void finish_interrupted(const std::string& reason);

  /// Frees the space reserve (see above); idempotent. The failure paths call it first.
  void release_space_reserve() noexcept;

  bool finished() const { return state_ == State::succeeded || state_ == State::failed || state_ == State::interrupted; }
  bool succeeded() const { return state_ == State::succeeded; }
  bool failed() const { return state_ == State::failed; }
  bool interrupted() const { return state_ == State::interrupted; }
  /// open_unfinished() and no resume() yet: nothing in the directory was changed.
  bool untouched() const { return state_ == State::opened; }

 private:
  enum class State { opened, running, succeeded, failed, interrupted, moved_from };
  explicit RunDirectory(std::string path) : path_(std::move(path)) {}
  void require_owned(const char* operation) const;
  void lock();
  void release_lock() noexcept;
  void write_running_marker() const;
  void write_marker(const char* name, const std::string& text) const;
  bool still_ours() const;
  void write_space_reserve() noexcept;
  void adopt(RunDirectory& other) noexcept;
  static void mark_failed_at_exit();
  std::string path_;
  State state_ = State::running;
  Stopped stopped_ = Stopped::killed;
  int lock_fd_ = -1;  ///< the directory, flock'ed while this object owns the run
  dev_t device_ = 0;  ///< the directory's identity, from lock_fd_
  ino_t inode_ = 0;
};

/// Why `sph run --restart` cannot continue a run directory (the message says so).
class RestartRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The run directory's path no longer names the run's directory (RunDirectory::check_still_ours).
class DirectoryLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sph::io
