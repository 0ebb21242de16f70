// Kernel verification (SPEC §1 "Kernel (17)" and §4 "Kernel"): normalisation, continuity,
// compact support, gradient against finite differences, the hyperbolic kernel's nonzero
// gradient at the origin, W(0)/W(dp), lattice sums, and float against double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "compare.hpp"
#include "quadrature.hpp"
#include "sph/physics/kernels.hpp"
#include "sph/physics/pair_terms.hpp"
#include "sph/physics/tensor.hpp"
#include "tolerances.hpp"

namespace {

namespace tol = sph::verification::tol;
using sph::verification::relative_close;
using sph::verification::within_abs;

constexpr double kPi = 3.14159265358979323846;


/// 4 pi int_0^{2h} r^2 W(r) dr, split at r = h (the break of the piecewise kernels).
template <class K>
double radial_integral(const K& k) {
  const sph::verification::GaussLegendre gl(16);
  auto f = [&](double r) { return 4.0 * kPi * r * r * k.value(r); };
  return gl.integrate(f, 0.0, k.h, 32) + gl.integrate(f, k.h, 2.0 * k.h, 32);
}

/// The float instantiation of a kernel type.
template <class K>
struct AsFloat;
template <template <class> class K>
struct AsFloat<K<double>> {
  using type = K<float>;
};

// Typed tests over the three kernels.
template <class K>
class KernelTest : public ::testing::Test {};
using KernelTypes =
    ::testing::Types<sph::HyperbolicKernel<double>, sph::CubicSplineKernel<double>, sph::WendlandC2Kernel<double>>;
/// Readable test names (and the third macro argument keeps clang -Wpedantic quiet).
struct KernelNames {
  template <class K>
  static std::string GetName(int) {
    if (std::is_same_v<K, sph::HyperbolicKernel<double>>) return "Hyperbolic";
    if (std::is_same_v<K, sph::CubicSplineKernel<double>>) return "CubicSpline";
    return "WendlandC2";
  }
};
TYPED_TEST_SUITE(KernelTest, KernelTypes, KernelNames);

const double kSmoothingLengths[] = {1.0, 2.0e-3 * 1.7, 0.37};

TYPED_TEST(KernelTest, NormalisedIn3D) {
  for (const double h : kSmoothingLengths) {
    const TypeParam k(h);
    EXPECT_TRUE(relative_close(radial_integral(k), 1.0, tol::kQuadrature)) << "h = " << h;
  }
}

TYPED_TEST(KernelTest, SupportIsTwoH) {
  for (const double h : kSmoothingLengths) {
    const TypeParam k(h);
    EXPECT_EQ(k.support_radius(), 2.0 * h);
    EXPECT_EQ(k.value(2.0 * h), 0.0);
    EXPECT_EQ(k.value(2.0 * h * (1.0 + 1e-12)), 0.0);
    EXPECT_EQ(k.value(3.0 * h), 0.0);
    EXPECT_EQ(k.value(100.0 * h), 0.0);
    EXPECT_EQ(k.gradient_factor(2.0 * h), 0.0);
    EXPECT_EQ(k.gradient_factor(2.5 * h), 0.0);
    EXPECT_EQ(k.dw_dq(2.0), 0.0);
    // W -> 0 continuously at q -> 2-: W(2 - d) = O(d^3) (O(d^4) for Wendland) << W(0).
    EXPECT_TRUE(within_abs(k.value(2.0 * h * (1.0 - 1e-6)), 0.0, tol::kDoubleManyUlps * k.value(0.0)));
  }
}

TYPED_TEST(KernelTest, ContinuousAtQEqualsOne) {
  // |W(1+d) - W(1-d)| <= 2 d h max|dW/dr| near q = 1 (Taylor) plus round-off; a jump between the
  // two polynomial pieces would be O(W(0)).
  for (const double h : kSmoothingLengths) {
    const TypeParam k(h);
    const double d = 1e-9;
    const double lo = k.value(h * (1.0 - d)), hi = k.value(h * (1.0 + d));
    const double slope = std::max(std::fabs(k.dw_dq(1.0 - d)), std::fabs(k.dw_dq(1.0 + d)));  // dW/dq
    EXPECT_TRUE(within_abs(lo, hi, 2.0 * d * slope * 1.01 + tol::kDoubleManyUlps * k.value(0.0))) << "h = " << h;
    // The derivative is continuous too (both pieces of each kernel are C1 at q = 1).
    EXPECT_TRUE(relative_close(k.dw_dq(1.0 - d), k.dw_dq(1.0 + d), tol::kFiniteDifferenceGradient))
        << "h = " << h;
  }
}

TYPED_TEST(KernelTest, GradientFactorMatchesFiniteDifference) {
  // gradient_factor(r) = (dW/dr) / r; central difference with step d = 1e-5 h.
  const double qs[] = {0.02, 0.1, 0.3, 0.55, 0.8, 0.97, 1.03, 1.3, 1.6, 1.9, 1.97};
  for (const double h : kSmoothingLengths) {
    const TypeParam k(h);
    const double d = 1e-5 * h;
    for (const double q : qs) {
      const double r = q * h;
      const double fd = (k.value(r + d) - k.value(r - d)) / (2.0 * d);
      EXPECT_TRUE(relative_close(k.gradient_factor(r) * r, fd, tol::kFiniteDifferenceGradient))
          << "h = " << h << ", q = " << q;
      EXPECT_TRUE(relative_close(k.dw_dq(q) / h, fd, tol::kFiniteDifferenceGradient)) << "h = " << h << ", q = " << q;
    }
  }
}

TYPED_TEST(KernelTest, FloatAgreesWithDouble) {
  using KD = TypeParam;
  using KF = typename AsFloat<KD>::type;
  for (const double h : kSmoothingLengths) {
    const float hf = static_cast<float>(h);
    const KF kf(hf);
    const KD kd(static_cast<double>(hf));
    const double w_scale = kd.value(0.0);
    double g_scale = 0.0;  // max |dW/dr| over the support
    for (int i = 1; i < 200; ++i) g_scale = std::max(g_scale, std::fabs(kd.dw_dq(i * 0.01)) / kd.h);
    for (int i = 0; i <= 210; ++i) {
      const float rf = static_cast<float>(i * 0.01 * h);
      const double r = static_cast<double>(rf);
      EXPECT_TRUE(within_abs(static_cast<double>(kf.value(rf)), kd.value(r), tol::kFloatVsDouble * w_scale))
          << "h = " << h << ", r = " << r;
      if (rf > 0.0f) {
        EXPECT_TRUE(within_abs(static_cast<double>(kf.gradient_factor(rf) * rf), kd.gradient_factor(r) * r,
                               tol::kFloatVsDouble * g_scale))
            << "h = " << h << ", r = " << r;
      }
    }
  }
}

// -------------------------------------------------------------------------------------------
// Hyperbolic kernel specifics
// -------------------------------------------------------------------------------------------

TEST(HyperbolicKernel, ClosedFormValues) {
  // SPEC §1: W = a_D (q^3 - 6q + 6) for q < 1, a_D (2 - q)^3 for 1 <= q < 2, a_D = 15/(62 pi h^3).
  const double h = 3.4e-3;
  const sph::HyperbolicKernel<double> k(h);
  const double a = 15.0 / (62.0 * kPi * h * h * h);
  EXPECT_TRUE(relative_close(k.value(0.0), 6.0 * a, tol::kDoubleFewUlps));
  EXPECT_TRUE(relative_close(k.value(0.5 * h), a * (0.125 - 3.0 + 6.0), tol::kDoubleFewUlps));
  EXPECT_TRUE(relative_close(k.value(1.5 * h), a * 0.125, tol::kDoubleFewUlps));
}

TEST(HyperbolicKernel, GradientNonzeroAtOrigin) {
  // SPEC §1: "Its gradient is nonzero at q -> 0 by design": dW/dq(0) = -6 a_D.
  for (const double h : kSmoothingLengths) {
    const sph::HyperbolicKernel<double> k(h);
    const double a = 15.0 / (62.0 * kPi * h * h * h);
    EXPECT_TRUE(relative_close(k.dw_dq(0.0), -6.0 * a, tol::kDoubleFewUlps)) << "h = " << h;
    // (dW/dr) = gradient_factor * r -> -6 a_D / h as r -> 0 (the q^2 term is 1e-16 relative here).
    const double r = 1e-8 * h;
    EXPECT_TRUE(relative_close(k.gradient_factor(r) * r, -6.0 * a / h, tol::kDoubleFewUlps)) << "h = " << h;
  }
}

TEST(HyperbolicKernel, CentralToNeighbourRatio) {
  // SPEC §4: W(0)/W(dp) = 6.00 / 3.80 / 3.26 / 2.61 / 2.24 at h/dp = 1 / 1.2 / 1.3 / 1.5 / 1.7.
  const double dp = 2.0e-3;
  const double ratios[] = {1.0, 1.2, 1.3, 1.5, 1.7};
  const double spec[] = {6.00, 3.80, 3.26, 2.61, 2.24};
  for (int i = 0; i < 5; ++i) {
    const sph::HyperbolicKernel<double> k(ratios[i] * dp);
    EXPECT_TRUE(within_abs(k.value(0.0) / k.value(dp), spec[i], tol::printed_digits(2))) << "h/dp = " << ratios[i];
  }
}

// -------------------------------------------------------------------------------------------
// Lattice sums on a perfect cubic lattice (SPEC §1)
// -------------------------------------------------------------------------------------------

struct LatticeSums {
  double sum_vw = 0.0;   ///< sum_j V_j W_ij (j includes i)
  double c[3][3] = {};   ///< C_ab = sum_j V_j (x_j - x_i)_a dW_ij/dx_i,b (the consistency matrix)
};

/// Lattice sums about the origin particle. Definition used (the one that reproduces SPEC):
///   C_ab = sum_j V_j (x_j - x_i)_a (grad_i W_ij)_b,   grad_i W_ij = F(r_ij) (x_i - x_j),
/// which is the identity for a kernel-consistent gradient (grad of the linear field x_a is
/// delta_ab); it is exactly the matrix the velocity gradient of pair_terms.hpp multiplies a
/// linear velocity field with. On the lattice C = c I by cubic symmetry, c = -sum V F x^2 > 0.
template <class K>
LatticeSums lattice_sums(const K& k, double dp) {
  LatticeSums s;
  const double v = dp * dp * dp;
  const int n = static_cast<int>(std::ceil(k.support_radius() / dp)) + 1;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int l = -n; l <= n; ++l) {
        const double xj[3] = {i * dp, j * dp, l * dp};  // x_j - x_i
        const double r = std::sqrt(xj[0] * xj[0] + xj[1] * xj[1] + xj[2] * xj[2]);
        s.sum_vw += v * k.value(r);
        if (r == 0.0) continue;
        const double f = k.gradient_factor(r);
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) s.c[a][b] += v * xj[a] * (f * -xj[b]);
      }
  return s;
}

