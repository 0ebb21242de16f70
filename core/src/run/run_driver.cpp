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
#include "sph/run/watchdog.hpp"
#include "sph/scene/scene_loader.hpp"

namespace sph {

namespace {

std::atomic<bool> g_stop_requested{false};
std::atomic<int> g_stop_signal{0};

/// Per-body extremes over the impact phase (SPEC 3).
struct BodyExtremes {
  double peak_axial_force = -INFINITY, peak_axial_force_time = 0;
  double max_depth = -INFINITY, max_depth_time = 0;
  double initial_lowest_z = 0;
};

/// What the driver carries through a run besides the engine: saved in each checkpoint, so that
/// the summary of a continued run accounts for the part before the restart.
struct Trackers {
  bool released = false;
  double e0 = 0, gravitational0 = 0, elastic0 = 0;  ///< the initial state's total, gravitational, elastic energy
  double e_release = 0, e_ref = 0, drive_at_release = 0, max_energy_error = 0;
  double min_dt = INFINITY, max_dt = 0;
  std::int64_t impact_steps = 0;
  std::vector<BodyExtremes> extremes;
  double wall_seconds = 0;                 ///< of the earlier sessions, up to their checkpoints
  std::vector<std::int64_t> restarts;      ///< steps the run was continued from
  std::int64_t snapshot_count = 0, timeseries_rows = 0;
  std::string scene_file;                  ///< the scene file the run was started from
};

StateRecord to_record(const Trackers& t) {
  StateRecord r;
  r.set_integer("released", t.released ? 1 : 0);
  r.set_real("initial_energy_j", t.e0);
  r.set_real("initial_gravitational_j", t.gravitational0);
  r.set_real("initial_elastic_j", t.elastic0);
  r.set_real("release_energy_j", t.e_release);
  r.set_real("energy_reference_j", t.e_ref);
  r.set_real("drive_work_at_release_j", t.drive_at_release);
  r.set_real("max_energy_error_relative", t.max_energy_error);
  r.set_real("min_dt_s", t.min_dt);
  r.set_real("max_dt_s", t.max_dt);
  r.set_integer("impact_steps", t.impact_steps);
  r.set_real("wall_seconds", t.wall_seconds);
  r.set_integer("snapshot_count", t.snapshot_count);
  r.set_integer("timeseries_rows", t.timeseries_rows);
  r.set_array("restarted_from_steps", t.restarts);
  r.set_text("scene_file", t.scene_file);
  const std::size_t nb = t.extremes.size();
  std::vector<double> x(5 * nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const BodyExtremes& e = t.extremes[b];
    const double v[5] = {e.peak_axial_force, e.peak_axial_force_time, e.max_depth, e.max_depth_time, e.initial_lowest_z};
    for (int c = 0; c < 5; ++c) x[5 * b + c] = v[c];
  }
  r.set_array("body_extremes", x.data(), nb, 5);
  r.set_text("body_extremes_columns",
             "peak_axial_force_n, peak_axial_force_time_s, max_depth_m, max_depth_time_s, initial_lowest_z_m");
  return r;
}

Trackers trackers_from(const StateRecord& r, std::size_t bodies) {
  Trackers t;
  t.released = r.integer("released") != 0;
  t.e0 = r.real("initial_energy_j");
  t.gravitational0 = r.real("initial_gravitational_j");
  t.elastic0 = r.real("initial_elastic_j");
  t.e_release = r.real("release_energy_j");
  t.e_ref = r.real("energy_reference_j");
  t.drive_at_release = r.real("drive_work_at_release_j");
  t.max_energy_error = r.real("max_energy_error_relative");
  t.min_dt = r.real("min_dt_s");
  t.max_dt = r.real("max_dt_s");
  t.impact_steps = r.integer("impact_steps");
  t.wall_seconds = r.real("wall_seconds");
  t.snapshot_count = r.integer("snapshot_count");
  t.timeseries_rows = r.integer("timeseries_rows");
  t.restarts = r.array<std::int64_t>("restarted_from_steps", r.rows_of("restarted_from_steps"));
  t.scene_file = r.text("scene_file");
  const std::vector<double> x = r.array<double>("body_extremes", bodies, 5);
  t.extremes.resize(bodies);
  for (std::size_t b = 0; b < bodies; ++b)
    t.extremes[b] = {x[5 * b], x[5 * b + 1], x[5 * b + 2], x[5 * b + 3], x[5 * b + 4]};
  return t;
}

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case 0: return "a stop request";
    default: return "signal " + std::to_string(signal);
  }
}

