// The resolved scene as YAML: every key of data/scenes/README.md, defaults filled, in the
// documented order. Reading it back gives an identical Scene: doubles are written as the
// shortest decimal that round-trips, always with a '.' and a signed exponent so that YAML 1.1
// readers (PyYAML) also see floats. Resolved "auto" values are added as comments.
#include <charconv>
#include <cmath>

#include <yaml-cpp/yaml.h>

#include "scene_rules.hpp"
#include "sph/scene/scene_enums.hpp"

namespace sph {

namespace {

std::string yaml_double(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  const std::string s(buf, res.ptr);
  const auto e = s.find('e');
  std::string mantissa = s.substr(0, e);
  const std::string exponent = e == std::string::npos ? "" : s.substr(e);
  if (mantissa.find('.') == std::string::npos) mantissa += ".0";
  return mantissa + exponent;
}

/// Names that a YAML reader would take for a number, boolean or null are quoted.
bool needs_quotes(const std::string& s) {
  static const char* words[] = {"y",   "n",     "yes",  "no", "true", "false", "on",
                                "off", "null",  "~",    ""};
  std::string l;
  for (char c : s) l += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* w : words)
    if (l == w) return true;
  const std::string digits = "0123456789";
  return s.find_first_not_of(digits + ".-+eE_") == std::string::npos ||
         (l.size() >= 4 && (l.find(".inf") != std::string::npos || l.find(".nan") != std::string::npos));
}

class Writer {
 public:
  YAML::Emitter out;

  void key(const char* k) { out << YAML::Key << k << YAML::Value; }
  void num(const char* k, double v) { key(k), out << yaml_double(v); }
  void integer(const char* k, int v) { key(k), out << std::to_string(v); }
  void text(const char* k, const char* v) { key(k), out << v; }
  void boolean(const char* k, bool v) { key(k), out << (v ? "true" : "false"); }
  void name(const char* k, const std::string& v) {
    key(k);
    if (needs_quotes(v)) out << YAML::DoubleQuoted;
    out << v;
  }
  template <std::size_t N>
  void list(const char* k, const std::array<double, N>& v) {
    key(k), out << YAML::Flow << YAML::BeginSeq;
    for (double x : v) out << yaml_double(x);
    out << YAML::EndSeq;
  }
  void pair(const char* k, const char* k1, double v1, const char* k2, double v2) {
    key(k), out << YAML::Flow << YAML::BeginMap;
    num(k1, v1);
    num(k2, v2);
    out << YAML::EndMap;
  }
  void layers(const char* k, int v, int resolved) {
    key(k);
    if (v == 0) {
      out << "auto" << YAML::Comment("resolves to " + std::to_string(resolved));
    } else {
      out << std::to_string(v);
    }
  }
};

void write_body(Writer& w, const Scene& s, const BodyParams& b) {
  w.out << YAML::BeginMap;
  w.name("name", b.name);
  w.text("shape", to_string(b.shape));
  w.num("diameter_m", b.diameter_m);
  w.num("height_m", b.height_m);
  w.num("mass_kg", b.mass_kg);
  w.num("initial_gap_m", b.initial_gap_m);
  w.list("position_xy_m", b.position_xy_m);
  w.list("velocity_m_s", b.velocity_m_s);
  w.list("angular_velocity_rad_s", b.angular_velocity_rad_s);
  w.text("motion", to_string(b.motion));
  w.layers("particle_layers", b.particle_layers, s.resolved_body_layers(b));
  w.key("pad_offsets_m");
  w.out << YAML::Flow << YAML::BeginSeq;
  for (const auto& o : b.pad_offsets_m) w.out << YAML::Flow << YAML::BeginSeq << yaml_double(o[0]) << yaml_double(o[1]) << YAML::EndSeq;
  w.out << YAML::EndSeq;
  w.out << YAML::EndMap;
}

}  // namespace

