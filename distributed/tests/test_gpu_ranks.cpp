// GPU ranks (issue 6): the GPU engine decomposed over the MPI ranks of this test (1, 2, 3),
// all sharing the host's GPU, against the same engine alone on the whole bed. ctest label gpu:
// skipped without a usable GPU, failing instead when SPH_REQUIRE_GPU=1.
//
// What "the same" means between two float32 runs whose sums add the same terms in another order
// (each rank sorts its own particles; the step's sums are reduced over the ranks): the bounds of
// the GPU-against-CPU comparison (tolerances.hpp), which are bounds on float32 round-off grown
// over the steps: fields after kGpuComparisonSteps within gpu_field_tolerance, the body within
// kGpuBodyPosition, peak axial force and maximum penetration over the impact within
// kGpuHeadline, momentum over all ranks within kMomentumRoundOffFloat.
#include <gtest/gtest.h>


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "compare.hpp"
#include "mpi_test_support.hpp"
#include "require_gpu.hpp"
#include "sph/distributed/mpi_domain.hpp"
#include "sph/distributed/mpi_session.hpp"
#include "sph/io/checkpoint_writer.hpp"
#include "sph/particles/generate.hpp"
#include "sph/solver/gpu_engine.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

using sph::distributed::DistributedGpuEngine;

using sph::test::world_rank;
using sph::test::world_size;

