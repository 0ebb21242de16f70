// Scene files: YAML text -> Scene. This file checks the structure (known keys, types,
// required keys, finite numbers); the allowed ranges and the cross-field rules are in
// scene_validate.cpp. The format is documented in data/scenes/README.md.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "scene_rules.hpp"
#include "scene_text.hpp"
#include "sph/scene/scene_enums.hpp"

namespace sph {

namespace {

using namespace scene_rules;

constexpr int kNoLine = INT_MAX;  // issues without a place in the file sort last

std::string join_key(const std::string& path, const std::string& leaf) { return path.empty() ? leaf : path + "." + leaf; }
std::string index_key(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_quoted(const YAML::Node& n) { return n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str"; }

// YAML 1.1 booleans, as yaml-cpp reads them.
bool is_bool_word(const std::string& s) {
  static const char* words[] = {"y", "n", "yes", "no", "true", "false", "on", "off"};
  const std::string l = lower(s);
  return std::any_of(std::begin(words), std::end(words), [&](const char* w) { return l == w; });
}

enum class NumberText { finite, non_finite, unrepresentable, not_a_number };

/// Reads a plain scalar as a YAML 1.2 core-schema number: [-+]? digits [. digits] [e[-+]digits],
/// or .inf / .nan (and the bare words inf, infinity, nan, which are reported as non-finite).
NumberText parse_number(const std::string& text, double& out) {
  std::string s = text;
  const bool negative = !s.empty() && s[0] == '-';
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.erase(0, 1);
  const std::string l = lower(s);
  if (l == ".inf" || l == "inf" || l == "infinity") {
    out = negative ? -HUGE_VAL : HUGE_VAL;
    return NumberText::non_finite;
  }
  if (l == ".nan" || l == "nan") {
    out = std::nan("");
    return NumberText::non_finite;
  }
  std::size_t i = 0, digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return NumberText::not_a_number;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    const std::size_t exp_start = i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    if (i == exp_start) return NumberText::not_a_number;
  }
  if (i != s.size()) return NumberText::not_a_number;
  double v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return NumberText::unrepresentable;
  out = negative ? -v : v;
  return NumberText::finite;
}

/// What a node is, for "expected X, got Y" messages.
std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Scalar: {
      const std::string& s = n.Scalar();
      if (is_quoted(n)) return "the quoted string \"" + s + "\"";
      double v = 0;
      if (parse_number(s, v) != NumberText::not_a_number) return "the number " + s;
      if (is_bool_word(s)) return "the boolean '" + s + "' (booleans are not numbers)";
      return "the string '" + s + "'";
    }
    case YAML::NodeType::Undefined: break;
  }
  return "an undefined node";
}

/// Collects the issues of one file with their lines, and the keys that failed.
class Reader {
 public:
  using ReadFn = std::function<void(const YAML::Node& value, const std::string& key)>;
  struct Field {
    std::string name;
    bool required;
    ReadFn read;
  };
  struct Located {
    int line;
    SceneIssue issue;
  };

  std::vector<Located> issues;
  std::set<std::string> bad;          ///< keys with an issue (their sub-keys are skipped by validation)
  std::map<std::string, int> lines;   ///< 0-based line of each key or list item seen

  void fail(const std::string& key, int line, std::string message) {
    issues.push_back({line, {key, std::move(message)}});
    bad.insert(key);
  }
  void fail(const std::string& key, std::string message) { fail(key, line_of(key), std::move(message)); }

  /// Line of `key`, or of the nearest enclosing key that appears in the file.
  int line_of(std::string key) const {
    for (;;) {
      const auto it = lines.find(key);
      if (it != lines.end()) return it->second;
      if (key.empty()) return kNoLine;
      key = parent_key(key);
    }
  }

