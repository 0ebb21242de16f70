#pragma once
// Single-material-point driver for the Drucker-Prager update (header-only, double precision).
//
// It integrates sph::drucker_prager_update over n steps of size dt under a prescribed velocity
// gradient L (constant over the run), optionally with *mixed control*: chosen normal stress
// components sigma_aa (a in {xx, yy, zz}) are held at target values, and the corresponding
// diagonal entries L_aa are the unknowns of each step. Example, drained triaxial compression:
// L_zz = -rate prescribed (axial compression), sigma_xx = sigma_yy = -sigma3 held constant;
// L_xx and L_yy are solved for.
//
// The unknown strain rates x = (L_aa) of a step solve r(x) = sigma_aa(end of step; x) - target = 0.
// The iteration is Newton/secant (Broyden's "good" update) started with the elastic stiffness
// as the Jacobian, dr_a/dx_b = dt (K - 2G/3 + 2G delta_ab), which is exact while the step is
// elastic and without spin (one iteration then). If it has not converged after a batch of
// secant iterations, the Jacobian is rebuilt by finite differences. The step is converged when
// max_a |r_a| < tolerance * stress scale, with the stress scale
//   max(max_ij |sigma_ij| at the start of the step, max_a |target_a|, k_c).
//
// Each recorded state holds the stress, the accumulated small-strain measure sum sym(L) dt,
// the accumulated plastic strain eps_p_bar (as defined by drucker_prager.hpp), the plastic work
// density of the step and its running sum, the yield function, and the solver's diagnostics.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sph/physics/drucker_prager.hpp"
#include "sph/physics/material.hpp"
#include "sph/physics/tensor.hpp"

namespace sph::verification {

/// Which normal stress components are held, and at what value (Pa, tension positive).
struct StressControl {
  std::array<bool, 3> controlled{{false, false, false}};  ///< xx, yy, zz
  std::array<double, 3> target{{0.0, 0.0, 0.0}};

  /// No stress control: the whole velocity gradient is prescribed.
  static StressControl none() { return {}; }
  /// sigma_xx = sigma_yy = lateral held (drained triaxial with axial z).
  static StressControl lateral(double lateral) {
    StressControl c;
    c.controlled = {{true, true, false}};
    c.target = {{lateral, lateral, 0.0}};
    return c;
  }
  int count() const { return int(controlled[0]) + int(controlled[1]) + int(controlled[2]); }
};

/// State after a step (or the initial state).
struct MaterialPointState {
  Sym3<double> stress{};
  Sym3<double> strain{};                ///< accumulated sum sym(L) dt (tension positive)
  Mat3<double> velocity_gradient{};     ///< L used over the step that led here (zero initially)
  double plastic_strain{0.0};           ///< accumulated eps_p_bar
  double plastic_strain_increment{0.0}; ///< eps_p_bar increment of the step that led here
  double plastic_work_step{0.0};        ///< plastic work density of that step (J/m^3)
  double plastic_work{0.0};             ///< accumulated plastic work density
  double yield_value{0.0};              ///< f at this state
  int iterations{0};                    ///< mixed-control iterations of the step
  double residual{0.0};                 ///< final max |r| / stress scale of the step
  bool converged{true};
};

struct MaterialPointHistory {
  std::vector<MaterialPointState> states;  ///< states[0]: initial; states[k]: after step k

  bool all_converged() const {
    return std::all_of(states.begin(), states.end(), [](const MaterialPointState& s) { return s.converged; });
  }
  double max_residual() const {
    double r = 0.0;
    for (const auto& s : states) r = std::max(r, s.residual);
    return r;
  }
  const MaterialPointState& back() const { return states.back(); }
};

namespace mp_detail {

inline double normal(const Sym3<double>& s, int a) { return a == 0 ? s.xx : (a == 1 ? s.yy : s.zz); }

inline double max_abs(const Sym3<double>& s) {
  return std::max({std::fabs(s.xx), std::fabs(s.yy), std::fabs(s.zz), std::fabs(s.xy), std::fabs(s.yz),
                   std::fabs(s.xz)});
}

/// Solves J x = b (n <= 3) by Gaussian elimination with partial pivoting; false if singular.
inline bool solve(int n, std::array<std::array<double, 3>, 3> J, std::array<double, 3> b,
                  std::array<double, 3>& x) {
  for (int c = 0; c < n; ++c) {
    int p = c;
    for (int r = c + 1; r < n; ++r)
      if (std::fabs(J[r][c]) > std::fabs(J[p][c])) p = r;
    if (!(std::fabs(J[p][c]) > 0.0)) return false;
    std::swap(J[p], J[c]);
    std::swap(b[p], b[c]);
    for (int r = c + 1; r < n; ++r) {
      const double f = J[r][c] / J[c][c];
      for (int k = c; k < n; ++k) J[r][k] -= f * J[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = n - 1; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < n; ++k) s -= J[r][k] * x[k];
    x[r] = s / J[r][r];
    if (!std::isfinite(x[r])) return false;
  }
  return true;
}

}  // namespace mp_detail

/// Drives one material point over n_steps steps of dt. The velocity gradient is prescribed
/// except for the diagonal entries of stress-controlled components (their values in
/// `velocity_gradient` are only the first guess).
inline MaterialPointHistory drive_material_point(const DruckerPragerMaterial<double>& m,
                                                 const Sym3<double>& initial_stress,
                                                 const Mat3<double>& velocity_gradient, double dt, int n_steps,
                                                 const StressControl& control = StressControl::none(),
                                                 double solve_tolerance = 1e-9, int max_iterations = 200) {
  MaterialPointHistory h;
  h.states.reserve(static_cast<std::size_t>(std::max(n_steps, 0)) + 1);
  MaterialPointState s0;
  s0.stress = initial_stress;
  s0.yield_value = yield_function(initial_stress, m);
  h.states.push_back(s0);

  // Controlled components.
  std::array<int, 3> idx{{0, 0, 0}};
  int n = 0;
  for (int a = 0; a < 3; ++a)
    if (control.controlled[static_cast<std::size_t>(a)]) idx[static_cast<std::size_t>(n++)] = a;

  const double lame = m.bulk_modulus - 2.0 * m.shear_modulus / 3.0;
  using Jac = std::array<std::array<double, 3>, 3>;
  auto elastic_jacobian = [&]() {
    Jac J{};
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) J[a][b] = dt * (lame + (a == b ? 2.0 * m.shear_modulus : 0.0));
    return J;
  };

