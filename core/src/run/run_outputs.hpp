#pragma once
// Internal to core/src/run: what a run writes while it goes (the time series, the snapshots, the
// checkpoints), for one process or every rank of a decomposed run. The run driver (run_driver.cpp)
// decides when; this decides how: rank 0 writes the directory's files and every rank its snapshot
// pieces, an error on one rank becomes every rank's (Collective), every write by path is preceded
// by the directory's identity check (io::RunDirectory::check_still_ours), and a continued run's
// files are read before any is touched (plan_resume) and brought back to the checkpoint after
// the directory is resumed (commit_resume).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sph/io/checkpoint_writer.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/io/snapshot_writer.hpp"
#include "sph/io/timeseries_writer.hpp"
#include "sph/particles/particle_set.hpp"
#include "sph/run/engine.hpp"
#include "sph/run/run_group.hpp"
#include "sph/scene/scene.hpp"

namespace sph::run_outputs {

/// Runs work on the processes of a run so that all take the same branch: with a group, `f` runs
/// where `here` holds, then every rank learns the first error of any of them and throws it
/// (GroupError). Alone, f() runs as it is.
class Collective {
 public:
  explicit Collective(RunGroup* group) : group_(group) {}
  RunGroup* group() const { return group_; }
  bool root() const { return group_ == nullptr || group_->rank() == 0; }  ///< writes the directory's files
  template <class F>
  void run(bool here, F&& f) {
    if (group_ == nullptr) {
      f();
      return;
    }
    std::string error;
    if (here) {
      try {
        f();
      } catch (const std::exception& e) {
        error = e.what();
        if (error.empty()) error = "an error without a message";
      }
    }
    error = group_->first_error(error);
    if (!error.empty()) throw GroupError(error);
  }

 private:
  RunGroup* group_;
};

class RunOutputs {
 public:
  /// `dir`: rank 0's run directory (nullptr on the other ranks, which write into `run_dir`).
  RunOutputs(const Scene& scene, io::RunDirectory* dir, std::string run_dir, Collective& all);

  /// A new run: scene.resolved.yaml (`scene_text`), the time-series files, the snapshot folder.
  void start(const std::string& scene_text);
  /// A continued run, first step: reads the time series up to `step` (`rows` rows) and the first
  /// `snapshots` snapshots back. Writes nothing (throws what does not match the checkpoint).
  void plan_resume(std::int64_t step, std::size_t rows, std::size_t snapshots);
  /// Second step, once the directory is the run's again: removes the temporary files of writes a
  /// kill cut short, rebuilds the time series and deletes the snapshots after the checkpoint.
  void commit_resume();

  void append_row(const std::vector<double>& row);
  /// The engine's particles now, as the next snapshot (its time: the engine's minus `settle`).
  void write_snapshot(Engine& engine, double settle);
  /// Makes the rows so far durable, then writes the checkpoint (rank 0, keeping `keep`); its
  /// path on every rank.
  std::string write_checkpoint(const io::Checkpoint& checkpoint, int keep);
  void flush();
  /// Closes the time series (errors are thrown).
  void close();
  /// After a failure, once the directory is marked: closes what is open, errors ignored.
  void abandon() noexcept;

  std::size_t rows() const { return series_ ? series_->rows() : 0; }
  std::size_t snapshot_count() const { return snapshots_ ? snapshots_->snapshot_count() : 0; }

 private:
  void still_ours() const;
  const Scene& scene_;
  io::RunDirectory* dir_;
  std::string run_dir_;
  Collective& all_;
  std::unique_ptr<io::TimeSeriesWriter> series_;
  std::unique_ptr<io::SnapshotWriter> snapshots_;
  io::TimeSeriesWriter::ResumePlan series_plan_;
  ParticleSet host_;  ///< staging for snapshots
};

}  // namespace sph::run_outputs
