// The symmetric pair loop's schedule (reference/include/sph/reference/pair_schedule.hpp): every
// unordered pair of a neighbour list is visited exactly once, every owned particle is in one
// chunk, and the chunks of one colour never write to the same particle (the property that makes
// the loop's sums independent of the thread count).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "sph/reference/neighbour_list.hpp"
#include "sph/reference/pair_schedule.hpp"

namespace {

using sph::reference::NeighbourList;
using sph::reference::PairSchedule;
using sph::reference::PositionArrays;

struct Cloud {
  std::vector<double> x, y, z;
  PositionArrays view() const { return {x.data(), y.data(), z.data(), x.size()}; }
};

Cloud random_cloud(std::size_t n) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back(u(rng));
    c.y.push_back(0.6 * u(rng));
    c.z.push_back(0.4 * u(rng));
  }
  return c;
}

TEST(PairSchedule, VisitsEveryPairOnceAndColoursNeverShareAWrittenParticle) {
  const Cloud cloud = random_cloud(4000);
  // The last 500 points stand for ghosts: in the lists, never owned, never written to.
  const std::size_t owned = 3500;
  for (double radius : {0.05, 0.11, 0.3}) {
    SCOPED_TRACE("radius " + std::to_string(radius));
    NeighbourList list;
    list.build_cell_list(cloud.view(), radius, owned);
    PairSchedule schedule;
    schedule.build(cloud.view(), list, owned);
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> visits;
    schedule.for_each_pair(list, [&](std::size_t i, const std::uint32_t* first, const std::uint32_t* last) {
      for (const std::uint32_t* it = first; it != last; ++it) {
#pragma omp critical
        ++visits[{static_cast<std::uint32_t>(i), *it}];
      }
    });
    // Every list entry (i, j) with j > i visited once; (j, i) never.
    std::size_t expected = 0;
    for (std::size_t i = 0; i < owned; ++i)
      for (const std::uint32_t* it = list.begin(i); it != list.end(i); ++it) {
        if (*it < i) continue;
        ++expected;
        ASSERT_EQ((visits[{static_cast<std::uint32_t>(i), *it}]), 1) << i << " " << *it;
      }
    EXPECT_EQ(visits.size(), expected);
    // Each owned particle in exactly one chunk.
    std::vector<std::uint32_t> order = schedule.particle_order();
    ASSERT_EQ(order.size(), owned);
    std::sort(order.begin(), order.end());
    for (std::size_t i = 0; i < owned; ++i) ASSERT_EQ(order[i], i);
    // The particles a chunk's visits write to (its own and their owned partners j > i) are
    // disjoint from those of every other chunk of its colour.
    ASSERT_EQ(schedule.colour_count(), 9u);
    for (std::size_t c = 0; c < schedule.colour_count(); ++c) {
      std::map<std::uint32_t, std::size_t> writer;  // particle -> chunk
      for (std::size_t k = schedule.first_chunk(c); k < schedule.first_chunk(c + 1); ++k)
        for (std::size_t m = schedule.chunk_particles(k); m < schedule.chunk_particles(k + 1); ++m) {
          const std::uint32_t i = schedule.particle_order()[m];
          std::set<std::uint32_t> written = {i};
          for (const std::uint32_t* it = list.begin(i); it != list.end(i); ++it)
            if (*it > i && *it < owned) written.insert(*it);
          for (std::uint32_t w : written) {
            const auto [at, fresh] = writer.emplace(w, k);
            ASSERT_TRUE(fresh || at->second == k)
                << "colour " << c << ": chunks " << at->second << " and " << k << " both write particle " << w;
          }
        }
    }
    if (radius < 0.1) {
      EXPECT_GT(schedule.chunk_count(), 9u) << "enough chunks for the threads to share";
    }
  }
}

}  // namespace
