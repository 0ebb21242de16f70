#pragma once
// Internal to core/src/scene: the allowed ranges of the scene keys (one table shared by the
// loader and validate_scene, documented in data/scenes/README.md) and message formatting.
#include <climits>
#include <set>
#include <string>
#include <vector>

#include "sph/scene/scene_loader.hpp"

namespace sph::scene_rules {

/// An interval of allowed values; open ends are strict inequalities.
struct Bound {
  double lo, hi;
  bool lo_open, hi_open;
};

constexpr Bound closed(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Bound left_open(double lo, double hi) { return {lo, hi, true, false}; }
constexpr Bound open(double lo, double hi) { return {lo, hi, true, true}; }

// names: the default output folder runs/<name>-YYYYmmdd-HHMMSS[-N] must fit a file name
// (NAME_MAX = 255 bytes on Linux file systems), with room for the stamp and a suffix.
inline constexpr std::size_t kMaxNameLength = 200;
// material (TJ-1 defaults: paper Table 2)
inline constexpr Bound kDensity = left_open(0, 20000);
inline constexpr Bound kYoungs = left_open(0, 1e12);
inline constexpr Bound kPoisson = open(-1, 0.5);       // K > 0 and G > 0, Eqs. (4)-(5)
inline constexpr Bound kFriction = open(0, 90);
inline constexpr Bound kCohesion = closed(0, 1e9);
inline constexpr Bound kDilatancy = closed(0, 90);     // upper end is friction_angle_deg (cross rule)
// numerics
inline constexpr Bound kSpacing = left_open(0, 1);
inline constexpr Bound kSmoothingRatio = closed(1, 3);
inline constexpr Bound kCfl = left_open(0, 1);
inline constexpr Bound kForceFactor = left_open(0, 10);
inline constexpr Bound kViscosity = closed(0, 10);
inline constexpr Bound kStressEpsilon = closed(0, 1);
inline constexpr Bound kStressExponent = left_open(0, 10);
inline constexpr Bound kRepulsionStrength = closed(0, 1e8);  // m^2/s^2: D ~ v_max^2 (Bui et al. 2008)
inline constexpr Bound kGravity = closed(0, 100);
// initial_state
inline constexpr Bound kK0 = closed(0, 2);
inline constexpr Bound kSettlingDuration = closed(0, 10);
inline constexpr Bound kSettlingDamping = closed(0, 1e6);
// domain
inline constexpr Bound kBedSize = left_open(0, 100);
inline constexpr double kBedMinSpacings = 4;           // each side >= 4 dp
inline constexpr Bound kLayers = closed(1, 50);        // explicit wall_layers / particle_layers
// bodies
inline constexpr std::size_t kMaxBodies = 16;
inline constexpr Bound kBodyLength = left_open(0, 100);
inline constexpr Bound kMass = left_open(0, 1e6);
inline constexpr Bound kGap = closed(0, 100);
inline constexpr Bound kVelocity = closed(-1000, 1000);
inline constexpr Bound kAngularVelocity = closed(-1e4, 1e4);
inline constexpr std::size_t kMaxPads = 16;
inline constexpr Bound kPadOffset = closed(-100, 100);
inline constexpr double kDiameterMinSpacings = 8;      // diameter_m >= 8 dp
inline constexpr double kHeightMinSpacings = 4;        // height_m >= 4 dp
// run (integers; Scene stores them as int, hence INT_MAX for max_steps)
inline constexpr Bound kEndTime = left_open(0, 100);
inline constexpr Bound kTimeseriesEvery = closed(1, 1e9);
inline constexpr Bound kSnapshotEvery = closed(0, 1e9);
inline constexpr Bound kMaxSteps = closed(0, INT_MAX);
inline constexpr Bound kProgressEvery = closed(1, 3600);
inline constexpr Bound kCheckpointEverySteps = closed(0, 1e9);
inline constexpr Bound kCheckpointEveryWall = closed(0, 1e6);
inline constexpr Bound kCheckpointsKept = closed(1, 100);
inline constexpr Bound kRunawaySpeed = closed(0, 1e9);

bool in_bound(double v, const Bound& b);
/// Shortest decimal that reads back to v, with a plain exponent: 1e6, 2.5e-7, 0.002.
std::string format_number(double v);
/// Six significant digits, for values computed from the scene (2h, distances, limits).
std::string format_approx(double v);
/// "0 < mass_kg <= 1e6".
std::string bound_text(const std::string& name, const Bound& b);
/// "value -1 is out of range; allowed: 0 < mass_kg <= 1e6" (`extra` appended to the range).
std::string range_message(const std::string& name, double v, const Bound& b, const std::string& extra = "");
/// The key with its last component removed: "a.b[2]" -> "a.b" -> "a" -> "".
std::string parent_key(const std::string& key);
/// The last component of a dotted key: "bodies[0].mass_kg" -> "mass_kg".
std::string leaf_name(const std::string& key);
/// "" or "; did you mean 'x'?" for the closest candidate within edit distance 2.
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates);
/// Scene names and body names: non-empty, [A-Za-z0-9._-]+.
bool valid_name(const std::string& s);
/// `v` rounded up in its third significant digit, as text: advice ("at least 0.0123") that holds.
std::string format_at_least(double v);

/// Range and cross-field checks of a built Scene, in key order. Keys in `skip` (already
/// reported by the loader) are not checked again, nor are rules that depend on them.
std::vector<SceneIssue> scene_issues(const Scene& scene, const std::set<std::string>& skip);

/// The file name used in messages about `scene`.
std::string scene_file(const Scene& scene);

}  // namespace sph::scene_rules