std::string resolved_scene_yaml(const Scene& s) {
  Writer w;
  w.out << YAML::BeginMap;
  w.name("name", s.name);

  w.key("material");
  w.out << YAML::BeginMap;
  const MaterialParams& m = s.material;
  w.num("density_kg_m3", m.density_kg_m3);
  w.num("youngs_modulus_pa", m.youngs_modulus_pa);
  w.num("poisson_ratio", m.poisson_ratio);
  w.num("friction_angle_deg", m.friction_angle_deg);
  w.num("cohesion_pa", m.cohesion_pa);
  w.num("dilatancy_angle_deg", m.dilatancy_angle_deg);
  w.text("dp_matching", to_string(m.dp_matching));
  w.text("constitutive_model", to_string(m.constitutive_model));
  w.out << YAML::EndMap;

  w.key("numerics");
  w.out << YAML::BeginMap;
  const NumericsParams& n = s.numerics;
  w.num("particle_spacing_m", n.particle_spacing_m);
  w.num("smoothing_length_ratio", n.smoothing_length_ratio);
  w.text("kernel", to_string(n.kernel));
  w.num("cfl_number", n.cfl_number);
  w.num("force_time_step_factor", n.force_time_step_factor);
  w.text("integrator", to_string(n.integrator));
  w.pair("artificial_viscosity", "alpha", n.viscosity_alpha, "beta", n.viscosity_beta);
  w.pair("artificial_stress", "epsilon", n.artificial_stress_epsilon, "exponent", n.artificial_stress_exponent);
  w.num("gravity_m_s2", n.gravity_m_s2);
  w.text("neighbour_search", to_string(n.neighbour_search));
  w.text("boundary_treatment", to_string(n.boundary_treatment));
  w.text("viscosity_sound_speed", to_string(n.viscosity_sound_speed));
  w.pair("boundary_repulsion", "strength_m2_s2", n.boundary_repulsion_strength_m2_s2, "range_dp",
         n.boundary_repulsion_range_dp);
  w.out << YAML::EndMap;

  w.key("initial_state");
  w.out << YAML::BeginMap;
  const InitialStateParams& is = s.initial_state;
  w.text("stress", to_string(is.stress));
  if (is.k0_rule == K0Rule::value) {
    w.num("k0", is.k0_value);
  } else {
    w.text("k0", to_string(is.k0_rule));
    w.out << YAML::Comment("K0 = " + scene_rules::format_approx(resolved_k0(s)));
  }
  w.pair("settling", "duration_s", is.settling_duration_s, "damping_per_s", is.settling_damping_per_s);
  w.out << YAML::EndMap;

  w.key("domain");
  w.out << YAML::BeginMap;
  w.list("bed_size_m", s.domain.bed_size_m);
  w.layers("wall_layers", s.domain.wall_layers, s.resolved_wall_layers());
  w.text("symmetry", to_string(s.domain.symmetry));
  w.out << YAML::EndMap;

  w.key("bodies");
  if (s.bodies.empty()) w.out << YAML::Flow;
  w.out << YAML::BeginSeq;
  for (const BodyParams& b : s.bodies) write_body(w, s, b);
  w.out << YAML::EndSeq;

  w.key("run");
  w.out << YAML::BeginMap;
  const RunParams& r = s.run;
  w.num("end_time_s", r.end_time_s);
  w.integer("timeseries_every_steps", r.timeseries_every_steps);
  w.integer("snapshot_every_steps", r.snapshot_every_steps);
  w.integer("max_steps", r.max_steps);
  w.integer("progress_every_seconds", r.progress_every_seconds);
  w.integer("checkpoint_every_steps", r.checkpoint_every_steps);
  w.num("checkpoint_every_wall_seconds", r.checkpoint_every_wall_seconds);
  w.integer("checkpoints_kept", r.checkpoints_kept);
  w.num("runaway_speed_m_s", r.runaway_speed_m_s);
  if (r.runaway_speed_m_s == 0)
    w.out << YAML::Comment("resolves to " + scene_rules::format_approx(resolved_runaway_speed(s)) + " m/s");
  const StopWhenParams& sw = r.stop_when;
  w.key("stop_when");
  w.out << YAML::BeginMap;
  w.boolean("at_rest", sw.at_rest);
  w.boolean("free_flight", sw.free_flight);
  w.num("rest_window_s", sw.rest_window_s);
  w.num("rest_speed_m_s", sw.rest_speed_m_s);
  w.num("rest_force_ratio", sw.rest_force_ratio);
  w.num("flight_window_s", sw.flight_window_s);
  w.num("flight_force_ratio", sw.flight_force_ratio);
  w.out << YAML::EndMap;
  w.out << YAML::EndMap;

  w.out << YAML::EndMap;
  return std::string("# Resolved scene: every key, defaults filled (key reference: data/scenes/README.md).\n") +
         w.out.c_str() + "\n";
}

}  // namespace sph
