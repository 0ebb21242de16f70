#include "sph/reference/pair_schedule.hpp"

#include <algorithm>
#include <stdexcept>

namespace sph::reference {

void PairSchedule::build(const PositionArrays& built, const NeighbourList& list, std::size_t owned) {
  if (list.rows() < owned) throw std::logic_error("PairSchedule: the list has fewer rows than owned particles");
  upper_.resize(owned);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i)
    upper_[i] = static_cast<std::uint32_t>(std::upper_bound(list.begin(i), list.end(i), static_cast<std::uint32_t>(i)) -
                                           list.begin(i));
  // Rows (z, y) of cells of the list's radius over the owned particles' built positions.
  const PositionArrays own{built.x, built.y, built.z, owned};
  const CellGrid grid = CellGrid::covering(own, list.radius());
  const std::size_t ny = static_cast<std::size_t>(grid.dims[1]), nz = static_cast<std::size_t>(grid.dims[2]);
  const std::size_t rows = ny * nz;
  std::vector<std::size_t> row(owned);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) row[i] = grid.cell_of(built.x[i], built.y[i], built.z[i]) / static_cast<std::size_t>(grid.dims[0]);
  // Counting sort by row (stable: index order inside a row), the rows taken colour by colour.
  std::vector<std::size_t> count(rows, 0);
  for (std::size_t i = 0; i < owned; ++i) ++count[row[i]];
  std::vector<std::size_t> row_start(rows, 0);
  chunk_start_.clear();
  colour_start_.assign(1, 0);
  std::size_t filled = 0;
  for (std::size_t colour = 0; colour < 9; ++colour) {
    for (std::size_t z = colour / 3; z < nz; z += 3)
      for (std::size_t y = colour % 3; y < ny; y += 3) {
        const std::size_t r = z * ny + y;
        if (count[r] == 0) continue;
        row_start[r] = filled;
        chunk_start_.push_back(filled);
        filled += count[r];
      }
    colour_start_.push_back(chunk_start_.size());
  }
  chunk_start_.push_back(filled);
  particles_.resize(owned);
  for (std::size_t i = 0; i < owned; ++i) particles_[row_start[row[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace sph::reference