/// Every rank's values concatenated in rank order, on every rank.
std::vector<double> gather_all(const std::vector<double>& local) {
  const int n = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<std::size_t>(world_size())), offsets(counts.size(), 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (std::size_t r = 1; r < counts.size(); ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<double> all(static_cast<std::size_t>(offsets.back() + counts.back()));
  MPI_Allgatherv(local.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  return all;
}

/// Displacement, velocity and stress by generation id of the particles of every rank (each rank
/// passes its own); `copies` counts how often each id came (1 for every particle if the ranks
/// own each particle once).
struct FieldsById {
  std::vector<double> displacement, velocity, stress;
  std::vector<int> copies;
};

FieldsById fields_by_id(const sph::ParticleSet& mine, const sph::ParticleSet& initial) {
  std::vector<double> flat;  // id, dx, dy, dz, vx, vy, vz, six stresses
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const auto i = static_cast<std::size_t>(mine.id[k]);
    const double row[13] = {static_cast<double>(mine.id[k]), mine.x[k] - initial.x[i], mine.y[k] - initial.y[i],
                            mine.z[k] - initial.z[i], mine.vx[k], mine.vy[k], mine.vz[k], mine.sxx[k], mine.syy[k],
                            mine.szz[k], mine.sxy[k], mine.syz[k], mine.sxz[k]};
    flat.insert(flat.end(), row, row + 13);
  }
  const std::vector<double> all = gather_all(flat);
  const std::size_t n = initial.size();
  FieldsById f;
  f.displacement.assign(3 * n, 0);
  f.velocity.assign(3 * n, 0);
  f.stress.assign(6 * n, 0);
  f.copies.assign(n, 0);
  for (std::size_t r = 0; r + 13 <= all.size(); r += 13) {
    const auto i = static_cast<std::size_t>(all[r]);
    ++f.copies[i];
    for (int c = 0; c < 3; ++c) f.displacement[3 * i + c] = all[r + 1 + c];
    for (int c = 0; c < 3; ++c) f.velocity[3 * i + c] = all[r + 4 + c];
    for (int c = 0; c < 6; ++c) f.stress[6 * i + c] = all[r + 7 + c];
  }
  return f;
}

sph::ParticleSet particles_of(sph::Engine& e) {
  sph::ParticleSet p;
  e.copy_particles(p);
  return p;
}

/// Both engines after kGpuComparisonSteps of the comparison impact: every particle once over
/// the ranks, fields and body within float round-off of the single engine's.
TEST(GpuRanks, FieldsAgreeWithOneGpuAfterTheFirstSteps) {
  SPH_SKIP_WITHOUT_GPU();
  const sph::Scene scene = sph::test::gpu_comparison_impact();
  const sph::ParticleSet initial = sph::generate_particles(scene);
  ASSERT_GE(initial.size(), 50000u);
  auto alone = sph::solver::make_gpu_engine(scene, initial);
  DistributedGpuEngine d = sph::distributed::make_distributed_gpu_engine(scene, initial, MPI_COMM_WORLD);
  EXPECT_EQ(d.engine->particle_count(), initial.size());
  alone->release_bodies();
  d.engine->release_bodies();
  const int steps = sph::test::kGpuComparisonSteps;
  for (int s = 0; s < steps; ++s) {
    alone->step();
    d.engine->step();
  }
  const sph::ParticleSet mine = particles_of(*d.engine);
  const FieldsById a = fields_by_id(mine, initial);
  // The single engine's fields: rank 0's engine contributes them all, the others none.
  const FieldsById b = fields_by_id(world_rank() == 0 ? particles_of(*alone) : sph::ParticleSet{}, initial);
  const std::size_t not_once = static_cast<std::size_t>(std::count_if(a.copies.begin(), a.copies.end(),
                                                                      [](int c) { return c != 1; }));
  EXPECT_EQ(not_once, 0u) << "particles owned by no rank or by two";
  const double bound = sph::test::gpu_field_tolerance(steps);
  const double dz = d.engine->body_diagnostics()[0].position.z - alone->body_diagnostics()[0].position.z;
  if (world_rank() == 0)
    std::printf("[ info ] %d GPU ranks against one GPU after %d steps: relative L2 displacement %.3g, velocity %.3g, "
                "stress %.3g (bound %.3g); body z difference %.3g m\n",
                world_size(), steps, sph::verification::relative_l2(a.displacement, b.displacement),
                sph::verification::relative_l2(a.velocity, b.velocity),
                sph::verification::relative_l2(a.stress, b.stress), bound, dz);
  EXPECT_TRUE(sph::test::relative_l2_within(a.displacement, b.displacement, bound)) << "displacement";
  EXPECT_TRUE(sph::test::relative_l2_within(a.velocity, b.velocity, bound)) << "velocity";
  EXPECT_TRUE(sph::test::relative_l2_within(a.stress, b.stress, bound)) << "stress";
  EXPECT_LT(std::fabs(dz), sph::test::kGpuBodyPosition);
}

/// The whole rapid-penetration stage: peak axial force and maximum penetration depth of the
/// decomposed run within kGpuHeadline of one GPU's.
TEST(GpuRanks, PeakForceAndMaximumPenetrationAgreeWithOneGpu) {
  SPH_SKIP_WITHOUT_GPU();
  const sph::Scene scene = sph::test::gpu_comparison_impact();
  const sph::ParticleSet initial = sph::generate_particles(scene);
  const double z_surface = scene.domain.bed_size_m[2];
  auto impact = [&](sph::Engine& e, double& peak_force, double& max_depth) {
    e.release_bodies();
    peak_force = max_depth = -1e300;
    while (e.time() < sph::test::kGpuImpactDuration) {
      e.step();
      const auto b = e.body_diagnostics()[0];
      peak_force = std::max(peak_force, b.force.z);
      max_depth = std::max(max_depth, z_surface - b.lowest_point_z);
    }
  };
  double alone[2] = {0, 0}, ranks[2] = {0, 0};
  if (world_rank() == 0) {  // one single engine is enough
    auto e = sph::solver::make_gpu_engine(scene, initial);
    impact(*e, alone[0], alone[1]);
  }
  MPI_Bcast(alone, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  DistributedGpuEngine d = sph::distributed::make_distributed_gpu_engine(scene, initial, MPI_COMM_WORLD);
  impact(*d.engine, ranks[0], ranks[1]);
  ASSERT_GT(alone[0], 10.0);
  if (world_rank() == 0)
    std::printf("[ info ] peak axial force: %d GPU ranks %.6g N, one GPU %.6g N; max penetration: %.6g m, %.6g m; "
                "%lld sorts, %lld particles migrated by rank 0\n",
                world_size(), ranks[0], alone[0], ranks[1], alone[1],
                static_cast<long long>(d.domain->stats().builds), static_cast<long long>(d.domain->stats().migrated_out));
  EXPECT_TRUE(sph::test::relative_close(ranks[0], alone[0], sph::test::kGpuHeadline)) << "peak axial force";
  EXPECT_TRUE(sph::test::relative_close(ranks[1], alone[1], sph::test::kGpuHeadline)) << "max penetration";
}

/// The free, spinning body hitting the bed obliquely (as GpuVsCpu.MomentumIsConservedOnTheGpu):
/// momentum of soil, bodies and walls over all ranks changes by the gravity and wall impulses.
TEST(GpuRanks, MomentumIsConservedOverAllRanks) {
  SPH_SKIP_WITHOUT_GPU();
  sph::Scene scene = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::free, {0.4, -0.2, -3.0});
  scene.bodies[0].angular_velocity_rad_s = {0.0, 5.0, 20.0};
  sph::solver::GpuEngineOptions options;
  options.track_wall_reaction = true;
  DistributedGpuEngine d =
      sph::distributed::make_distributed_gpu_engine(scene, sph::generate_particles(scene), MPI_COMM_WORLD, options);
  d.engine->release_bodies();
  const sph::StepDiagnostics d0 = d.engine->diagnostics();
  double force_scale = 0;
  for (int s = 0; s < 150; ++s) {
    d.engine->step();
    force_scale = std::max(force_scale, sph::norm(d.engine->body_diagnostics()[0].force));
  }
  const sph::StepDiagnostics e = d.engine->diagnostics();
  ASSERT_GT(force_scale, 1.0);
  const sph::Vec3<double> residual = e.momentum - d0.momentum - e.gravity_impulse - e.wall_impulse;
  const double scale = force_scale * e.time_s + sph::norm(d0.momentum);
  if (world_rank() == 0)
    std::printf("[ info ] %d GPU ranks: momentum residual / impulse scale %.3g\n", world_size(),
                sph::norm(residual) / scale);
  EXPECT_LT(sph::norm(residual) / scale, sph::test::kMomentumRoundOffFloat);
}

/// A decomposed GPU run continued from its checkpoint file follows the uninterrupted one. Not bit
/// for bit (gpu_engine_state.cu: the restored subdomains re-sort at once): within the bounds of
/// GpuVsCpu.RestartedRunFollowsTheUninterruptedOne.
TEST(GpuRanks, ACheckpointContinuesTheRun) {
  SPH_SKIP_WITHOUT_GPU();
  const sph::Scene scene = sph::test::gpu_comparison_impact();
  const sph::ParticleSet initial = sph::generate_particles(scene);
  const int half = sph::test::kGpuRestartHalfSteps;
  DistributedGpuEngine a = sph::distributed::make_distributed_gpu_engine(scene, initial, MPI_COMM_WORLD);
  a.engine->release_bodies();
  for (int s = 0; s < half; ++s) a.engine->step();
  sph::io::Checkpoint c;
  c.scene_yaml = "test";
  a.engine->save_state(c.engine);
  if (world_rank() == 0) {
    EXPECT_EQ(c.engine.data.integer("ranks"), world_size());
    EXPECT_EQ(c.engine.particle_count, initial.size());
  }
  const sph::io::Checkpoint back = sph::test::checkpoint_through_a_file(c, "sph-gpu-ranks-");
  DistributedGpuEngine b = sph::distributed::make_distributed_gpu_engine(scene, initial, MPI_COMM_WORLD);
  b.engine->restore_state(back.engine);
  for (int s = 0; s < half; ++s) {
    a.engine->step();
    b.engine->step();
  }
  EXPECT_EQ(b.engine->step_count(), a.engine->step_count());
  const FieldsById fa = fields_by_id(particles_of(*a.engine), initial);
  const FieldsById fb = fields_by_id(particles_of(*b.engine), initial);
  EXPECT_EQ(std::count(fb.copies.begin(), fb.copies.end(), 1), static_cast<std::ptrdiff_t>(initial.size()));
  const double bound = sph::test::gpu_field_tolerance(half);
  const double dz = b.engine->body_diagnostics()[0].position.z - a.engine->body_diagnostics()[0].position.z;
  if (world_rank() == 0)
    std::printf("[ info ] %d GPU ranks restarted after %d + %d steps: relative L2 displacement %.3g, velocity %.3g, "
                "stress %.3g (bound %.3g); body z difference %.3g m\n",
                world_size(), half, half, sph::verification::relative_l2(fb.displacement, fa.displacement),
                sph::verification::relative_l2(fb.velocity, fa.velocity),
                sph::verification::relative_l2(fb.stress, fa.stress), bound, dz);
  EXPECT_TRUE(sph::test::relative_l2_within(fb.displacement, fa.displacement, bound)) << "displacement";
  EXPECT_TRUE(sph::test::relative_l2_within(fb.velocity, fa.velocity, bound)) << "velocity";
  EXPECT_TRUE(sph::test::relative_l2_within(fb.stress, fa.stress, bound)) << "stress";
  EXPECT_LT(std::fabs(dz), sph::test::kGpuBodyPosition);
  // A one-GPU engine refuses the decomposed checkpoint.
  if (world_rank() == 0) {
    auto one = sph::solver::make_gpu_engine(scene, initial);
    EXPECT_THROW(one->restore_state(back.engine), std::runtime_error);
  }
}

}  // namespace