  /// Visits the entries of a map in file order. A null node (a key with nothing after it)
  /// counts as an empty map.
  void visit(const YAML::Node& node, const std::string& path, const std::vector<Field>& fields) {
    std::vector<std::string> names;
    for (const Field& f : fields) names.push_back(f.name);
    auto allowed = [&] {
      std::string s;
      for (const std::string& nm : names) s += (s.empty() ? "" : ", ") + nm;
      return s;
    };
    if (!node.IsNull() && !node.IsMap()) {
      fail(path, "expected a map with the keys " + allowed() + "; got " + describe(node));
      return;
    }
    std::map<std::string, int> seen;
    int last_line = line_of(path);
    if (node.IsMap()) {
      for (const auto& kv : node) {
        const int line = kv.first.Mark().line;
        last_line = std::max(last_line == kNoLine ? line : last_line, line);
        if (!kv.first.IsScalar()) {
          fail(path, line, "a key must be a plain name, got " + describe(kv.first));
          continue;
        }
        const std::string leaf = kv.first.Scalar();
        const std::string key = join_key(path, leaf);
        const auto field = std::find_if(fields.begin(), fields.end(), [&](const Field& f) { return f.name == leaf; });
        if (field == fields.end()) {
          fail(key, line, "unknown key '" + leaf + "'; allowed keys here: " + allowed() + suggestion(leaf, names));
          continue;
        }
        if (const auto dup = seen.find(leaf); dup != seen.end()) {
          fail(key, line, "duplicate key (first given at line " + std::to_string(dup->second + 1) +
                              "); each key may appear once");
          continue;
        }
        seen[leaf] = line;
        lines[key] = line;
        field->read(kv.second, key);
      }
    }
    for (const Field& f : fields)
      if (f.required && seen.count(f.name) == 0) fail(join_key(path, f.name), last_line, "required key missing");
  }

  bool number(const YAML::Node& v, const std::string& key, double& out) {
    if (v.IsScalar() && !is_quoted(v)) {
      double x = 0;
      switch (parse_number(v.Scalar(), x)) {
        case NumberText::finite: out = x; return true;
        case NumberText::non_finite: fail(key, "must be a finite number; got " + v.Scalar()); return false;
        case NumberText::unrepresentable:
          fail(key, "value " + v.Scalar() + " is not representable as a double; it must be a finite number");
          return false;
        case NumberText::not_a_number: break;
      }
    }
    fail(key, "expected a number, got " + describe(v));
    return false;
  }

  /// Integers may be written in any number form with an integral value (10, 1e3). Their
  /// range is checked by validation, except for values an int cannot hold, which are
  /// reported against `bound` here.
  bool integer(const YAML::Node& v, const std::string& key, int& out, const Bound& bound, const std::string& extra = "") {
    double x = 0;
    if (!number(v, key, x)) return false;
    if (std::floor(x) != x) {
      fail(key, "expected an integer, got " + v.Scalar());
      return false;
    }
    if (x < INT_MIN || x > INT_MAX) {
      fail(key, range_message(leaf_name(key), x, bound, extra));
      return false;
    }
    out = static_cast<int>(x);
    return true;
  }

  /// "auto" (stored as 0) or an explicit count; an explicit 0 is out of range.
  void layers(const YAML::Node& v, const std::string& key, int& out) {
    if (v.IsScalar() && v.Scalar() == "auto") {
      out = 0;
      return;
    }
    double x = 0;
    if (v.IsScalar() && !is_quoted(v) && parse_number(v.Scalar(), x) != NumberText::not_a_number) {
      if (integer(v, key, out, kLayers, ", or auto") && out == 0)
        fail(key, range_message(leaf_name(key), 0, kLayers, ", or auto"));
      return;
    }
    fail(key, "expected auto or an integer, got " + describe(v));
  }

  /// true or false (the YAML 1.2 core schema's words; yes/no/on/off and quoted text are refused:
  /// PyYAML and yaml-cpp read those differently).
  void boolean(const YAML::Node& v, const std::string& key, bool& out) {
    if (v.IsScalar() && !is_quoted(v)) {
      const std::string& s = v.Scalar();
      if (s == "true" || s == "True" || s == "TRUE") {
        out = true;
        return;
      }
      if (s == "false" || s == "False" || s == "FALSE") {
        out = false;
        return;
      }
    }
    fail(key, "expected true or false, got " + describe(v));
  }

