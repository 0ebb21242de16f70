// Scene loading and validation: shipped scenes, every bad-input class (from files in
// data/scenes/broken and inline), the report format, defaults against SPEC.md, and the
// memory check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sph/scene/scene_enums.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/scene/scene_memory.hpp"
#include "scene_test_helpers.hpp"

namespace fs = std::filesystem;
using namespace sph;
using namespace sph::scene_test;

namespace {

const fs::path kScenes = fs::path(SPH_SOURCE_DIR) / "data" / "scenes";

std::vector<fs::path> yaml_files(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------- shipped scenes

TEST(SceneShipped, EveryShippedSceneLoads) {
  std::size_t n = 0;
  for (const char* dir : {"paper", "small", "tiny"}) {
    for (const fs::path& p : yaml_files(kScenes / dir)) {
      SCOPED_TRACE(p.string());
      Scene s;
      ASSERT_NO_THROW(s = load_scene(p.string())) << [&] {
        try { load_scene(p.string()); } catch (const std::exception& e) { return std::string(e.what()); }
        return std::string();
      }();
      EXPECT_EQ(s.source_path, p.string());
      ++n;
    }
  }
  EXPECT_EQ(n, 17u);  // 7 paper cases + case 2 in a quarter domain + hemisphere, 4 small, 4 tiny
}

TEST(SceneShipped, PaperCasesAreTable3) {
  // (v0 m/s, mass kg) of paper Table 3.
  const std::vector<std::pair<double, double>> cases{{2, 1.5}, {4, 1.5}, {6, 1.5}, {8, 1.5},
                                                     {2, 3.0}, {2, 4.5}, {2, 6.0}};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "footpad-case%zu-v%g-m%.1f", i + 1, cases[i].first, cases[i].second);
    SCOPED_TRACE(name);
    const Scene s = load_scene((kScenes / "paper" / (std::string(name) + ".yaml")).string());
    EXPECT_EQ(s.name, name);
    ASSERT_EQ(s.bodies.size(), 1u);
    const BodyParams& b = s.bodies[0];
    EXPECT_EQ(b.velocity_m_s[2], -cases[i].first);
    EXPECT_EQ(b.mass_kg, cases[i].second);
    EXPECT_EQ(b.shape, BodyShape::cylinder);
    EXPECT_EQ(b.diameter_m, 0.083);
    EXPECT_EQ(b.height_m, 0.15);
    EXPECT_EQ(b.initial_gap_m, 0.010);
    EXPECT_EQ(b.motion, BodyMotion::vertical);
    EXPECT_EQ(b.position_xy_m[0], 0.3);
    EXPECT_EQ(b.position_xy_m[1], 0.3);
    EXPECT_EQ(s.numerics.particle_spacing_m, 0.002);
    EXPECT_EQ(s.domain.bed_size_m, (std::array<double, 3>{0.6, 0.6, 0.35}));
    EXPECT_EQ(s.material.density_kg_m3, 1202.0);
    EXPECT_EQ(s.material.friction_angle_deg, 40.0);
    EXPECT_EQ(s.material.poisson_ratio, 0.33);
    EXPECT_EQ(s.material.youngs_modulus_pa, 3.0e6);
    EXPECT_EQ(s.material.cohesion_pa, 700.0);
    EXPECT_EQ(s.run.end_time_s, 0.15);
    EXPECT_EQ(s.run.timeseries_every_steps, 10);
    EXPECT_EQ(s.run.snapshot_every_steps, 1000);
  }
}

TEST(SceneShipped, HemisphereAndTinyScenes) {
  const Scene h = load_scene((kScenes / "paper" / "hemisphere-drop.yaml").string());
  ASSERT_EQ(h.bodies.size(), 1u);
  EXPECT_EQ(h.bodies[0].shape, BodyShape::hemisphere_nosed);
  EXPECT_EQ(h.bodies[0].diameter_m, 0.040);
  EXPECT_EQ(h.bodies[0].mass_kg, 2.0);
  EXPECT_EQ(h.bodies[0].velocity_m_s[2], -4.0);
  EXPECT_EQ(h.domain.bed_size_m, (std::array<double, 3>{0.4, 0.4, 0.2}));

  const Scene g = load_scene((kScenes / "tiny" / "geostatic-column.yaml").string());
  EXPECT_TRUE(g.bodies.empty());
  EXPECT_EQ(g.numerics.particle_spacing_m, 0.005);

  const Scene t = load_scene((kScenes / "tiny" / "footpad-impact.yaml").string());
  EXPECT_EQ(t.numerics.particle_spacing_m, 0.008);
  EXPECT_EQ(t.run.timeseries_every_steps, 1);
  EXPECT_EQ(t.run.snapshot_every_steps, 0);
}

// ---------------------------------------------------------------------------- broken scenes

