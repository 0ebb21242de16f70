#pragma once
// The complete state of an engine between two steps: what Engine::save_state() hands out and
// Engine::restore_state() takes back, so that a run continued from it is the run that was never
// stopped (checkpoints: sph/io/checkpoint_writer.hpp; restart: sph run --restart).
//
//   common part (typed, the same for every engine): step, time, last dt, settling on/off, the
//     bodies' dynamic state (HostRigidBody: pose, velocities, motion, last force and torque, drive
//     work), the accumulated energy terms, the wall force and the accumulated impulses;
//   engine part (`data`, named values and arrays): whatever else the engine carries from one step
//     to the next, in its own storage order and number type (the CPU engine's double arrays and
//     positions at the last neighbour-list build; the GPU engine's packed float 4-vectors with the
//     low position words, sort keys and cell grid). Each engine's save_state() says what it stores
//     and why the rest is not needed.
//
// StateRecord is also what a checkpoint file holds, group by group: reals, integers and texts
// become HDF5 attributes, arrays become datasets of their own number type.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "sph/physics/rigid_body.hpp"
#include "sph/run/engine.hpp"

namespace sph {

/// Number types of StateArray (and of the checkpoint datasets).
enum class StateType : std::uint8_t { f64, f32, i64, i32, u32, u8 };

const char* to_string(StateType t);
std::size_t size_of(StateType t);

template <class T>
constexpr StateType state_type_of() {
  if constexpr (std::is_same_v<T, double>) return StateType::f64;
  else if constexpr (std::is_same_v<T, float>) return StateType::f32;
  else if constexpr (std::is_same_v<T, std::int64_t>) return StateType::i64;
  else if constexpr (std::is_same_v<T, std::int32_t>) return StateType::i32;
  else if constexpr (std::is_same_v<T, std::uint32_t>) return StateType::u32;
  else {
    static_assert(std::is_same_v<T, std::uint8_t>, "StateArray holds f64, f32, i64, i32, u32 or u8");
    return StateType::u8;
  }
}

/// A rows x columns array (row-major) of one number type, kept as raw bytes.
struct StateArray {
  StateType type = StateType::f64;
  std::size_t rows = 0, columns = 1;
  std::vector<unsigned char> bytes;
};

/// Named values and arrays. The getters throw std::runtime_error naming `source` (e.g. the
/// checkpoint file) and the entry when it is missing or has another type or shape.
class StateRecord {
 public:
  std::string source = "engine state";
  std::map<std::string, double> reals;
  std::map<std::string, std::int64_t> integers;
  std::map<std::string, std::string> texts;
  std::map<std::string, StateArray> arrays;

  void set_real(const std::string& name, double v) { reals[name] = v; }
  void set_integer(const std::string& name, std::int64_t v) { integers[name] = v; }
  void set_text(const std::string& name, std::string v) { texts[name] = std::move(v); }
  void set_vec3(const std::string& name, const Vec3<double>& v);

  double real(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  Vec3<double> vec3(const std::string& name) const;

  template <class T>
  void set_array(const std::string& name, const T* data, std::size_t rows, std::size_t columns = 1) {
    StateArray& a = arrays[name];
    a.type = state_type_of<T>();
    a.rows = rows;
    a.columns = columns;
    a.bytes.resize(rows * columns * sizeof(T));
    if (!a.bytes.empty() && data != nullptr) std::memcpy(a.bytes.data(), data, a.bytes.size());
  }
  template <class T>
  void set_array(const std::string& name, const std::vector<T>& v) {
    set_array(name, v.data(), v.size());
  }

  /// Copies array `name` into out[rows * columns], after checking its type and shape.
  template <class T>
  void get_array(const std::string& name, T* out, std::size_t rows, std::size_t columns = 1) const {
    const StateArray& a = checked_array(name, state_type_of<T>(), rows, columns);
    if (!a.bytes.empty()) std::memcpy(out, a.bytes.data(), a.bytes.size());
  }
  template <class T>
  std::vector<T> array(const std::string& name, std::size_t rows, std::size_t columns = 1) const {
    std::vector<T> v(rows * columns);
    get_array(name, v.data(), rows, columns);
    return v;
  }
  /// Rows of array `name` (throws if it is missing).
  std::size_t rows_of(const std::string& name) const;

 private:
  const StateArray& checked_array(const std::string& name, StateType type, std::size_t rows,
                                  std::size_t columns) const;
  [[noreturn]] void missing(const std::string& what, const std::string& name) const;
};

/// The dynamic part of a HostRigidBody (host_rigid_body.hpp: body_state / restore_body_state);
/// mass, inertia and geometry come from the scene.
struct BodyState {
  Vec3<double> position, velocity, angular_velocity;
  Quaternion<double> orientation;
  BodyMotion motion = BodyMotion::vertical;
  Vec3<double> force, torque;
  double drive_work = 0;
};

/// What the energy accounting of the pair terms carries from one step to the next
/// (pair_term_work.hpp): per term, the power at the start of the next opening kick and Q.
struct PairWorkState {
  double viscous_opening_power_w = 0, viscous_along_acceleration_w_s = 0;
  double artificial_stress_opening_power_w = 0, artificial_stress_along_acceleration_w_s = 0;
};

struct EngineState {
  std::string engine;        ///< Engine::name() of the engine that saved it
  std::string precision;     ///< Engine::precision()
  std::size_t particle_count = 0;
  std::int64_t step = 0;
  double time_s = 0;         ///< run time (settling included)
  double dt_s = 0;           ///< last step size
  bool settling = false;
  std::vector<BodyState> bodies;
  EnergyBudget accumulated;  ///< the accumulated (dissipation and work) terms; stored energies are 0
  Vec3<double> wall_force, wall_impulse, gravity_impulse;
  PairWorkState pair_work;
  double soil_mass_kg = 0;   ///< over the whole run
  StateRecord data;          ///< the engine's own part (see the engine's save_state)

  /// The common part as a record (group "engine" of a checkpoint) and back; the engine part
  /// travels separately (group "engine_data").
  StateRecord common_record() const;
  static EngineState from_records(const StateRecord& common, StateRecord data);
};

/// Throws std::runtime_error unless `state` was saved by engine `name` at `precision` with
/// `particles` particles and `bodies` bodies: the message names what differs.
void require_compatible(const EngineState& state, const std::string& name, const std::string& precision,
                        std::size_t particles, std::size_t bodies);

}  // namespace sph
