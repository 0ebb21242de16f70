#pragma once
// The directory that one run writes everything into (the app's -o), and the markers that tell
// a reader whether the run is still going, finished, or failed.
//
// Life cycle and what a reader can rely on:
//   create()          the directory is new (or was empty), and holds `RUNNING` (pid, start time).
//   finish_success()  `RUNNING` is removed. The caller writes summary.json before this call:
//                     summary.json exists only for runs that succeeded.
//   finish_failure()  `FAILED` (reason, time) is written, `RUNNING` removed, and each result file
//                     a reader could take for a finished result is renamed `<name>.incomplete`
//                     (see kIncompleteOnFailure), summary.json included should one exist.
//   neither           (crash, kill): `RUNNING` stays, naming the pid that no longer runs.
#include <string>
#include <utility>

namespace sph::io {

/// Writes `text` to `path` so that a reader sees either the old file or the whole new one,
/// never a partial one: write `path + ".tmp"`, fsync, rename over `path`. Used for the
/// JSON/YAML/XDMF files that are rewritten while a run goes on. Throws std::runtime_error
/// naming the path and the failed step.
void write_text_file_atomically(const std::string& path, const std::string& text);

/// Current time as ISO 8601 UTC with a 'Z' suffix, e.g. "2026-12-01T09:30:00Z".
std::string iso8601_utc_now();

class RunDirectory {
 public:
  /// Result files renamed to `<name>.incomplete` by finish_failure().
  static constexpr const char* kIncompleteOnFailure[] = {"timeseries.csv", "timeseries.h5",
                                                         "snapshots.xdmf", "summary.json"};

  /// Creates the run directory (with parents) and its `RUNNING` marker. The path must not
  /// exist or must be an empty directory, so that no run ever mixes its files with an older
  /// run's; otherwise throws std::runtime_error naming the path and asking for another -o.
  static RunDirectory create(const std::string& path);

  // A moved-from RunDirectory is inert: finishing it throws std::logic_error, so it can never
  // mark (or rename files in) a directory it no longer owns.
  RunDirectory(RunDirectory&& other) noexcept
      : path_(std::move(other.path_)), state_(std::exchange(other.state_, State::moved_from)) {}
  RunDirectory& operator=(RunDirectory&& other) noexcept {
    if (this != &other) {
      path_ = std::move(other.path_);
      state_ = std::exchange(other.state_, State::moved_from);
    }
    return *this;
  }
  RunDirectory(const RunDirectory&) = delete;  // one owner decides how the run ends
  RunDirectory& operator=(const RunDirectory&) = delete;
  ~RunDirectory() = default;  // deliberately leaves RUNNING: unfinished looks like a crash

  const std::string& path() const { return path_; }
  /// `<path>/<name>` (name may contain subdirectories, e.g. "snapshots/snapshot_000000.h5").
  std::string path_of(const std::string& name) const;

  /// Marks the run as finished successfully: removes `RUNNING`. Call it after summary.json is
  /// written. A second call is a no-op; after finish_failure() it throws std::logic_error (a
  /// failed run never becomes a successful one). Throws std::runtime_error if the marker
  /// cannot be removed (the run then still counts as unfinished, so finish_failure() works).
  void finish_success();

  /// Marks the run as failed: writes `FAILED` (reason and time), renames the files in
  /// kIncompleteOnFailure that exist, removes `RUNNING`. Meant for catch blocks, so:
  ///  - a second call is a no-op (the first reason stands), which lets nested handlers each
  ///    call it without care;
  ///  - after finish_success() it still marks the run failed (summary.json becomes
  ///    summary.json.incomplete): the caller's word that the run failed wins;
  ///  - it does every step it can, then throws std::runtime_error if any step failed.
  void finish_failure(const std::string& reason);

  bool finished() const { return state_ == State::succeeded || state_ == State::failed; }
  bool succeeded() const { return state_ == State::succeeded; }
  bool failed() const { return state_ == State::failed; }

 private:
  enum class State { running, succeeded, failed, moved_from };
  explicit RunDirectory(std::string path) : path_(std::move(path)) {}
  void require_owned(const char* operation) const;
  std::string path_;
  State state_ = State::running;
};

}  // namespace sph::io
