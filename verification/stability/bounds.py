"""The bounds of the stability tests and why (verification/stability/README.md quotes them).

ENERGY_BALANCE: summary.json energy.balance_error_relative (the largest |E(t) - E(release)|
  over the impact phase, relative to the bodies' kinetic energy at release, the initial
  elastic energy without bodies, or the drives' work where larger). The same 5 % as
  verification/support/tolerances.hpp kDrivenEnergyBalance: the kick-drift-kick scheme is
  second order but the artificial viscosity and the plastic return are first order, and
  impacts on beds this coarse show 1-3 %; a run that loses or gains a twentieth of its impact
  energy is no longer a faithful one, and an instability (energy growing exponentially) goes
  far past it within a few steps.

DISORDER: the time step's particle disorder in the CFL sweep: the RMS of the non-affine
  disorder D_i (metrics.py) of a run's final arrangement against the final arrangement of the
  reference run (the same scene at half the smallest CFL number of the ladder), over the soil
  away from the bodies (reference horizontal distance from every body's axis > its radius +
  2h). The disorder against the initial lattice is not the measure: in the small confined test
  beds the whole bed yields (equivalent plastic strain 4-10 % far from the pad) and that
  disorder is physical and the same at every CFL number (0.148-0.154 from C = 0.0375 to 1,
  measured; README.md). 0.15: for independent Gaussian jitter of s per coordinate
  D = sqrt(6 - 9/n) s/dp (n = 18 in the bulk); at the default h/dp = 1.7 the kernel sum
  sum_j V_j W_ij of a perfect lattice is 1.0154 (a 1.5 % zeroth-order error), and the jitter
  that gives D = 0.15 makes the kernel sum fluctuate by less than that, the one that gives
  D = 0.2 by more (tests/test_metrics.py computes both on a lattice). Below the bound the noise
  a time step adds is smaller than the discretisation's own consistency error on a perfect
  lattice; above it that noise dominates the SPH sums.

SURFACE_DRIFT_DP: the settled bed's top layer moves less than dp/10 (max |z - z0| over the
  top-layer soil particles and over the run), the issue's bound.

SETTLED_SPEED: the settled bed's largest soil speed at any output row stays below
  (dp/10) / T, T the run's physical time: the speed that, sustained over the run, would by
  itself carry a particle out of the drift band (2 mm/s for dp = 20 mm over 1 s).

TENSION: artificial stress on (epsilon 0.3, the paper's) against off (0) in the same tension
  scene: the run with artificial stress must have fewer clumped particles (nearest neighbour
  closer than dp/2, metrics.CLUMP_FRACTION_DP) and a smallest pair distance at least as
  large; and the scene must put the soil into tension (TENSION_FRACTION of the soil with a
  tensile largest principal stress in some snapshot), else it tests nothing.
"""

ENERGY_BALANCE = 0.05
DISORDER = 0.15
SURFACE_DRIFT_DP = 0.1
SETTLED_SPEED_DP_PER_RUN = 0.1
TENSION_FRACTION = 0.5
MIN_SETTLED_DURATION_S = 1.0