  template <std::size_t N>
  void numbers(const YAML::Node& v, const std::string& key, std::array<double, N>& out) {
    static const char* const axes[] = {"x", "y", "z"};
    std::string shape = "[";
    for (std::size_t i = 0; i < N; ++i) shape += (i ? ", " : "") + std::string(axes[i]);
    shape += "]";
    if (!v.IsSequence()) {
      fail(key, "expected a list of " + std::to_string(N) + " numbers " + shape + ", got " + describe(v));
      return;
    }
    if (v.size() != N) {
      fail(key, "expected a list of " + std::to_string(N) + " numbers " + shape + ", got " +
                    std::to_string(v.size()) + (v.size() == 1 ? " item" : " items"));
      return;
    }
    for (std::size_t i = 0; i < N; ++i) {
      const std::string k = index_key(key, i);
      lines[k] = v[i].Mark().line >= 0 ? v[i].Mark().line : line_of(key);
      number(v[i], k, out[i]);
    }
  }

  template <class E>
  void enumeration(const YAML::Node& v, const std::string& key, E& out) {
    if (v.IsScalar()) {
      if (const auto e = from_string<E>(v.Scalar())) {
        out = *e;
        return;
      }
      std::vector<std::string> names;
      for (E e : enum_values<E>()) names.emplace_back(to_string(e));
      fail(key, "unknown value '" + v.Scalar() + "'; allowed: " + enum_names<E>() + suggestion(v.Scalar(), names));
      return;
    }
    fail(key, "expected one of " + enum_names<E>() + ", got " + describe(v));
  }

  void name(const YAML::Node& v, const std::string& key, std::string& out) {
    if (v.IsScalar()) {
      out = v.Scalar();
      return;
    }
    fail(key, "expected a name (one or more of A-Z a-z 0-9 . _ -), got " + describe(v));
  }

  /// jaky | elastic | a number (then k0_rule = value).
  void k0(const YAML::Node& v, const std::string& key, InitialStateParams& p) {
    if (v.IsScalar() && (v.Scalar() == "jaky" || v.Scalar() == "elastic")) {
      p.k0_rule = *from_string<K0Rule>(v.Scalar());
      return;
    }
    double x = 0;
    if (v.IsScalar() && !is_quoted(v) && parse_number(v.Scalar(), x) != NumberText::not_a_number) {
      if (number(v, key, x)) {
        p.k0_rule = K0Rule::value;
        p.k0_value = x;
      }
      return;
    }
    fail(key, "expected jaky, elastic or a number " + bound_text("k0", kK0) + ", got " + describe(v) +
                  (v.IsScalar() ? suggestion(v.Scalar(), {"jaky", "elastic"}) : ""));
  }

