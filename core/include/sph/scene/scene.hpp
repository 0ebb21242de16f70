#pragma once
// The scene: everything a run needs, with every default of SPEC.md as a field.
// Units are SI and are part of every YAML key name (see data/scenes/README.md).
// A Scene is produced only by load_scene() (scene_loader.hpp), which validates it.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sph/physics/formulation.hpp"
#include "sph/physics/kernels.hpp"
#include "sph/physics/material.hpp"
#include "sph/physics/rigid_body.hpp"
#include "sph/physics/symmetry.hpp"

namespace sph {

struct MaterialParams {
  double density_kg_m3 = 1202.0;          ///< rho0, TJ-1 (paper Table 2)
  double youngs_modulus_pa = 3.0e6;       ///< E
  double poisson_ratio = 0.33;            ///< nu, in (-1, 0.5)
  double friction_angle_deg = 40.0;       ///< phi, in (0, 90)
  double cohesion_pa = 700.0;             ///< c >= 0
  double dilatancy_angle_deg = 0.0;       ///< psi in [0, phi]; SPEC default 0
  DpMatching dp_matching = DpMatching::triaxial_compression;  ///< paper Eqs. (12)-(14)
  ConstitutiveModel constitutive_model = ConstitutiveModel::drucker_prager;  ///< physics/formulation.hpp
};

enum class IntegratorKind { kick_drift_kick };
/// The c_s of the artificial viscosity (Eq. 18): the P-wave speed sqrt((K + 4G/3) / rho0)
/// (SPEC 1), or the bar speed sqrt(E / rho0) (issue 17 item 2: the paper does not say which).
/// The time step always uses the P-wave speed (the fastest wave).
enum class ViscositySoundSpeed { p_wave, bar };
enum class NeighbourSearch { cell_list, brute_force };

struct NumericsParams {
  double particle_spacing_m = 0.002;      ///< dp
  double smoothing_length_ratio = 1.7;    ///< h/dp (SPEC: n = W(0)/W(dp) = 2.25 at 1.7)
  KernelKind kernel = KernelKind::hyperbolic;
  double cfl_number = 0.2;                ///< C in dt = C h / (c_s + |v|max)
  double force_time_step_factor = 1.0;    ///< dt <= factor * sqrt(h / |a|max)
  IntegratorKind integrator = IntegratorKind::kick_drift_kick;
  double viscosity_alpha = 0.1;           ///< alpha of Eq. (18)
  double viscosity_beta = 0.0;            ///< beta (quadratic term; paper: 0)
  double artificial_stress_epsilon = 0.3; ///< epsilon of Eq. (20)
  double artificial_stress_exponent = 2.25; ///< n of F_ij^n
  double gravity_m_s2 = 9.81;             ///< downward (-z)
  NeighbourSearch neighbour_search = NeighbourSearch::cell_list;
  BoundaryTreatment boundary_treatment = BoundaryTreatment::constitutive_points;  ///< physics/formulation.hpp
  ViscositySoundSpeed viscosity_sound_speed = ViscositySoundSpeed::p_wave;
  /// The repulsive layer on soil-boundary pairs (physics/boundary/repulsive_layer.hpp, Bui et al.
  /// 2008): D (m^2/s^2; 0: none) and its range r0 in particle spacings.
  double boundary_repulsion_strength_m2_s2 = 0.0;
  double boundary_repulsion_range_dp = 1.0;
};

/// Lateral earth-pressure coefficient of the geostatic initial state.
enum class K0Rule { jaky, elastic, value };
/// The initial stress of soil and walls: geostatic (sigma_zz = -rho0 g (z_s - z), sigma_h = K0
/// sigma_zz; SPEC 1), or zero, the bed then settling under gravity (issue 17 item 2; needs
/// initial_state.settling.duration_s > 0).
enum class InitialStress { geostatic, zero };

struct InitialStateParams {
  InitialStress stress = InitialStress::geostatic;
  K0Rule k0_rule = K0Rule::jaky;          ///< jaky: 1 - sin(phi); elastic: nu/(1-nu); value: k0_value
  double k0_value = 0.0;                  ///< used when k0_rule == value, in [0, 2]
  double settling_duration_s = 0.0;       ///< damped settling before the impact (0: none)
  double settling_damping_per_s = 200.0;  ///< velocity damping rate during settling
};

/// Mirror planes through the bed centre (sph/physics/symmetry.hpp): none; half: x = Lx/2, the
/// part x > Lx/2 computed; quarter: also y = Ly/2, the part x > Lx/2, y > Ly/2.
enum class DomainSymmetry { none, half, quarter };

struct DomainParams {
  std::array<double, 3> bed_size_m = {0.6, 0.6, 0.35};  ///< soil bed, x y z; bed surface at z = size_z
  int wall_layers = 0;                    ///< 0: ceil(2h / dp) (fills the kernel support)
  DomainSymmetry symmetry = DomainSymmetry::none;
};

enum class BodyShape {
  cylinder,          ///< flat-bottomed cylinder with a vertical axis (footpad)
  hemisphere_nosed,  ///< cylinder of the same radius ending in a hemisphere at the bottom
};

struct BodyParams {
  std::string name = "footpad";
  BodyShape shape = BodyShape::cylinder;
  double diameter_m = 0.083;
  double height_m = 0.15;                 ///< total height (hemisphere_nosed: includes the nose)
  double mass_kg = 1.5;
  double initial_gap_m = 0.010;           ///< lowest point above the bed surface at t = 0
  std::array<double, 2> position_xy_m = {0.3, 0.3};   ///< axis position; default: bed centre
  std::array<double, 3> velocity_m_s = {0.0, 0.0, -4.0};
  std::array<double, 3> angular_velocity_rad_s = {0.0, 0.0, 0.0};
  BodyMotion motion = BodyMotion::vertical;
  int particle_layers = 0;                ///< shell thickness in dp; 0: ceil(2h / dp)
  /// The body's pads: one of `shape`, diameter_m and height_m on each of these axes, [x, y]
  /// relative to position_xy_m, all rigidly joined (a lander: four footpads on one rigid body).
  /// mass_kg is the whole body's, spread uniformly over the pads. Default: one pad on the axis.
  std::vector<std::array<double, 2>> pad_offsets_m = {{0.0, 0.0}};
};

/// run.stop_when: an early stop before end_time_s (data/scenes/README.md; the rules in
/// sph/run/stop_criteria.hpp). Off by default. Only bodies of motion vertical or free count;
/// the weight W = mass_kg * gravity_m_s2 is the whole body's (with symmetry planes too).
struct StopWhenParams {
  bool at_rest = false;                   ///< stop once every counted body is at rest in the soil
  bool free_flight = false;               ///< stop once every counted body is in free flight after a rebound
  double rest_window_s = 0.02;            ///< at rest: how long it must hold without a break (s)
  double rest_speed_m_s = 0.005;          ///< at rest: speed below this (m/s)
  double rest_force_ratio = 0.1;          ///< at rest: |F_z - W| / W below this
  double flight_window_s = 0.005;         ///< free flight: how long it must hold without a break (s)
  double flight_force_ratio = 0.1;        ///< free flight: |F| / W below this (and v_z > 0)
  bool enabled() const { return at_rest || free_flight; }
};

struct RunParams {
  double end_time_s = 0.15;               ///< physical time after settling
  int timeseries_every_steps = 10;
  int snapshot_every_steps = 0;           ///< 0: only the initial and final snapshots
  int max_steps = 0;                      ///< 0: no limit (stop at end_time_s)
  int progress_every_seconds = 2;         ///< progress line refresh (wall seconds)
  int checkpoint_every_steps = 0;         ///< a checkpoint every N steps; 0: none by step count
  double checkpoint_every_wall_seconds = 600.0;  ///< a checkpoint every so many wall seconds; 0: none by time
  int checkpoints_kept = 2;               ///< the newest K checkpoints are kept
  double runaway_speed_m_s = 0.0;         ///< watchdog speed bound; 0: 100 (c_s + fastest initial body speed)
  StopWhenParams stop_when;               ///< early stop (off by default)
};

struct Scene {
  std::string name = "footpad";
  std::string source_path;                ///< file it was read from ("<built-in>" if none)
  MaterialParams material;
  NumericsParams numerics;
  InitialStateParams initial_state;
  DomainParams domain;
  std::vector<BodyParams> bodies;
  RunParams run;

