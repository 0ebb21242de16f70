#pragma once
// Verlet neighbour lists for the CPU engine, in compressed-row form: the neighbours of i
// are indices[offsets[i] .. offsets[i+1]). A list built with radius 2h + skin stays valid
// until some particle has moved more than skin/2 since the build (checked by the engine).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sph::reference {

struct PositionArrays {
  const double* x;
  const double* y;
  const double* z;
  std::size_t count;
};

/// Uniform grid of cubic cells over the particles' bounding box.
struct CellGrid {
  double origin[3] = {0, 0, 0};
  double cell_size = 0;
  long dims[3] = {1, 1, 1};
  std::size_t cell_count() const { return static_cast<std::size_t>(dims[0] * dims[1] * dims[2]); }
  std::size_t cell_of(double x, double y, double z) const;
  static CellGrid covering(const PositionArrays& p, double cell_size);
};

/// Permutation that orders particles by cell (counting sort; stable within a cell), so that
/// neighbours sit close in memory. order[new_index] = old_index.
std::vector<std::uint32_t> spatial_order(const PositionArrays& p, const CellGrid& grid);

class NeighbourList {
 public:
  /// The cell-list build's cells are radius / kCellsPerRadius wide.
  static constexpr long kCellsPerRadius = 2;
  /// Cell-list build: only the 27 cells around each particle are searched. Lists for the
  /// first `rows` particles (all by default; a subdomain's owned ones), over all p.count.
  void build_cell_list(const PositionArrays& p, double radius, std::size_t rows = kAll);
  /// O(N^2) build, the oracle for the cell list in tests.
  void build_brute_force(const PositionArrays& p, double radius, std::size_t rows = kAll);
  static constexpr std::size_t kAll = static_cast<std::size_t>(-1);

  std::size_t rows() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t count(std::size_t i) const { return offsets_[i + 1] - offsets_[i]; }
  const std::uint32_t* begin(std::size_t i) const { return indices_.data() + offsets_[i]; }
  const std::uint32_t* end(std::size_t i) const { return indices_.data() + offsets_[i + 1]; }
  std::size_t total_pairs() const { return indices_.size(); }
  double radius() const { return radius_; }
  std::size_t memory_bytes() const {
    return offsets_.capacity() * sizeof(std::size_t) + indices_.capacity() * sizeof(std::uint32_t);
  }

 private:
  std::vector<std::size_t> offsets_;
  std::vector<std::uint32_t> indices_;
  double radius_ = 0;
};

}  // namespace sph::reference
