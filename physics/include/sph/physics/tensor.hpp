#pragma once
// Small fixed-size vector and tensor types for pointwise physics, templated on the real type.
//
// Sym3 stores a symmetric 3x3 tensor as six components in the order
//   (xx, yy, zz, xy, yz, xz)
// This order is used everywhere: particle arrays, HDF5 "stress" datasets, and tests.
#include "sph/physics/config.hpp"

namespace sph {

template <class T>
struct Vec3 {
  T x{0}, y{0}, z{0};
  SPH_HD T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  SPH_HD const T& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

template <class T> SPH_HD Vec3<T> operator+(Vec3<T> a, Vec3<T> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T> SPH_HD Vec3<T> operator-(Vec3<T> a, Vec3<T> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T> SPH_HD Vec3<T> operator-(Vec3<T> a) { return {-a.x, -a.y, -a.z}; }
template <class T> SPH_HD Vec3<T> operator*(T s, Vec3<T> a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T> SPH_HD Vec3<T> operator*(Vec3<T> a, T s) { return {s * a.x, s * a.y, s * a.z}; }
template <class T> SPH_HD Vec3<T>& operator+=(Vec3<T>& a, Vec3<T> b) { a.x += b.x; a.y += b.y; a.z += b.z; return a; }
template <class T> SPH_HD Vec3<T>& operator-=(Vec3<T>& a, Vec3<T> b) { a.x -= b.x; a.y -= b.y; a.z -= b.z; return a; }
template <class T> SPH_HD T dot(Vec3<T> a, Vec3<T> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> SPH_HD Vec3<T> cross(Vec3<T> a, Vec3<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T> SPH_HD T norm2(Vec3<T> a) { return dot(a, a); }
template <class T> SPH_HD T norm(Vec3<T> a) { return math::sqrt(dot(a, a)); }

/// General 3x3 matrix, row-major: m[a][b]. Used for the velocity gradient L_ab = dv_a/dx_b.
template <class T>
struct Mat3 {
  T m[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
};

template <class T> SPH_HD Mat3<T>& operator+=(Mat3<T>& a, const Mat3<T>& b) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a.m[r][c] += b.m[r][c];
  return a;
}

/// Outer-product accumulation M += s * a b^T.
template <class T> SPH_HD void add_outer(Mat3<T>& M, T s, Vec3<T> a, Vec3<T> b) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M.m[r][c] += s * a[r] * b[c];
}

template <class T>
struct Sym3 {
  T xx{0}, yy{0}, zz{0}, xy{0}, yz{0}, xz{0};
  SPH_HD static Sym3 identity(T s = T(1)) { return {s, s, s, T(0), T(0), T(0)}; }
  SPH_HD T operator()(int a, int b) const {
    if (a == b) return a == 0 ? xx : (a == 1 ? yy : zz);
    const int k = a + b;  // 1: xy, 3: yz, 2: xz
    return k == 1 ? xy : (k == 3 ? yz : xz);
  }
  SPH_HD T trace() const { return xx + yy + zz; }
};

template <class T> SPH_HD Sym3<T> operator+(const Sym3<T>& a, const Sym3<T>& b) {
  return {a.xx + b.xx, a.yy + b.yy, a.zz + b.zz, a.xy + b.xy, a.yz + b.yz, a.xz + b.xz};
}
template <class T> SPH_HD Sym3<T> operator-(const Sym3<T>& a, const Sym3<T>& b) {
  return {a.xx - b.xx, a.yy - b.yy, a.zz - b.zz, a.xy - b.xy, a.yz - b.yz, a.xz - b.xz};
}
template <class T> SPH_HD Sym3<T> operator*(T s, const Sym3<T>& a) {
  return {s * a.xx, s * a.yy, s * a.zz, s * a.xy, s * a.yz, s * a.xz};
}
/// Double contraction a:b = sum_ab a_ab b_ab.
template <class T> SPH_HD T ddot(const Sym3<T>& a, const Sym3<T>& b) {
  return a.xx * b.xx + a.yy * b.yy + a.zz * b.zz + T(2) * (a.xy * b.xy + a.yz * b.yz + a.xz * b.xz);
}
/// Deviator s = a - tr(a)/3 I.
template <class T> SPH_HD Sym3<T> deviator(const Sym3<T>& a) {
  const T p = a.trace() / T(3);
  return {a.xx - p, a.yy - p, a.zz - p, a.xy, a.yz, a.xz};
}
/// Second invariant of the deviator, J2 = s:s / 2.
template <class T> SPH_HD T j2_of_deviator(const Sym3<T>& s) { return T(0.5) * ddot(s, s); }

/// Matrix-vector product of a symmetric tensor with a vector.
template <class T> SPH_HD Vec3<T> mul(const Sym3<T>& a, Vec3<T> v) {
  return {a.xx * v.x + a.xy * v.y + a.xz * v.z, a.xy * v.x + a.yy * v.y + a.yz * v.z,
          a.xz * v.x + a.yz * v.y + a.zz * v.z};
}

/// Strain rate (6) and spin rate (7) of a velocity gradient L_ab = dv_a/dx_b.
template <class T> SPH_HD Sym3<T> symmetric_part(const Mat3<T>& L) {
  return {L.m[0][0], L.m[1][1], L.m[2][2], T(0.5) * (L.m[0][1] + L.m[1][0]),
          T(0.5) * (L.m[1][2] + L.m[2][1]), T(0.5) * (L.m[0][2] + L.m[2][0])};
}
/// Spin w_ab = (L_ab - L_ba)/2 as its three independent components (w_xy, w_yz, w_xz).
template <class T>
struct Spin3 {
  T xy{0}, yz{0}, xz{0};
};
template <class T> SPH_HD Spin3<T> skew_part(const Mat3<T>& L) {
  return {T(0.5) * (L.m[0][1] - L.m[1][0]), T(0.5) * (L.m[1][2] - L.m[2][1]),
          T(0.5) * (L.m[0][2] - L.m[2][0])};
}

/// Jaumann corotational term of paper Eq. (3)/(21):
///   sigma^{ag} w^{bg} + sigma^{gb} w^{ag} = (w sigma - sigma w)_{ab},
/// symmetric for symmetric sigma and antisymmetric w.
template <class T> SPH_HD Sym3<T> jaumann_rotation(const Sym3<T>& s, const Spin3<T>& w) {
  // Full antisymmetric w: [[0, wxy, wxz], [-wxy, 0, wyz], [-wxz, -wyz, 0]].
  // (w s)_ab - (s w)_ab, written out for the six independent components.
  const T a = w.xy, b = w.xz, c = w.yz;
  Sym3<T> r;
  r.xx = T(2) * (a * s.xy + b * s.xz);
  r.yy = T(2) * (-a * s.xy + c * s.yz);
  r.zz = T(2) * (-b * s.xz - c * s.yz);
  r.xy = a * (s.yy - s.xx) + b * s.yz + c * s.xz;
  r.yz = c * (s.zz - s.yy) - a * s.xz - b * s.xy;
  r.xz = b * (s.zz - s.xx) + a * s.yz - c * s.xy;
  return r;
}

}  // namespace sph
