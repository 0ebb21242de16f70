// run.stop_when in scene files (data/scenes/README.md, run table): its defaults, a valid block,
// the resolved scene's copy, unknown keys, wrong types, out-of-range values and the gravity rule,
// with messages naming the file, the key and the allowed range.
#include <gtest/gtest.h>

#include <string>

#include "scene_test_helpers.hpp"
#include "sph/scene/scene_loader.hpp"

namespace sph {
namespace {

using scene_test::expect_single;
using scene_test::issues_of;
using scene_test::kMinimal;
using scene_test::with;

/// kMinimal with `block` (the lines of run.stop_when, indented by four) under run.
std::string with_stop_when(const std::string& block) {
  return with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  stop_when:\n" + block);
}

TEST(SceneStopWhen, OffByDefaultWithTheMeasuredThresholds) {
  const Scene s = load_scene_from_string(kMinimal, "test.yaml");
  const StopWhenParams& w = s.run.stop_when;
  EXPECT_FALSE(w.at_rest);
  EXPECT_FALSE(w.free_flight);
  EXPECT_FALSE(w.enabled());
  EXPECT_EQ(w.rest_window_s, StopWhenParams{}.rest_window_s);
  EXPECT_EQ(w.rest_speed_m_s, StopWhenParams{}.rest_speed_m_s);
  EXPECT_EQ(w.rest_force_ratio, StopWhenParams{}.rest_force_ratio);
  EXPECT_EQ(w.flight_window_s, StopWhenParams{}.flight_window_s);
  EXPECT_EQ(w.flight_force_ratio, StopWhenParams{}.flight_force_ratio);
  // An empty block is the defaults too.
  const Scene e = load_scene_from_string(with_stop_when(""), "test.yaml");
  EXPECT_FALSE(e.run.stop_when.enabled());
}

TEST(SceneStopWhen, EveryKeyIsRead) {
  const Scene s = load_scene_from_string(with_stop_when("    at_rest: true\n    free_flight: false\n"
                                                        "    rest_window_s: 0.03\n    rest_speed_m_s: 0.002\n"
                                                        "    rest_force_ratio: 0.2\n    flight_window_s: 0.004\n"
                                                        "    flight_force_ratio: 0.05\n"),
                                         "test.yaml");
  const StopWhenParams& w = s.run.stop_when;
  EXPECT_TRUE(w.at_rest);
  EXPECT_FALSE(w.free_flight);
  EXPECT_EQ(w.rest_window_s, 0.03);
  EXPECT_EQ(w.rest_speed_m_s, 0.002);
  EXPECT_EQ(w.rest_force_ratio, 0.2);
  EXPECT_EQ(w.flight_window_s, 0.004);
  EXPECT_EQ(w.flight_force_ratio, 0.05);
  // Flow style too, and the YAML 1.2 spellings of the booleans.
  const Scene f = load_scene_from_string(
      with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  stop_when: {at_rest: False, free_flight: TRUE}\n"),
      "test.yaml");
  EXPECT_FALSE(f.run.stop_when.at_rest);
  EXPECT_TRUE(f.run.stop_when.free_flight);
}

TEST(SceneStopWhen, TheResolvedSceneHoldsItAndReadsBack) {
  Scene s = load_scene_from_string(kMinimal, "test.yaml");
  std::string text = resolved_scene_yaml(s);
  for (const char* line : {"  stop_when:\n", "    at_rest: false\n", "    free_flight: false\n", "    rest_window_s: ",
                           "    rest_speed_m_s: ", "    rest_force_ratio: ", "    flight_window_s: ",
                           "    flight_force_ratio: "})
    EXPECT_NE(text.find(line), std::string::npos) << line << " in\n" << text;
  s.run.stop_when = {true, true, 0.0123, 0.00456, 0.25, 0.0078, 0.333};
  const Scene back = load_scene_from_string(resolved_scene_yaml(s), "resolved.yaml");
  const StopWhenParams& w = back.run.stop_when;
  EXPECT_TRUE(w.at_rest);
  EXPECT_TRUE(w.free_flight);
  EXPECT_EQ(w.rest_window_s, 0.0123);
  EXPECT_EQ(w.rest_speed_m_s, 0.00456);
  EXPECT_EQ(w.rest_force_ratio, 0.25);
  EXPECT_EQ(w.flight_window_s, 0.0078);
  EXPECT_EQ(w.flight_force_ratio, 0.333);
  EXPECT_EQ(resolved_scene_yaml(back), resolved_scene_yaml(s));
}

TEST(SceneStopWhen, UnknownKeysAreRefusedWithTheAllowedOnes) {
  expect_single(with_stop_when("    at_rst: true\n"), "run.stop_when.at_rst",
                "unknown key 'at_rst'; allowed keys here: at_rest, free_flight, rest_window_s, rest_speed_m_s, "
                "rest_force_ratio, flight_window_s, flight_force_ratio; did you mean 'at_rest'?");
  expect_single(with_stop_when("    window_s: 0.01\n"), "run.stop_when.window_s", "unknown key 'window_s'");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  stop_whenn: {at_rest: true}\n"),
                "run.stop_whenn", "did you mean 'stop_when'?");
}

TEST(SceneStopWhen, WrongTypes) {
  expect_single(with_stop_when("    at_rest: yes\n"), "run.stop_when.at_rest", "expected true or false, got");
  expect_single(with_stop_when("    free_flight: 1\n"), "run.stop_when.free_flight",
                "expected true or false, got the number 1");
  expect_single(with_stop_when("    at_rest: \"true\"\n"), "run.stop_when.at_rest",
                "expected true or false, got the quoted string \"true\"");
  expect_single(with_stop_when("    rest_window_s: true\n"), "run.stop_when.rest_window_s", "expected a number");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  stop_when: true\n"), "run.stop_when",
                "expected a map with the keys at_rest, free_flight");
}

