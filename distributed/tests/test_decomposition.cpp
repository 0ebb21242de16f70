// The decomposition on synthetic particle sets (any rank count; run with 1, 2 and 3 ranks):
// slab cuts by count, the halo (every neighbour of an owned particle is present, every ghost a
// bit-exact copy of its owner), migration (a particle that crosses a cut changes owner and is
// counted exactly once, every step), rebalancing, and a short impact run against one rank.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <set>
#include <vector>


#include "mpi_test_support.hpp"
#include "sph/distributed/mpi_domain.hpp"
#include "sph/io/checkpoint_writer.hpp"
#include "sph/distributed/mpi_session.hpp"
#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

using sph::distributed::DecompositionOptions;
using sph::distributed::DistributedCpuEngine;
using sph::distributed::MpiDomain;
using sph::distributed::SlabDecomposition;

using sph::test::world_rank;
using sph::test::world_size;

/// Every rank's `local` values concatenated in rank order, on every rank.
template <class T>
std::vector<T> gather_all(const std::vector<T>& local) {
  const MPI_Datatype type = sizeof(T) == 8 ? MPI_INT64_T : MPI_INT32_T;
  static_assert(sizeof(T) == 8 || sizeof(T) == 4, "8- or 4-byte values");
  const int n = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<std::size_t>(world_size())), offsets(counts.size(), 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (std::size_t r = 1; r < counts.size(); ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<T> all(static_cast<std::size_t>(offsets.back() + counts.back()));
  // Doubles travel as their bits (an 8-byte integer type): exact.
  MPI_Allgatherv(local.data(), n, type, all.data(), counts.data(), offsets.data(), type, MPI_COMM_WORLD);
  return all;
}

template <class T>
std::vector<T> prefix(const std::vector<T>& v, std::size_t n) {
  return std::vector<T>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
}

/// The owned particles of every rank, gathered: id -> index into the arrays.
struct Everyone {
  std::vector<std::int64_t> id;
  std::vector<double> x, y, z, vx, vy, vz, density, sxx, syy, szz, sxy, syz, sxz;
  std::map<std::int64_t, std::size_t> where;
  std::size_t duplicates = 0;
  explicit Everyone(const sph::reference::CpuEngine& e) {
    const sph::ParticleSet& p = e.particles();
    const std::size_t n = e.owned_count();
    id = gather_all(prefix(p.id, n));
    for (auto [to, from] : {std::pair{&x, &p.x}, {&y, &p.y}, {&z, &p.z}, {&vx, &p.vx}, {&vy, &p.vy}, {&vz, &p.vz},
                            {&density, &p.density}, {&sxx, &p.sxx}, {&syy, &p.syy}, {&szz, &p.szz},
                            {&sxy, &p.sxy}, {&syz, &p.syz}, {&sxz, &p.sxz}})
      *to = gather_all(prefix(*from, n));
    for (std::size_t k = 0; k < id.size(); ++k)
      if (!where.emplace(id[k], k).second) ++duplicates;
  }
};

void expect_each_particle_once(const sph::reference::CpuEngine& e, std::size_t total, const char* when) {
  const Everyone all(e);
  EXPECT_EQ(all.id.size(), total) << when << ": particles owned over all ranks";
  EXPECT_EQ(all.duplicates, 0u) << when << ": particles owned by two ranks";
  EXPECT_EQ(e.particle_count(), total) << when;
}

TEST(SlabCuts, TheRanksTogetherCutAsOneArrayDoesAndByCount) {
  const sph::Scene scene = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::vertical, {0, 0, -1});
  const sph::ParticleSet all = sph::generate_particles(scene);
  for (int parts : {2, 3, 5}) {
    const std::vector<double> cuts = sph::distributed::cuts_by_count(all.x, parts);
    ASSERT_EQ(cuts.size(), static_cast<std::size_t>(parts - 1));
    // This rank's share (every size-th particle) of the same coordinates, cut together.
    std::vector<double> mine;
    for (std::size_t i = static_cast<std::size_t>(world_rank()); i < all.size(); i += static_cast<std::size_t>(world_size()))
      mine.push_back(all.x[i]);
    const std::vector<double> together = sph::distributed::cuts_by_count(MPI_COMM_WORLD, mine, parts);
    EXPECT_EQ(std::memcmp(cuts.data(), together.data(), cuts.size() * sizeof(double)), 0) << parts << " parts";
    // Each cut in the middle of the gap between the coordinates either side of it; each slab
    // holds its share to within one lattice plane.
    std::vector<double> sorted = all.x;
    std::sort(sorted.begin(), sorted.end());
    for (double c : cuts) {
      const auto above = std::lower_bound(sorted.begin(), sorted.end(), c);
      ASSERT_TRUE(above != sorted.begin() && above != sorted.end());
      const double a = *(above - 1), b = *above;
      EXPECT_LE(std::fabs(c - 0.5 * (a + b)), 2 * std::nextafter(b, 1e9) - 2 * b) << "cut " << c;
    }
    SlabDecomposition d;
    d.cuts = cuts;
    std::vector<std::size_t> count(static_cast<std::size_t>(parts), 0);
    std::map<double, std::size_t> plane;
    for (double x : all.x) {
      ++count[static_cast<std::size_t>(d.owner(x))];
      ++plane[x];
    }
    std::size_t largest_plane = 0;
    for (const auto& [x, c] : plane) largest_plane = std::max(largest_plane, c);
    for (int r = 0; r < parts; ++r)
      EXPECT_LE(std::fabs(static_cast<double>(count[static_cast<std::size_t>(r)]) - static_cast<double>(all.size()) / parts),
                static_cast<double>(largest_plane))
          << "slab " << r << " of " << parts;
  }
}