  Mat3<double> L = velocity_gradient;
  for (int step = 0; step < n_steps; ++step) {
    const MaterialPointState& prev = h.states.back();
    const Sym3<double> stress = prev.stress;

    auto evaluate = [&](const std::array<double, 3>& x, std::array<double, 3>& r) {
      Mat3<double> Lx = L;
      for (int a = 0; a < n; ++a) Lx.m[idx[a]][idx[a]] = x[a];
      const StressUpdate<double> u = drucker_prager_update(stress, Lx, dt, m);
      for (int a = 0; a < n; ++a) r[a] = mp_detail::normal(u.stress, idx[a]) - control.target[idx[a]];
      return u;
    };
    auto rnorm = [&](const std::array<double, 3>& r) {
      double v = 0.0;
      for (int a = 0; a < n; ++a) v = std::max(v, std::fabs(r[a]));
      return v;
    };

    double scale = std::max(mp_detail::max_abs(stress), m.k_c);
    for (int a = 0; a < n; ++a) scale = std::max(scale, std::fabs(control.target[idx[a]]));

    std::array<double, 3> x{{0.0, 0.0, 0.0}}, r{{0.0, 0.0, 0.0}};
    for (int a = 0; a < n; ++a) x[a] = L.m[idx[a]][idx[a]];  // previous step's solution
    StressUpdate<double> u = evaluate(x, r);
    int it = 0;
    bool converged = rnorm(r) < solve_tolerance * scale;
    Jac J = elastic_jacobian();
    const int batch = 25;
    while (!converged && it < max_iterations) {
      ++it;
      if (it % batch == 0) {  // rebuild the Jacobian by forward differences
        double rate_scale = 0.0;
        for (int a = 0; a < n; ++a) rate_scale = std::max(rate_scale, std::fabs(x[a]));
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) rate_scale = std::max(rate_scale, std::fabs(L.m[a][b]));
        const double hfd = 1e-7 * (rate_scale > 0.0 ? rate_scale : 1.0);
        for (int b = 0; b < n; ++b) {
          std::array<double, 3> xp = x, rp{{0.0, 0.0, 0.0}};
          xp[b] += hfd;
          evaluate(xp, rp);
          for (int a = 0; a < n; ++a) J[a][b] = (rp[a] - r[a]) / hfd;
        }
      }
      std::array<double, 3> minus_r{{-r[0], -r[1], -r[2]}}, dx{{0.0, 0.0, 0.0}};
      if (!mp_detail::solve(n, J, minus_r, dx)) {
        J = elastic_jacobian();
        if (!mp_detail::solve(n, J, minus_r, dx)) break;
      }
      std::array<double, 3> x_new = x, r_new{{0.0, 0.0, 0.0}};
      for (int a = 0; a < n; ++a) x_new[a] += dx[a];
      const StressUpdate<double> u_new = evaluate(x_new, r_new);
      // Broyden update J += ((dr - J dx) dx^T) / (dx . dx).
      double dxdx = 0.0;
      for (int a = 0; a < n; ++a) dxdx += dx[a] * dx[a];
      if (dxdx > 0.0) {
        for (int a = 0; a < n; ++a) {
          double jdx = 0.0;
          for (int b = 0; b < n; ++b) jdx += J[a][b] * dx[b];
          const double c = ((r_new[a] - r[a]) - jdx) / dxdx;
          for (int b = 0; b < n; ++b) J[a][b] += c * dx[b];
        }
      }
      x = x_new;
      r = r_new;
      u = u_new;
      converged = rnorm(r) < solve_tolerance * scale;
    }
    for (int a = 0; a < n; ++a) L.m[idx[a]][idx[a]] = x[a];

    MaterialPointState next;
    next.stress = u.stress;
    next.strain = prev.strain + dt * symmetric_part(L);
    next.velocity_gradient = L;
    next.plastic_strain_increment = u.plastic_strain_increment;
    next.plastic_strain = prev.plastic_strain + u.plastic_strain_increment;
    next.plastic_work_step = u.plastic_work_density;
    next.plastic_work = prev.plastic_work + u.plastic_work_density;
    next.yield_value = yield_function(u.stress, m);
    next.iterations = it;
    next.residual = rnorm(r) / scale;
    next.converged = converged;
    h.states.push_back(next);
  }
  return h;
}

}  // namespace sph::verification
