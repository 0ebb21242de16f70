#pragma once
// The neighbours of a list range that lie inside the kernel's support, in batches (private to the
// CPU engine's pair loops). The square root and the kernel gradient's division are the pair
// terms' longest latencies; computed for a batch in loops of their own, the compiler vectorises
// them and the processor overlaps them, instead of each pair waiting for its own. The visits
// come in list order with the same values as one pair at a time: the results are unchanged.
#include <cmath>
#include <cstdint>

#include "sph/physics/tensor.hpp"

namespace sph::reference {

/// visit(j, x_ij, r, F) for every j of [first, last) with 0 < |x_ij| < support (support2 its
/// square), x_ij = x_i - x_j, r = |x_ij| and F = kernel.gradient_factor(r), in list order.
template <class Kernel, class PositionOf, class Visit>
inline void for_each_in_support(const std::uint32_t* first, const std::uint32_t* last, const Vec3<double>& x_i,
                                PositionOf&& position_of, const Kernel& kernel, double support2, Visit&& visit) {
  constexpr int kBatch = 16;
  std::uint32_t neighbour[kBatch];
  double dx[kBatch], dy[kBatch], dz[kBatch], r[kBatch], gradient_factor[kBatch];
  while (first != last) {
    int m = 0;
    for (; first != last && m < kBatch; ++first) {
      const Vec3<double> x_ij = x_i - position_of(*first);
      const double r2 = norm2(x_ij);
      if (r2 >= support2 || r2 == 0.0) continue;
      neighbour[m] = *first;
      dx[m] = x_ij.x; dy[m] = x_ij.y; dz[m] = x_ij.z;
      r[m] = r2;
      ++m;
    }
    for (int k = 0; k < m; ++k) r[k] = std::sqrt(r[k]);
    for (int k = 0; k < m; ++k) gradient_factor[k] = kernel.gradient_factor(r[k]);
    for (int k = 0; k < m; ++k) visit(neighbour[k], Vec3<double>{dx[k], dy[k], dz[k]}, r[k], gradient_factor[k]);
  }
}

}  // namespace sph::reference
