// Rigid-body integrator (rigid_body.hpp, paper Eqs. 27-29) against SPEC §4's closed form and
// the conservation laws of torque-free rotation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "compare.hpp"
#include "quadrature.hpp"
#include "sph/physics/rigid_body.hpp"
#include "sph/physics/tensor.hpp"
#include "tolerances.hpp"

namespace {

namespace tol = sph::verification::tol;
using sph::verification::relative_close;
using sph::verification::within_abs;
using V3 = sph::Vec3<double>;
using Body = sph::RigidBodyState<double>;

constexpr double kPi = 3.14159265358979323846;

// -------------------------------------------------------------------------------------------
// The closed form of SPEC §4: m z'' = m g - (m/d1) z'^2 - k z, z downward, z(0) = 0, z'(0) = v0.
//
// Derivation. While the body moves down (z' > 0), write u(z) = z'^2 as a function of depth:
// du/dz = 2 z'' (since d(z'^2)/dt = 2 z' z''), so
//     u' + (2/d1) u = 2 g - 2 (k/m) z,
// a linear ODE with the solution
//     u(z) = a - c z + (v0^2 - a) exp(-2z/d1),   c = (k/m) d1,   a = g d1 + (k/m) d1^2 / 2
// (check: u' + (2/d1) u = -c + 2a/d1 - 2cz/d1 = 2g - 2(k/m) z). The maximum depth is the first
// root of u: with A = a - v0^2 and y = z - a/c,
//     c y = -A exp(-2a/(c d1)) exp(-2y/d1)
//  => (2y/d1) exp(2y/d1) = X,   X = -(2A/(c d1)) exp(-2a/(c d1)),
// so 2y/d1 = W(X) (Lambert W) and
//     z_max = a/c + (d1/2) W(X).
// For SPEC's numbers X = -0.3223 lies in (-1/e, 0), where W has two real branches; the lower one
// (W_-1 < -1) gives z < a/c - d1/2 < 0 (unphysical), the principal branch W_0 gives the first
// positive root. The time to reach it is t_max = int_0^z_max dz / sqrt(u(z)); the substitution
// z = z_max (1 - s^2) removes the inverse-square-root end point singularity (u'(z_max) != 0):
//     t_max = int_0^1 2 z_max s / sqrt(u(z_max (1 - s^2))) ds,
// a smooth integrand, integrated by Gauss-Legendre.
// -------------------------------------------------------------------------------------------

struct ImpactCase {
  double m = 2.0, k = 2000.0, d1 = 0.5, v0 = 4.0, g = 9.81;
};

/// Principal branch W_0(x), x >= -1/e, by Halley's iteration.
double lambert_w0(double x) {
  const double e = std::exp(1.0);
  double w;
  if (x < -0.25) {  // near the branch point: w ~ -1 + p - p^2/3, p = sqrt(2 (e x + 1))
    const double p = std::sqrt(std::max(0.0, 2.0 * (e * x + 1.0)));
    w = -1.0 + p - p * p / 3.0;
  } else {
    w = std::log1p(x);
  }
  for (int it = 0; it < 100; ++it) {
    const double ew = std::exp(w);
    const double f = w * ew - x;
    const double fp = ew * (w + 1.0);
    if (fp == 0.0) break;
    const double dw = f / (fp - (w + 2.0) * f / (2.0 * w + 2.0));
    w -= dw;
    if (std::fabs(dw) <= 1e-16 * (1.0 + std::fabs(w))) break;
  }
  return w;
}

double u_of_z(const ImpactCase& p, double z) {
  const double c = p.k / p.m * p.d1, a = p.g * p.d1 + p.k / p.m * p.d1 * p.d1 / 2.0;
  return a - c * z + (p.v0 * p.v0 - a) * std::exp(-2.0 * z / p.d1);
}

double closed_form_z_max(const ImpactCase& p) {
  const double c = p.k / p.m * p.d1, a = p.g * p.d1 + p.k / p.m * p.d1 * p.d1 / 2.0;
  const double A = a - p.v0 * p.v0;
  const double X = -(2.0 * A / (c * p.d1)) * std::exp(-2.0 * a / (c * p.d1));
  return a / c + 0.5 * p.d1 * lambert_w0(X);
}

double closed_form_t_max(const ImpactCase& p) {
  const double zm = closed_form_z_max(p);
  return sph::verification::GaussLegendre(64).integrate(
      [&](double s) { return 2.0 * zm * s / std::sqrt(u_of_z(p, zm * (1.0 - s * s))); }, 0.0, 1.0, 1);
}

TEST(RigidBodyClosedForm, LambertWItself) {
  // W(x) e^W(x) = x, W(0) = 0, W(-1/e) = -1, W(e) = 1.
  for (const double x : {-0.36, -0.3223, -0.1, 0.0, 0.5, 1.0, 10.0}) {
    const double w = lambert_w0(x);
    EXPECT_TRUE(within_abs(w * std::exp(w), x, tol::kDoubleManyUlps * (1.0 + std::fabs(x)))) << x;
  }
  EXPECT_TRUE(within_abs(lambert_w0(std::exp(1.0)), 1.0, tol::kDoubleFewUlps));
  EXPECT_TRUE(within_abs(lambert_w0(-std::exp(-1.0)), -1.0, 1e-7));  // sqrt-singular at the branch point:
  // an O(eps) error in x moves W by O(sqrt(eps)) = 1.5e-8.
}

TEST(RigidBodyClosedForm, LambertWFormulaGivesSpecNumbers) {
  // SPEC §4: m = 2 kg, k = 2000 N/m, d1 = 0.5 m, v0 = 4 m/s: z_max = 0.117333 m at t = 0.04994 s.
  const ImpactCase p;
  const double zm = closed_form_z_max(p);
  EXPECT_TRUE(within_abs(zm, 0.117333, tol::printed_digits(6)));
  EXPECT_TRUE(relative_close(zm, 0.117333, tol::kRigidBodyClosedForm));
  EXPECT_TRUE(within_abs(u_of_z(p, zm), 0.0, tol::kDoubleManyUlps * p.v0 * p.v0));  // it is the root
  EXPECT_GT(u_of_z(p, 0.5 * zm), 0.0);                                               // and the first one
  const double tm = closed_form_t_max(p);
  EXPECT_TRUE(within_abs(tm, 0.04994, tol::printed_digits(5)));
}

// -------------------------------------------------------------------------------------------
// Integration with sph::kick / sph::drift
// -------------------------------------------------------------------------------------------

struct Peak {
  double z_max, t_max;
};

/// World frame: z up; the body starts at Z0 = 0 moving down at v0; depth z = Z0 - Z.
/// The non-gravity force passed to kick is F_z = -(m/d1) V|V| - k (Z - Z0): quadratic drag
/// opposing the motion and a spring pushing back up. The step is the engines' kick-drift-kick:
///   kick(F_n, dt/2); drift(dt); F_{n+1} = F(Z_{n+1}, V); kick(F_{n+1}, dt/2).
/// With `consistent_velocity` false, F_{n+1} is evaluated at the velocity the body has when
/// the force is computed (V_{n+1/2}, after the drift), as an engine does once per step; the
/// velocity-dependent part then lags half a step and the scheme is first order. With it true,
/// the second half kick is solved for V_{n+1} = V_{n+1/2} + dt/2 (F(Z_{n+1}, V_{n+1})/m + g) by
/// fixed-point iteration (trapezoidal in the drag), which is second order.
Peak integrate_impact(const ImpactCase& p, double dt, bool consistent_velocity) {
  Body b{};
  b.mass = p.m;
  b.inertia_body = {1.0, 1.0, 1.0};
  b.velocity = {0.0, 0.0, -p.v0};
  b.motion = sph::BodyMotion::vertical;
  const V3 gravity{0.0, 0.0, -p.g};
  auto force = [&](double Z, double Vz) { return V3{0.0, 0.0, -(p.m / p.d1) * Vz * std::fabs(Vz) - p.k * Z}; };
  std::vector<double> depth{0.0}, time{0.0};
  V3 f = force(b.position.z, b.velocity.z);
  double t = 0.0;
  while (true) {
    sph::kick(b, f, V3{}, gravity, 0.5 * dt);
    sph::drift(b, dt);
    t += dt;
    if (!consistent_velocity) {
      f = force(b.position.z, b.velocity.z);
      sph::kick(b, f, V3{}, gravity, 0.5 * dt);
    } else {
      double v = b.velocity.z;
      Body trial = b;
      for (int it = 0; it < 100; ++it) {
        trial = b;
        f = force(b.position.z, v);
        sph::kick(trial, f, V3{}, gravity, 0.5 * dt);
        if (trial.velocity.z == v) break;
        v = trial.velocity.z;
      }
      b = trial;
    }
    depth.push_back(-b.position.z);
    time.push_back(t);
    // Stop once the depth has decreased: the discrete maximum and both its neighbours are stored.
    if (depth.size() > 3 && depth.back() < depth[depth.size() - 2]) break;
  }
  // Discrete maximum, refined by the parabola through it and its two neighbours.
  const std::size_t k = static_cast<std::size_t>(std::max_element(depth.begin(), depth.end()) - depth.begin());
  const double y0 = depth[k - 1], y1 = depth[k], y2 = depth[k + 1];
  const double den = y0 - 2.0 * y1 + y2;
  const double off = den != 0.0 ? 0.5 * (y0 - y2) / den : 0.0;  // in steps, |off| <= 1/2
  return {y1 - 0.25 * (y0 - y2) * off, time[k] + off * dt};
}

TEST(RigidBodyIntegrator, ImpactMatchesClosedForm) {
  // SPEC §4: z_max = 0.117333 m at t = 0.04994 s within 1e-4 relative, engine-like force
  // evaluation at dt = 1 us (50 000 steps).
  const ImpactCase p;
  const Peak pk = integrate_impact(p, 1e-6, false);
  EXPECT_TRUE(relative_close(pk.z_max, 0.117333, tol::kRigidBodyClosedForm));
  EXPECT_TRUE(relative_close(pk.z_max, closed_form_z_max(p), tol::kRigidBodyClosedForm));
  EXPECT_TRUE(relative_close(pk.t_max, 0.04994, tol::kRigidBodyClosedForm));
  EXPECT_TRUE(relative_close(pk.t_max, closed_form_t_max(p), tol::kRigidBodyClosedForm));
}

TEST(RigidBodyIntegrator, ConvergesToClosedForm) {
  // Error in z_max when dt halves: first order with the lagged drag velocity, second order when
  // the drag of the second half kick uses the end-of-step velocity.
  const ImpactCase p;
  const double zm = closed_form_z_max(p);
  const double dts[] = {2e-4, 1e-4, 5e-5};
  double e_lag[3], e_con[3];
  for (int i = 0; i < 3; ++i) {
    e_lag[i] = std::fabs(integrate_impact(p, dts[i], false).z_max - zm) / zm;
    e_con[i] = std::fabs(integrate_impact(p, dts[i], true).z_max - zm) / zm;
  }
  for (int i = 0; i + 1 < 3; ++i) {
    EXPECT_GT(std::log2(e_lag[i] / e_lag[i + 1]), tol::kFirstOrderMin) << "dt = " << dts[i];
    EXPECT_GT(std::log2(e_con[i] / e_con[i + 1]), tol::kSecondOrderMin) << "dt = " << dts[i];
  }
  // The consistent scheme meets SPEC's 1e-4 already at dt = 50 us.
  EXPECT_TRUE(relative_close(integrate_impact(p, 5e-5, true).z_max, 0.117333, tol::kRigidBodyClosedForm));
}

TEST(RigidBodyIntegrator, ConstantForceIsExact) {
  // Kick-drift-kick integrates a constant acceleration exactly: X = X0 + V0 t + a t^2 / 2.
  Body b{};
  b.mass = 3.0;
  b.inertia_body = {1.0, 2.0, 3.0};
  b.position = {0.1, -0.2, 0.3};
  b.velocity = {1.0, -2.0, 0.5};
  b.motion = sph::BodyMotion::free;
  const V3 force{0.3, 0.6, -0.9}, gravity{0.0, 0.0, -9.81};
  const double dt = 1e-3;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    sph::kick(b, force, V3{}, gravity, 0.5 * dt);
    sph::drift(b, dt);
    sph::kick(b, force, V3{}, gravity, 0.5 * dt);
  }
  const double t = n * dt;
  const V3 a = (1.0 / 3.0) * force + gravity;
  const V3 x0{0.1, -0.2, 0.3}, v0{1.0, -2.0, 0.5};
  for (int c = 0; c < 3; ++c) {
    EXPECT_TRUE(within_abs(b.position[c], x0[c] + v0[c] * t + 0.5 * a[c] * t * t, n * tol::kDoubleManyUlps)) << c;
    EXPECT_TRUE(within_abs(b.velocity[c], v0[c] + a[c] * t, n * tol::kDoubleManyUlps)) << c;
  }
}

