#pragma once
// The MPI side of a process of a distributed run: MPI_Init_thread (FUNNELED: only the main
// thread calls MPI; the OpenMP loops of the CPU engine make no MPI call) and MPI_Finalize, the
// rank and size of MPI_COMM_WORLD, and the collectives the rest of distributed/ builds on.
//
// Reductions whose result steers the run (body forces, energies, time step) must give every
// rank the same bits: MPI_Allreduce(MPI_SUM) does not promise that, nor a fixed order. Here a
// sum is an MPI_Allgather of the ranks' partial sums added on every rank in rank order
// (sum_in_rank_order): deterministic for a given rank count, identical on every rank. Max and
// min are exact in any order and use MPI_Allreduce.
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sph::distributed {

class MpiSession {
 public:
  /// Initialises MPI (once per process). Throws std::runtime_error if it cannot.
  MpiSession(int* argc, char*** argv);
  ~MpiSession();  ///< MPI_Finalize
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ranks of this run on this rank's host (MPI_COMM_TYPE_SHARED), for the default thread count.
  int local_size() const { return local_size_; }
  /// This rank's index among them (which GPU of the host it takes).
  int local_rank() const { return local_rank_; }

  /// Ends every rank at once (MPI_Abort) after printing `message` on this one: for errors that
  /// leave the ranks out of step (an exception in the middle of a collective step).
  [[noreturn]] static void abort(const std::string& message, int status);

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1, local_rank_ = 0;
};

/// values[0 .. k) summed over the ranks in rank order; every rank gets the same bits.
void sum_in_rank_order(MPI_Comm comm, double* values, std::size_t k);
/// In-place MPI_MAX over the ranks (exact).
void max_over_ranks(MPI_Comm comm, double* values, std::size_t k);
/// Every rank's value, in rank order.
std::vector<std::int64_t> all_gather(MPI_Comm comm, std::int64_t value);
/// `text` of rank `root` on every rank.
std::string broadcast_text(MPI_Comm comm, const std::string& text, int root);

}  // namespace sph::distributed
