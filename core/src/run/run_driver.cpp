// The run driver (see run_driver.hpp). Phases: optional damped settling with bodies held,
// then release and impact until end_time_s. Reported time is impact time: t_impact =
// t_run - settling_duration (negative during settling).
#include "sph/run/run_driver.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "sph/bodies/host_rigid_body.hpp"
#include "sph/io/checkpoint_writer.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/io/snapshot_writer.hpp"
#include "sph/io/summary_writer.hpp"
#include "sph/io/timeseries_writer.hpp"
#include "sph/run/engine_state.hpp"
#include "sph/run/progress.hpp"
#include "sph/run/run_group.hpp"
#include "sph/run/stop_criteria.hpp"
#include "sph/run/watchdog.hpp"
#include "sph/scene/scene_loader.hpp"
#include "run_outputs.hpp"
#include "run_records.hpp"

namespace sph {

namespace {

std::atomic<bool> g_stop_requested{false};
std::atomic<int> g_stop_signal{0};

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case 0: return "a stop request";
    default: return "signal " + std::to_string(signal);
  }
}

/// "0.004 s", "12.5 ms" style: seconds with six significant digits.
std::string format_seconds(double t) {
  char text[40];
  std::snprintf(text, sizeof text, "%.6g s", t);
  return text;
}

/// The scene file as an absolute path, so that a restart from another working directory still
/// names it ("<built-in>" and other non-paths stay as they are).
std::string absolute_scene_file(const std::string& file) {
  if (file.empty() || file.front() == '<') return file;
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
  return ec ? file : absolute.lexically_normal().string();
}

/// summary.json's scene.file: relative to the run directory when the two share a folder below
/// the file system's root (a run of the repository's scene in the repository: committed results
/// then carry no machine's absolute paths), else absolute (docs/OUTPUTS.md).
std::string summary_scene_file(const std::string& file, const std::string& run_dir) {
  if (file.empty() || file.front() == '<') return file;
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::absolute(run_dir, ec).lexically_normal();
  if (ec) return file;
  const std::filesystem::path scene = absolute_scene_file(file);
  auto d = dir.begin(), f = scene.begin();
  int shared = 0;  // path elements in common, the root "/" included
  for (; d != dir.end() && f != scene.end() && *d == *f; ++d, ++f) ++shared;
  if (shared < 2) return scene.string();
  const std::filesystem::path relative = scene.lexically_relative(dir);
  return relative.empty() ? scene.string() : relative.string();
}

std::string relative_to(const std::string& path, const std::string& dir) {
  std::error_code ec;
  const std::filesystem::path r = std::filesystem::relative(path, dir, ec);
  return ec || r.empty() ? path : r.string();
}

}  // namespace

void request_stop(int signal) {
  g_stop_signal = signal;
  g_stop_requested = true;
}

bool stop_requested() { return g_stop_requested; }

void clear_stop_request() {
  g_stop_requested = false;
  g_stop_signal = 0;
}

RunResult run_simulation(const Scene& scene, const ParticleCounts& counts, Engine& engine, io::RunDirectory& directory,
                         const RunOptions& options) {
  return run_simulation(scene, counts, engine, &directory, options);
}