std::string relative_to(const std::string& path, const std::string& dir) {
  std::error_code ec;
  const std::filesystem::path r = std::filesystem::relative(path, dir, ec);
  return ec || r.empty() ? path : r.string();
}

std::vector<io::TimeSeriesColumn> timeseries_columns(const Scene& scene) {
  std::vector<io::TimeSeriesColumn> c = {
      {"time_s", "s", "impact time (0 at release of the bodies; negative during settling)"},
      {"run_time_s", "s", "time since the start of the run"},
      {"step", "1", "time step index"},
      {"dt_s", "s", "last time step"},
  };
  for (const BodyParams& b : scene.bodies) {
    const std::string p = b.name + "_";
    c.push_back({p + "com_x_m", "m", b.name + ": centre-of-mass x"});
    c.push_back({p + "com_y_m", "m", b.name + ": centre-of-mass y"});
    c.push_back({p + "com_z_m", "m", b.name + ": centre-of-mass z"});
    c.push_back({p + "lowest_z_m", "m", b.name + ": lowest point of the body, z"});
    c.push_back({p + "velocity_x_m_s", "m/s", b.name + ": velocity x"});
    c.push_back({p + "velocity_y_m_s", "m/s", b.name + ": velocity y"});
    c.push_back({p + "velocity_z_m_s", "m/s", b.name + ": velocity z"});
    c.push_back({p + "acceleration_z_m_s2", "m/s^2", b.name + ": acceleration z (gravity included)"});
    c.push_back({p + "axial_force_n", "N", b.name + ": vertical force of the soil on the body, Eqs. (30)-(31)"});
    c.push_back({p + "force_x_n", "N", b.name + ": horizontal force x of the soil on the body"});
    c.push_back({p + "force_y_n", "N", b.name + ": horizontal force y of the soil on the body"});
    c.push_back({p + "penetration_depth_m", "m",
                 b.name + ": depth of the lowest point below the undisturbed bed surface, z_surface - z_lowest "
                          "(SPEC 3; negative while above the surface)"});
    c.push_back({p + "displacement_from_start_m", "m",
                 b.name + ": paper's H = Z0 - Z, descent of the lowest point since release (includes the air gap)"});
    c.push_back({p + "angular_velocity_x_rad_s", "rad/s", b.name + ": angular velocity x"});
    c.push_back({p + "angular_velocity_y_rad_s", "rad/s", b.name + ": angular velocity y"});
    c.push_back({p + "angular_velocity_z_rad_s", "rad/s", b.name + ": angular velocity z"});
  }
  const std::vector<io::TimeSeriesColumn> tail = {
      {"kinetic_soil_j", "J", "kinetic energy of the soil"},
      {"kinetic_bodies_j", "J", "kinetic energy of the bodies (translation and rotation)"},
      {"gravitational_j", "J", "gravitational energy relative to the start of the run"},
      {"elastic_j", "J", "elastic strain energy relative to the start of the run"},
      {"plastic_dissipated_j", "J", "plastic work since the start of the run"},
      {"viscous_dissipated_j", "J", "artificial-viscosity dissipation since the start of the run"},
      {"artificial_stress_work_j", "J", "work absorbed by the artificial stress since the start of the run"},
      {"damping_removed_j", "J", "kinetic energy removed by settling damping"},
      {"drive_work_j", "J", "work done by the drives of prescribed-motion bodies (subtracted in the balance)"},
      {"energy_balance_error_j", "J", "sum of all terms minus its initial value (0 for exact balance)"},
      {"momentum_z_kg_m_s", "kg m/s", "vertical momentum of soil and bodies"},
      {"max_speed_m_s", "m/s", "largest particle or body speed"},
  };
  c.insert(c.end(), tail.begin(), tail.end());
  return c;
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

RunResult run_simulation(const Scene& scene, const ParticleCounts& counts, Engine& engine, io::RunDirectory* dir,
                         const RunOptions& options) {
  RunGroup* const group = options.group;
  const bool root = group == nullptr || group->rank() == 0;  // writes the directory's files
  if (root && dir == nullptr) throw std::invalid_argument("run_simulation: no run directory");
  const std::string run_dir = dir != nullptr ? dir->path() : options.output_directory;
  // With a group, `f` runs on the ranks where `here` holds, then every rank learns the first
  // error of any of them and throws it (GroupError), so that all take the same branch. Alone,
  // f() runs as it is.
  auto together = [&](bool here, auto&& f) {
    if (group == nullptr) {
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
    error = group->first_error(error);
    if (!error.empty()) throw GroupError(error);
  };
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
  tr.scene_file = scene.source_path;
  std::string last_checkpoint;
  std::int64_t last_checkpoint_step = -1;
  double last_checkpoint_wall = 0;
  bool continuing = false;  // resumed and set up: from here a failure is the run's
  try {
    std::unique_ptr<io::TimeSeriesWriter> series;
    std::unique_ptr<io::SnapshotWriter> snapshots;
    ParticleSet host;
    auto write_snapshot = [&] {
      engine.copy_particles(host);
      const SnapshotView view = host.view(engine.time() - settle, engine.step_count());
      if (group == nullptr) {
        snapshots->write(view);
        return;
      }
      // A piece per rank, then rank 0 indexes the snapshot made of them.
      together(true, [&] { snapshots->write_piece(view); });
      const std::vector<std::int64_t> piece_counts = group->gather(static_cast<std::int64_t>(view.count));
      together(root, [&] { snapshots->index_pieces(view, piece_counts); });
    };
    auto write_checkpoint = [&] {
      // The rows up to this step are durable before the checkpoint that counts them.
      together(root, [&] { series->sync(); });
      io::Checkpoint c;
      c.scene_yaml = scene_text;
      engine.save_state(c.engine);  // decomposed: collective, the whole state on rank 0
      Trackers saved = tr;
      saved.snapshot_count = static_cast<std::int64_t>(snapshots->snapshot_count());
      saved.timeseries_rows = series ? static_cast<std::int64_t>(series->rows()) : 0;
      saved.wall_seconds = tr.wall_seconds + session_seconds();
      c.driver = to_record(saved);
      std::string written;
      together(root, [&] { written = io::write_checkpoint(dir->path(), c, scene.run.checkpoints_kept); });
      last_checkpoint = root ? written : (std::filesystem::path(run_dir) / io::checkpoint_name(c.engine.step)).string();
      last_checkpoint_step = engine.step_count();
      last_checkpoint_wall = session_seconds();
    };
    auto energy_reference = [&](const StepDiagnostics& d) {
      tr.drive_at_release = d.energy.drive_work;
      // Scale of the balance error: the bodies' kinetic energy at release, or the initial
      // elastic energy when there are no moving bodies.
      tr.e_release = d.energy.total();
      tr.e_ref = d.energy.kinetic_bodies > 0 ? d.energy.kinetic_bodies : std::fabs(d.energy.elastic);
      if (tr.e_ref <= 0) tr.e_ref = 1.0;
    };
    auto record = [&](const StepDiagnostics& d) {
      std::vector<double> row = {d.time_s - settle, d.time_s, static_cast<double>(d.step), d.dt_s};
      for (std::size_t b = 0; b < d.bodies.size(); ++b) {
        const BodyDiagnostics& bd = d.bodies[b];
        row.insert(row.end(), {bd.position.x, bd.position.y, bd.position.z, bd.lowest_point_z, bd.velocity.x,
                               bd.velocity.y, bd.velocity.z, bd.acceleration.z, bd.force.z, bd.force.x, bd.force.y,
                               z_surface - bd.lowest_point_z, tr.extremes[b].initial_lowest_z - bd.lowest_point_z,
                               bd.angular_velocity.x, bd.angular_velocity.y, bd.angular_velocity.z});
      }
      const EnergyBudget& e = d.energy;
      row.insert(row.end(), {e.kinetic_soil, e.kinetic_bodies, e.gravitational - tr.gravitational0,
                             e.elastic - tr.elastic0, e.plastic_dissipated, e.viscous_dissipated,
                             e.artificial_stress_work, e.damping_removed, e.drive_work, e.total() - tr.e0, d.momentum.z,
                             d.max_speed});
      together(root, [&] { series->append(row); });
      // A driven body's work, when larger, is the scale (plate sinkage: the drive puts in far
      // more than the plate's kinetic energy).
      if (tr.released && d.time_s >= settle)
        tr.max_energy_error =
            std::max(tr.max_energy_error, std::fabs(e.total() - tr.e_release) /
                                              std::max(tr.e_ref, std::fabs(e.drive_work - tr.drive_at_release)));
    };

    if (options.resume_from != nullptr) {
      // Continue: the engine, the trackers, the outputs as they were at the checkpoint.
      const io::Checkpoint& c = *options.resume_from;
      // Temporary files of writes that a kill cut short (checkpoints, markers, the XDMF index).
      together(root, [&] {
        for (const std::string sub : {"", "checkpoints"}) {
          std::error_code ec;
          for (const auto& entry : std::filesystem::directory_iterator(dir->path_of(sub), ec)) {
            const std::string name = entry.path().filename().string();
            if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0)
              std::filesystem::remove(entry.path(), ec);
          }
        }
      });
      together(true, [&] { engine.restore_state(c.engine); });
      tr = trackers_from(c.driver, scene.bodies.size());
      tr.restarts.push_back(c.engine.step);
      together(root, [&] {
        series = std::make_unique<io::TimeSeriesWriter>(io::TimeSeriesWriter::resume(
            dir->path(), timeseries_columns(scene), "step", static_cast<double>(c.engine.step),
            static_cast<std::size_t>(tr.timeseries_rows)));
      });
      together(true, [&] {
        snapshots = std::make_unique<io::SnapshotWriter>(
            group == nullptr ? io::SnapshotWriter::resume(run_dir, static_cast<std::size_t>(tr.snapshot_count))
                             : io::SnapshotWriter::resume_pieces(run_dir, static_cast<std::size_t>(tr.snapshot_count),
                                                                 group->rank(), group->size()));
      });
      last_checkpoint = c.path;
      last_checkpoint_step = c.engine.step;
      continuing = true;
    } else {
      together(root, [&] {
        io::write_text_file_atomically(dir->path_of("scene.resolved.yaml"), scene_text);
        series = std::make_unique<io::TimeSeriesWriter>(dir->path(), timeseries_columns(scene));
      });
      together(true, [&] {
        snapshots = group == nullptr ? std::make_unique<io::SnapshotWriter>(run_dir)
                                     : std::make_unique<io::SnapshotWriter>(run_dir, group->rank(), group->size());
      });
      tr.released = settle <= 0.0;
      engine.set_settling(!tr.released);
      if (tr.released)
        engine.release_bodies();
      else
        engine.hold_bodies();
      const StepDiagnostics initial = engine.diagnostics();
      for (std::size_t b = 0; b < tr.extremes.size(); ++b) tr.extremes[b].initial_lowest_z = initial.bodies[b].lowest_point_z;
      tr.e0 = initial.energy.total();
      tr.gravitational0 = initial.energy.gravitational;
      tr.elastic0 = initial.energy.elastic;
      tr.e_release = tr.e0;
      if (tr.released) energy_reference(initial);
      record(initial);
      write_snapshot();
      write_checkpoint();  // from the start there is a last good state to name and to continue from
    }

    ProgressLine progress(stderr, scene.run.progress_every_seconds, !options.quiet && root);
    const std::size_t particles = engine.particle_count();
    const int ts_every = scene.run.timeseries_every_steps;
    const int snap_every = scene.run.snapshot_every_steps;
    const int checkpoint_every = scene.run.checkpoint_every_steps;
    const double checkpoint_wall = scene.run.checkpoint_every_wall_seconds;
    const std::int64_t session_first_step = engine.step_count();
    while (engine.time() < end_run_time * (1.0 - 1e-12)) {
      if (scene.run.max_steps > 0 && engine.step_count() >= scene.run.max_steps) break;
      // Decomposed: a request on any rank stops every rank after the same step.
      const bool stop = group == nullptr ? g_stop_requested.load() : group->any(g_stop_requested);
      if (stop) {
        std::string note;
        if (last_checkpoint_step != engine.step_count()) {
          try {
            write_checkpoint();
          } catch (const std::exception& e) {
            if (last_checkpoint.empty()) throw;
            note = " (the checkpoint of this step could not be written: " + std::string(e.what()) +
                   "; the run continues from the earlier one)";
          }
        }
        together(root, [&] { series->close(); });
        progress.finish();
        std::ostringstream m;
        m << "interrupted by " << signal_name(g_stop_signal) << " after step " << engine.step_count()
          << " (impact time " << engine.time() - settle << " s); last checkpoint: "
          << relative_to(last_checkpoint, run_dir) << " (step " << last_checkpoint_step << ")" << note
          << "; continue with: " << (group == nullptr ? "sph run --restart " : "mpirun -np " + std::to_string(group->size()) + " sph-mpi run --restart ")
          << run_dir;
        result.status = RunStatus::interrupted;
        result.message = m.str();
        result.checkpoint = last_checkpoint;
        together(root, [&] { dir->finish_interrupted(result.message); });
        return result;
      }
      if (!tr.released && engine.time() >= settle) {
        engine.set_settling(false);
        engine.release_bodies();
        tr.released = true;
        const StepDiagnostics d = engine.diagnostics();
        for (std::size_t b = 0; b < tr.extremes.size(); ++b) tr.extremes[b].initial_lowest_z = d.bodies[b].lowest_point_z;
        energy_reference(d);
      }
      engine.step();  // throws SimulationUnstable at a bad step, before any of its outputs
      if (tr.released) ++tr.impact_steps;
      const std::vector<BodyDiagnostics> bodies = engine.body_diagnostics();
      const double t_impact = engine.time() - settle;
      if (tr.released)
        for (std::size_t b = 0; b < bodies.size(); ++b) {
          BodyExtremes& x = tr.extremes[b];
          if (bodies[b].force.z > x.peak_axial_force) { x.peak_axial_force = bodies[b].force.z; x.peak_axial_force_time = t_impact; }
          const double depth = z_surface - bodies[b].lowest_point_z;
          if (depth > x.max_depth) { x.max_depth = depth; x.max_depth_time = t_impact; }
        }
      const std::int64_t s = engine.step_count();
      if (s % ts_every == 0) {
        const StepDiagnostics d = engine.diagnostics();
        tr.min_dt = std::min(tr.min_dt, d.dt_s);
        tr.max_dt = std::max(tr.max_dt, d.dt_s);
        record(d);
      }
      if (snap_every > 0 && s % snap_every == 0) write_snapshot();
      // Decomposed: rank 0's clock decides for all (the wall-time rule must hold on every rank).
      bool due = (checkpoint_every > 0 && s % checkpoint_every == 0) ||
                 (checkpoint_wall > 0 && session_seconds() - last_checkpoint_wall >= checkpoint_wall);
      if (group != nullptr) due = group->gather(due ? 1 : 0)[0] != 0;
      if (due) write_checkpoint();
      const double elapsed = session_seconds();
      progress.update(t_impact, scene.run.end_time_s, s,
                      static_cast<double>(particles) * static_cast<double>(s - session_first_step) / elapsed, elapsed,
                      engine.time() / end_run_time);
      if (s % 64 == 0) together(root, [&] { series->flush(); });
    }
    const StepDiagnostics final_state = engine.diagnostics();
    if (final_state.step % ts_every != 0) record(final_state);
    write_snapshot();
    together(root, [&] { series->close(); });
    progress.finish();
    const double elapsed = tr.wall_seconds + session_seconds();

    nlohmann::json summary;
    summary["scene"] = {{"name", scene.name}, {"file", tr.scene_file}, {"resolved", "scene.resolved.yaml"}};
    summary["engine"] = {{"name", engine.name()}, {"precision", engine.precision()},
                         {"device", engine.device_description()}, {"selection", options.engine_choice_note}};
    summary["build"] = io::build_info();
    summary["particles"] = {{"soil", counts.soil}, {"wall", counts.wall}, {"body", counts.body},
                            {"total", counts.total()}};
    const DruckerPragerMaterial<double> m = derived_material(scene);
    summary["derived"] = {{"shear_modulus_pa", m.shear_modulus}, {"bulk_modulus_pa", m.bulk_modulus},
                          {"alpha_phi", m.alpha_phi}, {"k_c_pa", m.k_c}, {"alpha_psi", m.alpha_psi},
                          {"sound_speed_m_s", p_wave_speed(m, scene.material.density_kg_m3)},
                          {"smoothing_length_m", scene.smoothing_length_m()}, {"k0", resolved_k0(scene)},
                          {"wall_layers", scene.resolved_wall_layers()}, {"bed_surface_z_m", z_surface},
                          {"runaway_speed_m_s", resolved_runaway_speed(scene)}};
    summary["steps"] = {{"total", final_state.step}, {"impact", tr.impact_steps},
                        {"min_dt_s", std::isfinite(tr.min_dt) ? tr.min_dt : final_state.dt_s},
                        {"max_dt_s", tr.max_dt > 0 ? tr.max_dt : final_state.dt_s}};
    summary["time"] = {{"end_time_s", final_state.time_s - settle}, {"settling_s", settle}};
    summary["performance"] = {{"wall_seconds", elapsed},
                              {"wall_seconds_definition",
                               "wall time of the last session plus, for a continued run, that of the earlier "
                               "sessions up to the checkpoints they were continued from"},
                              {"particle_steps_per_second",
                               static_cast<double>(particles) * static_cast<double>(final_state.step) / elapsed}};
    summary["restarts"] = {{"count", tr.restarts.size()}, {"from_steps", tr.restarts}};
    nlohmann::json bodies = nlohmann::json::array();
    for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
      const BodyDiagnostics& bd = final_state.bodies[b];
      const BodyExtremes& x = tr.extremes[b];
      bodies.push_back({{"name", scene.bodies[b].name},
                        {"peak_axial_force_n", x.peak_axial_force},
                        {"peak_axial_force_time_s", x.peak_axial_force_time},
                        {"max_penetration_depth_m", x.max_depth},
                        {"max_penetration_depth_time_s", x.max_depth_time},
                        {"max_penetration_depth_definition", "z_surface - z_lowest (SPEC 3)"},
                        {"max_displacement_from_start_m", x.max_depth + (x.initial_lowest_z - z_surface)},
                        {"max_displacement_from_start_definition", "paper Eq. (32), H = Z0 - Z (includes the gap)"},
                        {"final_penetration_depth_m", z_surface - bd.lowest_point_z},
                        {"final_velocity_z_m_s", bd.velocity.z}});
    }
    summary["bodies"] = bodies;
    if (options.summary_extras) {
      nlohmann::json extras = options.summary_extras();
      if (!extras.is_null()) summary["distributed"] = std::move(extras);
    }
    summary["energy"] = {{"balance_error_relative", tr.max_energy_error},
                         {"balance_error_definition",
                          "max over the impact phase of |E(t) - E(release)| / E_ref, E = kinetic + gravitational + "
                          "elastic + dissipated - drive work; E_ref = body kinetic energy at release (or initial elastic "
                          "energy), or the drives' work since release where larger"},
                         {"reference_j", tr.e_ref}};
    together(root, [&] {
      io::write_summary_json(dir->path_of("summary.json"), summary);
      dir->finish_success();
      // A completed run is not continued: its checkpoints go (summary.json and the last snapshot
      // hold the results).
      std::error_code ignored;
      std::filesystem::remove_all(dir->path_of("checkpoints"), ignored);
    });
    result.completed = true;
    result.status = RunStatus::completed;
    result.summary = summary;
  } catch (const SimulationUnstable& e) {
    result.status = RunStatus::unstable;
    std::ostringstream msg;
    msg << e.what() << ". Last good state: ";
    if (last_checkpoint.empty())
      msg << "none was saved";
    else
      msg << "the checkpoint " << relative_to(last_checkpoint, run_dir) << " (step " << last_checkpoint_step
          << ")";
    result.message = msg.str();
    result.checkpoint = last_checkpoint;
    if (dir != nullptr) dir->finish_failure(result.message);
  } catch (const std::exception& e) {
    result.status = RunStatus::failed;
    result.checkpoint = last_checkpoint;
    if (group != nullptr && dynamic_cast<const GroupError*>(&e) == nullptr) {
      // An error of this rank alone, maybe in the middle of a step the others are waiting in:
      // mark the run failed if this is rank 0, then end every rank.
      std::ostringstream msg;
      msg << e.what() << " (rank " << group->rank() << ", at step " << engine.step_count() << ")";
      if (dir != nullptr) {
        try {
          dir->finish_failure(msg.str());
        } catch (const std::exception&) {
        }
      }
      group->abort(msg.str());
    }
    if (options.resume_from != nullptr && !continuing) {
      // The restart could not set up (the engine state, the time series or the snapshots do not
      // match the checkpoint): nothing was computed and the files are as they were, so the run
      // stays resumable once the cause is fixed.
      result.message = std::string("cannot continue from ") + options.resume_from->path + ": " + e.what();
      try {
        if (dir != nullptr) dir->finish_interrupted(result.message);
        return result;
      } catch (const std::exception& marking) {
        result.message += std::string("; ") + marking.what();
      }
    }
    std::ostringstream msg;
    msg << e.what() << " (at step " << engine.step_count() << ", run time " << engine.time() << " s)";
    result.message = msg.str();
    if (dir != nullptr) dir->finish_failure(result.message);
  }
  return result;
}

}  // namespace sph