TEST(RigidBodyIntegrator, VerticalBodyNeverMovesHorizontally) {
  // BodyMotion::vertical (the paper's footpad): horizontal forces, torques and even an initial
  // horizontal velocity or spin never move it sideways or turn it.
  Body b{};
  b.mass = 1.5;
  b.inertia_body = {0.01, 0.02, 0.03};
  b.position = {0.3, 0.3, 0.36};
  b.velocity = {0.5, -0.25, -4.0};
  b.angular_velocity = {1.0, 2.0, 3.0};
  b.motion = sph::BodyMotion::vertical;
  const V3 gravity{0.0, 0.0, -9.81};
  for (int i = 0; i < 10000; ++i) {
    const double s = std::sin(0.01 * i);
    const V3 force{100.0 * s, -50.0 * s, 30.0 + 20.0 * s}, torque{5.0 * s, -3.0, 1.0};
    sph::kick(b, force, torque, gravity, 0.5e-5);
    sph::drift(b, 1e-5);
    sph::kick(b, force, torque, gravity, 0.5e-5);
    ASSERT_EQ(b.position.x, 0.3) << i;
    ASSERT_EQ(b.position.y, 0.3) << i;
    ASSERT_EQ(b.velocity.x, 0.0) << i;
    ASSERT_EQ(b.velocity.y, 0.0) << i;
    ASSERT_EQ(b.orientation.w, 1.0) << i;
    ASSERT_EQ(b.orientation.x, 0.0) << i;
    ASSERT_EQ(b.orientation.y, 0.0) << i;
    ASSERT_EQ(b.orientation.z, 0.0) << i;
  }
  EXPECT_NE(b.position.z, 0.36);  // it does move vertically
}

