// Quantities derived from a scene's parameters.
#include <algorithm>
#include <cmath>

#include "sph/scene/scene.hpp"

namespace sph {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }

/// Layers needed to fill the kernel support: n * dp >= 2h (SPEC.md section 1, "Walls").
/// The 1e-9 keeps an exact multiple (e.g. h/dp = 1.5 -> 3 layers) from rounding up.
int layers_for_support(const Scene& s) {
  return static_cast<int>(std::ceil(2.0 * s.smoothing_length_m() / s.numerics.particle_spacing_m - 1e-9));
}
}  // namespace

int Scene::resolved_wall_layers() const { return domain.wall_layers > 0 ? domain.wall_layers : layers_for_support(*this); }

int Scene::resolved_body_layers(const BodyParams& b) const {
  return b.particle_layers > 0 ? b.particle_layers : layers_for_support(*this);
}

/// G and K from paper Eqs. (4)-(5); alpha_phi, k_c, alpha_psi from Eqs. (12)-(14) or the
/// matching chosen in the scene (SPEC.md section 1, "DP constants").
DruckerPragerMaterial<double> derived_material(const Scene& scene) {
  const MaterialParams& m = scene.material;
  return make_drucker_prager(m.youngs_modulus_pa, m.poisson_ratio, deg_to_rad(m.friction_angle_deg),
                             m.cohesion_pa, deg_to_rad(m.dilatancy_angle_deg), m.dp_matching);
}

BoundaryParameters<double> boundary_parameters(const Scene& scene) {
  const double rho0 = scene.material.density_kg_m3;
  const double c_p = DruckerPragerModel::wave_speed(derived_material(scene), rho0);
  return {rho0, c_p * c_p, {0.0, 0.0, -scene.numerics.gravity_m_s2}};
}

/// SPEC.md section 1, "Initial state": Jaky K0 = 1 - sin(phi) (default), or the elastic
/// oedometric ratio nu / (1 - nu), or a value given in the scene.
double resolved_k0(const Scene& scene) {
  switch (scene.initial_state.k0_rule) {
    case K0Rule::elastic: return scene.material.poisson_ratio / (1.0 - scene.material.poisson_ratio);
    case K0Rule::value: return scene.initial_state.k0_value;
    case K0Rule::jaky: break;
  }
  return 1.0 - std::sin(deg_to_rad(scene.material.friction_angle_deg));
}

FormulationTerms formulation_terms(const Scene& scene, bool specialise) {
  FormulationTerms t;
  t.artificial_stress = scene.numerics.artificial_stress_epsilon > 0;
  t.specialise = specialise;
  return t;
}

MirrorPlanes<double> mirror_planes(const Scene& scene) {
  MirrorPlanes<double> p;
  p.x = scene.domain.symmetry != DomainSymmetry::none;
  p.y = scene.domain.symmetry == DomainSymmetry::quarter;
  p.x0 = 0.5 * scene.domain.bed_size_m[0];
  p.y0 = 0.5 * scene.domain.bed_size_m[1];
  return p;
}

double resolved_runaway_speed(const Scene& scene) {
  if (scene.run.runaway_speed_m_s > 0) return scene.run.runaway_speed_m_s;
  double body_speed = 0;
  for (const BodyParams& b : scene.bodies)
    body_speed = std::max(body_speed, std::sqrt(b.velocity_m_s[0] * b.velocity_m_s[0] + b.velocity_m_s[1] * b.velocity_m_s[1] +
                                                b.velocity_m_s[2] * b.velocity_m_s[2]));
  return 100.0 * (p_wave_speed(derived_material(scene), scene.material.density_kg_m3) + body_speed);
}

}  // namespace sph
