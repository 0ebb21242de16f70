// Eigen-decomposition of symmetric 3x3 tensors (eigen_sym3.hpp), artificial stress and
// artificial viscosity (artificial_terms.hpp, paper Eqs. 18-20) and the momentum pair term
// (pair_terms.hpp, Eq. 16).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "compare.hpp"
#include "sph/physics/artificial_terms.hpp"
#include "sph/physics/eigen_sym3.hpp"
#include "sph/physics/kernels.hpp"
#include "sph/physics/pair_terms.hpp"
#include "sph/physics/tensor.hpp"
#include "tolerances.hpp"

namespace {

namespace tol = sph::verification::tol;
using sph::verification::relative_close;
using sph::verification::within_abs;
using Sym = sph::Sym3<double>;

/// Deterministic, portable generator (splitmix64), uniform doubles in [lo, hi).
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
  }
};

using M3 = std::array<std::array<double, 3>, 3>;

/// Rotation matrix about unit axis n by angle t (Rodrigues).
M3 rotation(std::array<double, 3> n, double t) {
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (double& c : n) c /= len;
  const double c = std::cos(t), s = std::sin(t), C = 1.0 - c;
  return {{{c + n[0] * n[0] * C, n[0] * n[1] * C - n[2] * s, n[0] * n[2] * C + n[1] * s},
           {n[1] * n[0] * C + n[2] * s, c + n[1] * n[1] * C, n[1] * n[2] * C - n[0] * s},
           {n[2] * n[0] * C - n[1] * s, n[2] * n[1] * C + n[0] * s, c + n[2] * n[2] * C}}};
}

/// Q diag(d) Q^T as a Sym3.
Sym rotated_diagonal(const M3& Q, std::array<double, 3> d) {
  M3 a{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) a[r][c] += Q[r][k] * d[k] * Q[c][k];
  return {a[0][0], a[1][1], a[2][2], 0.5 * (a[0][1] + a[1][0]), 0.5 * (a[1][2] + a[2][1]), 0.5 * (a[0][2] + a[2][0])};
}

double max_abs(const Sym& s) {
  return std::max({std::fabs(s.xx), std::fabs(s.yy), std::fabs(s.zz), std::fabs(s.xy), std::fabs(s.yz),
                   std::fabs(s.xz)});
}

/// max |(A V - V diag(lambda))_ij| and max |(V^T V - I)_ij|.
void residuals(const Sym& A, const sph::SymEigen3<double>& e, double& eig_res, double& orth_res) {
  eig_res = 0.0;
  orth_res = 0.0;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      double av = 0.0;
      for (int c = 0; c < 3; ++c) av += A(r, c) * e.vector[c][k];
      eig_res = std::max(eig_res, std::fabs(av - e.vector[r][k] * e.value[k]));
      double vtv = 0.0;
      for (int c = 0; c < 3; ++c) vtv += e.vector[c][r] * e.vector[c][k];
      orth_res = std::max(orth_res, std::fabs(vtv - (r == k ? 1.0 : 0.0)));
    }
}

std::array<double, 3> sorted_values(const sph::SymEigen3<double>& e) {
  std::array<double, 3> v{e.value[0], e.value[1], e.value[2]};
  std::sort(v.begin(), v.end());
  return v;
}

// -------------------------------------------------------------------------------------------
// eigen_decompose
// -------------------------------------------------------------------------------------------

TEST(EigenSym3, RandomSymmetricTensors) {
  Rng rng(20241);
  for (int n = 0; n < 5000; ++n) {
    const double scale = std::pow(10.0, rng.uniform(-6.0, 8.0));
    const Sym A{scale * rng.uniform(-1, 1), scale * rng.uniform(-1, 1), scale * rng.uniform(-1, 1),
                scale * rng.uniform(-1, 1), scale * rng.uniform(-1, 1), scale * rng.uniform(-1, 1)};
    const auto e = sph::eigen_decompose(A);
    double eig_res = 0.0, orth_res = 0.0;
    residuals(A, e, eig_res, orth_res);
    const double norm_a = max_abs(A);
    ASSERT_TRUE(within_abs(eig_res / norm_a, 0.0, tol::kEigenResidual)) << "sample " << n;
    ASSERT_TRUE(within_abs(orth_res, 0.0, tol::kEigenResidual)) << "sample " << n;
    // Recomposition V diag(lambda) V^T returns A; the trace is the sum of eigenvalues.
    const Sym back = sph::recompose(e, e.value);
    ASSERT_TRUE(within_abs(max_abs(back - A) / norm_a, 0.0, tol::kEigenResidual)) << "sample " << n;
    ASSERT_TRUE(within_abs(e.value[0] + e.value[1] + e.value[2], A.trace(), tol::kEigenResidual * norm_a));
  }
}

