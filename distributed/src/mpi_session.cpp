#include "sph/distributed/mpi_session.hpp"

#include <cstdio>
#include <stdexcept>

namespace sph::distributed {

MpiSession::MpiSession(int* argc, char*** argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
      throw std::runtime_error("MPI_Init_thread failed");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_rank(local, &local_rank_);
  MPI_Comm_free(&local);
}

MpiSession::~MpiSession() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

void MpiSession::abort(const std::string& message, int status) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::fprintf(stderr, "sph-mpi: rank %d: %s; aborting every rank\n", rank, message.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, status);
  std::abort();  // MPI_Abort does not return
}

void sum_in_rank_order(MPI_Comm comm, double* values, std::size_t k) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (size == 1 || k == 0) return;
  std::vector<double> all(static_cast<std::size_t>(size) * k);
  MPI_Allgather(values, static_cast<int>(k), MPI_DOUBLE, all.data(), static_cast<int>(k), MPI_DOUBLE, comm);
  for (std::size_t c = 0; c < k; ++c) values[c] = 0.0;
  for (int r = 0; r < size; ++r)
    for (std::size_t c = 0; c < k; ++c) values[c] += all[static_cast<std::size_t>(r) * k + c];
}

void max_over_ranks(MPI_Comm comm, double* values, std::size_t k) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (size == 1 || k == 0) return;
  MPI_Allreduce(MPI_IN_PLACE, values, static_cast<int>(k), MPI_DOUBLE, MPI_MAX, comm);
}

std::vector<std::int64_t> all_gather(MPI_Comm comm, std::int64_t value) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  std::vector<std::int64_t> all(static_cast<std::size_t>(size));
  MPI_Allgather(&value, 1, MPI_INT64_T, all.data(), 1, MPI_INT64_T, comm);
  return all;
}

std::string broadcast_text(MPI_Comm comm, const std::string& text, int root) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::uint64_t n = rank == root ? text.size() : 0;
  MPI_Bcast(&n, 1, MPI_UINT64_T, root, comm);
  std::string out = rank == root ? text : std::string(n, '\0');
  if (n > 0) MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, root, comm);
  return out;
}

}  // namespace sph::distributed
