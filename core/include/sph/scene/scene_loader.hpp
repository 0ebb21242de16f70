#pragma once
// Reading, validating and writing scene files (YAML, yaml-cpp).
//
// Validation happens before any allocation. Every problem is reported with the file, the
// dotted key path (e.g. "bodies[0].mass_kg") and the allowed range or values; all problems
// of a file are collected and reported together.
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/scene/scene.hpp"

namespace sph {

struct SceneIssue {
  std::string key;      ///< dotted path, "" for the whole file
  std::string message;  ///< what is wrong and what is allowed
};

/// Thrown by the loader; what() is the full human-readable report, one line per issue:
///   "<file>: <key>: <message>"
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, std::vector<SceneIssue> issues);
  const std::string& file() const { return file_; }
  const std::vector<SceneIssue>& issues() const { return issues_; }

 private:
  std::string file_;
  std::vector<SceneIssue> issues_;
};

/// Loads and validates a scene file. Throws SceneError.
Scene load_scene(const std::string& path);
/// Same, from YAML text; `source_name` is used in messages.
Scene load_scene_from_string(const std::string& yaml_text, const std::string& source_name);

/// Checks the cross-field rules (body inside the bed, dp small against the body, wall
/// layers filling the kernel support, ...) of an already-built Scene, e.g. the built-in
/// default. Throws SceneError.
void validate_scene(const Scene& scene);

/// Checks that the run fits in memory: estimated particles x bytes_per_particle against
/// available_bytes. Throws SceneError naming numerics.particle_spacing_m and domain.bed_size_m.
void check_memory(const Scene& scene, double bytes_per_particle, double available_bytes,
                  const std::string& engine_name);

/// The resolved scene (every key, defaults filled) as YAML text that load_scene_from_string
/// reads back to an identical Scene.
std::string resolved_scene_yaml(const Scene& scene);

}  // namespace sph