TEST(HyperbolicKernel, LatticeSumsMatchSpec) {
  // SPEC §1: sum V W = 1.0601 / 1.0404 / 1.0254 and gradient consistency
  // sum V (x_j - x_i) dW/dx = 0.962 / 0.979 / 0.9995 at h/dp = 1.2 / 1.3 / 1.5.
  const double dp = 2.0e-3;
  const double ratios[] = {1.2, 1.3, 1.5};
  const double spec_sum[] = {1.0601, 1.0404, 1.0254};
  const double spec_grad[] = {0.962, 0.979, 0.9995};
  const int grad_decimals[] = {3, 3, 4};
  for (int i = 0; i < 3; ++i) {
    const sph::HyperbolicKernel<double> k(ratios[i] * dp);
    const LatticeSums s = lattice_sums(k, dp);
    EXPECT_TRUE(within_abs(s.sum_vw, spec_sum[i], tol::printed_digits(4))) << "h/dp = " << ratios[i];
    for (int a = 0; a < 3; ++a) {
      EXPECT_TRUE(within_abs(s.c[a][a], spec_grad[i], tol::printed_digits(grad_decimals[i])))
          << "h/dp = " << ratios[i] << ", C_" << a << a;
      for (int b = 0; b < 3; ++b)
        if (a != b) {
          EXPECT_TRUE(within_abs(s.c[a][b], 0.0, tol::kDoubleLatticeSum)) << "C_" << a << b;
        }
    }
  }
}

