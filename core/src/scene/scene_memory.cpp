// Memory budget of a run, checked before any particle is allocated.
#include <cmath>
#include <cstdio>

#include "scene_rules.hpp"
#include "sph/particles/generate.hpp"
#include "sph/scene/scene_memory.hpp"

namespace sph {

namespace {
constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

std::string three_digits(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}
std::string gib(double bytes) { return three_digits(bytes / kGiB) + " GiB"; }
/// A byte count per particle as a whole number ("1638", not "1638.3088553239998").
std::string whole_bytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", bytes);
  return buf;
}
}  // namespace

void check_memory_for_count(const Scene& scene, std::size_t particle_count, double bytes_per_particle,
                            double available_bytes, const std::string& engine_name) {
  const double estimate = static_cast<double>(particle_count) * bytes_per_particle;
  if (!(estimate > available_bytes)) return;
  const double dp = scene.numerics.particle_spacing_m;
  const double fit = dp * std::cbrt(estimate / available_bytes);
  throw SceneError(scene_rules::scene_file(scene),
                   {{"numerics.particle_spacing_m",
                     "the run needs about " + std::to_string(particle_count) + " particles x " +
                         whole_bytes(bytes_per_particle) + " bytes = " + gib(estimate) +
                         ", more than the " + gib(available_bytes) + " available to engine '" + engine_name +
                         "'; increase particle_spacing_m to at least " + scene_rules::format_at_least(fit) +
                         " (now " + scene_rules::format_number(dp) + ") or reduce domain.bed_size_m"}});
}

void check_memory(const Scene& scene, double bytes_per_particle, double available_bytes,
                  const std::string& engine_name) {
  check_memory_for_count(scene, count_particles(scene).total(), bytes_per_particle, available_bytes, engine_name);
}

}  // namespace sph