  double smoothing_length_m() const { return numerics.smoothing_length_ratio * numerics.particle_spacing_m; }
  /// Wall layers actually used (resolves the 0 = auto default).
  int resolved_wall_layers() const;
  int resolved_body_layers(const BodyParams& b) const;
};

/// Material constants derived from the scene (G, K, a_phi, k_c, a_psi).
DruckerPragerMaterial<double> derived_material(const Scene& scene);

/// The terms of the run's formulation (formulation.hpp): the artificial stress with
/// numerics.artificial_stress_epsilon > 0; `specialise` false keeps the general passes.
FormulationTerms formulation_terms(const Scene& scene, bool specialise = true);

/// The mirror planes of domain.symmetry (sph/physics/symmetry.hpp): x = Lx/2, and y = Ly/2 for
/// a quarter; none for symmetry none.
MirrorPlanes<double> mirror_planes(const Scene& scene);
/// rho0, c_p^2 and gravity for the boundary treatment (physics/boundary/boundary_rules.hpp).
BoundaryParameters<double> boundary_parameters(const Scene& scene);
/// K0 resolved from the rule.
double resolved_k0(const Scene& scene);
/// The watchdog's speed bound (m/s): run.runaway_speed_m_s, or for 0, 100 times the signal speed
/// at the start, c_s + the fastest initial body speed (c_s: P-wave speed of the material at rest).
double resolved_runaway_speed(const Scene& scene);

// Names of enumerations as written in scene files.
const char* to_string(DpMatching);
const char* to_string(KernelKind);
const char* to_string(ConstitutiveModel);
const char* to_string(BoundaryTreatment);
const char* to_string(IntegratorKind);
const char* to_string(NeighbourSearch);
const char* to_string(K0Rule);
const char* to_string(BodyShape);
const char* to_string(BodyMotion);
const char* to_string(DomainSymmetry);
const char* to_string(ViscositySoundSpeed);
const char* to_string(InitialStress);

}  // namespace sph
