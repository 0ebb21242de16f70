// The physics' own 3x3 algebra (tensor.hpp) and Jacobi eigen-decomposition (eigen_sym3.hpp)
// against Eigen 3.4, a well-kept independent implementation: the engines use the hand-written
// code (it runs on the GPU, templated on the real type), the tests check it against the library.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "sph/physics/eigen_sym3.hpp"
#include "sph/physics/tensor.hpp"
#include "tolerances.hpp"

namespace {

namespace tol = sph::verification::tol;
using Sym = sph::Sym3<double>;

/// Deterministic generator (splitmix64), uniform doubles in [lo, hi).
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed) {}
  double uniform(double lo, double hi) {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
  }
};

Eigen::Matrix3d dense(const Sym& a) {
  Eigen::Matrix3d m;
  m << a.xx, a.xy, a.xz, a.xy, a.yy, a.yz, a.xz, a.yz, a.zz;
  return m;
}

Eigen::Matrix3d dense(const sph::Mat3<double>& a) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a.m[r][c];
  return m;
}

/// A random symmetric tensor of scale `scale`, with a random spread of its eigenvalues (some
/// nearly equal, some of opposite signs: stress states of every kind).
Sym random_sym(Rng& rng, double scale) {
  return {scale * rng.uniform(-1, 1), scale * rng.uniform(-1, 1), scale * rng.uniform(-1, 1),
          scale * rng.uniform(-1, 1), scale * rng.uniform(-1, 1), scale * rng.uniform(-1, 1)};
}

double max_abs(const Eigen::Matrix3d& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace

TEST(AgainstEigen, TensorAlgebra) {
  Rng rng(20261218);
  for (int n = 0; n < 2000; ++n) {
    const double scale = std::pow(10.0, rng.uniform(-3, 7));  // Pa: from the surface to deep stress
    const Sym a = random_sym(rng, scale), b = random_sym(rng, scale);
    const Eigen::Matrix3d A = dense(a), B = dense(b);
    const double s2 = scale * scale;
    EXPECT_NEAR(sph::ddot(a, b), A.cwiseProduct(B).sum(), tol::kAgainstEigenAlgebra * 9 * s2) << n;
    const Eigen::Matrix3d dev = A - A.trace() / 3.0 * Eigen::Matrix3d::Identity();
    EXPECT_LE(max_abs(dense(sph::deviator(a)) - dev), tol::kAgainstEigenAlgebra * 3 * scale) << n;
    EXPECT_NEAR(sph::j2_of_deviator(sph::deviator(a)), 0.5 * dev.cwiseProduct(dev).sum(),
                tol::kAgainstEigenAlgebra * 9 * s2)
        << n;
    const sph::Vec3<double> v{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const Eigen::Vector3d Av = A * Eigen::Vector3d(v.x, v.y, v.z);
    const sph::Vec3<double> av = sph::mul(a, v);
    EXPECT_LE((Eigen::Vector3d(av.x, av.y, av.z) - Av).cwiseAbs().maxCoeff(), tol::kAgainstEigenAlgebra * 3 * scale)
        << n;
    // A velocity gradient: its strain rate, spin, and the Jaumann term (w s - s w) of Eq. (21).
    sph::Mat3<double> l;
    for (auto& row : l.m)
      for (double& x : row) x = rng.uniform(-1, 1);
    const Eigen::Matrix3d L = dense(l);
    const Eigen::Matrix3d D = 0.5 * (L + L.transpose()), W = 0.5 * (L - L.transpose());
    EXPECT_LE(max_abs(dense(sph::symmetric_part(l)) - D), tol::kAgainstEigenAlgebra) << n;
    const sph::Spin3<double> w = sph::skew_part(l);
    EXPECT_NEAR(w.xy, W(0, 1), tol::kAgainstEigenAlgebra) << n;
    EXPECT_NEAR(w.yz, W(1, 2), tol::kAgainstEigenAlgebra) << n;
    EXPECT_NEAR(w.xz, W(0, 2), tol::kAgainstEigenAlgebra) << n;
    EXPECT_LE(max_abs(dense(sph::jaumann_rotation(a, w)) - (W * A - A * W)), tol::kAgainstEigenAlgebra * 6 * scale)
        << n;
  }
}

TEST(AgainstEigen, EigenDecompositionOfSymmetricTensors) {
  Rng rng(7);
  int vectors_compared = 0;
  for (int n = 0; n < 5000; ++n) {
    const double scale = std::pow(10.0, rng.uniform(-3, 7));
    Sym a = random_sym(rng, scale);
    if (n % 5 == 0) a = a + Sym::identity(3 * scale);  // a dominant pressure: the geostatic case
    const Eigen::Matrix3d A = dense(a);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> reference(A);
    ASSERT_EQ(reference.info(), Eigen::Success);
    const sph::SymEigen3<double> mine = sph::eigen_decompose(a);
    const double norm = A.norm();
    // Eigen sorts ascending; the Jacobi sweep does not: sort its pairs.
    std::array<int, 3> order = {0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int i, int j) { return mine.value[i] < mine.value[j]; });
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(mine.value[order[k]], reference.eigenvalues()(k), tol::kAgainstEigenValues * norm)
          << "sample " << n << ", eigenvalue " << k;
    // Eigenvectors are defined (up to sign) where the eigenvalues are apart.
    const Eigen::Vector3d& lambda = reference.eigenvalues();
    for (int k = 0; k < 3; ++k) {
      const double gap = std::min(k > 0 ? lambda(k) - lambda(k - 1) : INFINITY, k < 2 ? lambda(k + 1) - lambda(k) : INFINITY);
      if (gap < tol::kAgainstEigenMinGap * norm) continue;
      const int i = order[k];
      const Eigen::Vector3d u(mine.vector[0][i], mine.vector[1][i], mine.vector[2][i]);
      EXPECT_NEAR(std::fabs(u.dot(reference.eigenvectors().col(k))), 1.0, tol::kAgainstEigenVectors)
          << "sample " << n << ", eigenvector " << k;
      ++vectors_compared;
    }
  }
  EXPECT_GT(vectors_compared, 10000) << "the gap rule should leave most eigenvectors to compare";
}
