// Range and cross-field rules of a Scene (data/scenes/README.md lists them with their
// sources), the SceneError report, and the message helpers shared with the loader.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>

#include "scene_rules.hpp"
#include "sph/particles/generate.hpp"

namespace sph {

namespace {
std::string report(const std::string& file, const std::vector<SceneIssue>& issues) {
  std::string out;
  for (const SceneIssue& i : issues) {
    if (!out.empty()) out += '\n';
    out += file + ": ";
    if (!i.key.empty()) out += i.key + ": ";
    out += i.message;
  }
  return out;
}
}  // namespace

SceneError::SceneError(std::string file, std::vector<SceneIssue> issues)
    : std::runtime_error(report(file, issues)), file_(std::move(file)), issues_(std::move(issues)) {}

namespace scene_rules {

bool in_bound(double v, const Bound& b) {
  const bool lo_ok = b.lo_open ? v > b.lo : v >= b.lo;
  const bool hi_ok = b.hi_open ? v < b.hi : v <= b.hi;
  return lo_ok && hi_ok;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  // to_chars writes "1e+06" / "2.5e-07"; drop the '+' and the exponent's leading zeros.
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
  std::string sign;
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
    if (exponent[0] == '-') sign = "-";
    exponent.erase(0, 1);
  }
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return mantissa + "e" + sign + exponent;
}

std::string format_at_least(double v) {
  if (!(v > 0) || !std::isfinite(v)) return format_approx(v);
  const double scale = std::pow(10.0, std::floor(std::log10(v)) - 2.0);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", std::ceil(v / scale) * scale);
  return buf;
}

std::string format_approx(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string bound_text(const std::string& name, const Bound& b) {
  return format_number(b.lo) + (b.lo_open ? " < " : " <= ") + name + (b.hi_open ? " < " : " <= ") +
         format_number(b.hi);
}

std::string range_message(const std::string& name, double v, const Bound& b, const std::string& extra) {
  return "value " + format_number(v) + " is out of range; allowed: " + bound_text(name, b) + extra;
}

std::string parent_key(const std::string& key) {
  const auto pos = key.find_last_of(".[");
  return pos == std::string::npos ? std::string() : key.substr(0, pos);
}

std::string leaf_name(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  std::size_t best = 3;
  std::string best_word;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best) {
      best = d;
      best_word = c;
    }
  }
  return best_word.empty() ? "" : "; did you mean '" + best_word + "'?";
}

bool valid_name(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char ch) {
    return (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '.' ||
           ch == '_' || ch == '-';
  });
}

std::string scene_file(const Scene& scene) { return scene.source_path.empty() ? "<built-in>" : scene.source_path; }

namespace {

/// Collects issues and remembers which keys failed, so that rules built on a failed key
/// stay silent instead of repeating the problem.
class Checker {
 public:
  explicit Checker(const std::set<std::string>& skip) : bad_(skip) {}

  /// False if `key` or any key enclosing it ("bodies[0]" for "bodies[0].mass_kg") failed.
  bool ok(std::string key) const {
    for (; !key.empty(); key = parent_key(key))
      if (bad_.count(key)) return false;
    return true;
  }
  void fail(const std::string& key, std::string message) {
    issues_.push_back({key, std::move(message)});
    bad_.insert(key);
  }
  /// Marks `key` failed without a message of its own (one of its items has one).
  void fail_quietly(const std::string& key) { bad_.insert(key); }
  /// Finite and inside `b`; `extra` is appended to the allowed range in the message.
  void range(const std::string& key, double v, const Bound& b, const std::string& extra = "") {
    if (!ok(key)) return;
    if (!std::isfinite(v)) return fail(key, "must be a finite number; got " + format_number(v));
    if (!in_bound(v, b)) fail(key, range_message(leaf_name(key), v, b, extra));
  }
  template <std::size_t N>
  void range(const std::string& key, const std::array<double, N>& v, const Bound& b) {
    if (!ok(key)) return;
    for (std::size_t i = 0; i < N; ++i) range(key + "[" + std::to_string(i) + "]", v[i], b);
    // Marked only now: a failed list would hide its later items from ok().
    for (std::size_t i = 0; i < N; ++i)
      if (!ok(key + "[" + std::to_string(i) + "]")) bad_.insert(key);
  }
  template <std::size_t N>
  void finite(const std::string& key, const std::array<double, N>& v) {
    for (std::size_t i = 0; i < N && ok(key); ++i) {
      const std::string k = key + "[" + std::to_string(i) + "]";
      if (!ok(k)) {
        bad_.insert(key);
      } else if (!std::isfinite(v[i])) {
        fail(k, "must be a finite number; got " + format_number(v[i]));
        bad_.insert(key);
      }
    }
  }
  std::vector<SceneIssue> take() { return std::move(issues_); }

