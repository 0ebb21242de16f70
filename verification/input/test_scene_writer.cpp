// The resolved scene (resolved_scene_yaml): every key written, defaults filled, and an exact
// round trip through load_scene_from_string.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "sph/scene/scene_loader.hpp"

namespace fs = std::filesystem;
using namespace sph;

namespace {

const fs::path kScenes = fs::path(SPH_SOURCE_DIR) / "data" / "scenes";

/// Every field of two scenes equal (doubles bit for bit), except source_path.
void expect_same(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.material.density_kg_m3, b.material.density_kg_m3);
  EXPECT_EQ(a.material.youngs_modulus_pa, b.material.youngs_modulus_pa);
  EXPECT_EQ(a.material.poisson_ratio, b.material.poisson_ratio);
  EXPECT_EQ(a.material.friction_angle_deg, b.material.friction_angle_deg);
  EXPECT_EQ(a.material.cohesion_pa, b.material.cohesion_pa);
  EXPECT_EQ(a.material.dilatancy_angle_deg, b.material.dilatancy_angle_deg);
  EXPECT_EQ(a.material.dp_matching, b.material.dp_matching);
  const NumericsParams &n = a.numerics, &m = b.numerics;
  EXPECT_EQ(n.particle_spacing_m, m.particle_spacing_m);
  EXPECT_EQ(n.smoothing_length_ratio, m.smoothing_length_ratio);
  EXPECT_EQ(n.kernel, m.kernel);
  EXPECT_EQ(n.cfl_number, m.cfl_number);
  EXPECT_EQ(n.force_time_step_factor, m.force_time_step_factor);
  EXPECT_EQ(n.integrator, m.integrator);
  EXPECT_EQ(n.viscosity_alpha, m.viscosity_alpha);
  EXPECT_EQ(n.viscosity_beta, m.viscosity_beta);
  EXPECT_EQ(n.artificial_stress_epsilon, m.artificial_stress_epsilon);
  EXPECT_EQ(n.artificial_stress_exponent, m.artificial_stress_exponent);
  EXPECT_EQ(n.gravity_m_s2, m.gravity_m_s2);
  EXPECT_EQ(n.neighbour_search, m.neighbour_search);
  EXPECT_EQ(a.initial_state.k0_rule, b.initial_state.k0_rule);
  EXPECT_EQ(a.initial_state.k0_value, b.initial_state.k0_value);
  EXPECT_EQ(a.initial_state.settling_duration_s, b.initial_state.settling_duration_s);
  EXPECT_EQ(a.initial_state.settling_damping_per_s, b.initial_state.settling_damping_per_s);
  EXPECT_EQ(a.domain.bed_size_m, b.domain.bed_size_m);
  EXPECT_EQ(a.domain.wall_layers, b.domain.wall_layers);
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t i = 0; i < a.bodies.size(); ++i) {
    const BodyParams &p = a.bodies[i], &q = b.bodies[i];
    EXPECT_EQ(p.name, q.name);
    EXPECT_EQ(p.shape, q.shape);
    EXPECT_EQ(p.diameter_m, q.diameter_m);
    EXPECT_EQ(p.height_m, q.height_m);
    EXPECT_EQ(p.mass_kg, q.mass_kg);
    EXPECT_EQ(p.initial_gap_m, q.initial_gap_m);
    EXPECT_EQ(p.position_xy_m, q.position_xy_m);
    EXPECT_EQ(p.velocity_m_s, q.velocity_m_s);
    EXPECT_EQ(p.angular_velocity_rad_s, q.angular_velocity_rad_s);
    EXPECT_EQ(p.motion, q.motion);
    EXPECT_EQ(p.particle_layers, q.particle_layers);
    EXPECT_EQ(p.pad_offsets_m, q.pad_offsets_m);
  }
  EXPECT_EQ(a.run.end_time_s, b.run.end_time_s);
  EXPECT_EQ(a.run.timeseries_every_steps, b.run.timeseries_every_steps);
  EXPECT_EQ(a.run.snapshot_every_steps, b.run.snapshot_every_steps);
  EXPECT_EQ(a.run.max_steps, b.run.max_steps);
  EXPECT_EQ(a.run.progress_every_seconds, b.run.progress_every_seconds);
  EXPECT_EQ(a.run.checkpoint_every_steps, b.run.checkpoint_every_steps);
  EXPECT_EQ(a.run.checkpoint_every_wall_seconds, b.run.checkpoint_every_wall_seconds);
  EXPECT_EQ(a.run.checkpoints_kept, b.run.checkpoints_kept);
  EXPECT_EQ(a.run.runaway_speed_m_s, b.run.runaway_speed_m_s);
}

void expect_round_trip(const Scene& s) {
  const std::string text = resolved_scene_yaml(s);
  Scene back;
  try {
    back = load_scene_from_string(text, "resolved.yaml");
  } catch (const SceneError& e) {
    FAIL() << e.what() << "\n" << text;
  }
  expect_same(s, back);
  EXPECT_EQ(resolved_scene_yaml(back), text);
}