TEST(RigidBodyIntegrator, FixedBodyNeverMoves) {
  Body b{};
  b.mass = 1.5;
  b.inertia_body = {0.01, 0.02, 0.03};
  b.position = {0.3, 0.3, 0.36};
  b.velocity = {0.5, -0.25, -4.0};
  b.motion = sph::BodyMotion::fixed;
  for (int i = 0; i < 100; ++i) {
    sph::kick(b, V3{1.0, 2.0, 3.0}, V3{1.0, 1.0, 1.0}, V3{0.0, 0.0, -9.81}, 0.5e-3);
    sph::drift(b, 1e-3);
    sph::kick(b, V3{1.0, 2.0, 3.0}, V3{1.0, 1.0, 1.0}, V3{0.0, 0.0, -9.81}, 0.5e-3);
  }
  EXPECT_EQ(b.position.x, 0.3);
  EXPECT_EQ(b.position.y, 0.3);
  EXPECT_EQ(b.position.z, 0.36);
}

// -------------------------------------------------------------------------------------------
// Torque-free rotation of an asymmetric body
// -------------------------------------------------------------------------------------------

struct Invariants {
  V3 L;       ///< world-frame angular momentum R I R^T Omega
  double E;   ///< kinetic energy Omega . L / 2
};

Invariants invariants(const Body& b) {
  const V3 wb = sph::rotate_inverse(b.orientation, b.angular_velocity);
  const V3 lb{b.inertia_body.x * wb.x, b.inertia_body.y * wb.y, b.inertia_body.z * wb.z};
  return {sph::rotate(b.orientation, lb), 0.5 * sph::dot(wb, lb)};
}