TEST(PairTerms, VelocityGradientOfLinearFieldOnLattice) {
  // accumulate_velocity_gradient over the lattice neighbours of a particle with a linear
  // velocity field v = A x gives L = A C = c A (C = c I from the lattice sums above) and
  // drho/dt = sum_j m_j v_ij . grad W = -rho0 c tr(A): the discrete div v. c = 0.9995 at h/dp = 1.5.
  const double dp = 2.0e-3, rho0 = 1202.0, m = rho0 * dp * dp * dp;
  const sph::HyperbolicKernel<double> k(1.5 * dp);
  const double A[3][3] = {{0.3, -1.2, 0.5}, {0.7, -0.4, 0.2}, {-0.9, 0.6, 1.1}};
  auto vel = [&](const sph::Vec3<double>& x) {
    return sph::Vec3<double>{A[0][0] * x.x + A[0][1] * x.y + A[0][2] * x.z,
                             A[1][0] * x.x + A[1][1] * x.y + A[1][2] * x.z,
                             A[2][0] * x.x + A[2][1] * x.y + A[2][2] * x.z};
  };
  const sph::Vec3<double> xi{0.1, -0.2, 0.05};  // the particle under test (arbitrary origin)
  sph::Mat3<double> L;
  double drho = 0.0;
  const int n = 4;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int l = -n; l <= n; ++l) {
        if (i == 0 && j == 0 && l == 0) continue;
        const sph::Vec3<double> xj = xi + sph::Vec3<double>{i * dp, j * dp, l * dp};
        const sph::Vec3<double> xij = xi - xj;
        const double r = sph::norm(xij);
        if (r >= k.support_radius()) continue;
        const sph::Vec3<double> grad = k.gradient_factor(r) * xij;
        sph::accumulate_velocity_gradient(L, drho, m, rho0, vel(xi) - vel(xj), grad);
      }
  const LatticeSums s = lattice_sums(k, dp);
  const double c = s.c[0][0];
  EXPECT_TRUE(within_abs(c, 0.9995, tol::printed_digits(4)));
  double a_scale = 0.0;
  for (const auto& row : A)
    for (const double v : row) a_scale = std::max(a_scale, std::fabs(v));
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      EXPECT_TRUE(within_abs(L.m[a][b], c * A[a][b], tol::kDoubleLatticeSum * a_scale)) << a << b;
  const double trace = A[0][0] + A[1][1] + A[2][2];
  EXPECT_TRUE(within_abs(drho, -rho0 * c * trace, tol::kDoubleLatticeSum * rho0 * a_scale));
}

}  // namespace
