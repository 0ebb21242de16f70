// Issue 17 item 3, the first diagnosis apart from the impact: a single material point of TJ-1
// taken through an oedometer load-unload (uniaxial strain, lateral strains zero) from its
// geostatic state 5 cm down to the impact's stress scale rho0 c_p v0 (1202 kg/m^3 x 60.8 m/s x
// 4 m/s = 292 kPa) and back to its initial axial stress. How much volumetric strain the model
// keeps, and how much of the work put in it gives back, is what a rebound feeds on.
//
// What the model does, by its equations: Drucker-Prager has no cap, so compression alone never
// yields, and with dilatancy psi = 0 (SPEC default) even a yielding point's plastic flow is
// purely deviatoric (g = sqrt(J2) + alpha_psi I1, alpha_psi = 0): it keeps no volumetric strain.
// Measured here: from the geostatic state (K0 = 0.357) the oedometric stress ratio heads for
// nu / (1 - nu) = 0.49, away from the cone (which it meets in compression at the active ratio
// (1 - sin phi) / (1 + sin phi) = 0.22), so the whole cycle to 6.6 % axial strain is elastic and
// every joule put in comes back. Real regolith compacts (a cap, crushing): this model cannot.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "material_point.hpp"
#include "sph/physics/drucker_prager.hpp"
#include "sph/physics/material.hpp"
#include "tolerances.hpp"

namespace {

using Material = sph::DruckerPragerMaterial<double>;
using Sym = sph::Sym3<double>;
using Mat = sph::Mat3<double>;
namespace tol = sph::verification::tol;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRho = 1202.0, kG = 9.81, kDepth = 0.05, kV0 = 4.0;

struct Cycle {
  double loaded_strain = 0;    ///< axial (= volumetric) strain at the top of the load
  double residual_strain = 0;  ///< back at the initial axial stress
  double work_in = 0;          ///< J/m^3 put in while loading
  double work_out = 0;         ///< J/m^3 given back while unloading
  double plastic_work = 0;     ///< J/m^3 dissipated over the cycle
  double ratio_at_peak = 0;    ///< sigma_xx / sigma_zz at the top of the load
  bool yielded = false;
};

/// Axial strain steps of `step` (compression negative) from `stress` until sigma_zz crosses
/// `target` (loading: below, unloading: above); accumulates the work sigma_zz d eps_zz.
Cycle oedometer_cycle(const Material& m) {
  const double sv0 = -kRho * kG * kDepth;
  const double k0 = 1.0 - std::sin(40.0 * kPi / 180.0);  // Jaky, SPEC default
  const Sym initial{k0 * sv0, k0 * sv0, sv0, 0.0, 0.0, 0.0};
  const double p_wave = std::sqrt((m.bulk_modulus + 4.0 * m.shear_modulus / 3.0) / kRho);
  const double peak = -kRho * p_wave * kV0;
  const double d_eps = 1e-5;  // strain per step: 0.5 % of the load in about 670 steps
  Cycle c;
  Sym s = sph::return_to_yield_surface(initial, m);
  double strain = 0;
  auto step = [&](double sign) {
    Mat L;
    L.m[2][2] = sign;  // D_zz = sign x 1/s over dt = d_eps
    const sph::StressUpdate<double> u = sph::drucker_prager_update(s, L, d_eps, m);
    const double w = 0.5 * (s.zz + u.stress.zz) * sign * d_eps;
    s = u.stress;
    strain += sign * d_eps;
    c.plastic_work += u.plastic_work_density;
    c.yielded = c.yielded || u.plastic_strain_increment > 0.0;
    return w;
  };
  while (s.zz > peak) c.work_in += step(-1.0);
  c.loaded_strain = strain;
  c.ratio_at_peak = s.xx / s.zz;
  while (s.zz < sv0) c.work_out -= step(+1.0);
  c.residual_strain = strain;
  return c;
}

Material tj1(double psi_deg) {
  return sph::make_drucker_prager(3.0e6, 0.33, 40.0 * kPi / 180.0, 700.0, psi_deg * kPi / 180.0,
                                  sph::DpMatching::triaxial_compression);
}

TEST(OedometerCycle, WithoutDilatancyTheModelKeepsNoVolumetricStrainAndGivesTheWorkBack) {
  const Cycle c = oedometer_cycle(tj1(0.0));
  std::printf("oedometer cycle, psi = 0: loaded to axial strain %.4g (sigma_h / sigma_v %.4f at the top), residual "
              "%.3g (%.3g of it); work in %.4g J/m^3, given back %.4g J/m^3 (%.4f), plastic %.3g J/m^3; yielded: %s\n",
              c.loaded_strain, c.ratio_at_peak, c.residual_strain, c.residual_strain / c.loaded_strain, c.work_in,
              c.work_out, c.work_out / c.work_in, c.plastic_work, c.yielded ? "yes" : "no");
  EXPECT_LT(c.loaded_strain, -0.01) << "the load reaches the impact's stress";
  // No plastic volume change: back at the initial stress the point is back at its initial volume.
  EXPECT_LT(std::fabs(c.residual_strain), 2e-5) << "one strain step of the unloading's end";
  EXPECT_GT(c.work_out / c.work_in, 0.99) << "what a confined point stores it returns";
  EXPECT_FALSE(c.yielded) << "the oedometric path from the geostatic state stays inside the cone";
}

}  // namespace
