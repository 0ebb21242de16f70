#pragma once
// The early stop of a run (scene run.stop_when, data/scenes/README.md; docs/OUTPUTS.md, stop
// reasons): besides run.end_time_s, a run stops once every counted body is done, each either
// at rest in the soil or in free flight after a rebound, its condition held without a break for
// run.stop_when.rest_window_s or flight_window_s. The run driver updates it once per impact step from
// Engine::body_diagnostics() (never during settling) and saves its state with its trackers in
// every checkpoint, so that a continued run stops at the same step.
//
// Per body, at each step (W = mass_kg * gravity_m_s2, the whole body's weight also with
// symmetry planes; F the force of soil and walls on the body, BodyDiagnostics::force, V its
// velocity):
//   at rest      speed < rest_speed_m_s and |F_z - W| < rest_force_ratio W: the soil carries the
//                body still; speed = |V| (+ |omega| R for motion free, R a bound of the body's
//                extent from its centre of mass: the farthest pad axis + diameter_m/2 + height_m);
//   free flight  V_z > 0 and |F| < flight_force_ratio W, after a rebound: the body has moved
//                down (V_z < 0) and the soil has pushed it up harder than its weight (F_z > W) at
//                some step since the release.
// A new largest F_z or a new lowest point of the body (the quantities summary.json reports as
// the peak axial force and the maximum depth) restarts both of its windows: a run stops only
// after a whole window without a new maximum, and the stop itself never shortens a maximum
// already reached. Counted bodies: motion vertical or free. A fixed or prescribed body's motion
// is imposed, so it is never "at rest" or "in flight" and is left out; a scene without a counted
// body never stops early.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sph/run/engine.hpp"
#include "sph/run/engine_state.hpp"
#include "sph/scene/scene.hpp"

namespace sph {

class StopCriteria {
 public:
  /// What each body carries from one step to the next.
  struct BodyState {
    bool descended = false;  ///< V_z < 0 at some step since the release
    double peak_force_z_n = -std::numeric_limits<double>::infinity();  ///< largest F_z since the release
    double lowest_z_m = std::numeric_limits<double>::infinity();       ///< lowest point's lowest z since the release
    bool resting = false;    ///< the at-rest condition held at the last step ...
    double rest_since_s = 0; ///< ... and since this impact time without a break
    bool flying = false;     ///< the same for free flight
    double flight_since_s = 0;
  };
  /// The whole state (saved with the driver's trackers in every checkpoint).
  struct State {
    std::vector<BodyState> bodies;
    bool fired = false;       ///< the run stops after this step
    std::int64_t fired_step = 0;
    double fired_time_s = 0;  ///< impact time of that step
    std::string reason;       ///< at_rest, free_flight or at_rest_and_free_flight
    std::string detail;       ///< which bodies, since when, at which step
  };

  /// From the scene: run.stop_when, each body's mass, motion and extent, the gravity.
  explicit StopCriteria(const Scene& scene);

  /// Whether the run can stop early at all: at_rest or free_flight on, and a counted body.
  bool active() const { return active_; }
  /// Whether body `b` counts (motion vertical or free).
  bool counted(std::size_t b) const { return counted_.at(b); }
  /// A fresh state for this scene's bodies.
  State initial_state() const;

  /// After an impact step: the bodies' diagnostics at impact time `impact_time_s` after step
  /// `step`. Updates `s`; returns true when the run stops after this step (then s.fired, with its
  /// reason and detail). Does nothing once fired, or when not active.
  bool update(State& s, const std::vector<BodyDiagnostics>& bodies, double impact_time_s, std::int64_t step) const;

  /// The two conditions alone at one step (no window, no history), for tests and the detail.
  bool rest_condition(std::size_t b, const BodyDiagnostics& d) const;
  bool flight_condition(std::size_t b, const BodyDiagnostics& d, const BodyState& s) const;

  /// The state as entries of the driver's checkpoint record (an array "stop_criteria", one row
  /// per body, and "stop_fired", "stop_fired_step", "stop_fired_time_s", "stop_reason",
  /// "stop_detail") and back; restore throws std::runtime_error naming what is missing or of
  /// another shape (StateRecord's getters).
  static void save(const State& s, StateRecord& r);
  static State restore(const StateRecord& r, std::size_t bodies);

 private:
  StopWhenParams p_;
  double g_ = 0;
  double end_time_s_ = 0;
  std::vector<std::string> names_;
  std::vector<double> weight_;      ///< W per body (N)
  std::vector<double> extent_;      ///< R per body (m); 0 for bodies that do not rotate
  std::vector<bool> counted_;
  bool any_counted_ = false;
  bool active_ = false;
  double speed(std::size_t b, const BodyDiagnostics& d) const;
  std::string body_detail(std::size_t b, const BodyState& s, const BodyDiagnostics& d, bool at_rest) const;
};

}  // namespace sph