TEST(SceneBroken, EachFailsNamingTheKeyAndTheAllowedValues) {
  struct Expect {
    std::string key, text;
  };
  const std::map<std::string, Expect> expected{
      {"unknown-key.yaml", {"material.poison_ratio", "did you mean 'poisson_ratio'?"}},
      {"wrong-type.yaml", {"bodies[0].mass_kg", "expected a number, got the string 'heavy'"}},
      {"wrong-list-length.yaml", {"domain.bed_size_m", "expected a list of 3 numbers [x, y, z], got 2 items"}},
      {"boolean-as-number.yaml", {"numerics.gravity_m_s2", "booleans are not numbers"}},
      {"missing-required-key.yaml", {"numerics.particle_spacing_m", "required key missing"}},
      {"nan-value.yaml", {"material.poisson_ratio", "must be a finite number"}},
      {"inf-value.yaml", {"run.end_time_s", "must be a finite number"}},
      {"poisson-ratio-out-of-range.yaml",
       {"material.poisson_ratio", "value 0.5 is out of range; allowed: -1 < poisson_ratio < 0.5"}},
      {"friction-angle-out-of-range.yaml",
       {"material.friction_angle_deg", "value 90 is out of range; allowed: 0 < friction_angle_deg < 90"}},
      {"spacing-not-positive.yaml",
       {"numerics.particle_spacing_m", "value 0 is out of range; allowed: 0 < particle_spacing_m <= 1"}},
      {"spacing-too-coarse-for-body.yaml",
       {"numerics.particle_spacing_m", "allowed: 0 < particle_spacing_m <= min(diameter_m/8, height_m/4) = 0.010375"}},
      {"body-outside-bed.yaml",
       {"bodies[0].position_xy_m", "allowed: 0.0415 <= x <= 0.2085 and 0.0415 <= y <= 0.2085"}},
      {"yaml-syntax-error.yaml", {"", "YAML syntax error at line"}},
      {"wall-layers-too-few.yaml", {"domain.wall_layers", "allowed: 4 <= wall_layers <= 50, or auto"}},
      {"dilatancy-above-friction.yaml",
       {"material.dilatancy_angle_deg", "allowed: 0 <= dilatancy_angle_deg <= 40 (friction_angle_deg)"}},
      {"bodies-overlap.yaml", {"bodies[1].position_xy_m", "overlaps bodies[0] 'pad-a'"}},
      {"pads-overlap.yaml", {"bodies[0].pad_offsets_m[1]", "pad 1 of body 'lander' overlaps pad 0"}},
      {"several-errors.yaml", {"material.poison_ratio", "did you mean 'poisson_ratio'?"}},
  };
  const auto files = yaml_files(kScenes / "broken");
  EXPECT_EQ(files.size(), expected.size()) << "every broken scene needs an entry here";
  for (const fs::path& p : files) {
    SCOPED_TRACE(p.string());
    const auto it = expected.find(p.filename().string());
    ASSERT_NE(it, expected.end()) << "no expectation for " << p.filename();
    try {
      load_scene(p.string());
      ADD_FAILURE() << "loaded without error";
    } catch (const SceneError& e) {
      EXPECT_EQ(e.file(), p.string());
      ASSERT_FALSE(e.issues().empty());
      const SceneIssue& first = e.issues()[0];
      EXPECT_EQ(first.key, it->second.key) << e.what();
      EXPECT_NE(first.message.find(it->second.text), std::string::npos) << e.what();
      if (p.filename() != "several-errors.yaml") {
        EXPECT_EQ(e.issues().size(), 1u) << e.what();
      }
    }
  }
}

TEST(SceneBroken, AllIssuesOfAFileAreReportedInFileOrder) {
  try {
    load_scene((kScenes / "broken" / "several-errors.yaml").string());
    FAIL() << "loaded";
  } catch (const SceneError& e) {
    std::vector<std::string> keys;
    for (const auto& i : e.issues()) keys.push_back(i.key);
    const std::vector<std::string> want{"material.poison_ratio", "material.cohesion_pa", "numerics.kernel",
                                        "domain.bed_size_m[2]", "bodies[0].mass_kg",   "bodies[0].shape",
                                        "run.end_time_s"};
    EXPECT_EQ(keys, want) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'hyperbolic'?"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("allowed: 0 <= cohesion_pa <= 1e9"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------- inline, per class

TEST(SceneBadInput, UnknownKeysAtEveryLevel) {
  expect_single(kMinimal + "material:\n  poison_ratio: 0.3\n", "material.poison_ratio",
                "unknown key 'poison_ratio'; allowed keys here: density_kg_m3, youngs_modulus_pa, poisson_ratio,");
  expect_single(kMinimal + "colour: red\n", "colour", "allowed keys here: name, material, numerics,");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    mas_kg: 2\n"), "bodies[0].mas_kg",
                "did you mean 'mass_kg'?");
  expect_single(with("  particle_spacing_m: 0.005\n",
                     "  particle_spacing_m: 0.005\n  artificial_viscosity: {alpha: 0.1, gamma: 1}\n"),
                "numerics.artificial_viscosity.gamma", "allowed keys here: alpha, beta");
  // Far from every known key: no suggestion.
  const auto issues = issues_of(kMinimal + "zzzzzzzz: 1\n");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].message.find("did you mean"), std::string::npos);
}

