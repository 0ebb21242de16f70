// The run driver's trackers and time-series columns (run_records.hpp).
#include "run_records.hpp"

#include <algorithm>
#include <cmath>

#include "sph/bodies/host_rigid_body.hpp"
#include "sph/io/summary_writer.hpp"
#include "sph/physics/material.hpp"
#include "sph/scene/scene_loader.hpp"

namespace sph::run_records {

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
  std::vector<double> parts(3 * nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const AxialForceParts& q = t.extremes[b].peak_axial_force_parts;
    parts[3 * b] = q.viscosity; parts[3 * b + 1] = q.artificial_stress; parts[3 * b + 2] = q.repulsion;
  }
  r.set_array("body_peak_axial_force_parts", parts.data(), nb, 3);
  for (std::size_t b = 0; b < nb; ++b) {
    t.extremes[b].force_average_0p5ms.save(r, "body" + std::to_string(b) + "_force_average_0p5ms");
    t.extremes[b].force_average_1ms.save(r, "body" + std::to_string(b) + "_force_average_1ms");
  }
  r.set_real("last_impact_time_s", t.last_impact_time);
  StopCriteria::save(t.stop, r);
  return r;
}

void start_tracking(Trackers& t, const StepDiagnostics& initial) {
  for (std::size_t b = 0; b < t.extremes.size(); ++b) t.extremes[b].initial_lowest_z = initial.bodies[b].lowest_point_z;
  t.e0 = initial.energy.total();
  t.gravitational0 = initial.energy.gravitational;
  t.elastic0 = initial.energy.elastic;
  t.e_release = t.e0;
}

void track_release(Trackers& t, const StepDiagnostics& d) {
  t.released = true;
  for (std::size_t b = 0; b < t.extremes.size(); ++b) t.extremes[b].initial_lowest_z = d.bodies[b].lowest_point_z;
  t.drive_at_release = d.energy.drive_work;
  // Scale of the balance error: the bodies' kinetic energy at release, or the initial elastic
  // energy when there are no moving bodies.
  t.e_release = d.energy.total();
  t.e_ref = d.energy.kinetic_bodies > 0 ? d.energy.kinetic_bodies : std::fabs(d.energy.elastic);
  if (t.e_ref <= 0) t.e_ref = 1.0;
}

void track_extremes(Trackers& t, const std::vector<BodyDiagnostics>& bodies, double impact_time, double z_surface) {
  const double step_start = t.last_impact_time;
  t.last_impact_time = impact_time;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    BodyExtremes& x = t.extremes[b];
    x.force_average_0p5ms.add(step_start, impact_time, bodies[b].force.z);
    x.force_average_1ms.add(step_start, impact_time, bodies[b].force.z);
    if (bodies[b].force.z > x.peak_axial_force) {
      x.peak_axial_force = bodies[b].force.z;
      x.peak_axial_force_time = impact_time;
      x.peak_axial_force_parts = bodies[b].axial_force_parts;
    }
    const double depth = z_surface - bodies[b].lowest_point_z;
    if (depth > x.max_depth) {
      x.max_depth = depth;
      x.max_depth_time = impact_time;
    }
  }
}

void track_energy(Trackers& t, const StepDiagnostics& d, double settle) {
  if (!t.released || d.time_s < settle) return;
  // A driven body's work, when larger, is the scale (plate sinkage: the drive puts in far more
  // than the plate's kinetic energy).
  const EnergyBudget& e = d.energy;
  t.max_energy_error = std::max(t.max_energy_error, std::fabs(e.total() - t.e_release) /
                                                        std::max(t.e_ref, std::fabs(e.drive_work - t.drive_at_release)));
}