Body spinning_body() {
  Body b{};
  b.mass = 1.5;
  b.inertia_body = {0.02, 0.035, 0.05};  // asymmetric
  // Orientation: 0.4 rad about (1, 1, 1)/sqrt3.
  const double h = 0.2, s = std::sin(h) / std::sqrt(3.0);
  b.orientation = {std::cos(h), s, s, s};
  b.angular_velocity = {0.4, -0.3, 1.2};  // rad/s, world frame; not along a principal axis
  b.motion = sph::BodyMotion::free;
  return b;
}

/// Relative drift of |L| vector and of E after integrating torque-free over t_end with dt.
void rotation_drift(double dt, double t_end, double& dl, double& de) {
  Body b = spinning_body();
  const Invariants i0 = invariants(b);
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int i = 0; i < n; ++i) {
    sph::kick(b, V3{}, V3{}, V3{}, 0.5 * dt);
    sph::drift(b, dt);
    sph::kick(b, V3{}, V3{}, V3{}, 0.5 * dt);
  }
  const Invariants i1 = invariants(b);
  dl = sph::norm(i1.L - i0.L) / sph::norm(i0.L);
  de = std::fabs(i1.E - i0.E) / i0.E;
}

TEST(RigidBodyRotation, TorqueFreeConservesAngularMomentumAndEnergy) {
  // 2 s of free rotation (several radians, the body tumbles about a non-principal axis) in
  // 40 000 steps of 50 us.
  double dl = 0.0, de = 0.0;
  rotation_drift(5e-5, 2.0, dl, de);
  EXPECT_TRUE(within_abs(dl, 0.0, tol::kRigidBodyConservation)) << "angular momentum";
  EXPECT_TRUE(within_abs(de, 0.0, tol::kRigidBodyConservation)) << "kinetic energy";
}

TEST(RigidBodyRotation, TorqueFreeRotationIsSecondOrder) {
  // SPEC §1: the integrator is a second-order scheme. The drift of the invariants over a fixed
  // time must then fall by 4x when dt halves.
  const double dts[] = {4e-3, 2e-3, 1e-3};
  double dl[3], de[3];
  for (int i = 0; i < 3; ++i) rotation_drift(dts[i], 2.0, dl[i], de[i]);
  for (int i = 0; i + 1 < 3; ++i) {
    EXPECT_GT(std::log2(dl[i] / dl[i + 1]), tol::kSecondOrderMin) << "|L| drift, dt = " << dts[i];
    // The implicit-midpoint kick conserves the energy of torque-free rotation exactly (up to
    // round-off): then there is no order to observe, only a drift at the round-off floor.
    if (de[i + 1] > tol::kRigidBodyEnergyRoundOff)
      EXPECT_GT(std::log2(de[i] / de[i + 1]), tol::kSecondOrderMin) << "energy drift, dt = " << dts[i];
    else
      EXPECT_LT(de[i], tol::kRigidBodyEnergyRoundOff) << "energy drift above round-off, dt = " << dts[i];
  }
}

}  // namespace