namespace {

/// The closing of an interrupted run: its message (with the checkpoint to continue from).
std::string interrupted_message(const Engine& engine, double settle, const std::string& checkpoint,
                                std::int64_t checkpoint_step, const std::string& note, const std::string& run_dir,
                                const RunGroup* group) {
  std::ostringstream m;
  m << "interrupted by " << signal_name(g_stop_signal) << " after step " << engine.step_count() << " (impact time "
    << engine.time() - settle << " s); last checkpoint: " << relative_to(checkpoint, run_dir) << " (step "
    << checkpoint_step << ")" << note << "; continue with: "
    << (group == nullptr ? "sph run --restart " : "mpirun -np " + std::to_string(group->size()) + " sph-mpi run --restart ")
    << run_dir;
  return m.str();
}

/// Why the run stops before its next step, if it does: its end time, run.stop_when (`early`:
/// the criteria fired, stop_criteria.hpp) or run.max_steps.
bool reached_an_end(const Scene& scene, const Engine& engine, double end_run_time, bool early,
                    const StopCriteria::State& criteria, run_records::StopRecord& stop) {
  const double settle = scene.initial_state.settling_duration_s;
  // Every step ends exactly at the end of its phase when it would pass it (Engine::step), so
  // the end time is reached, not passed.
  if (engine.time() >= end_run_time) {
    stop = {"end_time", "the run reached its end time, run.end_time_s = " + format_seconds(scene.run.end_time_s)};
    return true;
  }
  if (early) {
    stop = {criteria.reason, criteria.detail};
    return true;
  }
  if (scene.run.max_steps > 0 && engine.step_count() >= scene.run.max_steps) {
    stop = {"max_steps", "run.max_steps = " + std::to_string(scene.run.max_steps) +
                             " steps were taken, at impact time " + format_seconds(engine.time() - settle) +
                             ", before run.end_time_s = " + format_seconds(scene.run.end_time_s)};
    return true;
  }
  return false;
}

}  // namespace

