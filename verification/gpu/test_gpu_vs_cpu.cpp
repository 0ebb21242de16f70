// The GPU engine against the CPU reference (issue 3): fields after the first steps within
// float tolerance, peak axial force and maximum penetration over an impact within 0.5 %,
// and conservation of momentum on the GPU; a restarted GPU run against the uninterrupted one
// and the GPU watchdog (issue 5). Skipped without a usable GPU, failing instead when
// SPH_REQUIRE_GPU=1.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <unordered_map>

#include "compare.hpp"
#include "particle_fields.hpp"
#include "require_gpu.hpp"
#include "sph/io/checkpoint_writer.hpp"
#include "sph/particles/generate.hpp"
#include "sph/particles/particle_kind.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/run/engine_state.hpp"
#include "sph/run/watchdog.hpp"
#include "sph/scene/scene_enums.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/solver/gpu_engine.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

sph::Scene comparison_scene() { return sph::test::gpu_comparison_impact(); }

using Fields = sph::test::ParticleFields;
using sph::test::fields_by_id;

void compare_fields_after_first_steps(const sph::solver::GpuEngineOptions& options,
                                      const sph::Scene& scene = comparison_scene()) {
  const sph::ParticleSet initial = sph::generate_particles(scene);
  ASSERT_GE(initial.size(), 50000u);
  sph::reference::CpuEngine cpu(scene, initial);
  auto gpu = sph::solver::make_gpu_engine(scene, initial, options);
  cpu.release_bodies();
  gpu->release_bodies();
  const int steps = sph::test::kGpuComparisonSteps;
  for (int s = 0; s < steps; ++s) {
    cpu.step();
    gpu->step();
  }
  sph::ParticleSet pc, pg;
  cpu.copy_particles(pc);
  gpu->copy_particles(pg);
  const Fields a = fields_by_id(pg, initial), b = fields_by_id(pc, initial);
  const double bound = sph::test::gpu_field_tolerance(steps);
  std::printf("relative L2 after %d steps: displacement %.3g, velocity %.3g, stress %.3g (bound %.3g)\n", steps,
              sph::verification::relative_l2(a.displacement, b.displacement),
              sph::verification::relative_l2(a.velocity, b.velocity),
              sph::verification::relative_l2(a.stress, b.stress), bound);
  EXPECT_TRUE(sph::test::relative_l2_within(a.displacement, b.displacement, bound)) << "displacement";
  EXPECT_TRUE(sph::test::relative_l2_within(a.velocity, b.velocity, bound)) << "velocity";
  EXPECT_TRUE(sph::test::relative_l2_within(a.stress, b.stress, bound)) << "stress";
  EXPECT_NEAR(gpu->body_diagnostics()[0].position.z, cpu.body_diagnostics()[0].position.z, 1e-6);
}

TEST(GpuVsCpu, FieldsAfterTheFirstStepsAgreeWithinFloatTolerance) {
  SPH_SKIP_WITHOUT_GPU();
  compare_fields_after_first_steps(sph::solver::GpuEngineOptions{});
}

TEST(GpuVsCpu, EveryNeighbourLoopAgreesToo) {
  SPH_SKIP_WITHOUT_GPU();
  using sph::solver::NeighbourLoop;
  for (NeighbourLoop a : {NeighbourLoop::thread_per_particle, NeighbourLoop::warp_per_particle})
    for (NeighbourLoop b : {NeighbourLoop::thread_per_particle, NeighbourLoop::warp_per_particle}) {
      SCOPED_TRACE(std::string("pass A ") + (a == NeighbourLoop::warp_per_particle ? "warp" : "thread") + ", pass B " +
                   (b == NeighbourLoop::warp_per_particle ? "warp" : "thread"));
      sph::solver::GpuEngineOptions options;
      options.strain_rate_loop = a;
      options.force_loop = b;
      options.cells_per_search_radius = 1;
      compare_fields_after_first_steps(options);
    }
}