 private:
  std::set<std::string> bad_;
  std::vector<SceneIssue> issues_;
};

/// The layer count that "auto" resolves to (Scene::resolved_wall_layers with wall_layers = 0).
int support_layers(const Scene& s) {
  Scene probe;
  probe.numerics = s.numerics;
  probe.domain.wall_layers = 0;
  return probe.resolved_wall_layers();
}

/// Explicit layer counts must fill the kernel support, n * dp >= 2h (SPEC.md section 1,
/// "Walls"); the least such n is what auto (0) resolves to.
void check_layers(Checker& c, const std::string& key, int layers, const Scene& s) {
  if (layers == 0) return;
  c.range(key, layers, kLayers, ", or auto");
  if (!c.ok(key) || !c.ok("numerics.particle_spacing_m") || !c.ok("numerics.smoothing_length_ratio")) return;
  const int needed = support_layers(s);
  if (layers < needed) {
    const std::string name = leaf_name(key);
    c.fail(key, "value " + std::to_string(layers) + " does not fill the kernel support (" + name +
                    " * particle_spacing_m = " + format_approx(layers * s.numerics.particle_spacing_m) +
                    " < 2h = " + format_approx(2.0 * s.smoothing_length_m()) + "); allowed: " +
                    std::to_string(needed) + " <= " + name + " <= " + format_number(kLayers.hi) + ", or auto");
  }
}

// run.stop_when (data/scenes/README.md; sph/run/stop_criteria.hpp). The force thresholds are
// fractions of the weight, below 1: a free-flying body's net force points down (|F| < W), a
// resting one is carried by the soil (0 < F_z < 2 W).
constexpr Bound kStopWindow = left_open(0, 100);
constexpr Bound kRestSpeed = left_open(0, 1000);
constexpr Bound kStopForceRatio = left_open(0, 1);

void check_stop_when(Checker& c, const Scene& s) {
  const StopWhenParams& w = s.run.stop_when;
  c.range("run.stop_when.rest_window_s", w.rest_window_s, kStopWindow);
  c.range("run.stop_when.rest_speed_m_s", w.rest_speed_m_s, kRestSpeed);
  c.range("run.stop_when.rest_force_ratio", w.rest_force_ratio, kStopForceRatio);
  c.range("run.stop_when.flight_window_s", w.flight_window_s, kStopWindow);
  c.range("run.stop_when.flight_force_ratio", w.flight_force_ratio, kStopForceRatio);
  if (w.enabled() && c.ok("run.stop_when") && c.ok("numerics.gravity_m_s2") && !(s.numerics.gravity_m_s2 > 0))
    c.fail("run.stop_when", std::string("at_rest and free_flight compare each body's force with its weight "
                                        "(mass_kg * gravity_m_s2), so they need numerics.gravity_m_s2 > 0; got ") +
                                format_number(s.numerics.gravity_m_s2) + " (set at_rest and free_flight false)");
}

void check_fields(Checker& c, const Scene& s) {
  if (c.ok("name") && !valid_name(s.name))
    c.fail("name", "'" + s.name + "' is not a valid name; allowed: one or more of A-Z a-z 0-9 . _ -");
  if (c.ok("name") && s.name.size() > kMaxNameLength)
    c.fail("name", "a name of " + std::to_string(s.name.size()) + " characters; allowed: 1 to " +
                       std::to_string(kMaxNameLength) +
                       " characters (the default output folder runs/<name>-<date>-<time> must fit a file name)");

  const MaterialParams& m = s.material;
  c.range("material.density_kg_m3", m.density_kg_m3, kDensity);
  c.range("material.youngs_modulus_pa", m.youngs_modulus_pa, kYoungs);
  c.range("material.poisson_ratio", m.poisson_ratio, kPoisson);
  c.range("material.friction_angle_deg", m.friction_angle_deg, kFriction);
  c.range("material.cohesion_pa", m.cohesion_pa, kCohesion);
  // Dilatancy psi <= phi (SPEC.md section 1: non-associated flow, default psi = 0).
  const std::string psi_key = "material.dilatancy_angle_deg";
  if (c.ok("material.friction_angle_deg") && c.ok(psi_key)) {
    c.range(psi_key, m.dilatancy_angle_deg, closed(0, m.friction_angle_deg), " (friction_angle_deg)");
  } else {
    c.range(psi_key, m.dilatancy_angle_deg, kDilatancy);
  }

  const NumericsParams& n = s.numerics;
  c.range("numerics.particle_spacing_m", n.particle_spacing_m, kSpacing);
  c.range("numerics.smoothing_length_ratio", n.smoothing_length_ratio, kSmoothingRatio);
  c.range("numerics.cfl_number", n.cfl_number, kCfl);
  c.range("numerics.force_time_step_factor", n.force_time_step_factor, kForceFactor);
  c.range("numerics.artificial_viscosity.alpha", n.viscosity_alpha, kViscosity);
  c.range("numerics.artificial_viscosity.beta", n.viscosity_beta, kViscosity);
  c.range("numerics.artificial_stress.epsilon", n.artificial_stress_epsilon, kStressEpsilon);
  c.range("numerics.artificial_stress.exponent", n.artificial_stress_exponent, kStressExponent);
  c.range("numerics.gravity_m_s2", n.gravity_m_s2, kGravity);
  c.range("numerics.boundary_repulsion.strength_m2_s2", n.boundary_repulsion_strength_m2_s2, kRepulsionStrength);
  // r0 inside the kernel support 2h: the pair loops see no farther.
  c.range("numerics.boundary_repulsion.range_dp", n.boundary_repulsion_range_dp,
          left_open(0, 2.0 * n.smoothing_length_ratio), " (2 x smoothing_length_ratio)");

  const InitialStateParams& is = s.initial_state;
  if (is.k0_rule == K0Rule::value) c.range("initial_state.k0", is.k0_value, kK0, ", or jaky, or elastic");
  c.range("initial_state.settling.duration_s", is.settling_duration_s, kSettlingDuration);
  if (is.stress == InitialStress::zero && c.ok("initial_state.settling.duration_s") && is.settling_duration_s <= 0.0 &&
      c.ok("initial_state.stress"))
    c.fail("initial_state.settling.duration_s",
           "value " + format_number(is.settling_duration_s) +
               ": initial_state.stress: zero starts the bed without stress, to settle under gravity before the "
               "impact; allowed: duration_s > 0 (e.g. 0.1), or stress: geostatic");
  c.range("initial_state.settling.damping_per_s", is.settling_damping_per_s, kSettlingDamping);

  c.range("domain.bed_size_m", s.domain.bed_size_m, kBedSize);

  const RunParams& r = s.run;
  c.range("run.end_time_s", r.end_time_s, kEndTime);
  c.range("run.timeseries_every_steps", r.timeseries_every_steps, kTimeseriesEvery);
  c.range("run.snapshot_every_steps", r.snapshot_every_steps, kSnapshotEvery);
  c.range("run.max_steps", r.max_steps, kMaxSteps);
  c.range("run.progress_every_seconds", r.progress_every_seconds, kProgressEvery);
  c.range("run.checkpoint_every_steps", r.checkpoint_every_steps, kCheckpointEverySteps);
  c.range("run.checkpoint_every_wall_seconds", r.checkpoint_every_wall_seconds, kCheckpointEveryWall);
  c.range("run.checkpoints_kept", r.checkpoints_kept, kCheckpointsKept);
  c.range("run.runaway_speed_m_s", r.runaway_speed_m_s, kRunawaySpeed, " (0: automatic)");
  check_stop_when(c, s);
}

std::string body_key(std::size_t i, const std::string& leaf) { return "bodies[" + std::to_string(i) + "]." + leaf; }

void check_body_fields(Checker& c, const Scene& s, std::size_t i) {
  const BodyParams& b = s.bodies[i];
  auto k = [i](const char* leaf) { return body_key(i, leaf); };
  if (c.ok(k("name")) && !valid_name(b.name))
    c.fail(k("name"), "'" + b.name + "' is not a valid name; allowed: one or more of A-Z a-z 0-9 . _ -");
  for (std::size_t j = 0; j < i && c.ok(k("name")); ++j)
    if (s.bodies[j].name == b.name)
      c.fail(k("name"), "duplicate body name '" + b.name + "' (also bodies[" + std::to_string(j) +
                            "]); body names must be unique");
  c.range(k("diameter_m"), b.diameter_m, kBodyLength);
  c.range(k("height_m"), b.height_m, kBodyLength);
  c.range(k("mass_kg"), b.mass_kg, kMass);
  c.range(k("initial_gap_m"), b.initial_gap_m, kGap);
  c.finite(k("position_xy_m"), b.position_xy_m);  // its range is the bed (cross rule below)
  c.range(k("velocity_m_s"), b.velocity_m_s, kVelocity);
  c.range(k("angular_velocity_rad_s"), b.angular_velocity_rad_s, kAngularVelocity);
  if (c.ok(k("pad_offsets_m"))) {
    if (b.pad_offsets_m.empty() || b.pad_offsets_m.size() > kMaxPads)
      c.fail(k("pad_offsets_m"), std::to_string(b.pad_offsets_m.size()) + " pads; allowed: 1 to " +
                                     std::to_string(kMaxPads));
    for (std::size_t p = 0; p < b.pad_offsets_m.size() && p < kMaxPads; ++p) {
      const std::string key = k("pad_offsets_m") + "[" + std::to_string(p) + "]";
      c.range(key, b.pad_offsets_m[p], kPadOffset);
      if (!c.ok(key)) c.fail_quietly(k("pad_offsets_m"));
    }
  }
  // The nose of a hemisphere_nosed body is a hemisphere of radius diameter/2 (SPEC.md section 2).
  if (b.shape == BodyShape::hemisphere_nosed && c.ok(k("height_m")) && c.ok(k("diameter_m")) &&
      c.ok(k("shape")) && b.height_m < 0.5 * b.diameter_m)
    c.fail(k("height_m"), "value " + format_number(b.height_m) +
                              " is shorter than the hemispherical nose; allowed: diameter_m/2 = " +
                              format_approx(0.5 * b.diameter_m) + " <= height_m <= " + format_number(kBodyLength.hi));
  // What each motion leaves of the initial velocities (rigid_body.hpp kick() and drift()): a
  // component it would drop without a word must be zero.
  struct MotionRule {
    BodyMotion motion;
    std::array<bool, 3> velocity_kept;  ///< of velocity_m_s; the angular velocity is kept by free only
    const char* velocity_message;
    const char* spin_message;
  };
  static const MotionRule rules[] = {
      {BodyMotion::vertical, {false, false, true},
       "motion: vertical moves along z only; allowed: velocity_m_s = [0, 0, vz] (use motion: free for a horizontal "
       "velocity)",
       "motion: vertical does not rotate; allowed: angular_velocity_rad_s = [0, 0, 0] (use motion: free to spin the "
       "body)"},
      {BodyMotion::fixed, {false, false, false},
       "motion: fixed does not move; allowed: velocity_m_s = [0, 0, 0] (use motion: vertical, free or prescribed for "
       "a moving body)",
       "motion: fixed does not rotate; allowed: angular_velocity_rad_s = [0, 0, 0] (use motion: free to spin the "
       "body)"},
      // A prescribed body moves at velocity_m_s throughout; its drive's work is counted for
      // translation only (host_rigid_body.hpp kick), so it may not spin.
      {BodyMotion::prescribed, {true, true, true}, "",
       "motion: prescribed translates at velocity_m_s only; allowed: angular_velocity_rad_s = [0, 0, 0]"},
  };
  for (const MotionRule& rule : rules) {
    if (b.motion != rule.motion || !c.ok(k("motion"))) continue;
    bool dropped = false;
    for (int axis = 0; axis < 3; ++axis) dropped = dropped || (!rule.velocity_kept[axis] && b.velocity_m_s[axis] != 0.0);
    if (dropped && c.ok(k("velocity_m_s"))) c.fail(k("velocity_m_s"), rule.velocity_message);
    const auto& w = b.angular_velocity_rad_s;
    if ((w[0] != 0.0 || w[1] != 0.0 || w[2] != 0.0) && c.ok(k("angular_velocity_rad_s")))
      c.fail(k("angular_velocity_rad_s"), rule.spin_message);
  }
}

/// domain.symmetry (sph/physics/symmetry.hpp): the planes through the bed centre fall between
/// lattice planes, and every body is symmetric about them and stays so: its axis on them, moving
/// along z only, not rotating, its pads a layout the planes map onto itself.
void check_symmetry(Checker& c, const Scene& s) {
  if (s.domain.symmetry == DomainSymmetry::none || !c.ok("domain.symmetry")) return;
  const MirrorPlanes<double> planes = mirror_planes(s);
  const std::string name = to_string(s.domain.symmetry);
  const double dp = s.numerics.particle_spacing_m;
  const std::array<double, 3>& bed = s.domain.bed_size_m;
  const std::array<bool, 2> on{planes.x, planes.y};
  for (std::size_t a = 0; a < 2; ++a) {
    const std::string key = "domain.bed_size_m[" + std::to_string(a) + "]";
    if (!on[a] || !c.ok(key) || !c.ok("numerics.particle_spacing_m")) continue;
    const double cells = std::floor(bed[a] / dp + 0.5);
    if (std::fmod(cells, 2.0) != 0.0)
      c.fail(key, "value " + format_number(bed[a]) + " is " + format_number(cells) + " particle spacings, an odd number: "
                  "with domain.symmetry " + name + " the mirror plane through the bed centre must fall between "
                  "particles; allowed: an even number of particle_spacing_m, e.g. " +
                  format_approx((cells - 1) * dp) + " or " + format_approx((cells + 1) * dp));
  }
  const char* axis_names[2] = {"x", "y"};
  const double centre[2] = {planes.x0, planes.y0};
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    const BodyParams& b = s.bodies[i];
    auto k = [i](const char* leaf) { return body_key(i, leaf); };
    for (std::size_t a = 0; a < 2; ++a)
      if (on[a] && c.ok(k("position_xy_m")) && std::fabs(b.position_xy_m[a] - centre[a]) > 1e-9 * bed[a])
        c.fail(k("position_xy_m"), "body '" + b.name + "' at " + axis_names[a] + " = " + format_number(b.position_xy_m[a]) +
                                       " is off the mirror plane of domain.symmetry " + name + "; allowed: " +
                                       axis_names[a] + " = " + format_number(centre[a]) +
                                       " (the bed centre), or domain.symmetry: none");
    if (c.ok(k("motion")) && b.motion == BodyMotion::free)
      c.fail(k("motion"), "motion: free may leave the symmetry of domain.symmetry " + name +
                              "; allowed: vertical, fixed or prescribed (along z), or domain.symmetry: none");
    if (c.ok(k("velocity_m_s")) && (b.velocity_m_s[0] != 0.0 || b.velocity_m_s[1] != 0.0))
      c.fail(k("velocity_m_s"), "a horizontal velocity breaks the symmetry of domain.symmetry " + name +
                                    "; allowed: velocity_m_s = [0, 0, vz], or domain.symmetry: none");
    const auto& w = b.angular_velocity_rad_s;
    if (c.ok(k("angular_velocity_rad_s")) && (w[0] != 0.0 || w[1] != 0.0 || w[2] != 0.0))
      c.fail(k("angular_velocity_rad_s"), "a spin breaks the symmetry of domain.symmetry " + name +
                                              "; allowed: angular_velocity_rad_s = [0, 0, 0], or domain.symmetry: none");
    if (!c.ok(k("pad_offsets_m"))) continue;
    // Every pad's mirror image (across each plane) is a pad of the body.
    for (std::size_t p = 0; p < b.pad_offsets_m.size(); ++p)
      for (std::size_t a = 0; a < 2; ++a) {
        if (!on[a]) continue;
        std::array<double, 2> image = b.pad_offsets_m[p];
        image[a] = -image[a];
        bool found = false;
        for (const auto& o : b.pad_offsets_m)
          found = found || (std::fabs(o[0] - image[0]) <= 1e-9 && std::fabs(o[1] - image[1]) <= 1e-9);
        if (!found) {
          c.fail(k("pad_offsets_m") + "[" + std::to_string(p) + "]",
                 "pad " + std::to_string(p) + " of body '" + b.name + "' at [" + format_number(b.pad_offsets_m[p][0]) +
                     ", " + format_number(b.pad_offsets_m[p][1]) + "] has no mirror image across the " + axis_names[a] +
                     " plane of domain.symmetry " + name + "; allowed: a pad layout symmetric about the planes (a pad at "
                     "[" + format_number(image[0]) + ", " + format_number(image[1]) + "] too), or domain.symmetry: none");
          break;
        }
      }
  }
}

