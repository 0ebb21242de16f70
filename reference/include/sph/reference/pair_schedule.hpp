#pragma once
// Each unordered pair of a neighbour list visited once, by many threads, with every particle's
// sums taking their terms in an order fixed by the list build and not by the threads (private to
// the CPU engine; CpuEngineOptions::pair_loop symmetric).
//
// A pair term of both neighbour passes is the same expression for i and for j up to the masses
// and the sign of gradW (pair_terms.hpp), so computing it once and adding it to both halves the
// pair work. Adding to j from i's visit is a write another thread may make too; instead of locks
// or per-thread copies (whose order of adding up would depend on the thread count), the owned
// particles are cut into chunks by the row (z, y) of a cell of the list's radius that held them at
// the build, and the chunks are coloured (z mod 3, y mod 3). A pair of the list lies in
// neighbouring rows, so a chunk's visits write only to its own and the 8 neighbouring rows,
// which all have other colours: the chunks of one colour never write to the same particle, and
// the colours run one after the other. Each particle's sum thus receives its terms chunk by
// chunk in colour order and, inside a chunk, in index order, for any number of threads: a run
// with another --threads, or continued from a checkpoint (the same build), gives the same bits.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph/reference/neighbour_list.hpp"

namespace sph::reference {

class PairSchedule {
 public:
  /// The chunks of the first `owned` particles from their positions at the build of `list`
  /// (the list's radius is the cell size), and where each list's entries j > i begin (the lists
  /// are sorted by index; ghosts, after the owned particles, all come after).
  void build(const PositionArrays& built, const NeighbourList& list, std::size_t owned);

  /// visit(i, first, last) for every owned i with the entries [first, last) of its list that are
  /// greater than i: every pair of two owned particles once, every owned-ghost pair once.
  template <class F>
  void for_each_pair(const NeighbourList& list, F&& visit) const {
    for (std::size_t c = 0; c + 1 < colour_start_.size(); ++c) {
      const long first_chunk = static_cast<long>(colour_start_[c]), last_chunk = static_cast<long>(colour_start_[c + 1]);
#pragma omp parallel for schedule(dynamic, 1)
      for (long k = first_chunk; k < last_chunk; ++k) {
        for (std::size_t m = chunk_start_[static_cast<std::size_t>(k)]; m < chunk_start_[static_cast<std::size_t>(k) + 1];
             ++m) {
          const std::size_t i = particles_[m];
          visit(i, list.begin(i) + upper_[i], list.end(i));
        }
      }
    }
  }

  std::size_t chunk_count() const { return chunk_start_.empty() ? 0 : chunk_start_.size() - 1; }
  std::size_t colour_count() const { return colour_start_.empty() ? 0 : colour_start_.size() - 1; }
  /// The chunks of colour c are [first_chunk(c), first_chunk(c + 1)); chunk k holds
  /// chunk_particles(k) .. chunk_particles(k + 1) of particle_order() (for the tests).
  std::size_t first_chunk(std::size_t colour) const { return colour_start_[colour]; }
  std::size_t chunk_particles(std::size_t k) const { return chunk_start_[k]; }
  const std::vector<std::uint32_t>& particle_order() const { return particles_; }
  std::size_t memory_bytes() const {
    return upper_.capacity() * sizeof(std::uint32_t) + particles_.capacity() * sizeof(std::uint32_t) +
           (chunk_start_.capacity() + colour_start_.capacity()) * sizeof(std::size_t);
  }

 private:
  std::vector<std::uint32_t> upper_;        ///< per owned i: offset in its list of the first j > i
  std::vector<std::uint32_t> particles_;    ///< owned particles by chunk, the chunks by colour
  std::vector<std::size_t> chunk_start_;    ///< chunk k is particles_[chunk_start_[k] .. chunk_start_[k+1])
  std::vector<std::size_t> colour_start_;   ///< colour c is chunks [colour_start_[c] .. colour_start_[c+1])
};

}  // namespace sph::reference
