// The cell-list neighbour search against the O(N^2) oracle, and the engine's results with
// either search (they must be identical: both lists are sorted, so sums run in one order).
#include <gtest/gtest.h>

#include <random>

#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/reference/neighbour_list.hpp"
#include "test_scenes.hpp"

namespace {

using sph::reference::NeighbourList;
using sph::reference::PositionArrays;

TEST(NeighbourList, CellListEqualsBruteForceOnRandomPoints) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = 3000;
  std::vector<double> x(n), y(n), z(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = u(rng);
    y[i] = 0.5 * u(rng);
    z[i] = 0.25 * u(rng);
  }
  x[7] = x[8]; y[7] = y[8]; z[7] = z[8];  // a coincident pair
  const PositionArrays p{x.data(), y.data(), z.data(), n};
  for (double radius : {0.03, 0.07, 0.2}) {
    NeighbourList cells, brute;
    cells.build_cell_list(p, radius);
    brute.build_brute_force(p, radius);
    ASSERT_EQ(cells.total_pairs(), brute.total_pairs()) << "radius " << radius;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(cells.count(i), brute.count(i)) << "particle " << i;
      EXPECT_TRUE(std::equal(cells.begin(i), cells.end(i), brute.begin(i))) << "particle " << i;
    }
  }
}

TEST(NeighbourList, LatticeNeighbourCountMatchesSphereVolume) {
  // On a cubic lattice the number of neighbours within r of an interior point is the
  // number of integer points in a ball: 2h = 3.4 dp gives 170 (counted exactly below).
  const int m = 16;
  std::vector<double> x, y, z;
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        x.push_back(i);
        y.push_back(j);
        z.push_back(k);
      }
  const PositionArrays p{x.data(), y.data(), z.data(), x.size()};
  NeighbourList list;
  list.build_cell_list(p, 3.4);
  int expected = 0;
  for (int k = -4; k <= 4; ++k)
    for (int j = -4; j <= 4; ++j)
      for (int i = -4; i <= 4; ++i)
        if ((i || j || k) && i * i + j * j + k * k < 3.4 * 3.4) ++expected;
  const std::size_t centre = (8 * m + 8) * m + 8;
  EXPECT_EQ(list.count(centre), static_cast<std::size_t>(expected));
}

TEST(CpuEngine, CellListAndBruteForceRunsAreIdentical) {
  const sph::Scene scene = sph::test::small_impact(0.006, 0.05, sph::BodyMotion::vertical, {0.0, 0.0, -3.0});
  sph::reference::CpuEngineOptions options;
  options.sort_particles = false;  // same particle order in both runs
  sph::reference::CpuEngine a(scene, sph::generate_particles(scene), options);
  sph::Scene brute_scene = scene;
  brute_scene.numerics.neighbour_search = sph::NeighbourSearch::brute_force;
  sph::reference::CpuEngine b(brute_scene, sph::generate_particles(brute_scene), options);
  a.release_bodies();
  b.release_bodies();
  for (int s = 0; s < 40; ++s) {
    a.step();
    b.step();
  }
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    ASSERT_EQ(pa.z[i], pb.z[i]) << i;
    ASSERT_EQ(pa.szz[i], pb.szz[i]) << i;
  }
  EXPECT_EQ(a.bodies()[0].state.position.z, b.bodies()[0].state.position.z);
}

}  // namespace
