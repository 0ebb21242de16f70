// The early stop of a run (stop_criteria.hpp).
#include "sph/run/stop_criteria.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sph {

namespace {

std::string g6(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

/// A bound of the body's extent from its centre of mass: the farthest pad axis from the pads'
/// centroid (the centre of mass in x, y), plus the pad's radius, plus its height.
double extent_bound(const BodyParams& b) {
  double cx = 0, cy = 0;
  for (const auto& o : b.pad_offsets_m) cx += o[0], cy += o[1];
  const double n = static_cast<double>(std::max<std::size_t>(b.pad_offsets_m.size(), 1));
  cx /= n, cy /= n;
  double far = 0;
  for (const auto& o : b.pad_offsets_m) far = std::max(far, std::hypot(o[0] - cx, o[1] - cy));
  return far + 0.5 * b.diameter_m + b.height_m;
}

double norm(const Vec3<double>& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

constexpr int kColumns = 7;  // descended, peak F_z, lowest z, resting, rest since, flying, flight since

}  // namespace

StopCriteria::StopCriteria(const Scene& scene) : p_(scene.run.stop_when), g_(scene.numerics.gravity_m_s2) {
  end_time_s_ = scene.run.end_time_s;
  for (const BodyParams& b : scene.bodies) {
    names_.push_back(b.name);
    weight_.push_back(b.mass_kg * g_);
    extent_.push_back(b.motion == BodyMotion::free ? extent_bound(b) : 0.0);
    const bool counts = b.motion == BodyMotion::vertical || b.motion == BodyMotion::free;
    counted_.push_back(counts);
    if (counts) any_counted_ = true;
  }
  active_ = p_.enabled() && any_counted_ && g_ > 0;
}

StopCriteria::State StopCriteria::initial_state() const {
  State s;
  s.bodies.resize(names_.size());
  return s;
}

double StopCriteria::speed(std::size_t b, const BodyDiagnostics& d) const {
  return norm(d.velocity) + norm(d.angular_velocity) * extent_[b];
}

bool StopCriteria::rest_condition(std::size_t b, const BodyDiagnostics& d) const {
  const double w = weight_.at(b);
  return speed(b, d) < p_.rest_speed_m_s && std::fabs(d.force.z - w) < p_.rest_force_ratio * w;
}

bool StopCriteria::flight_condition(std::size_t b, const BodyDiagnostics& d, const BodyState& s) const {
  const double w = weight_.at(b);
  const bool rebounded = s.descended && s.peak_force_z_n > w;
  return rebounded && d.velocity.z > 0 && norm(d.force) < p_.flight_force_ratio * w;
}

std::string StopCriteria::body_detail(std::size_t b, const BodyState& s, const BodyDiagnostics& d,
                                      bool at_rest) const {
  const double w = weight_[b];
  if (at_rest)
    return names_[b] + " at rest since impact time " + g6(s.rest_since_s) + " s, for run.stop_when.rest_window_s = " +
           g6(p_.rest_window_s) + " s (at the stop: speed " + g6(speed(b, d)) + " m/s, F_z = " + g6(d.force.z / w) +
           " W, W = " + g6(w) + " N)";
  return names_[b] + " in free flight after its rebound since impact time " + g6(s.flight_since_s) +
         " s, for run.stop_when.flight_window_s = " + g6(p_.flight_window_s) + " s (at the stop: v_z = " +
         g6(d.velocity.z) + " m/s, |F| = " + g6(norm(d.force) / w) + " W, W = " + g6(w) + " N)";
}

bool StopCriteria::update(State& s, const std::vector<BodyDiagnostics>& bodies, double impact_time_s,
                          std::int64_t step) const {
  if (!active_ || s.fired) return false;
  if (bodies.size() != names_.size() || s.bodies.size() != names_.size())
    throw std::logic_error("StopCriteria::update: " + std::to_string(bodies.size()) + " bodies' diagnostics and " +
                           std::to_string(s.bodies.size()) + " states for a scene of " +
                           std::to_string(names_.size()) + " bodies");
  bool all_done = true, any_rest = false, any_flight = false;
  std::vector<int> done(names_.size(), 0);  // 1 at rest, 2 in free flight
  for (std::size_t b = 0; b < names_.size(); ++b) {
    if (!counted_[b]) continue;
    BodyState& x = s.bodies[b];
    const BodyDiagnostics& d = bodies[b];
    // A new maximum (peak axial force, lowest point) restarts both windows.
    bool new_maximum = false;
    if (d.force.z > x.peak_force_z_n) {
      x.peak_force_z_n = d.force.z;
      new_maximum = true;
    }
    if (d.lowest_point_z < x.lowest_z_m) {
      x.lowest_z_m = d.lowest_point_z;
      new_maximum = true;
    }
    if (d.velocity.z < 0) x.descended = true;
    if (new_maximum) x.resting = x.flying = false;
    const bool rest = p_.at_rest && rest_condition(b, d);
    const bool flight = p_.free_flight && flight_condition(b, d, x);
    if (!rest) {
      x.resting = false;
    } else if (!x.resting) {
      x.resting = true;
      x.rest_since_s = impact_time_s;
    }
    if (!flight) {
      x.flying = false;
    } else if (!x.flying) {
      x.flying = true;
      x.flight_since_s = impact_time_s;
    }
    if (x.resting && impact_time_s - x.rest_since_s >= p_.rest_window_s) {
      done[b] = 1;
      any_rest = true;
    } else if (x.flying && impact_time_s - x.flight_since_s >= p_.flight_window_s) {
      done[b] = 2;
      any_flight = true;
    } else {
      all_done = false;
    }
  }
  if (!all_done) return false;
  s.fired = true;
  s.fired_step = step;
  s.fired_time_s = impact_time_s;
  s.reason = any_rest && any_flight ? "at_rest_and_free_flight" : any_rest ? "at_rest" : "free_flight";
  std::string d;
  for (std::size_t b = 0; b < names_.size(); ++b) {
    if (!counted_[b]) continue;
    if (!d.empty()) d += "; ";
    d += body_detail(b, s.bodies[b], bodies[b], done[b] == 1);
  }
  std::string left_out;
  for (std::size_t b = 0; b < names_.size(); ++b)
    if (!counted_[b]) left_out += (left_out.empty() ? "" : ", ") + names_[b];
  d += "; stopped at impact time " +
       g6(impact_time_s) + " s (step " + std::to_string(step) + "), before run.end_time_s = " + g6(end_time_s_) + " s";
  if (!left_out.empty()) d += " (not counted, their motion imposed: " + left_out + ")";
  s.detail = d;
  return true;
}

void StopCriteria::save(const State& s, StateRecord& r) {
  std::vector<double> x(kColumns * s.bodies.size());
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    const BodyState& e = s.bodies[b];
    const double v[kColumns] = {e.descended ? 1.0 : 0.0, e.peak_force_z_n, e.lowest_z_m, e.resting ? 1.0 : 0.0,
                                e.rest_since_s, e.flying ? 1.0 : 0.0, e.flight_since_s};
    std::copy(v, v + kColumns, x.begin() + static_cast<std::ptrdiff_t>(kColumns * b));
  }
  r.set_array("stop_criteria", x.data(), s.bodies.size(), kColumns);
  r.set_text("stop_criteria_columns",
             "descended, peak_force_z_n, lowest_z_m, resting, rest_since_s, flying, flight_since_s");
  r.set_integer("stop_fired", s.fired ? 1 : 0);
  r.set_integer("stop_fired_step", s.fired_step);
  r.set_real("stop_fired_time_s", s.fired_time_s);
  r.set_text("stop_reason", s.reason);
  r.set_text("stop_detail", s.detail);
}

StopCriteria::State StopCriteria::restore(const StateRecord& r, std::size_t bodies) {
  State s;
  const std::vector<double> x = r.array<double>("stop_criteria", bodies, kColumns);
  s.bodies.resize(bodies);
  for (std::size_t b = 0; b < bodies; ++b) {
    const double* v = x.data() + kColumns * b;
    s.bodies[b] = {v[0] != 0, v[1], v[2], v[3] != 0, v[4], v[5] != 0, v[6]};
  }
  s.fired = r.integer("stop_fired") != 0;
  s.fired_step = r.integer("stop_fired_step");
  s.fired_time_s = r.real("stop_fired_time_s");
  s.reason = r.text("stop_reason");
  s.detail = r.text("stop_detail");
  return s;
}

}  // namespace sph