// Every formulation (formulation.hpp): each boundary treatment and constitutive model a scene can
// name runs through both engines' loops and agrees. A new treatment is tested here without an
// edit: the loops come from enum_values.
TEST(GpuVsCpu, EveryBoundaryTreatmentAndConstitutiveModelAgreesToo) {
  SPH_SKIP_WITHOUT_GPU();
  for (sph::BoundaryTreatment b : sph::enum_values<sph::BoundaryTreatment>())
    for (sph::ConstitutiveModel m : sph::enum_values<sph::ConstitutiveModel>()) {
      SCOPED_TRACE(std::string("boundary_treatment ") + sph::to_string(b) + ", constitutive_model " + sph::to_string(m));
      sph::Scene scene = comparison_scene();
      scene.numerics.boundary_treatment = b;
      scene.material.constitutive_model = m;
      compare_fields_after_first_steps(sph::solver::GpuEngineOptions{}, scene);
    }
  // The repulsive layer (an option on every treatment; boundary/repulsive_layer.hpp).
  SCOPED_TRACE("boundary_repulsion strength 16 m^2/s^2");
  sph::Scene scene = comparison_scene();
  scene.numerics.boundary_repulsion_strength_m2_s2 = 16.0;
  compare_fields_after_first_steps(sph::solver::GpuEngineOptions{}, scene);
}

// Issue 16 item 3: without the artificial stress (epsilon = 0) the GPU's specialised kernels (no
// R loaded, no F^n) against the CPU engine, and the GPU's general kernels too.
TEST(GpuVsCpu, KernelsWithoutTheArtificialStressAgreeToo) {
  SPH_SKIP_WITHOUT_GPU();
  sph::Scene scene = comparison_scene();
  scene.numerics.artificial_stress_epsilon = 0.0;
  for (bool specialise : {true, false}) {
    SCOPED_TRACE(specialise ? "specialised kernels" : "general kernels");
    sph::solver::GpuEngineOptions options;
    options.specialise_terms = specialise;
    compare_fields_after_first_steps(options, scene);
  }
}

TEST(GpuVsCpu, OctantSortAndSmallerCellsAgreeToo) {
  SPH_SKIP_WITHOUT_GPU();
  for (int cells : {2, 3}) {
    SCOPED_TRACE("cells_per_search_radius = " + std::to_string(cells));
    sph::solver::GpuEngineOptions options;
    options.sort_by_octant = true;
    options.cells_per_search_radius = cells;
    options.strain_rate_loop = options.force_loop =
        cells == 2 ? sph::solver::NeighbourLoop::warp_per_particle : sph::solver::NeighbourLoop::thread_per_particle;
    compare_fields_after_first_steps(options);
  }
}

// Slow motion in float32: soil drifting at 0.1 mm/s moves 2.8e-9 m a step, under half the ulp
// of x for 0.0625 <= x < 0.2 m (3.7e-9 to 7.5e-9 m), so a plain float position never moves
// there. The compensated drift (sph/physics/compensated_sum.hpp) must follow the double CPU
// engine, walls' disturbances included, within the float field bound.
TEST(GpuVsCpu, SlowDriftIsNotLostInFloat) {
  SPH_SKIP_WITHOUT_GPU();
  const sph::Scene scene = sph::test::soil_box(0.2, 0.1, 0.04, 0.005, 0.0);
  sph::ParticleSet initial = sph::generate_particles(scene);
  constexpr double kDriftSpeed = 1e-4;  // m/s
  for (std::size_t i = 0; i < initial.size(); ++i)
    if (initial.kind[i] == static_cast<std::uint8_t>(sph::ParticleKind::soil)) initial.vx[i] = kDriftSpeed;
  sph::reference::CpuEngine cpu(scene, initial);
  auto gpu = sph::solver::make_gpu_engine(scene, initial);
  constexpr int kSteps = 200;
  for (int s = 0; s < kSteps; ++s) {
    cpu.step();
    gpu->step();
  }
  sph::ParticleSet pc, pg;
  cpu.copy_particles(pc);
  gpu->copy_particles(pg);
  const Fields a = fields_by_id(pg, initial), b = fields_by_id(pc, initial);
  const double expected = kDriftSpeed * cpu.time();
  ASSERT_GT(expected, 5e-7);
  const double bound = sph::test::gpu_field_tolerance(kSteps);
  const double error = sph::verification::relative_l2(a.displacement, b.displacement);
  std::printf("slow drift: %.3g m in %d steps; displacement relative L2 gpu vs cpu %.3g (bound %.3g)\n", expected,
              kSteps, error, bound);
  EXPECT_TRUE(sph::test::relative_l2_within(a.displacement, b.displacement, bound)) << "displacement";
}

