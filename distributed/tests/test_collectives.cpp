// The collectives every other part of distributed/ relies on: rank-ordered sums give every rank
// the same bits, whatever the values.
#include <gtest/gtest.h>

#include <cstring>

#include "sph/distributed/mpi_session.hpp"

namespace {

TEST(Collectives, RankOrderedSumIsTheSameOnEveryRankAndInRankOrder) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // Values whose sum depends on the order of addition.
  double v[3] = {1e16 * (rank % 2 == 0 ? 1 : -1), 1.0 + rank, 0.1 * (rank + 1)};
  sph::distributed::sum_in_rank_order(MPI_COMM_WORLD, v, 3);
  double expected[3] = {0, 0, 0};
  for (int r = 0; r < size; ++r) {
    expected[0] += 1e16 * (r % 2 == 0 ? 1 : -1);
    expected[1] += 1.0 + r;
    expected[2] += 0.1 * (r + 1);
  }
  EXPECT_EQ(std::memcmp(v, expected, sizeof v), 0);
  double all[3 * 64];
  ASSERT_LE(size, 64);
  MPI_Allgather(v, 3, MPI_DOUBLE, all, 3, MPI_DOUBLE, MPI_COMM_WORLD);
  for (int r = 0; r < size; ++r) EXPECT_EQ(std::memcmp(all + 3 * r, v, sizeof v), 0) << "rank " << r;
}

TEST(Collectives, MaxGatherAndBroadcast) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  double m[2] = {static_cast<double>(rank), -static_cast<double>(rank)};
  sph::distributed::max_over_ranks(MPI_COMM_WORLD, m, 2);
  EXPECT_EQ(m[0], size - 1.0);
  EXPECT_EQ(m[1], 0.0);
  const std::vector<std::int64_t> g = sph::distributed::all_gather(MPI_COMM_WORLD, 10 * rank);
  ASSERT_EQ(g.size(), static_cast<std::size_t>(size));
  for (int r = 0; r < size; ++r) EXPECT_EQ(g[static_cast<std::size_t>(r)], 10 * r);
  EXPECT_EQ(sph::distributed::broadcast_text(MPI_COMM_WORLD, rank == size - 1 ? "from the last" : "", size - 1),
            "from the last");
}

}  // namespace