/// The particle count, in floating point, against kMaxParticleCount: a bed of 1e27 particles is
/// refused here, before anything counts it in integers (or loops over it).
void check_particle_count(Checker& c, const Scene& s) {
  for (const char* key : {"numerics.particle_spacing_m", "numerics.smoothing_length_ratio", "domain.bed_size_m",
                          "domain.wall_layers"})
    if (!c.ok(key)) return;
  for (std::size_t i = 0; i < s.bodies.size(); ++i)
    for (const char* leaf : {"diameter_m", "height_m", "shape", "pad_offsets_m", "particle_layers"})
      if (!c.ok(body_key(i, leaf))) return;
  const double count = particle_count_bound(s);
  if (!std::isfinite(count) || count <= kMaxParticleCount) return;
  // Counts scale about as dp^-3 (the lattice rounds, the walls keep their layers): from that
  // guess, the spacing grows until the bound is under the limit.
  Scene probe = s;
  double fit = s.numerics.particle_spacing_m * std::cbrt(count / kMaxParticleCount);
  for (int i = 0; i < 200; ++i, fit *= 1.01) {
    probe.numerics.particle_spacing_m = fit;
    if (particle_count_bound(probe) <= kMaxParticleCount) break;
  }
  c.fail("numerics.particle_spacing_m",
         "the scene needs about " + format_approx(count) + " particles (domain.bed_size_m / particle_spacing_m "
         "cubed, with walls and bodies); allowed: at most " +
             std::to_string(static_cast<long long>(kMaxParticleCount)) +
             " (2^31 - 1, the most the engines index); increase particle_spacing_m to at least " + format_at_least(fit) +
         " (now " + format_number(s.numerics.particle_spacing_m) + ") or reduce domain.bed_size_m");
}