TEST(GpuVsCpu, PeakForceAndMaximumPenetrationOverAnImpact) {
  SPH_SKIP_WITHOUT_GPU();
  sph::Scene scene = comparison_scene();
  const sph::ParticleSet initial = sph::generate_particles(scene);
  sph::reference::CpuEngine cpu(scene, initial);
  auto gpu = sph::solver::make_gpu_engine(scene, initial);
  std::vector<sph::Engine*> engines = {&cpu, gpu.get()};
  std::vector<double> peak_force(2, -1e300), max_depth(2, -1e300);
  // The axial force's split (AxialForceParts): the stress part at the peak, and the impulse of
  // the viscous part over the impact (it is a small, noisy share of the force at any one step).
  std::vector<double> peak_stress_part(2, 0.0), viscous_impulse(2, 0.0);
  const double z_surface = scene.domain.bed_size_m[2];
  for (std::size_t e = 0; e < 2; ++e) {
    engines[e]->release_bodies();
    while (engines[e]->time() < sph::test::kGpuImpactDuration) {
      const double t_before = engines[e]->time();
      engines[e]->step();
      const auto b = engines[e]->body_diagnostics()[0];
      if (b.force.z > peak_force[e]) peak_stress_part[e] = b.axial_force_parts.stress(b.force.z);
      peak_force[e] = std::max(peak_force[e], b.force.z);
      max_depth[e] = std::max(max_depth[e], z_surface - b.lowest_point_z);
      viscous_impulse[e] += (engines[e]->time() - t_before) * b.axial_force_parts.viscosity;
    }
  }
  ASSERT_GT(peak_force[1], 10.0);
  std::printf("peak axial force: gpu %.6g N, cpu %.6g N; max penetration: gpu %.6g m, cpu %.6g m\n", peak_force[1],
              peak_force[0], max_depth[1], max_depth[0]);
  EXPECT_TRUE(sph::test::relative_close(peak_force[1], peak_force[0], sph::test::kGpuHeadline)) << "peak axial force";
  EXPECT_TRUE(sph::test::relative_close(max_depth[1], max_depth[0], sph::test::kGpuHeadline)) << "max penetration";
  std::printf("stress part of the peak: gpu %.6g N, cpu %.6g N; viscous impulse: gpu %.6g N s, cpu %.6g N s\n",
              peak_stress_part[1], peak_stress_part[0], viscous_impulse[1], viscous_impulse[0]);
  EXPECT_TRUE(sph::test::relative_close(peak_stress_part[1], peak_stress_part[0], sph::test::kGpuHeadline))
      << "stress part of the peak axial force";
  ASSERT_GT(viscous_impulse[0], 0.0);
  EXPECT_TRUE(sph::test::relative_close(viscous_impulse[1], viscous_impulse[0], sph::test::kGpuPairTermWork))
      << "impulse of the viscous part of the axial force";
  // The energy accounting is EngineCore's in both (pair_term_work.hpp); the passes' sums are each engine's.
  const double viscous_gpu = gpu->diagnostics().energy.viscous_dissipated;
  const double viscous_cpu = cpu.diagnostics().energy.viscous_dissipated;
  std::printf("viscous dissipation over the impact: gpu %.6g J, cpu %.6g J\n", viscous_gpu, viscous_cpu);
  ASSERT_GT(viscous_cpu, 0.0);
  EXPECT_TRUE(sph::test::relative_close(viscous_gpu, viscous_cpu, sph::test::kGpuPairTermWork)) << "viscous work";
}

TEST(GpuVsCpu, MomentumIsConservedOnTheGpu) {
  SPH_SKIP_WITHOUT_GPU();
  sph::Scene scene = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::free, {0.4, -0.2, -3.0});
  scene.bodies[0].angular_velocity_rad_s = {0.0, 5.0, 20.0};
  sph::solver::GpuEngineOptions options;
  options.track_wall_reaction = true;
  auto gpu = sph::solver::make_gpu_engine(scene, sph::generate_particles(scene), options);
  gpu->release_bodies();
  const sph::StepDiagnostics d0 = gpu->diagnostics();
  double force_scale = 0;
  for (int s = 0; s < 150; ++s) {
    gpu->step();
    force_scale = std::max(force_scale, sph::norm(gpu->body_diagnostics()[0].force));
  }
  const sph::StepDiagnostics d = gpu->diagnostics();
  ASSERT_GT(force_scale, 1.0);
  const sph::Vec3<double> residual = d.momentum - d0.momentum - d.gravity_impulse - d.wall_impulse;
  const double scale = force_scale * d.time_s + sph::norm(d0.momentum);
  std::printf("momentum residual / impulse scale: %.3g\n", sph::norm(residual) / scale);
  EXPECT_LT(sph::norm(residual) / scale, sph::test::kMomentumRoundOffFloat)
      << "residual " << residual.x << " " << residual.y << " " << residual.z;
}