TEST(SceneBadInput, WrongTypes) {
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    mass_kg: heavy\n"), "bodies[0].mass_kg",
                "expected a number, got the string 'heavy'");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    mass_kg: \"1.5\"\n"), "bodies[0].mass_kg",
                "expected a number, got the quoted string \"1.5\"");
  expect_single(with("[0.25, 0.25, 0.12]", "{x: 0.25}"), "domain.bed_size_m",
                "expected a list of 3 numbers [x, y, z], got a map");
  expect_single(with("[0.25, 0.25, 0.12]", "[0.25, 0.25, 0.12, 1]"), "domain.bed_size_m", "got 4 items");
  expect_single(with("[0.25, 0.25, 0.12]", "[0.25, [1], 0.12]"), "domain.bed_size_m[1]",
                "expected a number, got a list");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  timeseries_every_steps: 2.5\n"),
                "run.timeseries_every_steps", "expected an integer, got 2.5");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: yes\n"), "run.end_time_s",
                "booleans are not numbers");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s:\n"), "run.end_time_s",
                "expected a number, got nothing (null)");
  expect_single(with("numerics:\n  particle_spacing_m: 0.005\n", "numerics: [1, 2]\n"), "numerics",
                "expected a map with the keys particle_spacing_m,");
  expect_single(with("bodies:\n  - name: footpad\n", "bodies: {name: footpad}\n"), "bodies",
                "expected a list of bodies");
  expect_single(with("bodies:\n  - name: footpad\n", "bodies:\n  - footpad\n"), "bodies[0]",
                "expected a map with the keys of a body");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    motion: sideways\n"), "bodies[0].motion",
                "unknown value 'sideways'; allowed: vertical | free | fixed");
  expect_single(with("  - name: footpad\n", "  - name: [a]\n"), "bodies[0].name", "expected a name");
  // Integers written as integral numbers are accepted.
  EXPECT_EQ(load_scene_from_string(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  snapshot_every_steps: 1e3\n"), "t")
                .run.snapshot_every_steps,
            1000);
}

TEST(SceneBadInput, MissingRequiredKeys) {
  expect_single(with("  particle_spacing_m: 0.005\n", "  cfl_number: 0.2\n"), "numerics.particle_spacing_m",
                "required key missing");
  expect_single(with("run:\n  end_time_s: 0.05\n", ""), "run", "required key missing");
  expect_single(with("name: t\n", ""), "name", "required key missing");
  expect_single(with("bodies:\n  - name: footpad\n", ""), "bodies", "required key missing");
  expect_single(with("  - name: footpad\n", "  - mass_kg: 1.5\n"), "bodies[0].name", "required key missing");
  // An empty list of bodies is a soil-only scene.
  EXPECT_TRUE(load_scene_from_string(with("  - name: footpad\n", "  []\n"), "t").bodies.empty());
}

TEST(SceneBadInput, NonFiniteNumbers) {
  for (const char* v : {".nan", ".NaN", ".inf", "-.inf", "+.Inf", "nan", "inf"}) {
    SCOPED_TRACE(v);
    expect_single(with("  end_time_s: 0.05\n", std::string("  end_time_s: ") + v + "\n"), "run.end_time_s",
                  "must be a finite number");
  }
  expect_single(with("[0.25, 0.25, 0.12]", "[0.25, .inf, 0.12]"), "domain.bed_size_m[1]", "must be a finite number");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 1e999\n"), "run.end_time_s", "must be a finite number");
}

TEST(SceneBadInput, OutOfRangeMessagesGiveTheValueAndTheRange) {
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    mass_kg: -1\n"), "bodies[0].mass_kg",
                "value -1 is out of range; allowed: 0 < mass_kg <= 1e6");
  expect_single(kMinimal + "material:\n  poisson_ratio: 0.5\n", "material.poisson_ratio",
                "value 0.5 is out of range; allowed: -1 < poisson_ratio < 0.5");
  expect_single(kMinimal + "material:\n  poisson_ratio: -1\n", "material.poisson_ratio",
                "allowed: -1 < poisson_ratio < 0.5");
  expect_single(kMinimal + "material:\n  friction_angle_deg: 0\n", "material.friction_angle_deg",
                "value 0 is out of range; allowed: 0 < friction_angle_deg < 90");
  expect_single(kMinimal + "material:\n  friction_angle_deg: 90\n", "material.friction_angle_deg",
                "allowed: 0 < friction_angle_deg < 90");
  expect_single(with("0.005", "0"), "numerics.particle_spacing_m",
                "value 0 is out of range; allowed: 0 < particle_spacing_m <= 1");
  expect_single(with("0.005", "-0.001"), "numerics.particle_spacing_m", "value -0.001 is out of range");
  expect_single(with("  particle_spacing_m: 0.005\n", "  particle_spacing_m: 0.005\n  smoothing_length_ratio: 0.9\n"),
                "numerics.smoothing_length_ratio", "allowed: 1 <= smoothing_length_ratio <= 3");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    velocity_m_s: [0, 0, -2000]\n"),
                "bodies[0].velocity_m_s[2]", "allowed: -1000 <= velocity_m_s[2] <= 1000");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  progress_every_seconds: 0\n"),
                "run.progress_every_seconds", "allowed: 1 <= progress_every_seconds <= 3600");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  max_steps: 1e15\n"), "run.max_steps",
                "value 1e15 is out of range; allowed: 0 <= max_steps <=");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  checkpoint_every_steps: -1\n"),
                "run.checkpoint_every_steps", "allowed: 0 <= checkpoint_every_steps <= 1e9");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  checkpoint_every_steps: 2.5\n"),
                "run.checkpoint_every_steps", "expected an integer, got 2.5");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  checkpoint_every_wall_seconds: -10\n"),
                "run.checkpoint_every_wall_seconds", "allowed: 0 <= checkpoint_every_wall_seconds <= 1e6");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  checkpoints_kept: 0\n"),
                "run.checkpoints_kept", "value 0 is out of range; allowed: 1 <= checkpoints_kept <= 100");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  runaway_speed_m_s: -1\n"),
                "run.runaway_speed_m_s", "allowed: 0 <= runaway_speed_m_s <= 1e9 (0: automatic)");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  runaway_speed_m_s: .inf\n"),
                "run.runaway_speed_m_s", "must be a finite number");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  checkpoint_every_step: 5\n"),
                "run.checkpoint_every_step", "did you mean 'checkpoint_every_steps'?");
  expect_single(kMinimal + "initial_state:\n  k0: 3\n", "initial_state.k0",
                "value 3 is out of range; allowed: 0 <= k0 <= 2, or jaky, or elastic");
  expect_single(with("[0.25, 0.25, 0.12]", "[0.25, 0.25, 0]"), "domain.bed_size_m[2]",
                "allowed: 0 < bed_size_m[2] <= 100");
}