  // Field factories.
  Field num(const char* n, double& out, bool required = false) {
    return {n, required, [this, &out](const YAML::Node& v, const std::string& k) { number(v, k, out); }};
  }
  Field integer_field(const char* n, int& out, const Bound& b) {
    return {n, false, [this, &out, b](const YAML::Node& v, const std::string& k) { integer(v, k, out, b); }};
  }
  Field bool_field(const char* n, bool& out) {
    return {n, false, [this, &out](const YAML::Node& v, const std::string& k) { boolean(v, k, out); }};
  }
  template <class E>
  Field enum_field(const char* n, E& out) {
    return {n, false, [this, &out](const YAML::Node& v, const std::string& k) { enumeration(v, k, out); }};
  }
  Field block(const char* n, bool required, std::function<void(const YAML::Node&, const std::string&)> f) {
    return {n, required, std::move(f)};
  }
};

void read_material(Reader& r, const YAML::Node& node, const std::string& path, MaterialParams& m) {
  r.visit(node, path,
          {r.num("density_kg_m3", m.density_kg_m3), r.num("youngs_modulus_pa", m.youngs_modulus_pa),
           r.num("poisson_ratio", m.poisson_ratio), r.num("friction_angle_deg", m.friction_angle_deg),
           r.num("cohesion_pa", m.cohesion_pa), r.num("dilatancy_angle_deg", m.dilatancy_angle_deg),
           r.enum_field("dp_matching", m.dp_matching), r.enum_field("constitutive_model", m.constitutive_model)});
}

void read_numerics(Reader& r, const YAML::Node& node, const std::string& path, NumericsParams& n) {
  r.visit(node, path,
          {r.num("particle_spacing_m", n.particle_spacing_m, true),
           r.num("smoothing_length_ratio", n.smoothing_length_ratio), r.enum_field("kernel", n.kernel),
           r.num("cfl_number", n.cfl_number), r.num("force_time_step_factor", n.force_time_step_factor),
           r.enum_field("integrator", n.integrator),
           r.block("artificial_viscosity", false,
                   [&](const YAML::Node& v, const std::string& k) {
                     r.visit(v, k, {r.num("alpha", n.viscosity_alpha), r.num("beta", n.viscosity_beta)});
                   }),
           r.block("artificial_stress", false,
                   [&](const YAML::Node& v, const std::string& k) {
                     r.visit(v, k, {r.num("epsilon", n.artificial_stress_epsilon),
                                    r.num("exponent", n.artificial_stress_exponent)});
                   }),
           r.num("gravity_m_s2", n.gravity_m_s2), r.enum_field("neighbour_search", n.neighbour_search),
           r.enum_field("boundary_treatment", n.boundary_treatment),
           r.enum_field("viscosity_sound_speed", n.viscosity_sound_speed),
           r.block("boundary_repulsion", false,
                   [&](const YAML::Node& v, const std::string& k) {
                     r.visit(v, k, {r.num("strength_m2_s2", n.boundary_repulsion_strength_m2_s2),
                                    r.num("range_dp", n.boundary_repulsion_range_dp)});
                   })});
}

void read_initial_state(Reader& r, const YAML::Node& node, const std::string& path, InitialStateParams& p) {
  r.visit(node, path,
          {r.enum_field("stress", p.stress),
           r.block("k0", false, [&](const YAML::Node& v, const std::string& k) { r.k0(v, k, p); }),
           r.block("settling", false, [&](const YAML::Node& v, const std::string& k) {
             r.visit(v, k, {r.num("duration_s", p.settling_duration_s), r.num("damping_per_s", p.settling_damping_per_s)});
           })});
}

void read_domain(Reader& r, const YAML::Node& node, const std::string& path, DomainParams& d) {
  r.visit(node, path,
          {r.block("bed_size_m", true, [&](const YAML::Node& v, const std::string& k) { r.numbers(v, k, d.bed_size_m); }),
           r.block("wall_layers", false, [&](const YAML::Node& v, const std::string& k) { r.layers(v, k, d.wall_layers); }),
           r.enum_field("symmetry", d.symmetry)});
}

/// Reads one body; returns whether position_xy_m was given (else it defaults to the bed centre).
bool read_body(Reader& r, const YAML::Node& node, const std::string& path, BodyParams& b) {
  bool has_position = false, has_velocity = false;
  r.visit(node, path,
          {r.block("name", true, [&](const YAML::Node& v, const std::string& k) { r.name(v, k, b.name); }),
           r.enum_field("shape", b.shape), r.num("diameter_m", b.diameter_m), r.num("height_m", b.height_m),
           r.num("mass_kg", b.mass_kg), r.num("initial_gap_m", b.initial_gap_m),
           r.block("position_xy_m", false,
                   [&](const YAML::Node& v, const std::string& k) {
                     has_position = true;
                     r.numbers(v, k, b.position_xy_m);
                   }),
           r.block("velocity_m_s", false,
                   [&](const YAML::Node& v, const std::string& k) {
                     has_velocity = true;
                     r.numbers(v, k, b.velocity_m_s);
                   }),
           r.block("angular_velocity_rad_s", false,
                   [&](const YAML::Node& v, const std::string& k) { r.numbers(v, k, b.angular_velocity_rad_s); }),
           r.enum_field("motion", b.motion),
           r.block("particle_layers", false,
                   [&](const YAML::Node& v, const std::string& k) { r.layers(v, k, b.particle_layers); }),
           r.block("pad_offsets_m", false, [&](const YAML::Node& v, const std::string& k) {
             // A list of [x, y] pairs: the pads' axes relative to position_xy_m.
             if (!v.IsSequence() || v.size() == 0) {
               r.fail(k, "expected a list of one or more [x, y] pad axes, e.g. [[-0.1, 0.0], [0.1, 0.0]], got " +
                             describe(v));
               return;
             }
             b.pad_offsets_m.assign(v.size(), {0.0, 0.0});
             for (std::size_t i = 0; i < v.size(); ++i) {
               const std::string ki = index_key(k, i);
               r.lines[ki] = v[i].Mark().line >= 0 ? v[i].Mark().line : r.line_of(k);
               r.numbers(v[i], ki, b.pad_offsets_m[i]);
             }
           })});
  // A fixed body's velocity defaults to rest (data/scenes/README.md); a velocity given with it
  // is refused by validation.
  if (b.motion == BodyMotion::fixed && !has_velocity) b.velocity_m_s = {0.0, 0.0, 0.0};
  return has_position;
}

void read_bodies(Reader& r, const YAML::Node& node, const std::string& path, Scene& s) {
  if (!node.IsSequence()) {
    r.fail(path, "expected a list of bodies (- name: ...), or [] for none; got " + describe(node));
    return;
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string key = index_key(path, i);
    const YAML::Node item = node[i];
    r.lines[key] = item.Mark().line >= 0 ? item.Mark().line : r.line_of(path);
    BodyParams b;
    const bool has_position = item.IsMap() && read_body(r, item, key, b);
    if (!item.IsMap()) r.fail(key, "expected a map with the keys of a body (name, shape, ...), got " + describe(item));
    // Default position: the bed centre (data/scenes/README.md).
    if (!has_position) b.position_xy_m = {0.5 * s.domain.bed_size_m[0], 0.5 * s.domain.bed_size_m[1]};
    s.bodies.push_back(b);
  }
}

void read_run(Reader& r, const YAML::Node& node, const std::string& path, RunParams& p) {
  r.visit(node, path,
          {r.num("end_time_s", p.end_time_s, true),
           r.integer_field("timeseries_every_steps", p.timeseries_every_steps, kTimeseriesEvery),
           r.integer_field("snapshot_every_steps", p.snapshot_every_steps, kSnapshotEvery),
           r.integer_field("max_steps", p.max_steps, kMaxSteps),
           r.integer_field("progress_every_seconds", p.progress_every_seconds, kProgressEvery),
           r.integer_field("checkpoint_every_steps", p.checkpoint_every_steps, kCheckpointEverySteps),
           r.num("checkpoint_every_wall_seconds", p.checkpoint_every_wall_seconds),
           r.integer_field("checkpoints_kept", p.checkpoints_kept, kCheckpointsKept),
           r.num("runaway_speed_m_s", p.runaway_speed_m_s),
           r.block("stop_when", false, [&](const YAML::Node& v, const std::string& k) {
             StopWhenParams& w = p.stop_when;
             r.visit(v, k, {r.bool_field("at_rest", w.at_rest), r.bool_field("free_flight", w.free_flight),
                            r.num("rest_window_s", w.rest_window_s), r.num("rest_speed_m_s", w.rest_speed_m_s),
                            r.num("rest_force_ratio", w.rest_force_ratio),
                            r.num("flight_window_s", w.flight_window_s),
                            r.num("flight_force_ratio", w.flight_force_ratio)});
           })});
}

/// Root map. Bodies are read after the domain regardless of their order in the file,
/// because their default position depends on the bed size.
void read_scene(Reader& r, const YAML::Node& root, Scene& s) {
  YAML::Node bodies_node;
  bool has_bodies = false;
  r.visit(root, "",
          {r.block("name", true, [&](const YAML::Node& v, const std::string& k) { r.name(v, k, s.name); }),
           r.block("material", false, [&](const YAML::Node& v, const std::string& k) { read_material(r, v, k, s.material); }),
           r.block("numerics", true, [&](const YAML::Node& v, const std::string& k) { read_numerics(r, v, k, s.numerics); }),
           r.block("initial_state", false,
                   [&](const YAML::Node& v, const std::string& k) { read_initial_state(r, v, k, s.initial_state); }),
           r.block("domain", true, [&](const YAML::Node& v, const std::string& k) { read_domain(r, v, k, s.domain); }),
           r.block("bodies", true,
                   [&](const YAML::Node& v, const std::string&) {
                     bodies_node = v;
                     has_bodies = true;
                   }),
           r.block("run", true, [&](const YAML::Node& v, const std::string& k) { read_run(r, v, k, s.run); })});
  if (has_bodies) read_bodies(r, bodies_node, "bodies", s);
}

/// Explicit YAML tags: the core schema's own (!!str, !!int, !!float, ...) name the plain values'
/// types; any other (a custom '!kg 1.5') would be dropped silently by the reader, so it is an
/// issue at its key.
bool standard_tag(const std::string& tag) {
  static const char* const allowed[] = {"", "?", "!", "tag:yaml.org,2002:str", "tag:yaml.org,2002:int",
                                        "tag:yaml.org,2002:float", "tag:yaml.org,2002:bool",
                                        "tag:yaml.org,2002:null", "tag:yaml.org,2002:map",
                                        "tag:yaml.org,2002:seq"};
  return std::any_of(std::begin(allowed), std::end(allowed), [&](const char* a) { return tag == a; });
}

void find_custom_tags(const YAML::Node& node, const std::string& key, std::vector<Reader::Located>& out) {
  if (!node.IsDefined()) return;
  if (!standard_tag(node.Tag()))
    out.push_back({node.Mark().line >= 0 ? node.Mark().line : kNoLine,
                   {key, "the YAML tag '" + node.Tag() + "' is not supported: a scene value is a plain number, name "
                         "or list (units are in the key names, e.g. mass_kg: 1.5); remove the tag"}});
  if (node.IsMap()) {
    for (const auto& kv : node)
      find_custom_tags(kv.second, join_key(key, kv.first.IsScalar() ? kv.first.Scalar() : "?"), out);
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) find_custom_tags(node[i], index_key(key, i), out);
  }
}