TEST(EigenSym3, KnownSpectrumUnderRandomRotations) {
  Rng rng(7);
  const std::array<std::array<double, 3>, 5> spectra{{{{-8e3, -5e3, 3e3}},
                                                      {{2.0, 2.0, 5.0}},       // double eigenvalue
                                                      {{-1.0, 4.0, 4.0}},      // double eigenvalue
                                                      {{1.0, 1.0 + 1e-10, 2.0}},  // nearly double
                                                      {{3.0, 3.0, 3.0}}}};     // triple
  for (const auto& d : spectra) {
    for (int n = 0; n < 200; ++n) {
      const M3 Q = rotation({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}, rng.uniform(0.0, 6.3));
      const Sym A = rotated_diagonal(Q, d);
      const auto e = sph::eigen_decompose(A);
      double eig_res = 0.0, orth_res = 0.0;
      residuals(A, e, eig_res, orth_res);
      const double norm_d = std::max({std::fabs(d[0]), std::fabs(d[1]), std::fabs(d[2])});
      EXPECT_TRUE(within_abs(eig_res / norm_d, 0.0, tol::kEigenResidual));
      EXPECT_TRUE(within_abs(orth_res, 0.0, tol::kEigenResidual));
      const auto v = sorted_values(e);
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(within_abs(v[k], d[k], tol::kEigenResidual * norm_d)) << k;
    }
  }
}

