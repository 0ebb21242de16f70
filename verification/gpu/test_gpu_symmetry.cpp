// Symmetry planes on the GPU (issue 16 item 1; sph/physics/symmetry.hpp, solver/src/
// gpu_engine_mirror.cu): the GPU's quarter and half domains against the CPU engine's (fields
// after the first steps within float tolerance), against the GPU's own full domain over an
// impact (peak axial force and maximum depth within kGpuHeadline, as the issue asks of the
// paper's cases), and a restarted quarter run against the uninterrupted one. Skipped without a
// usable GPU, failing instead when SPH_REQUIRE_GPU=1.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <utility>

#include "compare.hpp"
#include "particle_fields.hpp"
#include "require_gpu.hpp"
#include "sph/io/checkpoint_writer.hpp"
#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/run/engine_state.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/solver/gpu_engine.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

sph::Scene symmetric(sph::DomainSymmetry symmetry) {
  sph::Scene s = sph::test::gpu_comparison_impact();
  s.domain.symmetry = symmetry;
  return s;
}

using sph::test::fields_by_id;

TEST(GpuSymmetry, QuarterAndHalfDomainsAgreeWithTheCpuEngines) {
  SPH_SKIP_WITHOUT_GPU();
  // The quarter domain under adami too: its extrapolated boundary stress needs the ghosts
  // refreshed once more between passes A and B (issue 17 item 1).
  using sph::BoundaryTreatment;
  for (auto [symmetry, treatment] : {std::pair{sph::DomainSymmetry::half, BoundaryTreatment::constitutive_points},
                                     std::pair{sph::DomainSymmetry::quarter, BoundaryTreatment::constitutive_points},
                                     std::pair{sph::DomainSymmetry::quarter, BoundaryTreatment::adami}}) {
    SCOPED_TRACE(std::string("domain.symmetry ") + sph::to_string(symmetry) + ", boundary_treatment " +
                 sph::to_string(treatment));
    sph::Scene scene = symmetric(symmetry);
    scene.numerics.boundary_treatment = treatment;
    const sph::ParticleSet initial = sph::generate_particles(scene);
    sph::reference::CpuEngine cpu(scene, initial);
    auto gpu = sph::solver::make_gpu_engine(scene, initial);
    EXPECT_EQ(gpu->particle_count(), initial.size()) << "the ghosts are not counted";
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
    ASSERT_EQ(pg.size(), initial.size());
    const sph::test::ParticleFields g = fields_by_id(pg, initial), c = fields_by_id(pc, initial);
    const double bound = sph::test::gpu_field_tolerance(steps);
    std::printf("%s (%s): relative L2 after %d steps: displacement %.3g, velocity %.3g, stress %.3g (bound %.3g)\n",
                sph::to_string(symmetry), sph::to_string(treatment), steps, sph::verification::relative_l2(g.displacement, c.displacement),
                sph::verification::relative_l2(g.velocity, c.velocity),
                sph::verification::relative_l2(g.stress, c.stress), bound);
    EXPECT_TRUE(sph::test::relative_l2_within(g.displacement, c.displacement, bound)) << "displacement";
    EXPECT_TRUE(sph::test::relative_l2_within(g.velocity, c.velocity, bound)) << "velocity";
    EXPECT_TRUE(sph::test::relative_l2_within(g.stress, c.stress, bound)) << "stress";
    EXPECT_TRUE(sph::test::relative_close(gpu->body_diagnostics()[0].force.z, cpu.body_diagnostics()[0].force.z,
                                          sph::test::kGpuHeadline))
        << "whole-body force: gpu " << gpu->body_diagnostics()[0].force.z << ", cpu "
        << cpu.body_diagnostics()[0].force.z;
  }
}