TEST(SceneStopWhen, OutOfRangeMessagesNameTheFileTheKeyAndTheRange) {
  expect_single(with_stop_when("    rest_window_s: 0\n"), "run.stop_when.rest_window_s",
                "value 0 is out of range; allowed: 0 < rest_window_s <= 100");
  expect_single(with_stop_when("    flight_window_s: 101\n"), "run.stop_when.flight_window_s",
                "value 101 is out of range; allowed: 0 < flight_window_s <= 100");
  expect_single(with_stop_when("    rest_speed_m_s: -0.001\n"), "run.stop_when.rest_speed_m_s",
                "value -0.001 is out of range; allowed: 0 < rest_speed_m_s <= 1000");
  expect_single(with_stop_when("    rest_force_ratio: 1.5\n"), "run.stop_when.rest_force_ratio",
                "value 1.5 is out of range; allowed: 0 < rest_force_ratio <= 1");
  expect_single(with_stop_when("    flight_force_ratio: 0\n"), "run.stop_when.flight_force_ratio",
                "value 0 is out of range; allowed: 0 < flight_force_ratio <= 1");
  expect_single(with_stop_when("    flight_force_ratio: .nan\n"), "run.stop_when.flight_force_ratio",
                "must be a finite number");
  // The whole message: file, key, value and range on one line.
  try {
    load_scene_from_string(with_stop_when("    rest_force_ratio: 2\n"), "scene.yaml");
    ADD_FAILURE() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              "scene.yaml: run.stop_when.rest_force_ratio: value 2 is out of range; allowed: 0 < rest_force_ratio <= 1");
  }
  // Every bad key at once, in file order.
  const auto issues = issues_of(with_stop_when("    rest_window_s: -1\n    rest_speed_m_s: 0\n"
                                               "    flight_window_s: 0\n    flight_force_ratio: 3\n"));
  ASSERT_EQ(issues.size(), 4u) << scene_test::dump(issues);
  EXPECT_EQ(issues[0].key, "run.stop_when.rest_window_s");
  EXPECT_EQ(issues[3].key, "run.stop_when.flight_force_ratio");
  // The ends of the ranges are allowed.
  const Scene s = load_scene_from_string(with_stop_when("    rest_window_s: 100\n    rest_force_ratio: 1\n"
                                                        "    flight_force_ratio: 1\n    rest_speed_m_s: 1000\n"),
                                         "test.yaml");
  EXPECT_EQ(s.run.stop_when.rest_window_s, 100);
}

TEST(SceneStopWhen, NeedsGravityOnlyWhenOn) {
  const std::string weightless = with("  particle_spacing_m: 0.005\n", "  particle_spacing_m: 0.005\n  gravity_m_s2: 0\n");
  expect_single(with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  stop_when: {free_flight: true}\n", weightless),
                "run.stop_when", "need numerics.gravity_m_s2 > 0");
  EXPECT_NO_THROW(load_scene_from_string(
      with("  end_time_s: 0.05\n", "  end_time_s: 0.05\n  stop_when: {rest_window_s: 0.01}\n", weightless), "t.yaml"));
}

}  // namespace
}  // namespace sph