TEST(SceneBadInput, SpacingTooCoarseForTheBody) {
  // dp = 0.02: the 83 mm footpad needs dp <= min(0.083/8, 0.15/4) = 0.010375.
  expect_single(with("[0.25, 0.25, 0.12]", "[0.4, 0.4, 0.2]", with("0.005", "0.02")), "numerics.particle_spacing_m",
                "too coarse for bodies[0] 'footpad'");
  // Height >= 4 dp: a 0.015 m tall pad at dp = 0.005 is too short.
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    height_m: 0.015\n"), "numerics.particle_spacing_m",
                "min(diameter_m/8, height_m/4) = 0.00375");
}

TEST(SceneBadInput, BodyOutsideTheBed) {
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    position_xy_m: [0.125, 0.23]\n"),
                "bodies[0].position_xy_m", "allowed: 0.0415 <= x <= 0.2085 and 0.0415 <= y <= 0.2085");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    diameter_m: 0.3\n"), "bodies[0].position_xy_m",
                "diameter_m wider than the bed");
}

TEST(SceneBadInput, YamlSyntaxErrorHasLineAndColumn) {
  const auto issues = issues_of(with("[0.25, 0.25, 0.12]", "[0.25, 0.25, 0.12"));
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].key, "");
  EXPECT_NE(issues[0].message.find("YAML syntax error at line "), std::string::npos) << issues[0].message;
  EXPECT_NE(issues[0].message.find(", column "), std::string::npos) << issues[0].message;
}

TEST(SceneBadInput, WholeFileProblems) {
  expect_single("", "", "the file is empty");
  expect_single("# only a comment\n", "", "the file is empty");
  expect_single("- a\n- b\n", "", "expected a map of keys at the top level, got a list");
  expect_single(kMinimal + "---\n" + kMinimal, "", "2 YAML documents");
  expect_single(kMinimal + "name: u\n", "name", "duplicate key (first given at line 1)");
}

TEST(SceneCrossField, WallAndBodyLayers) {
  expect_single(with("[0.25, 0.25, 0.12]\n", "[0.25, 0.25, 0.12]\n  wall_layers: 3\n"), "domain.wall_layers",
                "value 3 does not fill the kernel support");
  expect_single(with("[0.25, 0.25, 0.12]\n", "[0.25, 0.25, 0.12]\n  wall_layers: 0\n"), "domain.wall_layers",
                "value 0 is out of range; allowed: 1 <= wall_layers <= 50, or auto");
  expect_single(with("[0.25, 0.25, 0.12]\n", "[0.25, 0.25, 0.12]\n  wall_layers: 51\n"), "domain.wall_layers",
                "allowed: 1 <= wall_layers <= 50, or auto");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    particle_layers: 2\n"), "bodies[0].particle_layers",
                "allowed: 4 <= particle_layers <= 50, or auto");
  const Scene s = load_scene_from_string(
      with("[0.25, 0.25, 0.12]\n", "[0.25, 0.25, 0.12]\n  wall_layers: 4\n",
           with("  - name: footpad\n", "  - name: footpad\n    particle_layers: auto\n")),
      "t");
  EXPECT_EQ(s.domain.wall_layers, 4);
  EXPECT_EQ(s.bodies[0].particle_layers, 0);
  EXPECT_EQ(s.resolved_body_layers(s.bodies[0]), 4);
  // h/dp = 1.5: 2h/dp = 3 exactly, so 3 layers suffice.
  const Scene t = load_scene_from_string(
      with("  particle_spacing_m: 0.005\n", "  particle_spacing_m: 0.005\n  smoothing_length_ratio: 1.5\n",
           with("[0.25, 0.25, 0.12]\n", "[0.25, 0.25, 0.12]\n  wall_layers: 3\n")),
      "t");
  EXPECT_EQ(t.resolved_wall_layers(), 3);
}

