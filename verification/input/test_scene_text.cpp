// Scene input a user trips over (issue 14, items 5, 6 and 8): a byte-order mark, tabs, quotes
// not closed, control bytes, custom YAML tags, files that are not scenes or are too large,
// a fixed body given a velocity, names too long for an output folder, and beds whose particle
// count would overflow an integer.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <array>
#include <string>

#include "scene_test_helpers.hpp"
#include "sph/particles/generate.hpp"
#include "sph/scene/scene_loader.hpp"

namespace fs = std::filesystem;
using namespace sph;
using namespace sph::scene_test;

namespace {

/// A file in the test's temporary folder holding `text`; its path.
std::string write_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("sph-scene-text-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

std::string message_of(const std::string& path) {
  try {
    load_scene(path);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SceneText, AByteOrderMarkIsAllowed) {
  // The scene's first key directly after the mark: the case a comment line used to hide.
  const Scene s = load_scene_from_string("\xEF\xBB\xBF" + kMinimal, "bom.yaml");
  EXPECT_EQ(s.name, "t");
  // Only at the start: elsewhere the three bytes are part of a word.
  expect_single(with("name: t", "name: t\xEF\xBB\xBF"), "name", "is not a valid name");
}

TEST(SceneText, TabsInTheIndentationAreNamed) {
  expect_single(with("  particle_spacing_m", "\tparticle_spacing_m"), "",
                "line 3, column 1: a tab in the indentation; YAML indents with spaces only");
  expect_single(with("  - name: footpad", " \t- name: footpad"), "", "line 7, column 2: a tab in the indentation");
  // A tab after the indentation (between a key and its value) is YAML's business, and allowed.
  EXPECT_NO_THROW(load_scene_from_string(with("end_time_s: 0.05", "end_time_s:\t0.05"), "t.yaml"));
  // Blank lines too (yaml-cpp refuses them as well).
  expect_single(with("run:\n", "  \t\nrun:\n"), "", "line 8, column 3: a tab in the indentation");
}

TEST(SceneText, AQuoteNotClosedOnItsLineIsNamed) {
  expect_single(with("name: t", "name: \"t"), "", "line 1, column 7: the quoted value opened here is not closed on "
                                                  "this line (a missing \")");
  expect_single(with("  - name: footpad", "  - name: 'footpad"), "", "line 7, column 11: the quoted value");
  expect_single(with("[0.25, 0.25, 0.12]", "['0.25, 0.25, 0.12]"), "", "line 5, column 16");
  // Closed quotes, escapes, quotes inside plain words and inside comments are fine.
  for (const std::string& ok : {with("name: t", "name: \"t\""), with("name: t", "name: 't'  # it's"),
                                with("name: t", "name: \"t\" # \"")})
    EXPECT_NO_THROW(load_scene_from_string(ok, "t.yaml")) << ok;
  expect_single(with("  - name: footpad", "  - name: \"pad\\\"x\""), "bodies[0].name", "is not a valid name");
  expect_single(with("  - name: footpad", "  - name: 'pad''x'"), "bodies[0].name", "'pad'x' is not a valid name");
  expect_single(with("name: t", "name: it's"), "name", "'it's' is not a valid name");
}

TEST(SceneText, ControlBytesAreNotAScene) {
  expect_single(std::string("name: t\0\n", 9), "", "line 1, column 8: a control character (byte 0x00)");
  expect_single(with("name: t", "name: t\x1b"), "", "byte 0x1B");
}

TEST(SceneText, CustomTagsAreRefused) {
  expect_single(with("end_time_s: 0.05", "end_time_s: !s 0.05"), "run.end_time_s",
                "the YAML tag '!s' is not supported");
  expect_single(with("[0.25, 0.25, 0.12]", "[0.25, !m 0.25, 0.12]"), "domain.bed_size_m[1]", "the YAML tag '!m'");
  expect_single(with("run:\n", "run: !settings\n"), "run", "the YAML tag '!settings'");
  // The core schema's own tags name the value's type, as its plain form would.
  EXPECT_EQ(load_scene_from_string(with("end_time_s: 0.05", "end_time_s: !!float 0.05"), "t.yaml").run.end_time_s,
            0.05);
  EXPECT_EQ(load_scene_from_string(with("name: t", "name: !!str t"), "t.yaml").name, "t");
}

TEST(SceneText, FilesThatAreNotScenesAreRefusedUnread) {
  // /dev/zero never ends: at most the cap is read.
  const std::string zero = message_of("/dev/zero");
  EXPECT_NE(zero.find("/dev/zero: the file is larger than 1048576 bytes"), std::string::npos) << zero;
  // A file just over the cap, and one at it (a scene with a long comment).
  const std::string big = write_file("big.yaml", kMinimal + "#" + std::string(1 << 20, 'x') + "\n");
  EXPECT_NE(message_of(big).find("larger than 1048576 bytes"), std::string::npos);
  std::string at_cap = kMinimal + "#";
  at_cap += std::string((1u << 20) - at_cap.size() - 1, 'x') + "\n";
  ASSERT_EQ(at_cap.size(), 1u << 20);
  EXPECT_NO_THROW(load_scene(write_file("at-cap.yaml", at_cap)));
  EXPECT_NE(message_of("/dev/null").find("the file is empty"), std::string::npos);
}

TEST(SceneRules, AFixedBodyMayNotBeGivenAVelocity) {
  // Without a velocity a fixed body is at rest (the other motions' default is [0, 0, -4]).
  const std::string fixed = with("  - name: footpad\n", "  - name: footpad\n    motion: fixed\n");
  const std::array<double, 3> rest = {0, 0, 0};
  EXPECT_EQ(load_scene_from_string(fixed, "t.yaml").bodies[0].velocity_m_s, rest);
  EXPECT_NO_THROW(load_scene_from_string(with("motion: fixed\n", "motion: fixed\n    velocity_m_s: [0, 0, 0]\n",
                                              fixed), "t.yaml"));
  expect_single(with("motion: fixed\n", "motion: fixed\n    velocity_m_s: [0, 0, -4]\n", fixed),
                "bodies[0].velocity_m_s", "motion: fixed does not move; allowed: velocity_m_s = [0, 0, 0]");
  expect_single(with("motion: fixed\n", "motion: fixed\n    angular_velocity_rad_s: [0, 0, 1]\n", fixed),
                "bodies[0].angular_velocity_rad_s", "motion: fixed does not rotate");
}

TEST(SceneRules, NamesFitAnOutputFolder) {
  EXPECT_NO_THROW(load_scene_from_string(with("name: t", "name: " + std::string(200, 'n')), "t.yaml"));
  expect_single(with("name: t", "name: " + std::string(201, 'n')), "name",
                "a name of 201 characters; allowed: 1 to 200 characters");
  expect_single(with("name: t", "name: " + std::string(300, 'n')), "name", "a name of 300 characters");
}

TEST(SceneRules, ParticleCountsCannotOverflow) {
  // 1e27 and about 2^64 = 1.8e19 particles: refused with the count and a spacing that fits,
  // where the integer count used to wrap to a small number and call the scene valid.
  for (const auto& [bed, dp] : {std::pair<std::string, std::string>{"[100, 100, 100]", "1e-7"},
                                {"[26.2144, 26.2144, 26.2144]", "1e-5"}}) {
    const std::string text = with("[0.25, 0.25, 0.12]", bed, with("0.005", dp));
    const auto issues = issues_of(text);
    ASSERT_FALSE(issues.empty()) << text;
    const SceneIssue& last = issues.back();
    EXPECT_EQ(last.key, "numerics.particle_spacing_m") << dump(issues);
    EXPECT_NE(last.message.find("allowed: at most 2147483647"), std::string::npos) << last.message;
    EXPECT_NE(last.message.find("increase particle_spacing_m to at least"), std::string::npos) << last.message;
  }
  const std::string wide = with("[0.25, 0.25, 0.12]", "[100, 100, 100]", with("0.005", "1e-7"));
  const std::string message = issues_of(wide).back().message;
  EXPECT_NE(message.find("about 1e+27 particles"), std::string::npos) << message;
  // The advice fits: at the advised spacing the bound is under the limit.
  const std::string advised = message.substr(message.find("at least ") + 9);
  const double fit = std::stod(advised);
  Scene s;
  s.numerics.particle_spacing_m = fit;
  s.domain.bed_size_m = {100, 100, 100};
  EXPECT_LE(particle_count_bound(s), kMaxParticleCount) << fit;
  // count_particles itself refuses rather than wrapping, for a scene built without validation.
  s.numerics.particle_spacing_m = 1e-7;
  EXPECT_THROW(count_particles(s), std::overflow_error);
}

TEST(SceneRules, TheCountBoundIsExactForTheBedAndBoundsTheBodies) {
  const Scene s = load_scene_from_string(kMinimal, "t.yaml");
  const ParticleCounts c = count_particles(s);
  const double bound = particle_count_bound(s);
  EXPECT_GE(bound, static_cast<double>(c.total()));
  Scene bare = s;
  bare.bodies.clear();
  EXPECT_EQ(particle_count_bound(bare), static_cast<double>(count_particles(bare).total()));
}