// Issue 5: a GPU run continued from a saved state (through a checkpoint file) against the
// uninterrupted one.
//
// Why it is not bit-identical, and the bound. restore_state() reinstates everything the next
// steps read: the packed 4-vectors with the low position words, the sort order, each particle's
// cell key and the cell grid (the cell table is rebuilt from the keys), the displacement bound
// that schedules the next sort, the last maxima and powers. So every particle's neighbour sums
// see the same candidates in the same order with the same float inputs and give the same bits;
// no re-sort happens at the restart (a re-sort would reorder the sums and differ at float
// round-off from the first step). What is not reproducible are the double sums accumulated with
// atomicAdd across blocks (body force and torque, wall force, viscous and artificial-stress
// power, plastic work, damping): their order follows the hardware's block scheduling, so two
// uninterrupted GPU runs differ in them as much as a restarted one does. That is a relative
// difference of ~ (number of blocks) x eps_double ~ 1e-13 in the body force each step, the same
// in the body's double state, and in its float pose (upload_poses rounds it to float) usually
// none at all. Where such a rounding does flip an ulp of a body particle's float position, the
// difference spreads through the neighbour sums as any float round-off does, which the
// GPU-against-CPU bound gpu_field_tolerance(steps) covers (and kGpuBodyPosition for the body).
// The energy terms differ by the same ~1e-13 relative. Hence the bound checked below: fields
// within gpu_field_tolerance(steps since the restart) in relative L2, the body's z within
// kGpuBodyPosition; the test also prints how many particles came out bit-identical.
TEST(GpuVsCpu, RestartedRunFollowsTheUninterruptedOne) {
  SPH_SKIP_WITHOUT_GPU();
  const sph::Scene scene = comparison_scene();
  const sph::ParticleSet initial = sph::generate_particles(scene);
  const int half = sph::test::kGpuRestartHalfSteps;
  auto straight = sph::solver::make_gpu_engine(scene, initial);
  straight->release_bodies();
  for (int s = 0; s < 2 * half; ++s) straight->step();

  auto first = sph::solver::make_gpu_engine(scene, initial);
  first->release_bodies();
  for (int s = 0; s < half; ++s) first->step();
  const std::int64_t sorts_at_save = first->phase_times().sorts;
  sph::io::Checkpoint c;
  c.scene_yaml = sph::resolved_scene_yaml(scene);
  first->save_state(c.engine);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("sph-gpu-restart-" + std::to_string(::getpid()));
  const sph::io::Checkpoint back = sph::io::read_checkpoint(sph::io::write_checkpoint(dir.string(), c, 1));
  std::filesystem::remove_all(dir);
  EXPECT_EQ(back.engine.precision, "float32");
  auto second = sph::solver::make_gpu_engine(scene, initial);
  second->restore_state(back.engine);
  for (int s = 0; s < half; ++s) second->step();
  EXPECT_GT(sorts_at_save, 1) << "sorts before the restart";
  EXPECT_GT(straight->phase_times().sorts, sorts_at_save) << "and after it";
  EXPECT_EQ(second->step_count(), straight->step_count());

  sph::ParticleSet a, b;
  straight->copy_particles(a);
  second->copy_particles(b);
  std::size_t identical = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    identical += a.id[k] == b.id[k] && a.x[k] == b.x[k] && a.y[k] == b.y[k] && a.z[k] == b.z[k] &&
                 a.vx[k] == b.vx[k] && a.vy[k] == b.vy[k] && a.vz[k] == b.vz[k] && a.sxx[k] == b.sxx[k] &&
                 a.szz[k] == b.szz[k] && a.sxz[k] == b.sxz[k];
  const Fields fa = fields_by_id(a, initial), fb = fields_by_id(b, initial);
  const double bound = sph::test::gpu_field_tolerance(half);
  std::printf("GPU restart after %d + %d steps: %zu of %zu particles bit-identical (same order: %s); relative L2 "
              "displacement %.3g, velocity %.3g, stress %.3g (bound %.3g); body z difference %.3g m\n",
              half, half, identical, a.size(), a.id == b.id ? "yes" : "no",
              sph::verification::relative_l2(fb.displacement, fa.displacement),
              sph::verification::relative_l2(fb.velocity, fa.velocity),
              sph::verification::relative_l2(fb.stress, fa.stress), bound,
              second->body_diagnostics()[0].position.z - straight->body_diagnostics()[0].position.z);
  EXPECT_TRUE(sph::test::relative_l2_within(fb.displacement, fa.displacement, bound)) << "displacement";
  EXPECT_TRUE(sph::test::relative_l2_within(fb.velocity, fa.velocity, bound)) << "velocity";
  EXPECT_TRUE(sph::test::relative_l2_within(fb.stress, fa.stress, bound)) << "stress";
  EXPECT_NEAR(second->body_diagnostics()[0].position.z, straight->body_diagnostics()[0].position.z,
              sph::test::kGpuBodyPosition);
}

