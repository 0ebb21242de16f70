#pragma once
// SPH smoothing kernels in 3D, all with support radius 2h (q = r/h < 2).
//
// Each kernel type provides, for a fixed smoothing length h,
//   value(r)            W(r, h)
//   gradient_factor(r)  F(r) = (dW/dr)/r, so that grad_i W_ij = F(r_ij) (x_i - x_j)
// and the support radius 2h. They are header-only and usable on host and device.
#include "sph/physics/config.hpp"

namespace sph {

enum class KernelKind { hyperbolic, cubic_spline, wendland_c2 };

namespace kernel_detail {
constexpr double pi = 3.14159265358979323846;
}

/// Hyperbolic-shaped kernel of Yang, Peng & Liu (2014), paper Eq. (17):
///   W = a_D (q^3 - 6q + 6)  for 0 <= q < 1,   a_D (2 - q)^3 for 1 <= q < 2,
///   a_D = 15 / (62 pi h^3).
/// Its gradient does not vanish as q -> 0 (dW/dq(0) = -6 a_D), by design.
template <class T>
struct HyperbolicKernel {
  T h, inv_h, alpha_d;
  explicit SPH_HD HyperbolicKernel(T h_)
      : h(h_), inv_h(T(1) / h_), alpha_d(T(15.0 / (62.0 * kernel_detail::pi)) / (h_ * h_ * h_)) {}
  SPH_HD T support_radius() const { return T(2) * h; }
  SPH_HD T value(T r) const {
    const T q = r * inv_h;
    if (q < T(1)) return alpha_d * (q * q * q - T(6) * q + T(6));
    if (q < T(2)) { const T u = T(2) - q; return alpha_d * u * u * u; }
    return T(0);
  }
  /// dW/dq.
  SPH_HD T dw_dq(T q) const {
    if (q < T(1)) return alpha_d * (T(3) * q * q - T(6));
    if (q < T(2)) { const T u = T(2) - q; return -T(3) * alpha_d * u * u; }
    return T(0);
  }
  SPH_HD T gradient_factor(T r) const { return dw_dq(r * inv_h) * inv_h / r; }
};

/// Cubic B-spline (Monaghan & Lattanzio 1985), sigma_3 = 1/(pi h^3):
///   W = s (1 - 1.5 q^2 + 0.75 q^3) for q < 1,  s 0.25 (2 - q)^3 for 1 <= q < 2.
template <class T>
struct CubicSplineKernel {
  T h, inv_h, sigma;
  explicit SPH_HD CubicSplineKernel(T h_)
      : h(h_), inv_h(T(1) / h_), sigma(T(1.0 / kernel_detail::pi) / (h_ * h_ * h_)) {}
  SPH_HD T support_radius() const { return T(2) * h; }
  SPH_HD T value(T r) const {
    const T q = r * inv_h;
    if (q < T(1)) return sigma * (T(1) - T(1.5) * q * q + T(0.75) * q * q * q);
    if (q < T(2)) { const T u = T(2) - q; return sigma * T(0.25) * u * u * u; }
    return T(0);
  }
  SPH_HD T dw_dq(T q) const {
    if (q < T(1)) return sigma * (-T(3) * q + T(2.25) * q * q);
    if (q < T(2)) { const T u = T(2) - q; return -sigma * T(0.75) * u * u; }
    return T(0);
  }
  SPH_HD T gradient_factor(T r) const { return dw_dq(r * inv_h) * inv_h / r; }
};

/// Wendland C2 (Wendland 1995) with support 2h, in 3D:
///   W = 21/(16 pi h^3) (1 - q/2)^4 (2q + 1)  for q < 2.
template <class T>
struct WendlandC2Kernel {
  T h, inv_h, alpha_d;
  explicit SPH_HD WendlandC2Kernel(T h_)
      : h(h_), inv_h(T(1) / h_), alpha_d(T(21.0 / (16.0 * kernel_detail::pi)) / (h_ * h_ * h_)) {}
  SPH_HD T support_radius() const { return T(2) * h; }
  SPH_HD T value(T r) const {
    const T q = r * inv_h;
    if (q >= T(2)) return T(0);
    const T u = T(1) - T(0.5) * q;
    const T u2 = u * u;
    return alpha_d * u2 * u2 * (T(2) * q + T(1));
  }
  /// dW/dq = -5 a q (1 - q/2)^3.
  SPH_HD T dw_dq(T q) const {
    if (q >= T(2)) return T(0);
    const T u = T(1) - T(0.5) * q;
    return -T(5) * alpha_d * q * u * u * u;
  }
  SPH_HD T gradient_factor(T r) const { return dw_dq(r * inv_h) * inv_h / r; }
};

/// Calls f(kernel) with the concrete kernel type for a run-time kind; engines use it
/// once, outside their loops, to instantiate their loops per kernel.
template <class T, class F>
decltype(auto) with_kernel(KernelKind kind, T h, F&& f) {
  switch (kind) {
    case KernelKind::cubic_spline: return f(CubicSplineKernel<T>(h));
    case KernelKind::wendland_c2: return f(WendlandC2Kernel<T>(h));
    case KernelKind::hyperbolic:
    default: return f(HyperbolicKernel<T>(h));
  }
}

}  // namespace sph
