#pragma once
// The single place where verification tolerances live. Every tolerance used by a test is a
// named constant here, with the reason for its value. Tests must not invent literals.
//
// Conventions
//   * "relative" tolerances are |actual - expected| / |expected|.
//   * A number that SPEC.md prints with d decimals is compared "to the printed digits", i.e.
//     within half a unit of its last printed digit: printed_digits(d) = 0.5 * 10^-d (absolute,
//     in the unit in which SPEC prints it). Where SPEC also gives a relative tolerance (e.g. the
//     0.5 % of the single-material-point tests) both are stated in the test.
#include <limits>

namespace sph::verification::tol {

// ---------------------------------------------------------------------------------------------
// Floating-point round-off
// ---------------------------------------------------------------------------------------------

/// Machine epsilon of double (2^-52 = 2.22e-16).
constexpr double kDoubleEps = std::numeric_limits<double>::epsilon();
/// Machine epsilon of float (2^-23 = 1.19e-7).
constexpr double kFloatEps = static_cast<double>(std::numeric_limits<float>::epsilon());

/// Round-off of a short chain of double operations (a sum of a handful of terms, a deviator,
/// a shift of three diagonal entries): each rounding contributes at most eps/2 of the stress
/// scale, and such a chain has of the order of ten of them; 16 eps is a safe bound that is still
/// thirteen orders of magnitude below any physical effect. Used e.g. for "I1 returns to the apex
/// exactly (to round-off)".
constexpr double kDoubleFewUlps = 16.0 * kDoubleEps;

/// Round-off of a longer double computation (a 3x3 eigen-decomposition by Jacobi sweeps,
/// recomposition V diag V^T, an O(100)-term lattice sum): ~ 64 roundings of the scale, the same
/// factor sph::yield_tolerance uses for "on the yield surface".
constexpr double kDoubleManyUlps = 64.0 * kDoubleEps;

/// Round-off of a lattice sum over all neighbours in the kernel support (up to ~ 700 terms of
/// O(1) size relative to the result, of mixed sign): worst case ~ N eps/2, typically sqrt(N) eps;
/// 1024 eps = 2.3e-13 covers the worst case of the sums used here.
constexpr double kDoubleLatticeSum = 1024.0 * kDoubleEps;

/// The float analogue of kDoubleManyUlps (a Jacobi eigen-decomposition in float, input rounding
/// included): 64 eps_f = 7.6e-6 of the scale.
constexpr double kFloatManyUlps = 64.0 * kFloatEps;

/// Float instantiation against double for a kernel evaluation: the float path rounds its input
/// (r/h), alpha_D and about six multiply-adds, each to eps_f/2 = 6e-8 relative, so the error is
/// below ~8 eps_f = 9.5e-7 of the kernel's scale; the brief asks for 1e-6.
constexpr double kFloatVsDouble = 1e-6;

// ---------------------------------------------------------------------------------------------
// Numerical methods inside the tests
// ---------------------------------------------------------------------------------------------

/// Radial quadrature of a kernel (composite Gauss-Legendre, panels aligned with the polynomial
/// pieces, so exact for these piecewise polynomials up to round-off ~ 1e-15): SPEC §4
/// "to quadrature accuracy"; the brief asks for 1e-10.
constexpr double kQuadrature = 1e-10;

/// Central finite difference (W(r+d) - W(r-d))/(2d) with d = 1e-5 h: truncation error
/// d^2 W'''/6 ~ 1e-11 relative, cancellation eps W / d ~ 2e-11 relative. 1e-6 (the brief) leaves
/// ample margin while still catching any wrong factor or wrong power of h.
constexpr double kFiniteDifferenceGradient = 1e-6;

/// Eigen-decomposition residual ||A V - V diag(lambda)|| / ||A|| and orthogonality
/// ||V^T V - I||: Jacobi is backward stable, a few hundred ulps at most; the brief asks 1e-12.
constexpr double kEigenResidual = 1e-12;

/// The physics' tensor algebra and Jacobi eigen-decomposition against Eigen 3.4, an independent
/// implementation (test_against_eigen.cpp). Products, contractions and the Jaumann term are a
/// handful of roundings each: a few ulps of the operands' scale. Eigenvalues: both algorithms are
/// backward stable (Jacobi a few ulps, Eigen's tridiagonal QL some tens), so they agree to
/// c eps ||A|| with c ~ 100: 1e-12 relative leaves a margin of ~40. Eigenvectors move by
/// eps ||A|| / gap (Davis-Kahan); on samples whose eigenvalues are 1e-3 ||A|| apart or more that
/// is ~2e-13, and 1e-10 leaves the same margin.
constexpr double kAgainstEigenAlgebra = kDoubleManyUlps;
constexpr double kAgainstEigenValues = 1e-12;
constexpr double kAgainstEigenVectors = 1e-10;
constexpr double kAgainstEigenMinGap = 1e-3;

/// Mixed stress control in the single-material-point driver: the unknown strain rates are
/// iterated until |sigma_controlled - target| < kMaterialPointSolve * stress scale (the brief).
constexpr double kMaterialPointSolve = 1e-9;

// ---------------------------------------------------------------------------------------------
// SPEC.md §4 tolerances
// ---------------------------------------------------------------------------------------------

/// SPEC §4: single-material-point tests within 0.5 %.
constexpr double kSpecConstitutive = 5e-3;

/// SPEC §4 rigid-body closed form: z_max within 1e-4 relative.
constexpr double kRigidBodyClosedForm = 1e-4;

/// SPEC §4 SPH level: geostatic column sigma_v = rho0 g d within 2 % (lattice/boundary effects
/// of an SPH column; used by the engine tests).
constexpr double kGeostatic = 0.02;

/// SPEC §4 SPH level: P-wave speed within 3 % (front position picked on a smeared SPH front;
/// used by the engine tests).
constexpr double kPWaveSpeed = 0.03;

/// Half a unit of the last printed digit of a SPEC number printed with `decimals` decimals
/// (absolute, in the unit SPEC prints it in): "to the printed digits".
constexpr double printed_digits(int decimals) {
  double u = 0.5;
  for (int i = 0; i < decimals; ++i) u /= 10.0;
  return u;
}

// ---------------------------------------------------------------------------------------------
// Convergence and conservation
// ---------------------------------------------------------------------------------------------

/// Observed order of a second-order scheme (midpoint stress update, kick-drift-kick): the ratio
/// of errors at dt and dt/2 is 4 asymptotically; 1.8 allows for pre-asymptotic terms at the
/// coarse steps used and still tells a second-order method from a first-order one (order 1).
constexpr double kSecondOrderMin = 1.8;

/// Observed order of a first-order scheme: 1 asymptotically; 0.9 allows for pre-asymptotic terms.
constexpr double kFirstOrderMin = 0.9;

/// Energy of torque-free rotation under an energy-conserving kick (implicit midpoint): each of
/// up to 2000 steps rounds it by a few eps; a random walk gives ~ sqrt(2000) x 4 eps ~ 4e-14.
constexpr double kRigidBodyEnergyRoundOff = 1e-12;

/// Torque-free rotation: relative drift of |L| and kinetic energy over the run (the brief).
constexpr double kRigidBodyConservation = 1e-6;

/// DP simple shear at the plateau: d eps_p_bar = d gamma / sqrt(3) holds when the whole
/// deviatoric strain increment is plastic. The departures are (i) the Jaumann normal stresses,
/// whose share of sqrt(J2) is ~ (tau/G)^2 ~ 1e-4 for TJ-1 at p0 = 10 kPa, and (ii) the elastic
/// part of the increment while the deviator still turns, ~ tau/G ~ 1 %; "within a few %" (the
/// brief): 2 %.
constexpr double kPlateauPlasticStrain = 0.02;


// ---------------------------------------------------------------------------------------------
// SPH engines
// ---------------------------------------------------------------------------------------------

/// Momentum of soil + bodies + walls in a double-precision impact of ~1e4 particles over 150
/// steps. Every pair force is exactly antisymmetric; only the order of the per-particle sums
/// differs. Each step the residual is ~ sqrt(N x 170 pair terms) x eps ~ 1300 x 2.2e-16 =
/// 3e-13 of the force scale, a random walk over 150 steps (x 12) gives ~4e-12: 1e-10 leaves a
/// factor 25 and still catches any non-antisymmetric term (those show at 1e-6 and above).
constexpr double kMomentumRoundOff = 1e-10;

/// One run decomposed over several MPI ranks against the same run on one (double precision,
/// ~1e4 particles, ~100 steps of an impact). The ranks add the same pair terms and per-particle
/// sums in another order (each rank sorts and lists its own particles; the block sums and the
/// rank-ordered MPI sums group them differently), so each step differs by round-off,
/// ~ sqrt(170 terms) x eps ~ 3e-15 relative, and the difference random-walks and grows through
/// the nonlinear (plastic, contact) update. Measured (distributed/README.md): 5e-15 of dp in
/// particle positions and 5e-15 of the force scale after 100 steps with 2 and 3 ranks. A halo
/// that misses a field (ghost stresses left stale, tried by hand) moves the body by 6e-4 of
/// its size and breaks momentum by 4e-4: 1e-10 sits four orders of magnitude above the first
/// and six below the second.
constexpr double kRankCountRoundOff = 1e-10;

/// The CPU engine's two pair loops (CpuEngineOptions::pair_loop: each pair once and added to
/// both, or each particle over its own neighbours): the same pair terms, bit for bit
/// (MomentumPairShared, pair_terms.hpp), added in another order, so as kRankCountRoundOff.
/// Measured (test_pair_loop, 80 steps of an oblique impact): 4e-16 of the peak force, 6e-15 dp
/// in positions, 3e-14 of the largest v_z, under every treatment. A pair added to one side only,
/// or with the wrong sign, moves the body force by its whole share.
constexpr double kPairOrderRoundOff = kRankCountRoundOff;

/// A half or quarter domain (domain.symmetry) against the full one, CPU engine (double): the
/// computed particles sum the same pair terms as the full run's particles beyond the planes, the
/// ghosts' terms in the ghosts' order rather than the mirrored particles', and the full run is
/// symmetric only to the round-off of its lattice (2 x0 - x is not bitwise the mirrored
/// coordinate): as kRankCountRoundOff, ~3e-15 a step growing through the nonlinear update.
/// Measured (test_symmetry): 1e-15 on the tiny footpad over 4 ms. A ghost with a stale or
/// unreflected stress moves the result by percent (the shear stress at the plane reverses).
constexpr double kMirrorRoundOff = kRankCountRoundOff;

/// The same in float32 on the GPU: per particle, 170 pair terms of magnitude ~ sigma dp^2
/// (~25 mN) sum to a net force of ~ m g (~1.5 mN), so rounding of the sum is ~ 4 N x 1.2e-7 x
/// sqrt(170) ~ 6e-6 N; over 5000 soil particles (random: x 70) and 150 steps (x 12) against a
/// body impulse ~ 100 N x 150 dt this is ~3e-7 relative, plus the float velocity kicks
/// (~1e-7): 1e-5 leaves a factor 30.
constexpr double kMomentumRoundOffFloat = 1e-5;

/// Steps after which GPU (float32) and CPU (float64) fields are compared.
constexpr int kGpuComparisonSteps = 20;

/// Relative L2 bound between float32 and float64 fields after `steps` steps: each step's rates
/// carry a summation error ~ eps_f sqrt(170 neighbours) ~ 1.6e-6 that adds up at most linearly
/// over the first steps (no instability amplifies it in 20 steps); a factor 10 covers the
/// rounding of the inputs (positions, stresses) to float.
constexpr double gpu_field_tolerance(int steps) { return 10.0 * kFloatEps * 13.04 * steps; }

/// Steps on each side of the restart in the GPU restart test: the comparison scene re-sorts
/// every few steps at 4 m/s, so that sorts fall before and after the restart point; short enough
/// for the linear growth that gpu_field_tolerance assumes.
constexpr int kGpuRestartHalfSteps = 20;

/// Body centre-of-mass z of two GPU runs that differ by float round-off after kGpuComparisonSteps
/// (GPU against CPU) or kGpuRestartHalfSteps (a restarted GPU run against the uninterrupted one):
/// a relative force difference of ~1e-5 (gpu_field_tolerance) over ~20 steps of ~4e-5 s moves a
/// 1.5 kg body at ~2000 N by ~ 1e-5 x 2000 / 1.5 x (8e-4 s)^2 / 2 ~ 4e-9 m; 1e-6 m (0.03 % of
/// the 8 mm it descends meanwhile) leaves a wide margin and still catches a lost force pass.
constexpr double kGpuBodyPosition = 1e-6;

/// Energy balance of a driven (prescribed-motion) plate pushed into the bed, relative to the
/// drive's work: the kick-drift-kick scheme is second order but the artificial viscosity and
/// the plastic return are first order (cpu_engine.hpp), and the impacts of the CLI tests show
/// 1-3 % on beds this coarse; 5 % leaves room for that and still fails if the drive's work is
/// missed (it is the whole of the input here: the balance error would be 100 %).
constexpr double kDrivenEnergyBalance = 0.05;

/// Duration of the GPU-against-CPU impact (s): the rapid-penetration stage of the comparison
/// scene, which contains the peak axial force.
constexpr double kGpuImpactDuration = 0.01;

/// Issue 3: peak axial force and maximum penetration over a whole impact within 0.5 %.
constexpr double kGpuHeadline = 5e-3;

/// The pair terms' accumulated work over the GPU-against-CPU impact (viscous dissipation): a
/// sum over every step of products of float pair terms that are each within the field bound,
/// dominated like the peak force by the few hundred contact particles, but a difference of
/// forces and velocities rather than a force alone; four times the headline bound, which still
/// fails when a kick's share (half of each step's work) is lost.
constexpr double kGpuPairTermWork = 4 * kGpuHeadline;

/// The pair-term work rule (pair_term_work.hpp) against the kick-by-kick work of a drag force:
/// the same products summed in another order, ~100 kicks of O(1) values: 1e-12 relative.
constexpr double kKickWorkRoundOff = 1e-12;

/// The viscous work of one step of 1e-9 s on a two-particle pair against the pair formula at
/// c_s(rho0): the stress and density change over the step by O(dt) ~ 1e-9 relative and the
/// closing kick's Q term by O(dt a / v) ~ 1e-6; 1e-5 leaves room and is far below the 11.8 %
/// that c_s(rho) at rho = 0.8 rho0 would give.
constexpr double kViscousSoundSpeed = 1e-5;

}  // namespace sph::verification::tol

// Names under which the engine and GPU tests (namespace sph::test) refer to the tolerances above.
namespace sph::test {
using sph::verification::tol::kGeostatic;
using sph::verification::tol::kPWaveSpeed;
using sph::verification::tol::kMomentumRoundOff;
using sph::verification::tol::kMomentumRoundOffFloat;
using sph::verification::tol::kRankCountRoundOff;
using sph::verification::tol::kMirrorRoundOff;
using sph::verification::tol::kPairOrderRoundOff;
using sph::verification::tol::kGpuComparisonSteps;
using sph::verification::tol::gpu_field_tolerance;
using sph::verification::tol::kGpuImpactDuration;
using sph::verification::tol::kGpuHeadline;
using sph::verification::tol::kGpuRestartHalfSteps;
using sph::verification::tol::kGpuBodyPosition;
using sph::verification::tol::kDrivenEnergyBalance;
using sph::verification::tol::kGpuPairTermWork;
using sph::verification::tol::kKickWorkRoundOff;
using sph::verification::tol::kViscousSoundSpeed;
}  // namespace sph::test