std::vector<double> timeseries_row(const StepDiagnostics& d, const Trackers& t, double settle, double z_surface) {
  std::vector<double> row = {d.time_s - settle, d.time_s, static_cast<double>(d.step), d.dt_s};
  for (std::size_t b = 0; b < d.bodies.size(); ++b) {
    const BodyDiagnostics& bd = d.bodies[b];
    row.insert(row.end(), {bd.position.x, bd.position.y, bd.position.z, bd.lowest_point_z, bd.velocity.x,
                           bd.velocity.y, bd.velocity.z, bd.acceleration.z, bd.force.z, bd.force.x, bd.force.y,
                           z_surface - bd.lowest_point_z, t.extremes[b].initial_lowest_z - bd.lowest_point_z,
                           bd.angular_velocity.x, bd.angular_velocity.y, bd.angular_velocity.z});
    const AxialForceParts& q = bd.axial_force_parts;
    row.insert(row.end(), {q.stress(bd.force.z), q.viscosity, q.artificial_stress, q.repulsion});
  }
  const EnergyBudget& e = d.energy;
  row.insert(row.end(), {e.kinetic_soil, e.kinetic_bodies, e.gravitational - t.gravitational0, e.elastic - t.elastic0,
                         e.plastic_dissipated, e.viscous_dissipated, e.artificial_stress_work, e.damping_removed,
                         e.drive_work, e.total() - t.e0, d.momentum.z, d.max_speed});
  return row;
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
  const std::vector<double> parts = r.array<double>("body_peak_axial_force_parts", bodies, 3);
  t.extremes.resize(bodies);
  for (std::size_t b = 0; b < bodies; ++b) {
    BodyExtremes& e = t.extremes[b];
    e.peak_axial_force = x[5 * b];
    e.peak_axial_force_time = x[5 * b + 1];
    e.max_depth = x[5 * b + 2];
    e.max_depth_time = x[5 * b + 3];
    e.initial_lowest_z = x[5 * b + 4];
    e.peak_axial_force_parts = {parts[3 * b], parts[3 * b + 1], parts[3 * b + 2]};
    t.extremes[b].force_average_0p5ms = WindowedPeak::restore(r, "body" + std::to_string(b) + "_force_average_0p5ms");
    t.extremes[b].force_average_1ms = WindowedPeak::restore(r, "body" + std::to_string(b) + "_force_average_1ms");
  }
  t.last_impact_time = r.real("last_impact_time_s");
  t.stop = StopCriteria::restore(r, bodies);
  return t;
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
    // axial_force_n by the terms of Eq. (16) (AxialForceParts, engine.hpp): they sum to it.
    c.push_back({p + "axial_force_stress_n", "N",
                 b.name + ": the stress term's part of axial_force_n, m_j (sigma_i + sigma_j)/(rho_i rho_j) gradW"});
    c.push_back({p + "axial_force_viscosity_n", "N",
                 b.name + ": the artificial viscosity's part of axial_force_n, -m_j Pi_ij gradW"});
    c.push_back({p + "axial_force_artificial_stress_n", "N",
                 b.name + ": the artificial stress's part of axial_force_n, m_j F^n (R_i + R_j) gradW"});
    c.push_back({p + "axial_force_repulsion_n", "N",
                 b.name + ": the repulsive layer's part of axial_force_n (numerics.boundary_repulsion; 0 when off)"});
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


nlohmann::json run_summary(const Scene& scene, const ParticleCounts& counts, Engine& engine,
                           const StepDiagnostics& final_state, const Trackers& tr, double wall_seconds,
                           const std::string& engine_choice_note, const std::string& scene_file,
                           const StopRecord& stop) {
  const double settle = scene.initial_state.settling_duration_s;
  const double z_surface = bed_surface_z(scene);
  nlohmann::json summary;
  summary["scene"] = {{"name", scene.name}, {"file", scene_file}, {"resolved", "scene.resolved.yaml"}};
  summary["engine"] = {{"name", engine.name()}, {"precision", engine.precision()},
                       {"device", engine.device_description()}, {"selection", engine_choice_note}};
  summary["build"] = io::build_info();
  // The computed particles; with symmetry planes the whole domain's sums stand for 2 or 4 times
  // as many (docs/OUTPUTS.md).
  summary["particles"] = {{"soil", counts.soil}, {"wall", counts.wall}, {"body", counts.body},
                          {"total", counts.total()}, {"symmetry", to_string(scene.domain.symmetry)},
                          {"domain_factor", mirror_planes(scene).domain_factor()}};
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
  summary["performance"] = {{"wall_seconds", wall_seconds},
                            {"wall_seconds_definition",
                             "wall time of the last session plus, for a continued run, that of the earlier "
                             "sessions up to the checkpoints they were continued from"},
                            {"particle_steps_per_second",
                             static_cast<double>(engine.particle_count()) * static_cast<double>(final_state.step) / wall_seconds}};
  summary["stop_reason"] = stop.reason;
  summary["stop_detail"] = stop.detail;
  summary["restarts"] = {{"count", tr.restarts.size()}, {"from_steps", tr.restarts}};
  nlohmann::json bodies = nlohmann::json::array();
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const BodyDiagnostics& bd = final_state.bodies[b];
    const BodyExtremes& x = tr.extremes[b];
    bodies.push_back({{"name", scene.bodies[b].name},
                      {"peak_axial_force_n", x.peak_axial_force},
                      {"peak_axial_force_time_s", x.peak_axial_force_time},
                      {"peak_axial_force_average_0.5ms_n", x.force_average_0p5ms.peak()},
                      {"peak_axial_force_average_0.5ms_time_s", x.force_average_0p5ms.peak_time()},
                      {"peak_axial_force_average_1ms_n", x.force_average_1ms.peak()},
                      {"peak_axial_force_average_1ms_time_s", x.force_average_1ms.peak_time()},
                      {"peak_axial_force_average_definition",
                       "peak over the impact of (1/w) x integral of F_z over the last w of impact time (F_z of each "
                       "step held over it, 0 before the release), w = 0.5 ms or 1 ms; its time: the window's end"},
                      {"peak_axial_force_parts_n",
                       {{"stress", x.peak_axial_force_parts.stress(x.peak_axial_force)},
                        {"viscosity", x.peak_axial_force_parts.viscosity},
                        {"artificial_stress", x.peak_axial_force_parts.artificial_stress},
                        {"repulsion", x.peak_axial_force_parts.repulsion}}},
                      {"peak_axial_force_parts_definition",
                       "peak_axial_force_n split by the terms of Eq. (16) at its step: stress "
                       "m_j (sigma_i + sigma_j)/(rho_i rho_j) gradW, artificial viscosity -m_j Pi_ij gradW, artificial "
                       "stress m_j F^n (R_i + R_j) gradW, repulsive layer; they sum to it"},
                      {"max_penetration_depth_m", x.max_depth},
                      {"max_penetration_depth_time_s", x.max_depth_time},
                      {"max_penetration_depth_definition", "z_surface - z_lowest (SPEC 3)"},
                      {"max_displacement_from_start_m", x.max_depth + (x.initial_lowest_z - z_surface)},
                      {"max_displacement_from_start_definition", "paper Eq. (32), H = Z0 - Z (includes the gap)"},
                      {"final_penetration_depth_m", z_surface - bd.lowest_point_z},
                      {"final_velocity_z_m_s", bd.velocity.z}});
  }
  summary["bodies"] = bodies;
  summary["energy"] = {{"balance_error_relative", tr.max_energy_error},
                       {"balance_error_definition",
                        "max over the impact phase of |E(t) - E(release)| / E_ref, E = kinetic + gravitational + "
                        "elastic + dissipated - drive work; E_ref = body kinetic energy at release (or initial elastic "
                        "energy), or the drives' work since release where larger"},
                       {"reference_j", tr.e_ref}};
  return summary;
}

}  // namespace sph::run_records
