// The writers of a run (run_outputs.hpp).
#include "run_outputs.hpp"

#include <filesystem>
#include <system_error>

#include "run_records.hpp"
#include "sph/io/atomic_file.hpp"

namespace sph::run_outputs {

RunOutputs::RunOutputs(const Scene& scene, io::RunDirectory* dir, std::string run_dir, Collective& all)
    : scene_(scene), dir_(dir), run_dir_(std::move(run_dir)), all_(all) {}

void RunOutputs::still_ours() const {
  if (dir_ != nullptr) dir_->check_still_ours();
}

void RunOutputs::start(const std::string& scene_text) {
  all_.run(all_.root(), [&] {
    still_ours();
    io::write_text_file_atomically(dir_->path_of("scene.resolved.yaml"), scene_text);
    series_ = std::make_unique<io::TimeSeriesWriter>(dir_->path(), run_records::timeseries_columns(scene_));
  });
  RunGroup* group = all_.group();
  all_.run(true, [&] {
    snapshots_ = group == nullptr ? std::make_unique<io::SnapshotWriter>(run_dir_)
                                  : std::make_unique<io::SnapshotWriter>(run_dir_, group->rank(), group->size());
  });
}

void RunOutputs::plan_resume(std::int64_t step, std::size_t rows, std::size_t snapshots) {
  all_.run(all_.root(), [&] {
    series_plan_ = io::TimeSeriesWriter::plan_resume(dir_->path(), run_records::timeseries_columns(scene_), "step",
                                                     static_cast<double>(step), rows);
  });
  RunGroup* group = all_.group();
  all_.run(true, [&] {
    snapshots_ = std::make_unique<io::SnapshotWriter>(
        group == nullptr ? io::SnapshotWriter::plan_resume(run_dir_, snapshots)
                         : io::SnapshotWriter::plan_resume_pieces(run_dir_, snapshots, group->rank(), group->size()));
  });
}

void RunOutputs::commit_resume() {
  all_.run(all_.root(), [&] {
    still_ours();
    // Temporary files of writes that a kill cut short (checkpoints, markers, the XDMF index).
    for (const std::string sub : {"", "checkpoints"}) {
      std::error_code ec;
      for (const auto& entry : std::filesystem::directory_iterator(dir_->path_of(sub), ec)) {
        const std::string name = entry.path().filename().string();
        if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0) std::filesystem::remove(entry.path(), ec);
      }
    }
    series_ = std::make_unique<io::TimeSeriesWriter>(
        io::TimeSeriesWriter::resume(dir_->path(), run_records::timeseries_columns(scene_), series_plan_));
  });
  all_.run(true, [&] { snapshots_->commit_resume(); });
}

void RunOutputs::append_row(const std::vector<double>& row) {
  all_.run(all_.root(), [&] {
    still_ours();
    series_->append(row);
  });
}

void RunOutputs::write_snapshot(Engine& engine, double settle) {
  engine.copy_particles(host_);
  const SnapshotView view = host_.view(engine.time() - settle, engine.step_count());
  RunGroup* group = all_.group();
  if (group == nullptr) {
    still_ours();
    snapshots_->write(view);
    return;
  }
  // A piece per rank, then rank 0 indexes the snapshot made of them.
  all_.run(all_.root(), [&] { still_ours(); });
  all_.run(true, [&] { snapshots_->write_piece(view); });
  const std::vector<std::int64_t> piece_counts = group->gather(static_cast<std::int64_t>(view.count));
  all_.run(all_.root(), [&] { snapshots_->index_pieces(view, piece_counts); });
}

std::string RunOutputs::write_checkpoint(const io::Checkpoint& checkpoint, int keep) {
  std::string written;
  all_.run(all_.root(), [&] {
    still_ours();
    series_->sync();  // the rows up to this step are durable before the checkpoint that counts them
    written = io::write_checkpoint(dir_->path(), checkpoint, keep);
  });
  return all_.root() ? written : (std::filesystem::path(run_dir_) / io::checkpoint_name(checkpoint.engine.step)).string();
}

void RunOutputs::flush() {
  all_.run(all_.root(), [&] { series_->flush(); });
}

void RunOutputs::close() {
  all_.run(all_.root(), [&] { series_->close(); });
}

void RunOutputs::abandon() noexcept {
  try {
    if (series_) series_->close();
  } catch (const std::exception&) {
    // the time series is marked incomplete; its CSV holds every row flushed so far
  }
  series_.reset();
  snapshots_.reset();
}

}  // namespace sph::run_outputs