RunResult run_simulation(const Scene& scene, const ParticleCounts& counts, Engine& engine, io::RunDirectory* dir,
                         const RunOptions& options) {
  using namespace run_records;
  RunGroup* const group = options.group;
  run_outputs::Collective all(group);
  const bool root = all.root();
  if (root && dir == nullptr) throw std::invalid_argument("run_simulation: no run directory");
  const std::string run_dir = dir != nullptr ? dir->path() : options.output_directory;
  RunResult result;
  const auto session_start = std::chrono::steady_clock::now();
  auto session_seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start).count();
  };
  const double settle = scene.initial_state.settling_duration_s;
  const double end_run_time = settle + scene.run.end_time_s;
  const double z_surface = bed_surface_z(scene);
  const std::string scene_text = resolved_scene_yaml(scene);
  Trackers tr;
  tr.extremes.resize(scene.bodies.size());
  tr.scene_file = absolute_scene_file(scene.source_path);
  // run.stop_when: its state travels with the trackers (checkpoints), so a continued run stops at
  // the same step.
  const StopCriteria criteria(scene);
  tr.stop = criteria.initial_state();
  std::string last_checkpoint;
  std::int64_t last_checkpoint_step = -1;
  double last_checkpoint_wall = 0;
  bool continuing = false;  // resumed and set up: from here a failure is the run's
  // Outside the try block: a failure marks the directory, then closes the writers.
  run_outputs::RunOutputs outputs(scene, dir, run_dir, all);
  // FAILED first (in the room the space reserve frees on a full disk), then the writers' last
  // data into the files it has renamed *.incomplete.
  auto mark_failed = [&](const std::string& why, const char* stop_reason) {
    result.message = why;
    if (dir != nullptr) {
      try {
        dir->finish_failure(why, stop_reason);
      } catch (const std::exception& e) {
        result.message += std::string("; marking the run failed: ") + e.what();
      }
    }
    outputs.abandon();
  };
  try {
    auto write_checkpoint = [&] {
      io::Checkpoint c;
      c.scene_yaml = scene_text;
      engine.save_state(c.engine);  // decomposed: collective, the whole state on rank 0
      Trackers saved = tr;
      saved.snapshot_count = static_cast<std::int64_t>(outputs.snapshot_count());
      saved.timeseries_rows = static_cast<std::int64_t>(outputs.rows());
      saved.wall_seconds = tr.wall_seconds + session_seconds();
      c.driver = to_record(saved);
      last_checkpoint = outputs.write_checkpoint(c, scene.run.checkpoints_kept);
      last_checkpoint_step = engine.step_count();
      last_checkpoint_wall = session_seconds();
    };
    auto record = [&](const StepDiagnostics& d) {
      outputs.append_row(timeseries_row(d, tr, settle, z_surface));
      track_energy(tr, d, settle);
    };

    if (options.resume_from != nullptr) {
      // Continue: the engine, the trackers, the outputs as they were at the checkpoint. First
      // everything that can refuse, reading only: a refused restart leaves every file as it was.
      const io::Checkpoint& c = *options.resume_from;
      all.run(true, [&] { engine.restore_state(c.engine); });
      tr = trackers_from(c.driver, scene.bodies.size());
      tr.restarts.push_back(c.engine.step);
      outputs.plan_resume(c.engine.step, static_cast<std::size_t>(tr.timeseries_rows),
                          static_cast<std::size_t>(tr.snapshot_count));
      // Then the directory is the run's again, and its files are brought back to the checkpoint.
      all.run(root, [&] {
        if (dir->untouched()) dir->resume();
      });
      continuing = true;
      outputs.commit_resume();
      last_checkpoint = c.path;
      last_checkpoint_step = c.engine.step;
    } else {
      outputs.start(scene_text);
      const bool released = settle <= 0.0;
      engine.set_settling(!released);
      if (released)
        engine.release_bodies();
      else
        engine.hold_bodies();
      const StepDiagnostics initial = engine.diagnostics();
      start_tracking(tr, initial);
      if (released) track_release(tr, initial);
      record(initial);
      outputs.write_snapshot(engine, settle);
      write_checkpoint();  // from the start there is a last good state to name and to continue from
    }

    ProgressLine progress(stderr, scene.run.progress_every_seconds, !options.quiet && root);
    const std::size_t particles = engine.particle_count();
    const int ts_every = scene.run.timeseries_every_steps;
    const int snap_every = scene.run.snapshot_every_steps;
    const int checkpoint_every = scene.run.checkpoint_every_steps;
    const double checkpoint_wall = scene.run.checkpoint_every_wall_seconds;
    const std::int64_t session_first_step = engine.step_count();
    StopRecord stop;
    // Decomposed: rank 0's criteria decide for all (every rank's diagnostics are the global ones).
    auto stopped_early = [&] {
      if (!criteria.active()) return false;
      return group == nullptr ? tr.stop.fired : group->gather(tr.stop.fired ? 1 : 0)[0] != 0;
    };
    while (!reached_an_end(scene, engine, end_run_time, stopped_early(), tr.stop, stop)) {
      // Decomposed: a request on any rank stops every rank after the same step.
      const bool stop_now = group == nullptr ? g_stop_requested.load() : group->any(g_stop_requested);
      if (stop_now) {
        std::string note;
        if (last_checkpoint_step != engine.step_count()) {
          try {
            write_checkpoint();
          } catch (const io::DirectoryLost&) {
            throw;
          } catch (const std::exception& e) {
            if (last_checkpoint.empty()) throw;
            note = " (the checkpoint of this step could not be written: " + std::string(e.what()) +
                   "; the run continues from the earlier one)";
          }
        }
        outputs.close();
        progress.finish();
        result.status = RunStatus::interrupted;
        result.stop_reason = "interrupted";
        result.message =
            interrupted_message(engine, settle, last_checkpoint, last_checkpoint_step, note, run_dir, group);
        result.checkpoint = last_checkpoint;
        all.run(root, [&] { dir->finish_interrupted(result.message); });
        return result;
      }
      if (!tr.released && engine.time() >= settle) {
        engine.set_settling(false);
        engine.release_bodies();
        track_release(tr, engine.diagnostics());
      }
      engine.step(tr.released ? end_run_time : settle);  // throws SimulationUnstable at a bad step, before any output
      if (tr.released) {
        ++tr.impact_steps;
        const std::vector<BodyDiagnostics> bodies = engine.body_diagnostics();
        track_extremes(tr, bodies, engine.time() - settle, z_surface);
        criteria.update(tr.stop, bodies, engine.time() - settle, engine.step_count());
      }
      const std::int64_t s = engine.step_count();
      if (s % ts_every == 0) {
        const StepDiagnostics d = engine.diagnostics();
        tr.min_dt = std::min(tr.min_dt, d.dt_s);
        tr.max_dt = std::max(tr.max_dt, d.dt_s);
        record(d);
      }
      if (snap_every > 0 && s % snap_every == 0) outputs.write_snapshot(engine, settle);
      // Decomposed: rank 0's clock decides for all (the wall-time rule must hold on every rank).
      bool due = (checkpoint_every > 0 && s % checkpoint_every == 0) ||
                 (checkpoint_wall > 0 && session_seconds() - last_checkpoint_wall >= checkpoint_wall);
      if (group != nullptr) due = group->gather(due ? 1 : 0)[0] != 0;
      if (due) write_checkpoint();
      const double elapsed = session_seconds();
      progress.update(engine.time() - settle, scene.run.end_time_s, s,
                      static_cast<double>(particles) * static_cast<double>(s - session_first_step) / elapsed, elapsed,
                      engine.time() / end_run_time);
      if (s % 64 == 0) outputs.flush();
    }
    const StepDiagnostics final_state = engine.diagnostics();
    if (final_state.step % ts_every != 0) record(final_state);
    outputs.write_snapshot(engine, settle);
    outputs.close();
    progress.finish();
    const double elapsed = tr.wall_seconds + session_seconds();
    nlohmann::json summary = run_summary(scene, counts, engine, final_state, tr, elapsed, options.engine_choice_note,
                                         summary_scene_file(tr.scene_file, run_dir), stop);
    if (options.summary_extras) {
      nlohmann::json extras = options.summary_extras();
      if (!extras.is_null()) summary["distributed"] = std::move(extras);
    }
    all.run(root, [&] {
      dir->check_still_ours();
      io::write_summary_json(dir->path_of("summary.json"), summary);
      dir->finish_success();
      // A completed run is not continued: its checkpoints go (summary.json and the last snapshot
      // hold the results).
      std::error_code ignored;
      std::filesystem::remove_all(dir->path_of("checkpoints"), ignored);
    });
    result.completed = true;
    result.status = RunStatus::completed;
    result.stop_reason = stop.reason;
    result.summary = summary;
  } catch (const SimulationUnstable& e) {
    result.status = RunStatus::unstable;
    result.stop_reason = "watchdog";
    std::ostringstream msg;
    msg << e.what() << ". Last good state: ";
    if (last_checkpoint.empty())
      msg << "none was saved";
    else
      msg << "the checkpoint " << relative_to(last_checkpoint, run_dir) << " (step " << last_checkpoint_step << ")";
    result.checkpoint = last_checkpoint;
    mark_failed(msg.str(), "watchdog");
  } catch (const std::exception& e) {
    result.status = RunStatus::failed;
    result.checkpoint = last_checkpoint;
    const bool lost = dynamic_cast<const io::DirectoryLost*>(&e) != nullptr;
    result.stop_reason = lost ? "directory_lost" : "failed";
    if (group != nullptr && dynamic_cast<const GroupError*>(&e) == nullptr) {
      // An error of this rank alone, maybe in the middle of a step the others are waiting in:
      // mark the run failed if this is rank 0, then end every rank.
      std::ostringstream msg;
      msg << e.what() << " (rank " << group->rank() << ", at step " << engine.step_count() << ")";
      mark_failed(msg.str(), "failed");
      group->abort(result.message);
    }
    if (options.resume_from != nullptr && !continuing) {
      // The restart could not set up (the engine state, the time series or the snapshots do not
      // match the checkpoint): nothing was written, so the run stays resumable as it was once the
      // cause is fixed.
      result.status = RunStatus::refused;
      result.stop_reason = "";
      result.message = std::string("cannot continue from ") + relative_to(options.resume_from->path, run_dir) + ": " +
                       e.what();
      outputs.abandon();
      if (dir != nullptr && !dir->untouched()) {
        // The caller had marked it running already: it goes back to INTERRUPTED.
        try {
          dir->finish_interrupted(result.message);
        } catch (const std::exception& marking) {
          result.message += std::string("; ") + marking.what();
        }
      }
      return result;
    }
    std::ostringstream msg;
    msg << e.what() << " (at step " << engine.step_count() << ", run time " << engine.time() << " s)";
    // A lost directory is marked where it went, if anywhere (finish_failure uses its descriptor).
    mark_failed(msg.str(), lost ? "directory_lost" : "failed");
  }
  return result;
}

}  // namespace sph
