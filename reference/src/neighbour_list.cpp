#include "sph/reference/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <omp.h>

namespace sph::reference {

CellGrid CellGrid::covering(const PositionArrays& p, double cell_size) {
  CellGrid g;
  g.cell_size = cell_size;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  const double* c[3] = {p.x, p.y, p.z};
  for (int a = 0; a < 3; ++a) {
    double l = lo[a], h = hi[a];
#pragma omp parallel for reduction(min : l) reduction(max : h) schedule(static)
    for (std::size_t i = 0; i < p.count; ++i) {
      l = std::min(l, c[a][i]);
      h = std::max(h, c[a][i]);
    }
    lo[a] = l;
    hi[a] = h;
  }
  for (int a = 0; a < 3; ++a) {
    if (p.count == 0) { lo[a] = 0; hi[a] = 0; }
    g.origin[a] = lo[a];
    g.dims[a] = std::max(1L, static_cast<long>(std::floor((hi[a] - lo[a]) / cell_size)) + 1);
  }
  if (static_cast<double>(g.dims[0]) * static_cast<double>(g.dims[1]) * static_cast<double>(g.dims[2]) >
      4e9)
    throw std::runtime_error("neighbour search: particles spread over more than 4e9 cells (runaway particle?)");
  return g;
}

std::size_t CellGrid::cell_of(double x, double y, double z) const {
  auto index = [this](double v, int a) {
    const long i = static_cast<long>((v - origin[a]) / cell_size);
    return std::clamp(i, 0L, dims[a] - 1);
  };
  return static_cast<std::size_t>((index(z, 2) * dims[1] + index(y, 1)) * dims[0] + index(x, 0));
}

std::vector<std::uint32_t> spatial_order(const PositionArrays& p, const CellGrid& grid) {
  std::vector<std::size_t> cell(p.count);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.count; ++i) cell[i] = grid.cell_of(p.x[i], p.y[i], p.z[i]);
  std::vector<std::size_t> start(grid.cell_count() + 1, 0);
  for (std::size_t i = 0; i < p.count; ++i) ++start[cell[i] + 1];
  for (std::size_t c = 0; c < grid.cell_count(); ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> order(p.count);
  for (std::size_t i = 0; i < p.count; ++i) order[start[cell[i]]++] = static_cast<std::uint32_t>(i);
  return order;
}

void NeighbourList::build_cell_list(const PositionArrays& p, double radius, std::size_t rows) {
  if (p.count >= 0xFFFFFFFFu) throw std::runtime_error("neighbour list: more than 2^32-1 particles");
  radius_ = radius;
  // Cells of radius / kCellsPerRadius: the 5 x 5 x 5 cells around a particle's cover its sphere
  // with 125/8 = 15.6 r^3 of candidates against 27 r^3 for cells of the radius.
  const CellGrid grid = CellGrid::covering(p, radius / static_cast<double>(kCellsPerRadius));
  const std::size_t n = p.count, ncell = grid.cell_count();
  const std::size_t m = std::min(rows, n);  // particles that get a list
  // Counting sort of particle indices by cell.
  std::vector<std::size_t> cell(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) cell[i] = grid.cell_of(p.x[i], p.y[i], p.z[i]);
  std::vector<std::size_t> cell_start(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start[cell[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
  std::vector<std::uint32_t> sorted(n);
  {
    std::vector<std::size_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
  }
  const double r2max = radius * radius;
  const long reach = kCellsPerRadius;
  // Appends the neighbours of i in the surrounding cells to `out`, sorted by index.
  auto visit = [&](std::size_t i, std::vector<std::uint32_t>& out) {
    const std::size_t first = out.size();
    const long cx = static_cast<long>(cell[i] % static_cast<std::size_t>(grid.dims[0]));
    const long cy = static_cast<long>((cell[i] / static_cast<std::size_t>(grid.dims[0])) %
                                      static_cast<std::size_t>(grid.dims[1]));
    const long cz = static_cast<long>(cell[i] / static_cast<std::size_t>(grid.dims[0] * grid.dims[1]));
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i];
    for (long z = std::max(0L, cz - reach); z <= std::min(grid.dims[2] - 1, cz + reach); ++z)
      for (long y = std::max(0L, cy - reach); y <= std::min(grid.dims[1] - 1, cy + reach); ++y) {
        const std::size_t row = static_cast<std::size_t>((z * grid.dims[1] + y) * grid.dims[0]);
        const std::size_t c0 = row + static_cast<std::size_t>(std::max(0L, cx - reach));
        const std::size_t c1 = row + static_cast<std::size_t>(std::min(grid.dims[0] - 1, cx + reach));
        for (std::size_t k = cell_start[c0]; k < cell_start[c1 + 1]; ++k) {
          const std::uint32_t j = sorted[k];
          const double dx = xi - p.x[j], dy = yi - p.y[j], dz = zi - p.z[j];
          if (dx * dx + dy * dy + dz * dz < r2max && j != i) out.push_back(j);
        }
      }
    if (!std::is_sorted(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()))
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  };
  // One visit per particle: each thread lists a contiguous range of particles into its own
  // buffer, and the buffers are then copied in order (the lists do not depend on the threads).
  offsets_.assign(m + 1, 0);
  std::vector<std::vector<std::uint32_t>> parts;
#pragma omp parallel
  {
#pragma omp single
    parts.resize(static_cast<std::size_t>(omp_get_num_threads()));
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num()), threads = parts.size();
    const std::size_t begin = m * t / threads, end = m * (t + 1) / threads;
    std::vector<std::uint32_t>& mine = parts[t];
    mine.reserve((end - begin) * 64);
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t before = mine.size();
      visit(i, mine);
      offsets_[i + 1] = mine.size() - before;
    }
  }
  for (std::size_t i = 0; i < m; ++i) offsets_[i + 1] += offsets_[i];
  indices_.resize(offsets_[m]);
  std::size_t at = 0;
  for (const std::vector<std::uint32_t>& part : parts) {
    std::copy(part.begin(), part.end(), indices_.begin() + static_cast<std::ptrdiff_t>(at));
    at += part.size();
  }
}

void NeighbourList::build_brute_force(const PositionArrays& p, double radius, std::size_t rows) {
  radius_ = radius;
  const std::size_t n = p.count;
  const std::size_t m = std::min(rows, n);
  const double r2max = radius * radius;
  std::vector<std::vector<std::uint32_t>> lists(m);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
      if (dx * dx + dy * dy + dz * dz < r2max) lists[i].push_back(static_cast<std::uint32_t>(j));
    }
  offsets_.assign(m + 1, 0);
  for (std::size_t i = 0; i < m; ++i) offsets_[i + 1] = offsets_[i] + lists[i].size();
  indices_.clear();
  indices_.reserve(offsets_[m]);
  for (auto& l : lists) indices_.insert(indices_.end(), l.begin(), l.end());
}

}  // namespace sph::reference