TEST(Halo, EveryNeighbourOfAnOwnedParticleIsHereAndEveryGhostIsItsOwnersCopy) {
  const sph::Scene scene = sph::test::small_impact(0.006, 0.05, sph::BodyMotion::vertical, {0, 0, -3});
  const sph::ParticleSet generated = sph::generate_particles(scene);
  DistributedCpuEngine d = sph::distributed::make_distributed_cpu_engine(scene, generated, MPI_COMM_WORLD);
  const sph::reference::CpuEngine& e = *d.engine;
  expect_each_particle_once(e, generated.size(), "after the first build");
  const Everyone all(e);
  const sph::ParticleSet& p = e.particles();
  const std::size_t owned = e.owned_count();
  std::set<std::int64_t> here(p.id.begin(), p.id.end());
  EXPECT_EQ(here.size(), p.size()) << "a particle is here twice";
  EXPECT_EQ(static_cast<std::int64_t>(p.size() - owned), d.domain->stats().ghosts);
  if (world_size() == 1) {
    EXPECT_EQ(p.size(), owned) << "one rank has no ghosts";
  }
  // Brute force over all particles: the neighbours (within the search radius) of every owned one.
  const double r2 = e.search_radius() * e.search_radius();
  std::size_t missing = 0;
  for (std::size_t i = 0; i < owned; ++i)
    for (std::size_t k = 0; k < all.id.size(); ++k) {
      const double dx = p.x[i] - all.x[k], dy = p.y[i] - all.y[k], dz = p.z[i] - all.z[k];
      if (dx * dx + dy * dy + dz * dz < r2 && here.count(all.id[k]) == 0) ++missing;
    }
  EXPECT_EQ(missing, 0u) << "neighbours of owned particles that are neither owned nor ghosts";
  // Ghosts: the owner's values, bit for bit (after the constructor's refresh).
  std::size_t different = 0;
  for (std::size_t g = owned; g < p.size(); ++g) {
    const auto it = all.where.find(p.id[g]);
    ASSERT_NE(it, all.where.end()) << "ghost " << p.id[g] << " has no owner";
    const std::size_t k = it->second;
    const double mine[] = {p.x[g], p.y[g], p.z[g], p.vx[g], p.vy[g], p.vz[g], p.density[g],
                           p.sxx[g], p.syy[g], p.szz[g], p.sxy[g], p.syz[g], p.sxz[g]};
    const double theirs[] = {all.x[k], all.y[k], all.z[k], all.vx[k], all.vy[k], all.vz[k], all.density[k],
                             all.sxx[k], all.syy[k], all.szz[k], all.sxy[k], all.syz[k], all.sxz[k]};
    if (std::memcmp(mine, theirs, sizeof mine) != 0) ++different;
  }
  EXPECT_EQ(different, 0u) << "ghosts that differ from their owners";
  // Ghosts are within the halo of this slab, owned particles inside it.
  const SlabDecomposition& s = d.domain->slabs();
  const double w = e.search_radius();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double c = s.axis == 0 ? p.x[i] : p.y[i];
    if (i < owned) {
      EXPECT_EQ(s.owner(c), world_rank());
    } else {
      EXPECT_NE(s.owner(c), world_rank());
      EXPECT_TRUE(c >= s.lower(world_rank()) - w && c < s.upper(world_rank()) + w);
    }
  }
}

