// Single-material-point verification of the Drucker-Prager update against SPEC.md §4
// (TJ-1: E = 3 MPa, nu = 0.33, phi = 40 deg, c = 700 Pa, psi = 0, rho = 1202 kg/m^3).
//
// Sign convention of the code: tension positive. SPEC §4 quotes p and q compression positive:
//   p = -I1/3,  q = sigma_1 - sigma_3 (compression positive) = sigma_lateral - sigma_axial here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "compare.hpp"
#include "material_point.hpp"
#include "sph/physics/drucker_prager.hpp"
#include "sph/physics/material.hpp"
#include "sph/physics/tensor.hpp"
#include "tolerances.hpp"

namespace {

namespace tol = sph::verification::tol;
using sph::DpMatching;
using sph::verification::drive_material_point;
using sph::verification::MaterialPointHistory;
using sph::verification::relative_close;
using sph::verification::StressControl;
using sph::verification::within_abs;
using Sym = sph::Sym3<double>;
using Mat = sph::Mat3<double>;
using Material = sph::DruckerPragerMaterial<double>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kE = 3.0e6, kNu = 0.33, kPhi = 40.0 * kPi / 180.0, kC = 700.0, kRho = 1202.0;

Material tj1(DpMatching matching = DpMatching::triaxial_compression, double psi = 0.0) {
  return sph::make_drucker_prager(kE, kNu, kPhi, kC, psi, matching);
}
/// TJ-1 elasticity with a cohesion so large that nothing yields.
Material elastic_tj1() { return sph::make_drucker_prager(kE, kNu, kPhi, 1e12, 0.0, DpMatching::triaxial_compression); }

Mat simple_shear(double gamma_dot) {  // v_x = gamma_dot * y  =>  L_xy = dv_x/dy = gamma_dot
  Mat L;
  L.m[0][1] = gamma_dot;
  return L;
}

double sqrt_j2(const Sym& s) { return std::sqrt(sph::j2_of_deviator(sph::deviator(s))); }

double max_abs_diff(const Sym& a, const Sym& b) {
  return std::max({std::fabs(a.xx - b.xx), std::fabs(a.yy - b.yy), std::fabs(a.zz - b.zz), std::fabs(a.xy - b.xy),
                   std::fabs(a.yz - b.yz), std::fabs(a.xz - b.xz)});
}

/// Every step's plastic work is non-negative, up to the round-off of the scaling-back term
/// (sigma : C^-1 : (trial - final) is a difference of O(|sigma|^2 / 2G) quantities).
void expect_nonnegative_plastic_work(const MaterialPointHistory& h, const Material& m) {
  for (std::size_t k = 1; k < h.states.size(); ++k) {
    const double s = std::max(sqrt_j2(h.states[k].stress), std::fabs(h.states[k].stress.trace()));
    const double energy_scale = s * s / (2.0 * m.shear_modulus);
    ASSERT_GE(h.states[k].plastic_work_step, -tol::kDoubleManyUlps * energy_scale) << "step " << k;
  }
}

/// Every state is admissible: f <= yield_tolerance.
void expect_admissible(const MaterialPointHistory& h, const Material& m) {
  for (std::size_t k = 0; k < h.states.size(); ++k) {
    ASSERT_LE(h.states[k].yield_value, sph::yield_tolerance(h.states[k].stress, m)) << "step " << k;
  }
}

// -------------------------------------------------------------------------------------------
// Derived constants (SPEC §1, §4)
// -------------------------------------------------------------------------------------------

TEST(DruckerPragerConstants, Tj1DerivedConstants) {
  const Material m = tj1();
  EXPECT_TRUE(within_abs(m.shear_modulus / 1e6, 1.1278, tol::printed_digits(4)));
  EXPECT_TRUE(within_abs(m.bulk_modulus / 1e6, 2.9412, tol::printed_digits(4)));
  EXPECT_TRUE(within_abs((m.bulk_modulus + 4.0 * m.shear_modulus / 3.0) / 1e6, 4.4449, tol::printed_digits(4)));
  EXPECT_TRUE(within_abs(m.alpha_phi, 0.31487, tol::printed_digits(5)));
  EXPECT_TRUE(within_abs(m.k_c, 788.03, tol::printed_digits(2)));
  EXPECT_EQ(m.alpha_psi, 0.0);  // psi = 0 default (SPEC §1)
  EXPECT_TRUE(within_abs(sph::p_wave_speed(m, kRho), 60.81, tol::printed_digits(2)));
  // Closed forms (4)-(5), (12)-(14).
  const double s = std::sin(kPhi);
  EXPECT_TRUE(relative_close(m.shear_modulus, kE / (2.0 * (1.0 + kNu)), tol::kDoubleFewUlps));
  EXPECT_TRUE(relative_close(m.bulk_modulus, kE / (3.0 * (1.0 - 2.0 * kNu)), tol::kDoubleFewUlps));
  EXPECT_TRUE(relative_close(m.alpha_phi, 2.0 * s / (std::sqrt(3.0) * (3.0 - s)), tol::kDoubleFewUlps));
  EXPECT_TRUE(relative_close(m.k_c, 6.0 * kC * std::cos(kPhi) / (std::sqrt(3.0) * (3.0 - s)), tol::kDoubleFewUlps));
}

TEST(DruckerPragerConstants, PlaneStrainMatching) {
  const Material m = tj1(DpMatching::plane_strain);
  EXPECT_TRUE(within_abs(m.alpha_phi, 0.20088, tol::printed_digits(5)));
  EXPECT_TRUE(within_abs(m.k_c, 502.73, tol::printed_digits(2)));
}

TEST(DruckerPragerConstants, ApexSharedByAllMatchings) {
  // SPEC §1: all matchings share the apex I1 = k_c / alpha_phi = 2502.7 Pa (= 3 c cot(phi)).
  for (const DpMatching mt : {DpMatching::triaxial_compression, DpMatching::triaxial_extension, DpMatching::plane_strain}) {
    const Material m = tj1(mt);
    EXPECT_TRUE(within_abs(m.apex_i1(), 2502.7, tol::printed_digits(1))) << int(mt);
    EXPECT_TRUE(relative_close(m.apex_i1(), 3.0 * kC / std::tan(kPhi), tol::kDoubleFewUlps)) << int(mt);
  }
}

TEST(DruckerPragerConstants, AssociatedFlowSetsAlphaPsiEqualAlphaPhi) {
  const Material m = tj1(DpMatching::triaxial_compression, kPhi);
  EXPECT_EQ(m.alpha_psi, m.alpha_phi);
}

// -------------------------------------------------------------------------------------------
// Elastic Jaumann simple shear
// -------------------------------------------------------------------------------------------

struct ShearErrors {
  double tau, sxx;
};

/// Elastic simple shear to gamma = 1 in n steps; errors against tau = G sin(gamma),
/// sigma_xx = -sigma_yy = G (1 - cos gamma) (relative to G).
ShearErrors elastic_shear_errors(int n) {
  const Material m = elastic_tj1();
  const double gamma = 1.0, gamma_dot = 2.0;
  const auto h = drive_material_point(m, Sym{}, simple_shear(gamma_dot), gamma / gamma_dot / n, n);
  const Sym& s = h.back().stress;
  const double G = m.shear_modulus;
  return {std::fabs(s.xy - G * std::sin(gamma)) / G, std::fabs(s.xx - G * (1.0 - std::cos(gamma))) / G};
}

TEST(ElasticSimpleShear, JaumannClosedFormAtGammaOne) {
  // SPEC §4: tau = G sin(gamma), sigma_xx = -sigma_yy = G (1 - cos gamma); at gamma = 1,
  // tau = 0.8415 G and |sigma_xx| = 0.4597 G. Sign: with w = (L - L^T)/2 and the Jaumann term
  // (w sigma - sigma w), d sigma_xx/dt = 2 w_xy sigma_xy = gamma_dot tau > 0: sigma_xx is tensile.
  const Material m = elastic_tj1();
  const double G = m.shear_modulus;
  const int n = 1000;
  const auto h = drive_material_point(m, Sym{}, simple_shear(1.0), 1.0 / n, n);
  const Sym& s = h.back().stress;
  EXPECT_TRUE(relative_close(s.xy, G * std::sin(1.0), tol::kSpecConstitutive));
  EXPECT_TRUE(relative_close(s.xx, G * (1.0 - std::cos(1.0)), tol::kSpecConstitutive));
  EXPECT_TRUE(relative_close(s.yy, -G * (1.0 - std::cos(1.0)), tol::kSpecConstitutive));
  EXPECT_TRUE(within_abs(s.xy / G, 0.8415, tol::printed_digits(4)));
  EXPECT_TRUE(within_abs(std::fabs(s.xx) / G, 0.4597, tol::printed_digits(4)));
  // Out-of-plane components stay zero; no plastic strain.
  EXPECT_TRUE(within_abs(s.zz, 0.0, tol::kDoubleManyUlps * G));
  EXPECT_EQ(s.xz, 0.0);
  EXPECT_EQ(s.yz, 0.0);
  EXPECT_EQ(h.back().plastic_strain, 0.0);
  // Along the path too (every 100 steps).
  for (int k = 100; k <= n; k += 100) {
    const double g = k * 1.0 / n;
    EXPECT_TRUE(relative_close(h.states[static_cast<std::size_t>(k)].stress.xy, G * std::sin(g), tol::kSpecConstitutive));
    EXPECT_TRUE(
        relative_close(h.states[static_cast<std::size_t>(k)].stress.xx, G * (1.0 - std::cos(g)), tol::kSpecConstitutive));
  }
}

TEST(ElasticSimpleShear, SecondOrderInTimeStep) {
  // The update integrates the rate with the midpoint rule: the error at fixed gamma falls as dt^2.
  const int ns[] = {10, 20, 40, 80};
  ShearErrors e[4];
  for (int i = 0; i < 4; ++i) e[i] = elastic_shear_errors(ns[i]);
  for (int i = 0; i + 1 < 4; ++i) {
    const double order_tau = std::log2(e[i].tau / e[i + 1].tau);
    const double order_sxx = std::log2(e[i].sxx / e[i + 1].sxx);
    EXPECT_GT(order_tau, tol::kSecondOrderMin) << "n = " << ns[i] << " -> " << ns[i + 1];
    EXPECT_GT(order_sxx, tol::kSecondOrderMin) << "n = " << ns[i] << " -> " << ns[i + 1];
  }
}

// -------------------------------------------------------------------------------------------
// Drucker-Prager simple shear from an isotropic state
// -------------------------------------------------------------------------------------------

constexpr double kP0 = 1.0e4;  // isotropic compression p0 = 10 kPa

struct ShearRun {
  Material m;
  MaterialPointHistory h;
  double gamma_y;  // tau_y / G
  double dgamma;   // shear increment per step
  double tau_at(double gamma) const {  // tau at the recorded step nearest to gamma
    const std::size_t k = static_cast<std::size_t>(std::lround(gamma / dgamma));
    return h.states[k].stress.xy;
  }
  const sph::verification::MaterialPointState& at(double gamma) const {
    return h.states[static_cast<std::size_t>(std::lround(gamma / dgamma))];
  }
};

ShearRun dp_shear(const Material& m, double gamma_end_over_gamma_y, int steps_per_gamma_y) {
  const double tau_y = m.k_c + 3.0 * m.alpha_phi * kP0;
  const double gamma_y = tau_y / m.shear_modulus;
  const double dgamma = gamma_y / steps_per_gamma_y;
  const int n = static_cast<int>(std::lround(gamma_end_over_gamma_y * steps_per_gamma_y));
  const double gamma_dot = 10.0;  // rate-independent model: only dgamma = gamma_dot dt matters
  ShearRun r{m, drive_material_point(m, Sym::identity(-kP0), simple_shear(gamma_dot), dgamma / gamma_dot, n),
             gamma_y, dgamma};
  return r;
}

TEST(DpSimpleShear, YieldAtClosedFormThenPlateau) {
  // SPEC §4: yield at tau_y = k_c + 3 alpha_phi p0, then a plateau (dtau/dgamma = 0) for psi = 0:
  // I1 = -3 p0 stays fixed (tr L = 0 and no plastic dilation), so the cone radius is fixed.
  const ShearRun r = dp_shear(tj1(), 10.0, 400);
  const Material& m = r.m;
  const double tau_y = m.k_c + 3.0 * m.alpha_phi * kP0;
  // Elastic branch: tau = G sin(gamma) before yield.
  EXPECT_TRUE(relative_close(r.tau_at(0.5 * r.gamma_y), m.shear_modulus * std::sin(0.5 * r.gamma_y), tol::kSpecConstitutive));
  EXPECT_EQ(r.at(0.9 * r.gamma_y).plastic_strain, 0.0);
  // First plastic step: at gamma_y, with tau = tau_y.
  std::size_t first = 0;
  for (std::size_t k = 1; k < r.h.states.size() && first == 0; ++k)
    if (r.h.states[k].plastic_strain_increment > 0.0) first = k;
  ASSERT_GT(first, 0u);
  EXPECT_TRUE(relative_close(static_cast<double>(first) * r.dgamma, r.gamma_y, tol::kSpecConstitutive));
  EXPECT_TRUE(relative_close(r.h.states[first].stress.xy, tau_y, tol::kSpecConstitutive));
  // Plateau over 1.5 .. 10 gamma_y.
  for (const double g : {1.5, 2.0, 4.0, 6.0, 8.0, 10.0})
    EXPECT_TRUE(relative_close(r.tau_at(g * r.gamma_y), tau_y, tol::kSpecConstitutive)) << "gamma/gamma_y = " << g;
  const double slope = (r.tau_at(10.0 * r.gamma_y) - r.tau_at(2.0 * r.gamma_y)) / (8.0 * r.gamma_y);
  EXPECT_TRUE(within_abs(slope / m.shear_modulus, 0.0, tol::kSpecConstitutive));
  // Pressure unchanged.
  EXPECT_TRUE(relative_close(r.h.back().stress.trace(), -3.0 * kP0, tol::kDoubleManyUlps));
  expect_admissible(r.h, m);
  expect_nonnegative_plastic_work(r.h, m);
}

TEST(DpSimpleShear, PlasticStrainAndWorkOnThePlateau) {
  // Well past yield the deviatoric strain increment is all plastic: de_p = de (de_xy = dgamma/2),
  // so d eps_p_bar = sqrt(2/3 de_p:de_p) = sqrt(2/3 * 2 (dgamma/2)^2) = dgamma / sqrt(3), and the
  // plastic work is sigma : de_p = 2 tau_y (dgamma/2) = tau_y dgamma.
  const ShearRun r = dp_shear(tj1(), 10.0, 400);
  const double tau_y = r.m.k_c + 3.0 * r.m.alpha_phi * kP0;
  const double g0 = 4.0 * r.gamma_y, g1 = 10.0 * r.gamma_y;
  const double deps = r.at(g1).plastic_strain - r.at(g0).plastic_strain;
  EXPECT_TRUE(relative_close(deps, (g1 - g0) / std::sqrt(3.0), tol::kPlateauPlasticStrain));
  const double dw = r.at(g1).plastic_work - r.at(g0).plastic_work;
  EXPECT_TRUE(relative_close(dw, tau_y * (g1 - g0), tol::kPlateauPlasticStrain));
  // Before yield there is neither plastic strain nor plastic work.
  EXPECT_EQ(r.at(0.9 * r.gamma_y).plastic_work, 0.0);
}

TEST(DpSimpleShear, AssociatedFlowPostYieldSlope) {
  // SPEC §4: with alpha_psi = alpha_phi the post-yield slope is G 9K a_phi a_psi / (G + 9K a_phi a_psi).
  // Why: simple shear keeps the volume fixed (tr L = 0), but associated flow dilates at the rate
  // 3 a_psi lambda_dot. The dilation is constrained, so the elastic volumetric strain rate is
  // -3 a_psi lambda_dot and the mean stress changes at dI1/dt = -9 K a_psi lambda_dot: the pressure
  // rises and the cone widens, d sqrt(J2)/dt = -a_phi dI1/dt = 9 K a_phi a_psi lambda_dot. On the
  // other hand d tau/dt = G (gamma_dot - lambda_dot). Equating the two (consistency) gives
  // lambda_dot = G gamma_dot / (G + 9 K a_phi a_psi) and the slope above; and
  // dp/dgamma = 3 K a_psi G / (G + 9 K a_phi a_psi) for p = -I1/3.
  const ShearRun r = dp_shear(tj1(DpMatching::triaxial_compression, kPhi), 4.0, 400);
  const Material& m = r.m;
  const double G = m.shear_modulus, H = 9.0 * m.bulk_modulus * m.alpha_phi * m.alpha_psi;
  const double g0 = 1.5 * r.gamma_y, g1 = 3.0 * r.gamma_y;
  const double slope = (r.tau_at(g1) - r.tau_at(g0)) / (g1 - g0);
  EXPECT_TRUE(relative_close(slope, G * H / (G + H), tol::kSpecConstitutive));
  const double dp_dgamma = -(r.at(g1).stress.trace() - r.at(g0).stress.trace()) / 3.0 / (g1 - g0);
  EXPECT_TRUE(relative_close(dp_dgamma, 3.0 * m.bulk_modulus * m.alpha_psi * G / (G + H), tol::kSpecConstitutive));
  expect_admissible(r.h, m);
  expect_nonnegative_plastic_work(r.h, m);
}

// -------------------------------------------------------------------------------------------
// Drained triaxial compression (mixed control)
// -------------------------------------------------------------------------------------------

struct TriaxialCase {
  double sigma3;  // confining pressure (compression positive), Pa
  double q_spec;  // SPEC §4 q_f, Pa
  double q_printed_tol;  // half a unit of the last printed digit, Pa
};

/// q_f = (3 a_phi sigma3 + k_c) / (1/sqrt3 - a_phi) (SPEC §4).
double q_failure(const Material& m, double sigma3) {
  return (3.0 * m.alpha_phi * sigma3 + m.k_c) / (1.0 / std::sqrt(3.0) - m.alpha_phi);
}

void run_triaxial(const Material& m, const TriaxialCase& c) {
  const double qf = q_failure(m, c.sigma3);
  // The closed form reproduces SPEC's printed q_f.
  EXPECT_TRUE(within_abs(qf, c.q_spec, c.q_printed_tol)) << "sigma3 = " << c.sigma3;

  // Axial (z) compression at a prescribed rate to 3x the elastic strain at failure, lateral
  // stresses held at -sigma3.
  const double eps_end = 3.0 * qf / kE;
  const int n = 3000;
  const double rate = 1.0;
  Mat L;
  L.m[2][2] = -rate;
  L.m[0][0] = L.m[1][1] = kNu * rate;  // first guess (elastic)
  const auto h = drive_material_point(m, Sym::identity(-c.sigma3), L, eps_end / rate / n, n,
                                      StressControl::lateral(-c.sigma3), tol::kMaterialPointSolve);
  ASSERT_TRUE(h.all_converged()) << "sigma3 = " << c.sigma3;
  EXPECT_LT(h.max_residual(), tol::kMaterialPointSolve);
  auto q_of = [](const Sym& s) { return s.xx - s.zz; };  // sigma_1 - sigma_3, compression positive
  // Lateral stresses held.
  for (const auto& s : h.states) {
    ASSERT_TRUE(within_abs(s.stress.xx, -c.sigma3, tol::kMaterialPointSolve * std::max(c.sigma3, qf + c.sigma3)));
    ASSERT_TRUE(within_abs(s.stress.yy, -c.sigma3, tol::kMaterialPointSolve * std::max(c.sigma3, qf + c.sigma3)));
  }
  // Elastic branch: dq/d eps_axial = E (Young's modulus) under constant lateral stress.
  const std::size_t k_el = static_cast<std::size_t>(n / 6);  // eps = qf/(2E): half-way to failure
  EXPECT_TRUE(relative_close(q_of(h.states[k_el].stress), kE * -h.states[k_el].strain.zz, tol::kSpecConstitutive))
      << "sigma3 = " << c.sigma3;
  // Failure: q reaches q_f and stays there.
  EXPECT_TRUE(relative_close(q_of(h.back().stress), c.q_spec, tol::kSpecConstitutive)) << "sigma3 = " << c.sigma3;
  EXPECT_TRUE(relative_close(q_of(h.back().stress), qf, tol::kSpecConstitutive)) << "sigma3 = " << c.sigma3;
  EXPECT_TRUE(relative_close(q_of(h.states[static_cast<std::size_t>(2 * n / 3)].stress), qf, tol::kSpecConstitutive));
  EXPECT_GT(h.back().plastic_strain, 0.0);
  expect_admissible(h, m);
  expect_nonnegative_plastic_work(h, m);
}

TEST(DrainedTriaxial, OuterConeEqualsMohrCoulomb) {
  // SPEC §4: sigma3 = 1 / 10 / 100 kPa gives q_f = 6601 Pa / 38 991 Pa / 362.9 kPa.
  const Material m = tj1(DpMatching::triaxial_compression);
  run_triaxial(m, {1e3, 6601.0, tol::printed_digits(0)});
  run_triaxial(m, {1e4, 38991.0, tol::printed_digits(0)});
  run_triaxial(m, {1e5, 362.9e3, 1e3 * tol::printed_digits(1)});
  // Mohr-Coulomb: sigma1 = sigma3 (1 + sin phi)/(1 - sin phi) + 2 c cos phi / (1 - sin phi).
  const double s = std::sin(kPhi);
  for (const double s3 : {1e3, 1e4, 1e5}) {
    const double q_mc = s3 * (1.0 + s) / (1.0 - s) + 2.0 * kC * std::cos(kPhi) / (1.0 - s) - s3;
    EXPECT_TRUE(relative_close(q_failure(m, s3), q_mc, tol::kDoubleManyUlps)) << s3;
  }
}

TEST(DrainedTriaxial, PlaneStrainCone) {
  // SPEC §4: plane-strain cone 2936 Pa / 17 342 Pa / 161.4 kPa.
  const Material m = tj1(DpMatching::plane_strain);
  run_triaxial(m, {1e3, 2936.0, tol::printed_digits(0)});
  run_triaxial(m, {1e4, 17342.0, tol::printed_digits(0)});
  run_triaxial(m, {1e5, 161.4e3, 1e3 * tol::printed_digits(1)});
}

// -------------------------------------------------------------------------------------------
// Isotropic extension past the apex
// -------------------------------------------------------------------------------------------

TEST(IsotropicExtension, ReturnsToApexExactly) {
  // SPEC §4: isotropic extension past the apex returns to I1 = 2502.7 Pa exactly.
  for (const DpMatching mt : {DpMatching::triaxial_compression, DpMatching::plane_strain}) {
    const Material m = tj1(mt);
    const double p_start = 1e3;  // from isotropic compression of 1 kPa
    const double eps_vol_end = 2.0 * (m.apex_i1() + 3.0 * p_start) / m.bulk_modulus;  // twice what reaches the apex
    const int n = 200;
    Mat L;
    L.m[0][0] = L.m[1][1] = L.m[2][2] = 1.0 / 3.0;  // tr L = 1
    const auto h = drive_material_point(m, Sym::identity(-p_start), L, eps_vol_end / n, n);
    const Sym& s = h.back().stress;
    EXPECT_TRUE(within_abs(s.trace(), 2502.7, tol::printed_digits(1))) << int(mt);
    EXPECT_TRUE(relative_close(s.trace(), m.apex_i1(), tol::kDoubleFewUlps)) << int(mt);
    EXPECT_TRUE(within_abs(sqrt_j2(s), 0.0, tol::kDoubleFewUlps * m.apex_i1())) << int(mt);
    EXPECT_LE(h.back().yield_value, sph::yield_tolerance(s, m)) << int(mt);
    EXPECT_GT(h.back().plastic_work, 0.0);  // the tension cut dissipates
    expect_admissible(h, m);
    // Before the apex it is elastic: I1 = -3 p0 + 3 K eps_vol (eps_vol = tr of the strain).
    const std::size_t k = static_cast<std::size_t>(n / 8);
    EXPECT_TRUE(relative_close(h.states[k].stress.trace(), -3.0 * p_start + 3.0 * m.bulk_modulus * h.states[k].strain.trace(),
                               tol::kSpecConstitutive));
  }
}

TEST(IsotropicExtension, NoSpuriousDeviatoricPlasticFlowAtApex) {
  // On an isotropic path the deviator is zero, so the plastic flow past the apex is purely
  // volumetric: the equivalent deviatoric plastic strain eps_p_bar stays 0 (SPEC §1 definition:
  // de_p = lambda_dot dt s/(2 sqrt J2) + (s_trial - s)/(2G), both terms vanish with s), and the
  // plastic work of every step is >= 0 (the tension cut dissipates I1_apex tr(d)/(9K) > 0).
  for (const DpMatching mt : {DpMatching::triaxial_compression, DpMatching::plane_strain}) {
    const Material m = tj1(mt);
    const double p_start = 1e3;
    const double eps_vol_end = 2.0 * (m.apex_i1() + 3.0 * p_start) / m.bulk_modulus;
    const int n = 200;
    Mat L;
    L.m[0][0] = L.m[1][1] = L.m[2][2] = 1.0 / 3.0;
    const auto h = drive_material_point(m, Sym::identity(-p_start), L, eps_vol_end / n, n);
    // Round-off bound: the deviator of an isotropic tensor is eps |I1| at most, i.e. a strain of
    // eps |I1| / (2G) per step.
    EXPECT_TRUE(within_abs(h.back().plastic_strain, 0.0, n * tol::kDoubleManyUlps * m.apex_i1() / m.shear_modulus))
        << "matching " << int(mt);
    expect_nonnegative_plastic_work(h, m);
  }
}

TEST(IsotropicExtension, PlasticWorkPastApexIsApexMeanStressTimesVolumeStrain) {
  // Once the apex is reached the stress stays there (I1 = k_c / a_phi), so the elastic strain no
  // longer changes and all further volumetric strain is plastic, whatever the dilatancy: the
  // plastic work is W = (I1_apex / 3) (eps_v - eps_v,apex), eps_v,apex = (I1_apex + 3 p0) / (3K).
  // With psi = 0 the tension cut alone carries it (exact to round-off); with psi > 0 the plastic
  // multiplier carries part of it (sigma : lambda_dot dt a_psi I), evaluated at the midpoint
  // stress, which is first order in dt (0.07 % at 2000 steps).
  for (const double psi : {0.0, kPhi}) {
    for (const DpMatching mt : {DpMatching::triaxial_compression, DpMatching::plane_strain}) {
      const Material m = tj1(mt, psi);
      const double p_start = 1e3;
      const double eps_vol_apex = (m.apex_i1() + 3.0 * p_start) / (3.0 * m.bulk_modulus);
      const double eps_vol_end = 2.0 * eps_vol_apex;
      const int n = 2000;
      Mat L;
      L.m[0][0] = L.m[1][1] = L.m[2][2] = 1.0 / 3.0;
      const auto h = drive_material_point(m, Sym::identity(-p_start), L, eps_vol_end / n, n);
      const double expected = m.apex_i1() / 3.0 * (h.back().strain.trace() - eps_vol_apex);
      EXPECT_TRUE(relative_close(h.back().plastic_work, expected, tol::kSpecConstitutive))
          << "psi = " << psi << ", matching " << int(mt);
    }
  }
}

// -------------------------------------------------------------------------------------------
// Oedometer (uniaxial strain)
// -------------------------------------------------------------------------------------------

TEST(Oedometer, LateralRatioAndNoYield) {
  // SPEC §4: sigma_h / sigma_v = nu / (1 - nu) = 0.4925 and it never yields.
  const Material m = tj1();
  const int n = 500;
  Mat L;
  L.m[2][2] = -1.0;
  const auto h = drive_material_point(m, Sym{}, L, 0.05 / n, n);  // to 5 % axial strain
  for (std::size_t k = 1; k < h.states.size(); ++k) {
    const Sym& s = h.states[k].stress;
    ASSERT_TRUE(relative_close(s.xx / s.zz, kNu / (1.0 - kNu), tol::kSpecConstitutive)) << k;
    ASSERT_TRUE(within_abs(s.yy / s.zz, 0.4925, tol::printed_digits(4))) << k;
    ASSERT_LT(h.states[k].yield_value, 0.0) << k;
    ASSERT_EQ(h.states[k].plastic_strain, 0.0) << k;
  }
  // sigma_v = (K + 4G/3) eps: the constrained modulus, 4.4449 MPa.
  EXPECT_TRUE(relative_close(h.back().stress.zz, -(m.bulk_modulus + 4.0 * m.shear_modulus / 3.0) * 0.05,
                             tol::kSpecConstitutive));
}

// -------------------------------------------------------------------------------------------
// return_to_yield_surface on random inadmissible stresses
// -------------------------------------------------------------------------------------------

struct Rng {  // splitmix64: portable and deterministic
  std::uint64_t s;
  double uniform(double lo, double hi) {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
  }
};

/// cos(3 theta) = (3 sqrt3 / 2) J3 / J2^(3/2), the Lode angle of a deviator.
double cos_3_lode(const Sym& s) {
  const double j3 = s.xx * (s.yy * s.zz - s.yz * s.yz) - s.xy * (s.xy * s.zz - s.yz * s.xz) +
                    s.xz * (s.xy * s.yz - s.yy * s.xz);
  const double j2 = sph::j2_of_deviator(s);
  return 1.5 * std::sqrt(3.0) * j3 / (j2 * std::sqrt(j2));
}

TEST(ReturnToYieldSurface, RandomInadmissibleStresses) {
  Rng rng{12345};
  for (const Material& m : {tj1(), tj1(DpMatching::plane_strain), tj1(DpMatching::triaxial_compression, kPhi)}) {
    int scaled = 0, cracked = 0;
    for (int n = 0; n < 20000; ++n) {
      const Sym in{rng.uniform(-3e4, 5e3), rng.uniform(-3e4, 5e3), rng.uniform(-3e4, 5e3),
                   rng.uniform(-1e4, 1e4), rng.uniform(-1e4, 1e4), rng.uniform(-1e4, 1e4)};
      const Sym out = sph::return_to_yield_surface(in, m);
      const double scale = m.k_c + std::fabs(m.alpha_phi * in.trace()) + sqrt_j2(in);
      if (sph::yield_function(in, m) <= 0.0) {  // admissible: untouched
        ASSERT_EQ(max_abs_diff(in, out), 0.0) << n;
        continue;
      }
      ASSERT_LE(sph::yield_function(out, m), sph::yield_tolerance(out, m)) << n;
      if (-m.alpha_phi * in.trace() + m.k_c >= 0.0) {
        // (b) scaling back only: on the surface, same I1, same deviator direction and Lode angle.
        ++scaled;
        ASSERT_TRUE(within_abs(sph::yield_function(out, m), 0.0, tol::kDoubleManyUlps * scale)) << n;
        ASSERT_TRUE(within_abs(out.trace(), in.trace(), tol::kDoubleFewUlps * scale)) << n;
        const Sym si = sph::deviator(in), so = sph::deviator(out);
        const double ni = std::sqrt(sph::ddot(si, si)), no = std::sqrt(sph::ddot(so, so));
        ASSERT_GT(no, 0.0) << n;
        // The deviator of the result carries the round-off of its mean stress, eps |I1|, so the
        // direction is known to eps (|I1| + |s|) / |s| (large only close to the apex).
        const double dir_tol = tol::kDoubleManyUlps * (std::fabs(out.trace()) + no) / no;
        ASSERT_TRUE(within_abs(max_abs_diff((1.0 / ni) * si, (1.0 / no) * so), 0.0, dir_tol)) << n;
        ASSERT_TRUE(within_abs(cos_3_lode(so), cos_3_lode(si), dir_tol)) << n;
      } else {
        // (a) tension cracking: back to the apex.
        ++cracked;
        ASSERT_TRUE(relative_close(out.trace(), m.apex_i1(), tol::kDoubleFewUlps)) << n;
        ASSERT_TRUE(within_abs(sqrt_j2(out), 0.0, tol::kDoubleManyUlps * scale)) << n;
      }
    }
    // Both branches were exercised.
    EXPECT_GT(scaled, 1000);
    EXPECT_GT(cracked, 100);
  }
}

}  // namespace