TEST(GpuVsCpu, TheGpuWatchdogNamesTheParticle) {
  SPH_SKIP_WITHOUT_GPU();
  const sph::Scene scene = sph::test::soil_box(0.08, 0.08, 0.05, 0.008);
  sph::ParticleSet p = sph::generate_particles(scene);
  std::size_t middle = 0;
  double best = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != static_cast<std::uint8_t>(sph::ParticleKind::soil)) continue;
    const double d = std::fabs(p.x[i] - 0.04) + std::fabs(p.y[i] - 0.04) + std::fabs(p.z[i] - 0.025);
    if (d < best) best = d, middle = i;
  }
  const std::int64_t id = p.id[middle];
  // A bad initial state is refused by the constructor.
  {
    sph::ParticleSet bad = p;
    bad.vx[middle] = std::numeric_limits<double>::quiet_NaN();
    try {
      (void)sph::solver::make_gpu_engine(scene, bad);
      ADD_FAILURE() << "the NaN went unnoticed";
    } catch (const sph::SimulationUnstable& e) {
      EXPECT_EQ(e.report().step, 0);
      EXPECT_EQ(e.report().particle_id, id);
    }
  }
  // A NaN that appears mid-run (injected into a saved state) stops the next step, in pass B's flag.
  auto gpu = sph::solver::make_gpu_engine(scene, p);
  for (int s = 0; s < 3; ++s) gpu->step();
  sph::EngineState state;
  gpu->save_state(state);
  const std::size_t n = p.size();
  std::vector<float> v = state.data.array<float>("velocity_density", n, 4);
  const std::vector<std::int32_t> ids = state.data.array<std::int32_t>("id", n);
  for (std::size_t i = 0; i < n; ++i)
    if (ids[i] == id) v[4 * i + 2] = std::numeric_limits<float>::quiet_NaN();
  state.data.set_array("velocity_density", v.data(), n, 4);
  gpu->restore_state(state);
  try {
    gpu->step();
    FAIL() << "the NaN went unnoticed";
  } catch (const sph::SimulationUnstable& e) {
    EXPECT_EQ(e.report().step, 4);
    EXPECT_EQ(e.report().particle_id, id) << e.what();
    EXPECT_EQ(e.report().problem, "its position is not finite") << e.what();
  }
  // A speed above the runaway bound.
  sph::Scene slow = scene;
  slow.run.runaway_speed_m_s = 10.0;
  auto limited = sph::solver::make_gpu_engine(slow, p);
  limited->step();
  limited->save_state(state);
  v = state.data.array<float>("velocity_density", n, 4);
  const std::vector<std::int32_t> ids2 = state.data.array<std::int32_t>("id", n);
  for (std::size_t i = 0; i < n; ++i)
    if (ids2[i] == id) v[4 * i] = 50.0f;
  state.data.set_array("velocity_density", v.data(), n, 4);
  limited->restore_state(state);
  try {
    limited->step();
    FAIL() << "50 m/s went unnoticed";
  } catch (const sph::SimulationUnstable& e) {
    EXPECT_EQ(e.report().particle_id, id) << e.what();
    EXPECT_NE(std::string(e.what()).find("runaway bound 10 m/s"), std::string::npos) << e.what();
  }
}

}  // namespace

// What the GPU engine cannot run is said, not ignored (issue 15, item 7): host code, no GPU needed.
TEST(GpuEngineScope, TheBruteForceSearchIsRefusedNotIgnored) {
  sph::Scene scene = comparison_scene();
  EXPECT_EQ(sph::solver::gpu_unsupported(scene), "");
  scene.numerics.neighbour_search = sph::NeighbourSearch::brute_force;
  const std::string why = sph::solver::gpu_unsupported(scene);
  EXPECT_EQ(why.rfind("numerics.neighbour_search: brute_force", 0), 0u) << why;
  EXPECT_NE(why.find("allowed with the GPU engine: cell_list"), std::string::npos) << why;
}