TEST(EigenSym3, DiagonalInputIsExact) {
  const Sym A{-3.5, 7.25, 0.0, 0.0, 0.0, 0.0};
  const auto e = sph::eigen_decompose(A);
  EXPECT_EQ(e.value[0], -3.5);
  EXPECT_EQ(e.value[1], 7.25);
  EXPECT_EQ(e.value[2], 0.0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(e.vector[r][c], r == c ? 1.0 : 0.0);
  const auto z = sph::eigen_decompose(Sym{});
  for (int k = 0; k < 3; ++k) EXPECT_EQ(z.value[k], 0.0);
}

TEST(EigenSym3, FloatInstantiation) {
  const M3 Q = rotation({1.0, 2.0, 3.0}, 0.7);
  const Sym A = rotated_diagonal(Q, {-8e3, -5e3, 3e3});
  const sph::Sym3<float> Af{float(A.xx), float(A.yy), float(A.zz), float(A.xy), float(A.yz), float(A.xz)};
  const auto e = sph::eigen_decompose(Af);
  std::array<double, 3> v{double(e.value[0]), double(e.value[1]), double(e.value[2])};
  std::sort(v.begin(), v.end());
  // Input rounding and the Jacobi sweeps in float: a few tens of eps_f of ||A||.
  const double expected[3] = {-8e3, -5e3, 3e3};
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(within_abs(v[k], expected[k], tol::kFloatManyUlps * 8e3)) << k;
}

// -------------------------------------------------------------------------------------------
// Artificial stress (Eq. 20): R'_a = -eps sigma'_a / rho^2 for tensile principal values only.
// -------------------------------------------------------------------------------------------

constexpr double kRho = 1202.0;
constexpr double kEpsilon = 0.3;  // SPEC §1

TEST(ArtificialStress, ZeroForCompressiveStates) {
  Rng rng(99);
  EXPECT_EQ(max_abs(sph::artificial_stress(Sym{}, kRho, kEpsilon)), 0.0);
  for (int n = 0; n < 2000; ++n) {
    const M3 Q = rotation({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}, rng.uniform(0.0, 6.3));
    const Sym s = rotated_diagonal(Q, {-rng.uniform(1.0, 1e4), -rng.uniform(1.0, 1e4), -rng.uniform(0.0, 1e4)});
    ASSERT_EQ(max_abs(sph::artificial_stress(s, kRho, kEpsilon)), 0.0) << "sample " << n;
  }
}

TEST(ArtificialStress, OneTensilePrincipalValue) {
  // Principal values (+3, -5, -8) kPa in a frame rotated by a known rotation Q: only the tensile
  // direction n = Q e_0 contributes, R = -eps 3000 / rho^2 n n^T.
  const M3 Q = rotation({1.0, 2.0, 3.0}, 0.7);
  const Sym s = rotated_diagonal(Q, {3e3, -5e3, -8e3});
  const Sym expected = rotated_diagonal(Q, {-kEpsilon * 3e3 / (kRho * kRho), 0.0, 0.0});
  const Sym r = sph::artificial_stress(s, kRho, kEpsilon);
  const double scale = kEpsilon * 8e3 / (kRho * kRho);
  EXPECT_TRUE(within_abs(max_abs(r - expected) / scale, 0.0, tol::kEigenResidual));
  EXPECT_GT(max_abs(expected), 0.1 * scale);  // the test tensor is not trivially zero
}

TEST(ArtificialStress, TwoTensileAndAllTensile) {
  const M3 Q = rotation({-0.3, 0.5, 1.0}, 2.1);
  const double scale = kEpsilon * 8e3 / (kRho * kRho);
  {
    const Sym s = rotated_diagonal(Q, {3e3, 1e3, -8e3});
    const Sym expected = rotated_diagonal(Q, {-kEpsilon * 3e3 / (kRho * kRho), -kEpsilon * 1e3 / (kRho * kRho), 0.0});
    EXPECT_TRUE(within_abs(max_abs(sph::artificial_stress(s, kRho, kEpsilon) - expected) / scale, 0.0,
                           tol::kEigenResidual));
  }
  {
    const Sym s = rotated_diagonal(Q, {3e3, 1e3, 8e3});
    const Sym expected = (-kEpsilon / (kRho * kRho)) * s;
    EXPECT_TRUE(within_abs(max_abs(sph::artificial_stress(s, kRho, kEpsilon) - expected) / scale, 0.0,
                           tol::kEigenResidual));
  }
}

TEST(ArtificialStress, TensileEigenvalueHiddenBehindNegativeDiagonal) {
  // All diagonal entries negative but a tensile principal value: [[-1, 2, 0], [2, -1, 0], [0, 0, -1]] kPa
  // has eigenvalues +1 (along (1,1,0)/sqrt2), -3 and -1 kPa.
  const Sym s{-1e3, -1e3, -1e3, 2e3, 0.0, 0.0};
  const double a = -kEpsilon * 1e3 / (kRho * kRho);  // R = a n n^T, n = (1,1,0)/sqrt2
  const Sym expected{0.5 * a, 0.5 * a, 0.0, 0.5 * a, 0.0, 0.0};
  EXPECT_TRUE(within_abs(max_abs(sph::artificial_stress(s, kRho, kEpsilon) - expected) / std::fabs(a), 0.0,
                         tol::kEigenResidual));
}

TEST(ArtificialStress, FactorIsRatioToThePowerN) {
  // F_ij^n with F = W(r)/W(dp), n = 2.25 (SPEC §1); at r = dp it is exactly 1, outside the support 0,
  // and at r = 0 it is (W(0)/W(dp))^n, W(0)/W(dp) = 2.24 at h = 1.7 dp (SPEC §4).
  const double dp = 2e-3;
  const sph::HyperbolicKernel<double> k(1.7 * dp);
  const double inv_w_dp = 1.0 / k.value(dp);
  EXPECT_TRUE(relative_close(sph::artificial_stress_factor(k.value(dp), inv_w_dp, 2.25), 1.0, tol::kDoubleFewUlps));
  EXPECT_EQ(sph::artificial_stress_factor(k.value(2.0 * k.h), inv_w_dp, 2.25), 0.0);
  const double ratio = k.value(0.0) * inv_w_dp;
  EXPECT_TRUE(within_abs(ratio, 2.24, tol::printed_digits(2)));
  EXPECT_TRUE(
      relative_close(sph::artificial_stress_factor(k.value(0.0), inv_w_dp, 2.25), std::pow(ratio, 2.25), tol::kDoubleFewUlps));
}

// -------------------------------------------------------------------------------------------
// Artificial viscosity (Eq. 18)
// -------------------------------------------------------------------------------------------

TEST(ArtificialViscosity, ZeroWhenSeparatingOrSliding) {
  const double h = 3.4e-3, c = 60.81, rho = 1202.0;
  EXPECT_EQ(sph::artificial_viscosity(+1e-4, 4e-6, h, c, rho, 0.1, 0.0), 0.0);  // separating
  EXPECT_EQ(sph::artificial_viscosity(0.0, 4e-6, h, c, rho, 0.1, 0.0), 0.0);    // sliding past
  EXPECT_EQ(sph::artificial_viscosity(+1e-4, 4e-6, h, c, rho, 0.1, 2.0), 0.0);  // with beta
}

TEST(ArtificialViscosity, ClosedFormWhenApproaching) {
  // x_ij = (2 mm, 0, 0), v_ij = (-0.5, 0, 0) m/s: v.x = -1e-3 m^2/s, r^2 = 4e-6 m^2, h = 3.4 mm,
  // mu = h v.x / (r^2 + 0.01 h^2) = 3.4e-3 * -1e-3 / (4e-6 + 1.156e-7) = -8.26077e-4 m/s.
  const double h = 3.4e-3, c = 60.81, rho = 1202.0;
  const double mu = -3.4e-6 / 4.1156e-6;
  const double alpha = 0.1;
  EXPECT_TRUE(relative_close(sph::artificial_viscosity(-1e-3, 4e-6, h, c, rho, alpha, 0.0), -alpha * c * mu / rho,
                             tol::kDoubleFewUlps));
  EXPECT_GT(sph::artificial_viscosity(-1e-3, 4e-6, h, c, rho, alpha, 0.0), 0.0);  // resists approach
  const double beta = 2.0;
  EXPECT_TRUE(relative_close(sph::artificial_viscosity(-1e-3, 4e-6, h, c, rho, alpha, beta),
                             (-alpha * c * mu + beta * mu * mu) / rho, tol::kDoubleFewUlps));
}

// -------------------------------------------------------------------------------------------
// Momentum pair term (Eq. 16)
// -------------------------------------------------------------------------------------------

sph::MomentumPoint<double> random_point(Rng& rng, sph::Vec3<double> x) {
  sph::MomentumPoint<double> p;
  p.position = x;
  p.velocity = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  p.density = 1202.0 * rng.uniform(0.95, 1.05);
  p.sound_speed = 60.81;
  p.stress = {rng.uniform(-2e4, 2e3), rng.uniform(-2e4, 2e3), rng.uniform(-2e4, 2e3),
              rng.uniform(-5e3, 5e3), rng.uniform(-5e3, 5e3), rng.uniform(-5e3, 5e3)};
  p.artificial_stress = sph::artificial_stress(p.stress, p.density, 0.3);
  return p;
}

TEST(MomentumPair, ActionEqualsReaction) {
  // SPEC §4: momentum conserved to round-off, which needs m_i a_ij = -m_j a_ji for every pair.
  Rng rng(3);
  const double dp = 2e-3;
  const sph::HyperbolicKernel<double> k(1.7 * dp);
  sph::MomentumParameters<double> prm{k.h, 0.1, 0.0, 2.25, 1.0 / k.value(dp)};
  for (int n = 0; n < 500; ++n) {
    const sph::Vec3<double> xi{rng.uniform(0, 0.1), rng.uniform(0, 0.1), rng.uniform(0, 0.1)};
    const sph::Vec3<double> dx{rng.uniform(-1, 1) * k.h, rng.uniform(-1, 1) * k.h, rng.uniform(-1, 1) * k.h};
    const auto pi = random_point(rng, xi);
    const auto pj = random_point(rng, xi + dx);
    const double mi = 1202.0 * dp * dp * dp * rng.uniform(0.9, 1.1), mj = 1202.0 * dp * dp * dp * rng.uniform(0.9, 1.1);
    const sph::Vec3<double> xij = pi.position - pj.position;
    const double r = sph::norm(xij);
    const sph::Vec3<double> gij = k.gradient_factor(r) * xij;
    const sph::Vec3<double> gji = k.gradient_factor(r) * (pj.position - pi.position);
    const auto aij = sph::momentum_pair(pi, pj, mj, k.value(r), gij, prm);
    const auto aji = sph::momentum_pair(pj, pi, mi, k.value(r), gji, prm);
    const sph::Vec3<double> sum = mi * aij.acceleration + mj * aji.acceleration;
    const double scale = mi * sph::norm(aij.acceleration);
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(within_abs(sum[c], 0.0, tol::kDoubleManyUlps * scale)) << n;
  }
}

TEST(MomentumPair, IsotropicPressureClosedForm) {
  // sigma = -p I on both particles, no viscosity (separating), no artificial stress (compressive):
  // a_i = m_j (-2p / (rho_i rho_j)) grad_i W_ij, i.e. repulsion along x_ij.
  const double dp = 2e-3, p = 1e4, rho = 1202.0, m = rho * dp * dp * dp;
  const sph::HyperbolicKernel<double> k(1.7 * dp);
  sph::MomentumParameters<double> prm{k.h, 0.1, 0.0, 2.25, 1.0 / k.value(dp)};
  sph::MomentumPoint<double> pi, pj;
  pi.position = {0.0, 0.0, 0.0};
  pj.position = {dp, 0.0, 0.0};
  pi.velocity = {-0.1, 0.0, 0.0};  // separating: v_ij . x_ij > 0
  pi.density = pj.density = rho;
  pi.sound_speed = pj.sound_speed = 60.81;
  pi.stress = pj.stress = Sym::identity(-p);
  const sph::Vec3<double> xij = pi.position - pj.position;
  const sph::Vec3<double> g = k.gradient_factor(dp) * xij;
  const auto a = sph::momentum_pair(pi, pj, m, k.value(dp), g, prm);
  EXPECT_TRUE(relative_close(a.acceleration.x, m * (-2.0 * p / (rho * rho)) * g.x, tol::kDoubleFewUlps));
  EXPECT_LT(a.acceleration.x, 0.0);  // pushed away from j (j is at +x)
  EXPECT_EQ(a.acceleration.y, 0.0);
  EXPECT_EQ(a.acceleration.z, 0.0);
  EXPECT_EQ(a.viscous_power, 0.0);
  EXPECT_EQ(a.artificial_stress_power, 0.0);
}

}  // namespace