TEST(GpuSymmetry, QuarterDomainGivesTheFullDomainsPeakForceAndDepth) {
  SPH_SKIP_WITHOUT_GPU();
  std::map<sph::DomainSymmetry, std::tuple<double, double, double>> results;  // peak force, depth, final energy
  for (sph::DomainSymmetry symmetry : {sph::DomainSymmetry::none, sph::DomainSymmetry::quarter}) {
    const sph::Scene scene = symmetric(symmetry);
    auto gpu = sph::solver::make_gpu_engine(scene, sph::generate_particles(scene));
    gpu->release_bodies();
    double peak = -1e300, depth = -1e300;
    const double z_surface = scene.domain.bed_size_m[2];
    while (gpu->time() < sph::test::kGpuImpactDuration) {
      gpu->step();
      const sph::BodyDiagnostics b = gpu->body_diagnostics()[0];
      peak = std::max(peak, b.force.z);
      depth = std::max(depth, z_surface - b.lowest_point_z);
    }
    results[symmetry] = {peak, depth, gpu->diagnostics().energy.total()};
  }
  const auto [peak_full, depth_full, energy_full] = results[sph::DomainSymmetry::none];
  const auto [peak_quarter, depth_quarter, energy_quarter] = results[sph::DomainSymmetry::quarter];
  std::printf("peak axial force: full %.7g N, quarter %.7g N; max depth: full %.7g m, quarter %.7g m; total energy: "
              "full %.7g J, quarter %.7g J\n",
              peak_full, peak_quarter, depth_full, depth_quarter, energy_full, energy_quarter);
  ASSERT_GT(peak_full, 10.0);
  EXPECT_TRUE(sph::test::relative_close(peak_quarter, peak_full, sph::test::kGpuHeadline)) << "peak axial force";
  EXPECT_TRUE(sph::test::relative_close(depth_quarter, depth_full, sph::test::kGpuHeadline)) << "max depth";
  EXPECT_TRUE(sph::test::relative_close(energy_quarter, energy_full, sph::test::kGpuHeadline)) << "total energy";
}

// As GpuVsCpu.RestartedRunFollowsTheUninterruptedOne, with the mirror ghosts saved and restored
// (their places and sources): the same bound, for the same reason.
TEST(GpuSymmetry, RestartedQuarterRunFollowsTheUninterruptedOne) {
  SPH_SKIP_WITHOUT_GPU();
  const sph::Scene scene = symmetric(sph::DomainSymmetry::quarter);
  const sph::ParticleSet initial = sph::generate_particles(scene);
  const int half = sph::test::kGpuRestartHalfSteps;
  auto straight = sph::solver::make_gpu_engine(scene, initial);
  straight->release_bodies();
  for (int s = 0; s < 2 * half; ++s) straight->step();

  auto first = sph::solver::make_gpu_engine(scene, initial);
  first->release_bodies();
  for (int s = 0; s < half; ++s) first->step();
  sph::io::Checkpoint c;
  c.scene_yaml = sph::resolved_scene_yaml(scene);
  first->save_state(c.engine);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("sph-gpu-mirror-restart-" + std::to_string(::getpid()));
  const sph::io::Checkpoint back = sph::io::read_checkpoint(sph::io::write_checkpoint(dir.string(), c, 1));
  std::filesystem::remove_all(dir);
  auto second = sph::solver::make_gpu_engine(scene, initial);
  second->restore_state(back.engine);
  for (int s = 0; s < half; ++s) second->step();
  EXPECT_GT(straight->phase_times().sorts, 1) << "sorts, each rebuilding the ghosts";

  sph::ParticleSet a, b;
  straight->copy_particles(a);
  second->copy_particles(b);
  ASSERT_EQ(a.size(), b.size());
  std::size_t identical = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    identical += a.id[k] == b.id[k] && a.x[k] == b.x[k] && a.y[k] == b.y[k] && a.z[k] == b.z[k] &&
                 a.vx[k] == b.vx[k] && a.szz[k] == b.szz[k] && a.sxz[k] == b.sxz[k];
  const sph::test::ParticleFields fa = fields_by_id(a, initial), fb = fields_by_id(b, initial);
  const double bound = sph::test::gpu_field_tolerance(half);
  std::printf("quarter GPU restart after %d + %d steps: %zu of %zu particles bit-identical; relative L2 displacement "
              "%.3g, velocity %.3g, stress %.3g (bound %.3g)\n",
              half, half, identical, a.size(), sph::verification::relative_l2(fb.displacement, fa.displacement),
              sph::verification::relative_l2(fb.velocity, fa.velocity),
              sph::verification::relative_l2(fb.stress, fa.stress), bound);
  EXPECT_TRUE(sph::test::relative_l2_within(fb.displacement, fa.displacement, bound)) << "displacement";
  EXPECT_TRUE(sph::test::relative_l2_within(fb.velocity, fa.velocity, bound)) << "velocity";
  EXPECT_TRUE(sph::test::relative_l2_within(fb.stress, fa.stress, bound)) << "stress";
  EXPECT_NEAR(second->body_diagnostics()[0].position.z, straight->body_diagnostics()[0].position.z,
              sph::test::kGpuBodyPosition);
}

}  // namespace
