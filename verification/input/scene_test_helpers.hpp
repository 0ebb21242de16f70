#pragma once
// What the scene-input tests share: a minimal valid scene, text edits of it, and the issues a
// text produces.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sph/scene/scene_loader.hpp"

namespace sph::scene_test {

/// A valid scene with one default footpad; tests edit it with with().
inline const std::string kMinimal =
    "name: t\n"
    "numerics:\n"
    "  particle_spacing_m: 0.005\n"
    "domain:\n"
    "  bed_size_m: [0.25, 0.25, 0.12]\n"
    "bodies:\n"
    "  - name: footpad\n"
    "run:\n"
    "  end_time_s: 0.05\n";

/// kMinimal with the first occurrence of `from` replaced by `to`.
inline std::string with(const std::string& from, const std::string& to, std::string text = kMinimal) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in the scene text";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

inline std::vector<SceneIssue> issues_of(const std::string& yaml) {
  try {
    sph::load_scene_from_string(yaml, "test.yaml");
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), "test.yaml");
    return e.issues();
  }
  ADD_FAILURE() << "expected a SceneError for:\n" << yaml;
  return {};
}

inline std::string dump(const std::vector<SceneIssue>& issues) {
  std::string s;
  for (const auto& i : issues) s += "  [" + i.key + "] " + i.message + "\n";
  return s;
}

/// Exactly one issue, with this key and a message containing `text`.
inline void expect_single(const std::string& yaml, const std::string& key, const std::string& text) {
  const auto issues = issues_of(yaml);
  ASSERT_EQ(issues.size(), 1u) << dump(issues);
  EXPECT_EQ(issues[0].key, key) << dump(issues);
  EXPECT_NE(issues[0].message.find(text), std::string::npos) << "message: " << issues[0].message << "\nwanted: " << text;
}

}  // namespace sph::scene_test