TEST(SceneCrossField, DilatancyBodiesAndNames) {
  expect_single(kMinimal + "material:\n  friction_angle_deg: 30\n  dilatancy_angle_deg: 35\n",
                "material.dilatancy_angle_deg", "allowed: 0 <= dilatancy_angle_deg <= 30 (friction_angle_deg)");
  const std::string two =
      "  - name: a\n    position_xy_m: [0.08, 0.125]\n  - name: b\n    position_xy_m: [0.15, 0.125]\n";
  expect_single(with("  - name: footpad\n", two), "bodies[1].position_xy_m", "overlaps bodies[0] 'a'");
  // Stacked bodies (b above a) do not collide.
  const std::string stacked =
      "  - name: a\n    height_m: 0.05\n  - name: b\n    height_m: 0.05\n    initial_gap_m: 0.07\n";
  EXPECT_EQ(load_scene_from_string(with("  - name: footpad\n", stacked), "t").bodies.size(), 2u);
  expect_single(with("  - name: footpad\n", "  - name: a\n  - name: a\n    initial_gap_m: 0.5\n"), "bodies[1].name",
                "duplicate body name 'a'");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    shape: hemisphere_nosed\n    height_m: 0.03\n"),
                "bodies[0].height_m", "allowed: diameter_m/2 = 0.0415 <= height_m <= 100");
  expect_single(with("name: t\n", "name: foot pad\n"), "name", "allowed: one or more of A-Z a-z 0-9 . _ -");
  expect_single(with("name: t\n", "name: \"\"\n"), "name", "is not a valid name");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    velocity_m_s: [1, 0, -4]\n"),
                "bodies[0].velocity_m_s", "motion: vertical moves along z only");
  EXPECT_NO_THROW(load_scene_from_string(
      with("  - name: footpad\n", "  - name: footpad\n    motion: free\n    velocity_m_s: [1, 0, -4]\n"), "t"));
  std::string many;
  for (int i = 0; i < 17; ++i)
    many += "  - name: b" + std::to_string(i) + "\n    diameter_m: 0.05\n    height_m: 0.025\n    initial_gap_m: " +
            std::to_string(0.03 * i) + "\n";
  expect_single(with("  - name: footpad\n", many), "bodies", "allowed: at most 16");
}

TEST(SceneCrossField, PadsOfALander) {
  // kMinimal's bed is 0.25 x 0.25; pads of 0.083 m at +-0.06 fit on it.
  const std::string square = "  - name: footpad\n    pad_offsets_m: [[-0.06, -0.06], [0.06, -0.06], [-0.06, 0.06], [0.06, 0.06]]\n";
  const Scene s = load_scene_from_string(with("  - name: footpad\n", square), "t");
  ASSERT_EQ(s.bodies[0].pad_offsets_m.size(), 4u);
  EXPECT_EQ(s.bodies[0].pad_offsets_m[3][0], 0.06);
  EXPECT_EQ(s.bodies[0].pad_offsets_m[1][1], -0.06);
  // The default is one pad on the axis.
  EXPECT_EQ(load_scene_from_string(kMinimal, "t").bodies[0].pad_offsets_m,
            (std::vector<std::array<double, 2>>{{0.0, 0.0}}));
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    pad_offsets_m: [[-0.03, 0.0], [0.03, 0.0]]\n"),
                "bodies[0].pad_offsets_m[1]", "pad 1 of body 'footpad' overlaps pad 0 (axis distance 0.06)");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    pad_offsets_m: [[-0.1, 0.0], [0.1, 0.0]]\n"),
                "bodies[0].position_xy_m", "pad 0 of body 'footpad' at [0.025, 0.125]");
  // Three pads on a right angle: x and y are not principal axes of the group.
  expect_single(with("  - name: footpad\n",
                     "  - name: footpad\n    pad_offsets_m: [[-0.045, -0.045], [0.045, -0.045], [-0.045, 0.045]]\n"),
                "bodies[0].pad_offsets_m", "must be principal axes");
  // An equilateral triangle is fine (isotropic in the plane).
  EXPECT_NO_THROW(load_scene_from_string(
      with("  - name: footpad\n",
           "  - name: footpad\n    pad_offsets_m: [[0.0, 0.06], [-0.05196152422706632, -0.03], [0.05196152422706632, -0.03]]\n"),
      "t"));
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    pad_offsets_m: []\n"), "bodies[0].pad_offsets_m",
                "expected a list of one or more [x, y] pad axes");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    pad_offsets_m: [[0.0, 0.0, 0.0]]\n"),
                "bodies[0].pad_offsets_m[0]", "expected a list of 2 numbers [x, y], got 3 items");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    pad_offsets_m: [[0.0, .nan]]\n"),
                "bodies[0].pad_offsets_m[0][1]", "must be a finite number");
  // A second body next to one of the pads.
  const std::string lander_and_pad =
      square + "  - name: other\n    diameter_m: 0.05\n    position_xy_m: [0.2, 0.2]\n";
  expect_single(with("  - name: footpad\n", lander_and_pad), "bodies[1].position_xy_m", "overlaps bodies[0] 'footpad'");
}