[[noreturn]] void throw_issues(const std::string& file, std::vector<Reader::Located> located) {
  std::stable_sort(located.begin(), located.end(),
                   [](const Reader::Located& a, const Reader::Located& b) { return a.line < b.line; });
  std::vector<SceneIssue> issues;
  for (Reader::Located& l : located) issues.push_back(std::move(l.issue));
  throw SceneError(file, std::move(issues));
}

}  // namespace

Scene load_scene_from_string(const std::string& file_text, const std::string& source_name) {
  const std::string yaml_text = scene_text::without_bom(file_text);
  if (std::vector<SceneIssue> text = scene_text::text_issues(yaml_text); !text.empty())
    throw SceneError(source_name, std::move(text));
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw SceneError(source_name, {{"", "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                                            std::to_string(e.mark.column + 1) + ": " + e.msg}});
  } catch (const YAML::Exception& e) {
    throw SceneError(source_name, {{"", std::string("cannot read the YAML: ") + e.what()}});
  }
  if (docs.size() > 1)
    throw SceneError(source_name, {{"", "the file holds " + std::to_string(docs.size()) +
                                            " YAML documents; a scene file holds exactly one"}});
  if (docs.empty() || docs[0].IsNull())
    throw SceneError(source_name, {{"", "the file is empty; a scene needs at least the keys name, numerics, "
                                        "domain, bodies and run (see data/scenes/README.md)"}});
  if (!docs[0].IsMap())
    throw SceneError(source_name, {{"", "expected a map of keys at the top level, got " + describe(docs[0])}});

  Reader reader;
  Scene scene;
  scene.source_path = source_name;
  read_scene(reader, docs[0], scene);

  std::vector<Reader::Located> located = std::move(reader.issues);
  find_custom_tags(docs[0], "", located);
  for (SceneIssue& issue : scene_issues(scene, reader.bad)) {
    const int line = reader.line_of(issue.key);
    located.push_back({line, std::move(issue)});
  }
  if (!located.empty()) throw_issues(source_name, std::move(located));
  return scene;
}

Scene load_scene(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw SceneError(path, {{"", "cannot read the scene file: no such file"}});
  if (fs::is_directory(st)) throw SceneError(path, {{"", "cannot read the scene file: it is a directory"}});
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, {{"", std::string("cannot open the scene file: ") + std::strerror(errno)}});
  // At most kMaxSceneBytes + 1 bytes are read, whatever the file is (a device, a pipe, a huge
  // data file): one more than the cap tells that it is too long.
  std::string text(scene_text::kMaxSceneBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw SceneError(path, {{"", "cannot read the scene file: read error"}});
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > scene_text::kMaxSceneBytes)
    throw SceneError(path, {{"", "the file is larger than " + std::to_string(scene_text::kMaxSceneBytes) +
                                     " bytes, the most a scene file may hold (a scene is a few kilobytes of YAML: is "
                                     "this the right file?)"}});
  return load_scene_from_string(text, path);
}

}  // namespace sph