TEST(Migration, AParticleThatCrossesACutChangesOwnerAndIsCountedOnceEveryStep) {
  // Soil sliding along x at 2 m/s without gravity: every particle crosses lattice planes and
  // the cuts between them.
  sph::Scene scene = sph::test::soil_box(0.06, 0.03, 0.02, 0.004, 0.0);
  sph::ParticleSet generated = sph::generate_particles(scene);
  for (std::size_t i = 0; i < generated.size(); ++i)
    if (generated.kind[i] == static_cast<std::uint8_t>(sph::ParticleKind::soil)) generated.vx[i] = 2.0;
  DistributedCpuEngine d = sph::distributed::make_distributed_cpu_engine(scene, generated, MPI_COMM_WORLD);
  sph::reference::CpuEngine& e = *d.engine;
  const SlabDecomposition first = d.domain->slabs();
  std::map<std::int64_t, int> first_owner;
  {
    const sph::ParticleSet& p = e.particles();
    for (std::size_t i = 0; i < e.owned_count(); ++i) first_owner[p.id[i]] = world_rank();
  }
  int steps = 0;
  for (; steps < 400 && e.time() < 2.5e-3; ++steps) {
    e.step();
    expect_each_particle_once(e, generated.size(), "after a step");
    if (::testing::Test::HasFailure()) break;
  }
  std::int64_t migrated = d.domain->stats().migrated_out;
  MPI_Allreduce(MPI_IN_PLACE, &migrated, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  // 2 m/s over 2.5 ms is 5 mm, more than a lattice spacing: particles have left their first slab.
  EXPECT_GT(e.neighbour_list_builds(), 2u);
  if (world_size() > 1) {
    EXPECT_GT(migrated, 0) << "no particle changed owner in " << steps << " steps";
    // Those now owned here that started elsewhere arrived by migration.
    const sph::ParticleSet& p = e.particles();
    std::size_t arrived = 0;
    for (std::size_t i = 0; i < e.owned_count(); ++i)
      if (first_owner.count(p.id[i]) == 0) ++arrived;
    std::int64_t arrivals = static_cast<std::int64_t>(arrived);
    MPI_Allreduce(MPI_IN_PLACE, &arrivals, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_GT(arrivals, 0);
    EXPECT_LE(arrivals, migrated);
  } else {
    EXPECT_EQ(migrated, 0);
  }
  (void)first;
}

TEST(Rebalance, ASkewedStartIsRecutByCountAtTheFirstBuild) {
  if (world_size() < 2) GTEST_SKIP() << "needs 2 or more ranks";
  const sph::Scene scene = sph::test::small_impact(0.006, 0.05, sph::BodyMotion::vertical, {0, 0, -3});
  const sph::ParticleSet generated = sph::generate_particles(scene);
  // All cuts just above the lowest x: rank 0 gets one plane, the last rank almost everything.
  SlabDecomposition skewed;
  skewed.axis = 0;
  const double lowest = *std::min_element(generated.x.begin(), generated.x.end());
  for (int k = 1; k < world_size(); ++k) skewed.cuts.push_back(lowest + 1e-6 * k);
  DistributedCpuEngine d = sph::distributed::make_distributed_cpu_engine(scene, generated, MPI_COMM_WORLD, {}, {},
                                                                         &skewed);
  EXPECT_EQ(d.domain->stats().rebalances, 1);
  expect_each_particle_once(*d.engine, generated.size(), "after the rebalance");
  const SlabDecomposition balanced = MpiDomain::initial(generated, 0, world_size());
  EXPECT_EQ(d.domain->slabs().cuts, balanced.cuts) << "the rebalance cuts as the initial decomposition does";
  EXPECT_LT(d.domain->imbalance(), 0.5);
}

/// The free, spinning body of verification/engine/test_conservation.cpp, hitting the bed obliquely.
sph::Scene oblique_impact() {
  sph::Scene scene = sph::test::small_impact(0.006, 0.05, sph::BodyMotion::free, {0.4, -0.2, -3.0});
  scene.bodies[0].angular_velocity_rad_s = {0.0, 5.0, 20.0};
  return scene;
}

TEST(Engine, AgreesWithOneRankAndConservesMomentumOverAllRanks) {
  const sph::Scene scene = oblique_impact();
  const sph::ParticleSet generated = sph::generate_particles(scene);
  sph::reference::CpuEngineOptions options;
  options.track_wall_reaction = true;
  sph::reference::CpuEngine alone(scene, generated, options);
  DistributedCpuEngine d = sph::distributed::make_distributed_cpu_engine(scene, generated, MPI_COMM_WORLD, options);
  sph::reference::CpuEngine& e = *d.engine;
  alone.release_bodies();
  e.release_bodies();
  const sph::StepDiagnostics d0 = e.diagnostics();
  double force_scale = 0;
  constexpr int kSteps = 100;
  for (int s = 0; s < kSteps; ++s) {
    alone.step();
    e.step();
    force_scale = std::max(force_scale, sph::norm(e.bodies()[0].force));
  }
  ASSERT_GT(force_scale, 1.0) << "the body must have hit the soil";
  expect_each_particle_once(e, generated.size(), "at the end");
  const sph::StepDiagnostics a = alone.diagnostics(), b = e.diagnostics();
  // Momentum over all ranks: change = gravity and wall impulses (as on one rank).
  const sph::Vec3<double> residual = b.momentum - d0.momentum - b.gravity_impulse - b.wall_impulse;
  const double scale = force_scale * b.time_s + sph::norm(d0.momentum);
  EXPECT_LT(sph::norm(residual) / scale, sph::test::kMomentumRoundOff);
  const sph::BodyState sa = sph::body_state(alone.bodies()[0]), sb = sph::body_state(e.bodies()[0]);
  if (world_size() == 1) {
    // One rank with a domain is the engine alone, bit for bit.
    EXPECT_EQ(std::memcmp(&sa, &sb, sizeof sa), 0) << "body state";
    EXPECT_EQ(std::memcmp(&a.energy, &b.energy, sizeof a.energy), 0) << "energies";
    EXPECT_EQ(std::memcmp(&a.momentum, &b.momentum, sizeof a.momentum), 0) << "momentum";
    EXPECT_EQ(a.dt_s, b.dt_s);
  }
  // Several ranks: the same sums in another order. The state agrees to round-off grown over the
  // steps (distributed/README.md: measured, and why this bound).
  const double tol = sph::test::kRankCountRoundOff;
  EXPECT_EQ(a.step, b.step);
  EXPECT_NEAR(a.time_s, b.time_s, tol * a.time_s);
  EXPECT_LT(sph::norm(sb.position - sa.position), tol * 0.05) << "body position (m, body size 0.05 m)";
  EXPECT_LT(sph::norm(sb.velocity - sa.velocity), tol * sph::norm(sa.velocity)) << "body velocity";
  EXPECT_LT(sph::norm(sb.force - sa.force), tol * force_scale) << "body force";
  EXPECT_NEAR(a.energy.total(), b.energy.total(), tol * (a.energy.kinetic_bodies + std::fabs(a.energy.total())));
  // Every particle, by id.
  const Everyone all(e);
  const sph::ParticleSet& p = alone.particles();
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto it = all.where.find(p.id[i]);
    ASSERT_NE(it, all.where.end());
    const std::size_t k = it->second;
    worst = std::max({worst, std::fabs(p.x[i] - all.x[k]), std::fabs(p.y[i] - all.y[k]), std::fabs(p.z[i] - all.z[k])});
  }
  RecordProperty("worst_position_difference_m", std::to_string(worst));
  if (world_rank() == 0) std::printf("[ info ] %d ranks: worst particle position difference %.3g m, body force %.3g N\n",
                                     world_size(), worst, sph::norm(sb.force - sa.force));
  EXPECT_LT(worst, tol * 0.006) << "particle position (m, against dp = 6 mm)";
}

TEST(Checkpoint, ADecomposedEngineContinuesBitForBitFromItsCheckpointFile) {
  sph::Scene scene = oblique_impact();
  scene.numerics.particle_spacing_m = 0.006;
  const sph::ParticleSet generated = sph::generate_particles(scene);
  DistributedCpuEngine a = sph::distributed::make_distributed_cpu_engine(scene, generated, MPI_COMM_WORLD);
  a.engine->release_bodies();
  for (int s = 0; s < 20; ++s) a.engine->step();
  // Through a file, as a restart does: rank 0 writes the gathered state, every rank reads it.
  sph::io::Checkpoint c;
  c.scene_yaml = "test";
  a.engine->save_state(c.engine);
  if (world_rank() == 0) {
    EXPECT_EQ(c.engine.data.integer("ranks"), world_size());
    EXPECT_EQ(c.engine.particle_count, generated.size());
  }
  const sph::io::Checkpoint back = sph::test::checkpoint_through_a_file(c, "sph-mpi-checkpoint-");
  DistributedCpuEngine b = sph::distributed::make_distributed_cpu_engine(scene, generated, MPI_COMM_WORLD);
  b.engine->restore_state(back.engine);
  EXPECT_EQ(b.engine->owned_count(), a.engine->owned_count());
  EXPECT_EQ(b.domain->slabs().cuts, a.domain->slabs().cuts);
  for (int s = 0; s < 25; ++s) {
    a.engine->step();
    b.engine->step();
  }
  const sph::ParticleSet& p = a.engine->particles();
  const sph::ParticleSet& q = b.engine->particles();
  ASSERT_EQ(p.size(), q.size());
  auto same = [](const std::vector<double>& u, const std::vector<double>& v) {
    return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(double)) == 0;
  };
  EXPECT_TRUE(same(p.x, q.x) && same(p.y, q.y) && same(p.z, q.z) && same(p.vx, q.vx) && same(p.density, q.density) &&
              same(p.sxx, q.sxx) && same(p.plastic_strain, q.plastic_strain));
  EXPECT_EQ(p.id, q.id);
  const sph::BodyState sa = sph::body_state(a.engine->bodies()[0]), sb = sph::body_state(b.engine->bodies()[0]);
  EXPECT_EQ(std::memcmp(&sa, &sb, sizeof sa), 0);
  const sph::StepDiagnostics da = a.engine->diagnostics(), db = b.engine->diagnostics();
  EXPECT_EQ(std::memcmp(&da.energy, &db.energy, sizeof da.energy), 0);
  EXPECT_EQ(a.domain->stats().builds, b.domain->stats().builds);
  EXPECT_EQ(a.domain->stats().halo_refreshes, b.domain->stats().halo_refreshes);
}

TEST(Checkpoint, ACheckpointOfAnotherRankCountIsRefused) {
  const sph::Scene scene = oblique_impact();
  const sph::ParticleSet generated = sph::generate_particles(scene);
  DistributedCpuEngine a = sph::distributed::make_distributed_cpu_engine(scene, generated, MPI_COMM_WORLD);
  sph::EngineState st;
  a.engine->save_state(st);
  // Every rank builds the same record by hand: as if saved by one more rank.
  sph::EngineState other = st;
  other.data = sph::StateRecord{};
  other.data.set_integer("ranks", world_size() + 1);
  other.particle_count = generated.size();
  try {
    a.engine->restore_state(other);
    ADD_FAILURE() << "restored a state of another rank count";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("continue it with mpirun -np " + std::to_string(world_size() + 1)),
              std::string::npos)
        << e.what();
  }
  // And the one-process engine refuses a decomposed state, naming sph-mpi.
  if (world_rank() == 0) {
    sph::reference::CpuEngine alone(scene, generated);
    EXPECT_THROW(alone.restore_state(st), std::runtime_error);
  }
}

}  // namespace