void check_cross_fields(Checker& c, const Scene& s) {
  const double dp = s.numerics.particle_spacing_m;
  const bool dp_ok = c.ok("numerics.particle_spacing_m");
  const std::array<double, 3>& bed = s.domain.bed_size_m;

  // Each bed side holds at least a few particles.
  for (std::size_t i = 0; i < 3 && dp_ok; ++i) {
    const std::string key = "domain.bed_size_m[" + std::to_string(i) + "]";
    if (c.ok(key) && bed[i] < kBedMinSpacings * dp) {
      c.fail(key, "value " + format_number(bed[i]) + " is smaller than " + format_number(kBedMinSpacings) +
                      " particle spacings; allowed: " + format_approx(kBedMinSpacings * dp) +
                      " (4 * particle_spacing_m) <= bed_size_m <= " + format_number(kBedSize.hi));
    }
    // The lattice fills the bed exactly, so that the bed surface is where the scene says
    // (penetration depths are measured from it): each side is a whole number of spacings.
    if (c.ok(key)) {
      const double cells = bed[i] / dp;
      const double whole = std::floor(cells + 0.5);
      if (std::fabs(cells - whole) > 1e-6 * std::max(1.0, whole)) {
        const double below = std::max(1.0, std::floor(cells)) * dp, above = std::ceil(cells) * dp;
        c.fail(key, "value " + format_number(bed[i]) + " is " + format_number(cells) +
                        " particle spacings; allowed: a whole number of particle_spacing_m, e.g. " +
                        format_approx(below) + " or " + format_approx(above));
      }
    }
  }
  check_layers(c, "domain.wall_layers", s.domain.wall_layers, s);

  if (s.bodies.size() > kMaxBodies)
    c.fail("bodies", std::to_string(s.bodies.size()) + " bodies; allowed: at most " + std::to_string(kMaxBodies));

  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    const BodyParams& b = s.bodies[i];
    auto k = [i](const char* leaf) { return body_key(i, leaf); };
    check_layers(c, k("particle_layers"), b.particle_layers, s);
    // Resolution: a body must be several particles across (diameter >= 8 dp, height >= 4 dp).
    if (dp_ok && c.ok(k("diameter_m")) && c.ok(k("height_m")) &&
        (b.diameter_m < kDiameterMinSpacings * dp || b.height_m < kHeightMinSpacings * dp)) {
      const double dp_max = std::min(b.diameter_m / kDiameterMinSpacings, b.height_m / kHeightMinSpacings);
      c.fail("numerics.particle_spacing_m",
             "value " + format_number(dp) + " is too coarse for bodies[" + std::to_string(i) + "] '" + b.name +
                 "' (diameter_m " + format_number(b.diameter_m) + ", height_m " + format_number(b.height_m) +
                 "; a body needs diameter_m >= 8 and height_m >= 4 particle spacings); allowed: "
                 "0 < particle_spacing_m <= min(diameter_m/8, height_m/4) = " + format_approx(dp_max));
    }
    const bool pads_ok = c.ok(k("pad_offsets_m"));
    const std::size_t pads = pads_ok ? b.pad_offsets_m.size() : 0;
    auto pad_key = [&](std::size_t p) { return k("pad_offsets_m") + "[" + std::to_string(p) + "]"; };
    // Pads of one body apart (their axes at least a diameter apart), and the body's x and y axes
    // principal axes of the pad group (the rigid-body update takes a diagonal inertia, so the
    // product of inertia sum (x - xc)(y - yc) over the pads must vanish: e.g. a layout symmetric
    // about x or y through its centre).
    if (pads_ok && c.ok(k("diameter_m")) && pads > 1) {
      for (std::size_t p = 0; p < pads; ++p)
        for (std::size_t q = 0; q < p; ++q) {
          const double dist = std::hypot(b.pad_offsets_m[p][0] - b.pad_offsets_m[q][0],
                                         b.pad_offsets_m[p][1] - b.pad_offsets_m[q][1]);
          if (dist < b.diameter_m)
            c.fail(pad_key(p), "pad " + std::to_string(p) + " of body '" + b.name + "' overlaps pad " +
                                   std::to_string(q) + " (axis distance " + format_approx(dist) +
                                   "); allowed: axis distance >= diameter_m = " + format_number(b.diameter_m));
        }
      if (c.ok(k("pad_offsets_m"))) {
        double xc = 0, yc = 0;
        for (const auto& o : b.pad_offsets_m) {
          xc += o[0] / static_cast<double>(pads);
          yc += o[1] / static_cast<double>(pads);
        }
        double product = 0, spread = 0;
        for (const auto& o : b.pad_offsets_m) {
          product += (o[0] - xc) * (o[1] - yc);
          spread += (o[0] - xc) * (o[0] - xc) + (o[1] - yc) * (o[1] - yc);
        }
        if (std::fabs(product) > 1e-9 * spread)
          c.fail(k("pad_offsets_m"), "the pads of body '" + b.name + "' have a product of inertia (sum over the pads "
                                     "of (x - xc)(y - yc) = " + format_approx(product) +
                                     " m^2): the body's x and y must be principal axes; allowed: a layout symmetric "
                                     "about the x or the y axis through its centre, e.g. four pads on a square");
      }
    }
    // The footprint circle of every pad lies on the bed: d/2 <= x <= bed_x - d/2, same for y.
    for (std::size_t p = 0; p < std::max<std::size_t>(pads, 1) && c.ok(k("position_xy_m")) && c.ok(k("diameter_m")) &&
                            c.ok("domain.bed_size_m[0]") && c.ok("domain.bed_size_m[1]") && pads_ok;
         ++p) {
      const double r = 0.5 * b.diameter_m;
      const double x = b.position_xy_m[0] + (pads > 0 ? b.pad_offsets_m[p][0] : 0.0);
      const double y = b.position_xy_m[1] + (pads > 0 ? b.pad_offsets_m[p][1] : 0.0);
      if (pads > 1 && (x - r < 0 || x + r > bed[0] || y - r < 0 || y + r > bed[1])) {
        c.fail(k("position_xy_m"),
               "pad " + std::to_string(p) + " of body '" + b.name + "' at [" + format_approx(x) + ", " +
                   format_approx(y) + "] (position_xy_m + pad_offsets_m[" + std::to_string(p) + "]) with diameter_m " +
                   format_number(b.diameter_m) + " is not inside the bed [0, " + format_number(bed[0]) + "] x [0, " +
                   format_number(bed[1]) + "]; allowed: every pad's footprint on the bed");
        break;
      }
      if (pads <= 1 && (x - r < 0 || x + r > bed[0] || y - r < 0 || y + r > bed[1])) {
        auto interval = [r](double side, const char* axis) {
          return r > side - r ? std::string("none for ") + axis + " (diameter_m wider than the bed)"
                              : format_approx(r) + " <= " + axis + " <= " + format_approx(side - r);
        };
        c.fail(k("position_xy_m"),
               "body '" + b.name + "' at [" + format_number(x) + ", " + format_number(y) + "] with diameter_m " +
                   format_number(b.diameter_m) + " is not inside the bed [0, " + format_number(bed[0]) + "] x [0, " +
                   format_number(bed[1]) + "]; allowed: " + interval(bed[0], "x") + " and " + interval(bed[1], "y"));
      }
    }
    // Bodies must not intersect: where their height ranges overlap, footprints are disjoint.
    for (std::size_t j = 0; j < i; ++j) {
      const BodyParams& o = s.bodies[j];
      auto ko = [j](const char* leaf) { return body_key(j, leaf); };
      const bool inputs_ok = c.ok(k("position_xy_m")) && c.ok(ko("position_xy_m")) && c.ok(k("diameter_m")) &&
                             c.ok(ko("diameter_m")) && c.ok(k("height_m")) && c.ok(ko("height_m")) &&
                             c.ok(k("initial_gap_m")) && c.ok(ko("initial_gap_m"));
      if (!inputs_ok) continue;
      if (!c.ok(k("pad_offsets_m")) || !c.ok(ko("pad_offsets_m"))) continue;
      const bool same_height = b.initial_gap_m < o.initial_gap_m + o.height_m &&
                               o.initial_gap_m < b.initial_gap_m + b.height_m;
      // The closest pair of pads (one pad each for plain bodies).
      double dist = INFINITY;
      for (const auto& pb : b.pad_offsets_m)
        for (const auto& po : o.pad_offsets_m)
          dist = std::min(dist, std::hypot(b.position_xy_m[0] + pb[0] - o.position_xy_m[0] - po[0],
                                           b.position_xy_m[1] + pb[1] - o.position_xy_m[1] - po[1]));
      const double min_dist = 0.5 * (b.diameter_m + o.diameter_m);
      if (same_height && dist < min_dist)
        c.fail(k("position_xy_m"), "body '" + b.name + "' overlaps bodies[" + std::to_string(j) + "] '" + o.name +
                                       "' (axis distance " + format_approx(dist) +
                                       "); allowed: axis distance >= (sum of the diameters)/2 = " +
                                       format_approx(min_dist) + " for bodies at the same height");
    }
  }
  check_symmetry(c, s);
  check_particle_count(c, s);
}

}  // namespace

std::vector<SceneIssue> scene_issues(const Scene& scene, const std::set<std::string>& skip) {
  Checker c(skip);
  check_fields(c, scene);
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) check_body_fields(c, scene, i);
  check_cross_fields(c, scene);
  return c.take();
}

}  // namespace scene_rules

void validate_scene(const Scene& scene) {
  std::vector<SceneIssue> issues = scene_rules::scene_issues(scene, {});
  if (!issues.empty()) throw SceneError(scene_rules::scene_file(scene), std::move(issues));
}

}  // namespace sph