// domain.symmetry (issue 16 item 1): the planes through the bed centre fall between particles,
// and a body must be symmetric about them and stay so.
TEST(SceneCrossField, SymmetryPlanes) {
  const std::string quarter = with("  bed_size_m: [0.25, 0.25, 0.12]\n", "  bed_size_m: [0.25, 0.25, 0.12]\n  symmetry: quarter\n");
  const Scene q = load_scene_from_string(quarter, "t");
  EXPECT_EQ(q.domain.symmetry, DomainSymmetry::quarter);
  EXPECT_EQ(load_scene_from_string(kMinimal, "t").domain.symmetry, DomainSymmetry::none);
  expect_single(with("symmetry: quarter", "symmetry: eighth", quarter), "domain.symmetry", "none | half | quarter");
  expect_single(with("[0.25, 0.25, 0.12]", "[0.25, 0.255, 0.12]", quarter), "domain.bed_size_m[1]",
                "51 particle spacings, an odd number");
  // half: only x is cut, so an odd count along y is fine.
  EXPECT_NO_THROW(load_scene_from_string(with("[0.25, 0.25, 0.12]", "[0.25, 0.255, 0.12]",
                                              with("symmetry: quarter", "symmetry: half", quarter)),
                                         "t"));
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    position_xy_m: [0.125, 0.1]\n", quarter),
                "bodies[0].position_xy_m", "at y = 0.1 is off the mirror plane of domain.symmetry quarter; allowed: y = 0.125");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    motion: free\n", quarter), "bodies[0].motion",
                "motion: free may leave the symmetry");
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    motion: prescribed\n    velocity_m_s: [0.1, 0, -1]\n",
                     quarter),
                "bodies[0].velocity_m_s", "a horizontal velocity breaks the symmetry");
  // Four pads on a square map onto themselves; a third pad off the x axis has no image across y.
  const std::string square = "  - name: footpad\n    pad_offsets_m: [[-0.06, -0.06], [0.06, -0.06], [-0.06, 0.06], [0.06, 0.06]]\n";
  EXPECT_NO_THROW(load_scene_from_string(with("  - name: footpad\n", square, quarter), "t"));
  expect_single(with("  - name: footpad\n", "  - name: footpad\n    pad_offsets_m: [[-0.06, 0.0], [0.06, 0.0], [0.0, 0.07]]\n",
                     quarter),
                "bodies[0].pad_offsets_m[2]", "has no mirror image across the y plane");
}

// Issue 17 item 1: the boundary treatment and the repulsive layer are scene choices.
TEST(SceneCrossField, BoundaryTreatmentAndRepulsiveLayer) {
  const Scene d = load_scene_from_string(kMinimal, "t");
  EXPECT_EQ(d.numerics.boundary_treatment, BoundaryTreatment::constitutive_points);
  EXPECT_EQ(d.numerics.boundary_repulsion_strength_m2_s2, 0.0) << "off by default";
  const std::string adami =
      with("  particle_spacing_m: 0.005\n", "  particle_spacing_m: 0.005\n  boundary_treatment: adami\n"
           "  boundary_repulsion: {strength_m2_s2: 16, range_dp: 1.0}\n");
  const Scene a = load_scene_from_string(adami, "t");
  EXPECT_EQ(a.numerics.boundary_treatment, BoundaryTreatment::adami);
  EXPECT_EQ(a.numerics.boundary_repulsion_strength_m2_s2, 16.0);
  expect_single(with("boundary_treatment: adami", "boundary_treatment: ghost", adami), "numerics.boundary_treatment",
                "allowed: constitutive_points | adami | mirror | dynamic_pressure");
  expect_single(with("range_dp: 1.0", "range_dp: 4.0", adami), "numerics.boundary_repulsion.range_dp",
                "(2 x smoothing_length_ratio)");
  expect_single(with("strength_m2_s2: 16", "strength_m2_s2: -1", adami), "numerics.boundary_repulsion.strength_m2_s2",
                "strength_m2_s2");
}

// Issue 17 item 2: the viscosity's sound speed and the initial stress are scene choices.
TEST(SceneCrossField, ViscositySoundSpeedAndInitialStress) {
  const Scene d = load_scene_from_string(kMinimal, "t");
  EXPECT_EQ(d.numerics.viscosity_sound_speed, ViscositySoundSpeed::p_wave);
  EXPECT_EQ(d.initial_state.stress, InitialStress::geostatic);
  const std::string bar = with("  particle_spacing_m: 0.005\n", "  particle_spacing_m: 0.005\n  viscosity_sound_speed: bar\n");
  EXPECT_EQ(load_scene_from_string(bar, "t").numerics.viscosity_sound_speed, ViscositySoundSpeed::bar);
  expect_single(with("viscosity_sound_speed: bar", "viscosity_sound_speed: sonic", bar), "numerics.viscosity_sound_speed",
                "allowed: p_wave | bar");
  const std::string zero = with("numerics:\n", "initial_state:\n  stress: zero\n  settling: {duration_s: 0.05}\nnumerics:\n");
  EXPECT_EQ(load_scene_from_string(zero, "t").initial_state.stress, InitialStress::zero);
  expect_single(with("  settling: {duration_s: 0.05}\n", "", zero), "initial_state.settling.duration_s",
                "allowed: duration_s > 0");
}

TEST(SceneCrossField, BedAtLeastFourSpacings) {
  expect_single(with("[0.25, 0.25, 0.12]", "[0.25, 0.015, 0.12]", with("  - name: footpad\n", "  []\n")),
                "domain.bed_size_m[1]", "allowed: 0.02 (4 * particle_spacing_m) <= bed_size_m <= 100");
}