std::vector<fs::path> shipped_scenes() {
  std::vector<fs::path> out;
  for (const char* dir : {"paper", "small", "tiny"})
    for (const auto& e : fs::directory_iterator(kScenes / dir))
      if (e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(SceneResolved, EveryShippedSceneRoundTrips) {
  const auto files = shipped_scenes();
  EXPECT_EQ(files.size(), 17u);  // 7 paper cases, case 2 in a quarter domain, hemisphere, 4 small, 4 tiny
  for (const fs::path& p : files) {
    SCOPED_TRACE(p.string());
    expect_round_trip(load_scene(p.string()));
  }
}

TEST(SceneResolved, WritesEveryKey) {
  const Scene s = load_scene((kScenes / "tiny" / "footpad-impact.yaml").string());
  const std::string text = resolved_scene_yaml(s);
  for (const char* key :
       {"name:", "material:", "density_kg_m3:", "youngs_modulus_pa:", "poisson_ratio:", "friction_angle_deg:",
        "cohesion_pa:", "dilatancy_angle_deg:", "dp_matching: triaxial_compression", "numerics:",
        "particle_spacing_m:", "smoothing_length_ratio:", "kernel: hyperbolic", "cfl_number:",
        "force_time_step_factor:", "integrator: kick_drift_kick", "artificial_viscosity: {alpha: 0.1, beta: 0.0}",
        "artificial_stress: {epsilon: 0.3, exponent: 2.25}", "gravity_m_s2: 9.81", "neighbour_search: cell_list",
        "initial_state:", "k0: jaky", "settling: {duration_s: 0.0, damping_per_s: 200.0}", "domain:",
        "bed_size_m: [0.16, 0.16, 0.08]", "wall_layers: auto", "bodies:", "- name: footpad", "shape: cylinder",
        "diameter_m: 0.083", "height_m: 0.05", "mass_kg: 1.5", "initial_gap_m: 0.002",
        "position_xy_m: [0.08, 0.08]", "velocity_m_s: [0.0, 0.0, -4.0]", "angular_velocity_rad_s: [0.0, 0.0, 0.0]",
        "motion: vertical", "particle_layers: auto", "pad_offsets_m: [[0.0, 0.0]]", "run:", "end_time_s: 0.004", "timeseries_every_steps: 1",
        "snapshot_every_steps: 0", "max_steps: 0", "progress_every_seconds: 2", "checkpoint_every_steps: 0",
        "checkpoint_every_wall_seconds: 600.0", "checkpoints_kept: 2", "runaway_speed_m_s: 0.0"})
    EXPECT_NE(text.find(key), std::string::npos) << key << " not in:\n" << text;
  // Floats are written so that YAML 1.1 readers (PyYAML) see floats too: a '.' and a signed exponent.
  EXPECT_NE(text.find("youngs_modulus_pa: 3.0e+06"), std::string::npos) << text;
  EXPECT_NE(text.find("density_kg_m3: 1202.0"), std::string::npos) << text;
  // Resolved values of the automatic choices are given as comments.
  EXPECT_NE(text.find("wall_layers: auto  # resolves to 4"), std::string::npos) << text;
  EXPECT_NE(text.find("k0: jaky  # K0 = 0.357"), std::string::npos) << text;
  EXPECT_NE(text.find("runaway_speed_m_s: 0.0  # resolves to 6481.08 m/s"), std::string::npos) << text;
}

TEST(SceneResolved, AwkwardValuesRoundTripExactly) {
  Scene s;
  s.name = "123";  // looks like a number: must come back as the same string
  s.material.poisson_ratio = 1.0 / 3.0;
  s.material.youngs_modulus_pa = 0.1 + 0.2;
  s.material.cohesion_pa = 123456.789e3;
  s.material.friction_angle_deg = 37.123456789012345;
  s.material.dilatancy_angle_deg = 1e-7;
  s.material.dp_matching = DpMatching::plane_strain;
  s.numerics.kernel = KernelKind::wendland_c2;
  s.numerics.neighbour_search = NeighbourSearch::brute_force;
  s.numerics.gravity_m_s2 = 0.0;
  s.numerics.viscosity_beta = 2.0 / 3.0;
  s.initial_state.k0_rule = K0Rule::value;
  s.initial_state.k0_value = 0.7071067811865476;
  s.initial_state.settling_duration_s = 0.05;
  s.domain.wall_layers = 7;
  s.domain.bed_size_m = {0.6000000000000001, 0.3, 0.35};
  BodyParams a;
  a.name = "true";
  a.position_xy_m = {0.1, 0.1};
  a.motion = BodyMotion::free;
  a.velocity_m_s = {-0.0, 1e-300, -4.0};
  a.angular_velocity_rad_s = {0.5, -0.25, 3.0};
  a.particle_layers = 5;
  BodyParams b;
  b.name = "b";
  b.shape = BodyShape::hemisphere_nosed;
  b.position_xy_m = {0.45, 0.2};
  b.motion = BodyMotion::fixed;
  b.velocity_m_s = {0, 0, 0};
  s.bodies = {a, b};
  s.run.max_steps = 2000000000;
  s.run.snapshot_every_steps = 123;
  s.run.checkpoint_every_steps = 500;
  s.run.checkpoint_every_wall_seconds = 0.25;
  s.run.checkpoints_kept = 7;
  s.run.runaway_speed_m_s = 123.456;
  ASSERT_NO_THROW(validate_scene(s));
  expect_round_trip(s);
}

TEST(SceneResolved, DefaultAndSoilOnlyScenes) {
  Scene s;
  expect_round_trip(s);  // no bodies
  EXPECT_NE(resolved_scene_yaml(s).find("bodies: []"), std::string::npos) << resolved_scene_yaml(s);
  s.bodies.push_back(BodyParams{});
  expect_round_trip(s);
  s.initial_state.k0_rule = K0Rule::elastic;
  expect_round_trip(s);
}
