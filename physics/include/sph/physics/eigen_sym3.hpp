#pragma once
// Eigen-decomposition of a symmetric 3x3 tensor by cyclic Jacobi rotations.
// A = V diag(lambda) V^T, V orthogonal with eigenvectors in its columns.
// Jacobi is unconditionally stable and accurate to a few ulps of ||A||; for 3x3 it
// converges quadratically, so a fixed small number of sweeps suffices.
#include "sph/physics/tensor.hpp"

namespace sph {

template <class T>
struct SymEigen3 {
  T value[3];
  T vector[3][3];  ///< vector[row][k]: component `row` of eigenvector k
};

template <class T>
SPH_HD SymEigen3<T> eigen_decompose(const Sym3<T>& A, int sweeps = 6) {
  T a[3][3] = {{A.xx, A.xy, A.xz}, {A.xy, A.yy, A.yz}, {A.xz, A.yz, A.zz}};
  SymEigen3<T> out{};
  T(&v)[3][3] = out.vector;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v[r][c] = r == c ? T(1) : T(0);
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    const T off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const T diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    if (off <= T(1e-30) * diag || off == T(0)) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        const T apq = a[p][q];
        if (apq == T(0)) continue;
        // Rotation angle that zeroes a[p][q] (Golub & Van Loan, Alg. 8.4.1).
        const T theta = (a[q][q] - a[p][p]) / (T(2) * apq);
        const T t = (theta >= T(0) ? T(1) : T(-1)) / (math::fabs(theta) + math::sqrt(theta * theta + T(1)));
        const T c = T(1) / math::sqrt(t * t + T(1));
        const T s = t * c;
        for (int k = 0; k < 3; ++k) {  // A <- A J (columns p, q)
          const T akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // A <- J^T A (rows p, q)
          const T apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {  // V <- V J
          const T vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  for (int k = 0; k < 3; ++k) out.value[k] = a[k][k];
  return out;
}

/// Rebuilds sum_k d_k v_k v_k^T from eigenvectors and new diagonal values.
template <class T>
SPH_HD Sym3<T> recompose(const SymEigen3<T>& e, const T d[3]) {
  Sym3<T> r;
  for (int k = 0; k < 3; ++k) {
    const T x = e.vector[0][k], y = e.vector[1][k], z = e.vector[2][k];
    r.xx += d[k] * x * x;
    r.yy += d[k] * y * y;
    r.zz += d[k] * z * z;
    r.xy += d[k] * x * y;
    r.yz += d[k] * y * z;
    r.xz += d[k] * x * z;
  }
  return r;
}

}  // namespace sph