TEST(SceneCrossField, FailedKeysDoNotCascade) {
  // A bad spacing is reported once, not again by every rule that uses it.
  EXPECT_EQ(issues_of(with("0.005", "-1")).size(), 1u);
  EXPECT_EQ(issues_of(with("0.005", "fine")).size(), 1u);
  // A bad bed hides the inside-the-bed rule.
  EXPECT_EQ(issues_of(with("[0.25, 0.25, 0.12]", "[0.25, x, 0.12]")).size(), 1u);
}

// ---------------------------------------------------------------------------- report format

TEST(SceneReport, WhatHasOneLinePerIssue) {
  const SceneError e("f.yaml", {{"a.b", "bad"}, {"", "whole file"}, {"c", "worse"}});
  EXPECT_STREQ(e.what(), "f.yaml: a.b: bad\nf.yaml: whole file\nf.yaml: c: worse");
  EXPECT_EQ(e.file(), "f.yaml");
  EXPECT_EQ(e.issues().size(), 3u);
}

TEST(SceneReport, MissingFile) {
  try {
    load_scene("/nonexistent/scene.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/scene.yaml");
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_scene(kScenes.string()), SceneError);  // a directory
}

TEST(SceneReport, SourcePath) {
  EXPECT_EQ(load_scene_from_string(kMinimal, "my-scene").source_path, "my-scene");
}

// ---------------------------------------------------------------------------- defaults and derived values

TEST(SceneDefaults, MinimalSceneGetsTheSpecDefaults) {
  const Scene s = load_scene_from_string(kMinimal, "t");
  const Scene d;
  EXPECT_EQ(s.material.density_kg_m3, 1202.0);
  EXPECT_EQ(s.material.youngs_modulus_pa, 3.0e6);
  EXPECT_EQ(s.material.poisson_ratio, 0.33);
  EXPECT_EQ(s.material.friction_angle_deg, 40.0);
  EXPECT_EQ(s.material.cohesion_pa, 700.0);
  EXPECT_EQ(s.material.dilatancy_angle_deg, 0.0);
  EXPECT_EQ(s.material.dp_matching, DpMatching::triaxial_compression);
  EXPECT_EQ(s.numerics.smoothing_length_ratio, 1.7);
  EXPECT_EQ(s.numerics.kernel, KernelKind::hyperbolic);
  EXPECT_EQ(s.numerics.cfl_number, 0.2);
  EXPECT_EQ(s.numerics.viscosity_alpha, 0.1);
  EXPECT_EQ(s.numerics.viscosity_beta, 0.0);
  EXPECT_EQ(s.numerics.artificial_stress_epsilon, 0.3);
  EXPECT_EQ(s.numerics.artificial_stress_exponent, 2.25);
  EXPECT_EQ(s.numerics.gravity_m_s2, 9.81);
  EXPECT_EQ(s.initial_state.k0_rule, K0Rule::jaky);
  EXPECT_EQ(s.initial_state.settling_duration_s, d.initial_state.settling_duration_s);
  EXPECT_EQ(s.domain.wall_layers, 0);
  EXPECT_EQ(s.resolved_wall_layers(), 4);  // ceil(2 * 1.7) = 4
  EXPECT_EQ(s.run.timeseries_every_steps, 10);
  EXPECT_EQ(s.run.snapshot_every_steps, 0);
  EXPECT_EQ(s.run.max_steps, 0);
  EXPECT_EQ(s.run.checkpoint_every_steps, 0);
  EXPECT_EQ(s.run.checkpoint_every_wall_seconds, 600.0);
  EXPECT_EQ(s.run.checkpoints_kept, 2);
  EXPECT_EQ(s.run.runaway_speed_m_s, 0.0);
  ASSERT_EQ(s.bodies.size(), 1u);
  // Default body position: the bed centre.
  EXPECT_EQ(s.bodies[0].position_xy_m[0], 0.125);
  EXPECT_EQ(s.bodies[0].position_xy_m[1], 0.125);
  EXPECT_EQ(s.bodies[0].diameter_m, 0.083);
  EXPECT_EQ(s.bodies[0].height_m, 0.15);
  EXPECT_EQ(s.bodies[0].mass_kg, 1.5);
  EXPECT_EQ(s.bodies[0].motion, BodyMotion::vertical);
}

TEST(SceneDefaults, DerivedMaterialOfTj1) {
  Scene s;
  const auto m = derived_material(s);
  EXPECT_NEAR(m.shear_modulus, 1.1278e6, 0.0001e6);  // SPEC.md §4
  EXPECT_NEAR(m.bulk_modulus, 2.9412e6, 0.0001e6);
  EXPECT_NEAR(m.bulk_modulus + 4.0 * m.shear_modulus / 3.0, 4.4449e6, 0.0001e6);
  EXPECT_NEAR(m.alpha_phi, 0.31487, 0.000005);
  EXPECT_NEAR(m.k_c, 788.03, 0.005);
  EXPECT_EQ(m.alpha_psi, 0.0);
  EXPECT_NEAR(m.apex_i1(), 2502.7, 0.05);
  EXPECT_NEAR(p_wave_speed(m, s.material.density_kg_m3), 60.81, 0.005);

  s.material.dp_matching = DpMatching::plane_strain;
  const auto ps = derived_material(s);
  EXPECT_NEAR(ps.alpha_phi, 0.20088, 0.000005);
  EXPECT_NEAR(ps.k_c, 502.73, 0.005);
  EXPECT_NEAR(ps.apex_i1(), 2502.7, 0.05);

  s.material.dp_matching = DpMatching::triaxial_extension;
  EXPECT_NEAR(derived_material(s).apex_i1(), 2502.7, 0.05);

  // Associated flow: psi = phi gives alpha_psi = alpha_phi.
  s.material.dp_matching = DpMatching::triaxial_compression;
  s.material.dilatancy_angle_deg = 40.0;
  EXPECT_DOUBLE_EQ(derived_material(s).alpha_psi, m.alpha_phi);
}

