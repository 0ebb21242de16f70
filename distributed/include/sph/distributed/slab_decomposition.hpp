#pragma once
// Slabs along one horizontal axis, cut by particle count (distributed/README.md).
//
// Slab r holds the coordinates c with cut[r-1] <= c < cut[r] (cut[-1] = -inf, cut[P-1] = +inf).
// Each cut k sits where the count of coordinates below it is nearest to round(k N / P), in the
// middle of the gap between the two coordinates either side of it (so that a particle on a
// lattice plane is not on a cut). The same algorithm runs on one array (all particles, e.g. the
// initial decomposition that every rank computes alike) or on the ranks' arrays together (a
// rebalance, collective): both give the same cuts for the same coordinates.
#include <mpi.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "sph/scene/scene.hpp"

namespace sph::distributed {

struct SlabDecomposition {
  int axis = 0;               ///< 0: x, 1: y
  std::vector<double> cuts;   ///< parts() - 1 values, ascending

  int parts() const { return static_cast<int>(cuts.size()) + 1; }
  /// The slab holding coordinate c (a NaN goes to slab 0).
  int owner(double c) const;
  double lower(int r) const { return r == 0 ? -std::numeric_limits<double>::infinity() : cuts[static_cast<std::size_t>(r - 1)]; }
  double upper(int r) const {
    return r == parts() - 1 ? std::numeric_limits<double>::infinity() : cuts[static_cast<std::size_t>(r)];
  }
};

/// 0 (x) unless the bed is longer in y.
int longest_horizontal_axis(const Scene& scene);

/// Cuts of `coordinates` (all of them, one array) into `parts` slabs of equal count.
std::vector<double> cuts_by_count(const std::vector<double>& coordinates, int parts);

/// The same over every rank's `coordinates` of `comm` (collective; every rank gets the same cuts).
std::vector<double> cuts_by_count(MPI_Comm comm, const std::vector<double>& coordinates, int parts);

}  // namespace sph::distributed
