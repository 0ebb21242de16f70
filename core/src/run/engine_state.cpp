// EngineState and StateRecord (engine_state.hpp).
#include "sph/run/engine_state.hpp"

#include <sstream>
#include <utility>

namespace sph {

const char* to_string(StateType t) {
  switch (t) {
    case StateType::f64: return "float64";
    case StateType::f32: return "float32";
    case StateType::i64: return "int64";
    case StateType::i32: return "int32";
    case StateType::u32: return "uint32";
    case StateType::u8: return "uint8";
  }
  return "?";
}

std::size_t size_of(StateType t) {
  switch (t) {
    case StateType::f64:
    case StateType::i64: return 8;
    case StateType::f32:
    case StateType::i32:
    case StateType::u32: return 4;
    case StateType::u8: return 1;
  }
  return 1;
}

void StateRecord::missing(const std::string& what, const std::string& name) const {
  throw std::runtime_error(source + ": " + what + " '" + name + "' is missing");
}

void StateRecord::set_vec3(const std::string& name, const Vec3<double>& v) {
  reals[name + "_x"] = v.x;
  reals[name + "_y"] = v.y;
  reals[name + "_z"] = v.z;
}

double StateRecord::real(const std::string& name) const {
  const auto it = reals.find(name);
  if (it == reals.end()) missing("value", name);
  return it->second;
}

std::int64_t StateRecord::integer(const std::string& name) const {
  const auto it = integers.find(name);
  if (it == integers.end()) missing("integer", name);
  return it->second;
}

const std::string& StateRecord::text(const std::string& name) const {
  const auto it = texts.find(name);
  if (it == texts.end()) missing("text", name);
  return it->second;
}

Vec3<double> StateRecord::vec3(const std::string& name) const {
  return {real(name + "_x"), real(name + "_y"), real(name + "_z")};
}

std::size_t StateRecord::rows_of(const std::string& name) const {
  const auto it = arrays.find(name);
  if (it == arrays.end()) missing("array", name);
  return it->second.rows;
}

const StateArray& StateRecord::checked_array(const std::string& name, StateType type, std::size_t rows,
                                             std::size_t columns) const {
  const auto it = arrays.find(name);
  if (it == arrays.end()) missing("array", name);
  const StateArray& a = it->second;
  if (a.type != type || a.rows != rows || a.columns != columns ||
      a.bytes.size() != rows * columns * size_of(type)) {
    std::ostringstream s;
    s << source << ": array '" << name << "' is " << a.rows << " x " << a.columns << " " << to_string(a.type)
      << ", expected " << rows << " x " << columns << " " << to_string(type);
    throw std::runtime_error(s.str());
  }
  return a;
}

StateRecord EngineState::common_record() const {
  StateRecord r;
  r.set_text("engine", engine);
  r.set_text("precision", precision);
  r.set_integer("particle_count", static_cast<std::int64_t>(particle_count));
  r.set_integer("step", step);
  r.set_real("time_s", time_s);
  r.set_real("dt_s", dt_s);
  r.set_integer("settling", settling ? 1 : 0);
  const EnergyBudget& e = accumulated;
  r.set_real("plastic_dissipated_j", e.plastic_dissipated);
  r.set_real("viscous_dissipated_j", e.viscous_dissipated);
  r.set_real("artificial_stress_work_j", e.artificial_stress_work);
  r.set_real("damping_removed_j", e.damping_removed);
  r.set_real("drive_work_j", e.drive_work);
  r.set_vec3("wall_force_n", wall_force);
  r.set_vec3("wall_impulse_n_s", wall_impulse);
  r.set_vec3("gravity_impulse_n_s", gravity_impulse);
  r.set_real("viscous_opening_power_w", pair_work.viscous_opening_power_w);
  r.set_real("viscous_along_acceleration_w_s", pair_work.viscous_along_acceleration_w_s);
  r.set_real("artificial_stress_opening_power_w", pair_work.artificial_stress_opening_power_w);
  r.set_real("artificial_stress_along_acceleration_w_s", pair_work.artificial_stress_along_acceleration_w_s);
  r.set_real("soil_mass_kg", soil_mass_kg);
  const std::size_t nb = bodies.size();
  r.set_integer("body_count", static_cast<std::int64_t>(nb));
  std::vector<double> position(3 * nb), velocity(3 * nb), angular(3 * nb), orientation(4 * nb), force(3 * nb),
      torque(3 * nb), drive(nb);
  std::vector<std::int32_t> motion(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const BodyState& s = bodies[b];
    for (int c = 0; c < 3; ++c) {
      position[3 * b + c] = s.position[c];
      velocity[3 * b + c] = s.velocity[c];
      angular[3 * b + c] = s.angular_velocity[c];
      force[3 * b + c] = s.force[c];
      torque[3 * b + c] = s.torque[c];
    }
    orientation[4 * b] = s.orientation.w;
    orientation[4 * b + 1] = s.orientation.x;
    orientation[4 * b + 2] = s.orientation.y;
    orientation[4 * b + 3] = s.orientation.z;
    motion[b] = static_cast<std::int32_t>(s.motion);
    drive[b] = s.drive_work;
  }
  r.set_array("body_position_m", position.data(), nb, 3);
  r.set_array("body_velocity_m_s", velocity.data(), nb, 3);
  r.set_array("body_angular_velocity_rad_s", angular.data(), nb, 3);
  r.set_array("body_orientation_wxyz", orientation.data(), nb, 4);
  r.set_array("body_force_n", force.data(), nb, 3);
  r.set_array("body_torque_n_m", torque.data(), nb, 3);
  r.set_array("body_drive_work_j", drive.data(), nb, 1);
  r.set_array("body_motion", motion.data(), nb, 1);
  return r;
}

EngineState EngineState::from_records(const StateRecord& r, StateRecord data) {
  EngineState s;
  s.engine = r.text("engine");
  s.precision = r.text("precision");
  s.particle_count = static_cast<std::size_t>(r.integer("particle_count"));
  s.step = r.integer("step");
  s.time_s = r.real("time_s");
  s.dt_s = r.real("dt_s");
  s.settling = r.integer("settling") != 0;
  EnergyBudget& e = s.accumulated;
  e.plastic_dissipated = r.real("plastic_dissipated_j");
  e.viscous_dissipated = r.real("viscous_dissipated_j");
  e.artificial_stress_work = r.real("artificial_stress_work_j");
  e.damping_removed = r.real("damping_removed_j");
  e.drive_work = r.real("drive_work_j");
  s.wall_force = r.vec3("wall_force_n");
  s.wall_impulse = r.vec3("wall_impulse_n_s");
  s.gravity_impulse = r.vec3("gravity_impulse_n_s");
  s.pair_work.viscous_opening_power_w = r.real("viscous_opening_power_w");
  s.pair_work.viscous_along_acceleration_w_s = r.real("viscous_along_acceleration_w_s");
  s.pair_work.artificial_stress_opening_power_w = r.real("artificial_stress_opening_power_w");
  s.pair_work.artificial_stress_along_acceleration_w_s = r.real("artificial_stress_along_acceleration_w_s");
  s.soil_mass_kg = r.real("soil_mass_kg");
  const auto nb = static_cast<std::size_t>(r.integer("body_count"));
  const auto position = r.array<double>("body_position_m", nb, 3);
  const auto velocity = r.array<double>("body_velocity_m_s", nb, 3);
  const auto angular = r.array<double>("body_angular_velocity_rad_s", nb, 3);
  const auto orientation = r.array<double>("body_orientation_wxyz", nb, 4);
  const auto force = r.array<double>("body_force_n", nb, 3);
  const auto torque = r.array<double>("body_torque_n_m", nb, 3);
  const auto drive = r.array<double>("body_drive_work_j", nb, 1);
  const auto motion = r.array<std::int32_t>("body_motion", nb, 1);
  for (std::size_t b = 0; b < nb; ++b) {
    BodyState bs;
    for (int c = 0; c < 3; ++c) {
      bs.position[c] = position[3 * b + c];
      bs.velocity[c] = velocity[3 * b + c];
      bs.angular_velocity[c] = angular[3 * b + c];
      bs.force[c] = force[3 * b + c];
      bs.torque[c] = torque[3 * b + c];
    }
    bs.orientation = {orientation[4 * b], orientation[4 * b + 1], orientation[4 * b + 2], orientation[4 * b + 3]};
    if (motion[b] < 0 || motion[b] > static_cast<std::int32_t>(BodyMotion::prescribed))
      throw std::runtime_error(r.source + ": body_motion of body " + std::to_string(b) + " is " +
                               std::to_string(motion[b]) + ", not a motion");
    bs.motion = static_cast<BodyMotion>(motion[b]);
    bs.drive_work = drive[b];
    s.bodies.push_back(bs);
  }
  s.data = std::move(data);
  return s;
}

void require_compatible(const EngineState& state, const std::string& name, const std::string& precision,
                        std::size_t particles, std::size_t bodies) {
  std::ostringstream s;
  if (state.engine != name || state.precision != precision)
    s << "it was saved by the " << state.engine << " engine (" << state.precision << "), this is the " << name
      << " engine (" << precision << ")";
  else if (state.particle_count != particles)
    s << "it holds " << state.particle_count << " particles, this engine " << particles;
  else if (state.bodies.size() != bodies)
    s << "it holds " << state.bodies.size() << " bodies, this engine " << bodies;
  else
    return;
  throw std::runtime_error("cannot restore the engine state from " + state.data.source + ": " + s.str());
}

}  // namespace sph