TEST(SceneDefaults, ResolvedK0) {
  Scene s;
  EXPECT_NEAR(resolved_k0(s), 0.35721, 0.000005);  // 1 - sin 40 deg
  s.initial_state.k0_rule = K0Rule::elastic;
  EXPECT_NEAR(resolved_k0(s), 0.4925, 0.00005);  // 0.33 / 0.67
  const Scene v = load_scene_from_string(kMinimal + "initial_state:\n  k0: 0.5\n", "t");
  EXPECT_EQ(v.initial_state.k0_rule, K0Rule::value);
  EXPECT_EQ(resolved_k0(v), 0.5);
  EXPECT_EQ(load_scene_from_string(kMinimal + "initial_state:\n  k0: elastic\n", "t").initial_state.k0_rule,
            K0Rule::elastic);
  expect_single(kMinimal + "initial_state:\n  k0: jacky\n", "initial_state.k0", "did you mean 'jaky'?");
}

TEST(SceneDefaults, EnumNamesRoundTrip) {
  for (auto e : enum_values<KernelKind>()) EXPECT_EQ(from_string<KernelKind>(to_string(e)), e);
  for (auto e : enum_values<DpMatching>()) EXPECT_EQ(from_string<DpMatching>(to_string(e)), e);
  for (auto e : enum_values<BodyMotion>()) EXPECT_EQ(from_string<BodyMotion>(to_string(e)), e);
  for (auto e : enum_values<BodyShape>()) EXPECT_EQ(from_string<BodyShape>(to_string(e)), e);
  for (auto e : enum_values<NeighbourSearch>()) EXPECT_EQ(from_string<NeighbourSearch>(to_string(e)), e);
  for (auto e : enum_values<IntegratorKind>()) EXPECT_EQ(from_string<IntegratorKind>(to_string(e)), e);
  for (auto e : enum_values<K0Rule>()) EXPECT_EQ(from_string<K0Rule>(to_string(e)), e);
  EXPECT_FALSE(from_string<KernelKind>("Hyperbolic").has_value());
  EXPECT_EQ(enum_names<KernelKind>(), "hyperbolic | cubic_spline | wendland_c2");
}

TEST(SceneValidate, BuiltSceneChecks) {
  Scene s;
  EXPECT_NO_THROW(validate_scene(s));
  s.bodies.push_back(BodyParams{});
  EXPECT_NO_THROW(validate_scene(s));
  s.material.poisson_ratio = 0.7;
  s.bodies[0].position_xy_m = {0.01, 0.3};
  try {
    validate_scene(s);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), "<built-in>");
    ASSERT_EQ(e.issues().size(), 2u) << e.what();
    EXPECT_EQ(e.issues()[0].key, "material.poisson_ratio");
    EXPECT_EQ(e.issues()[1].key, "bodies[0].position_xy_m");
  }
  Scene n;
  n.numerics.cfl_number = std::nan("");
  EXPECT_THROW(validate_scene(n), SceneError);
}

// ---------------------------------------------------------------------------- memory

TEST(SceneMemory, OverBudgetThrowsWithAdvice) {
  Scene s;
  s.source_path = "big.yaml";
  // 16e6 particles x 500 B = 8e9 B against 4e9 B: dp must grow by cbrt(2).
  try {
    check_memory_for_count(s, 16000000, 500.0, 4.0e9, "gpu");
    FAIL();
  } catch (const SceneError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    const SceneIssue& i = e.issues()[0];
    EXPECT_EQ(i.key, "numerics.particle_spacing_m");
    for (const char* part : {"16000000 particles", "7.45 GiB", "3.73 GiB", "engine 'gpu'",
                             "increase particle_spacing_m to at least 0.00252", "domain.bed_size_m"})
      EXPECT_NE(i.message.find(part), std::string::npos) << part << " not in: " << i.message;
    EXPECT_EQ(e.file(), "big.yaml");
  }
  EXPECT_NO_THROW(check_memory_for_count(s, 16000000, 500.0, 8.0e9, "gpu"));  // exactly fits
  EXPECT_NO_THROW(check_memory_for_count(s, 1000, 500.0, 4.0e9, "gpu"));
}

TEST(SceneMemory, CheckMemoryCountsTheScene) {
  const Scene s = load_scene((kScenes / "tiny" / "footpad-impact.yaml").string());
  EXPECT_NO_THROW(check_memory(s, 1000.0, 1.0e12, "cpu"));
  EXPECT_THROW(check_memory(s, 1000.0, 1000.0, "cpu"), SceneError);
}
