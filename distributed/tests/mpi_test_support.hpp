#pragma once
// Helpers of the MPI tests (distributed/tests): this rank and the rank count of MPI_COMM_WORLD,
// and a checkpoint's round trip through a file as a restart makes it (rank 0 writes, every
// rank reads).
#include <mpi.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "sph/distributed/mpi_session.hpp"
#include "sph/io/checkpoint_writer.hpp"

namespace sph::test {

inline int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

inline int world_size() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

/// Rank 0 writes `c` (its gathered engine state) under a temporary directory named `prefix` and
/// rank 0's pid, every rank reads it back, and the directory is removed (collective).
inline io::Checkpoint checkpoint_through_a_file(const io::Checkpoint& c, const std::string& prefix) {
  std::int64_t pid = ::getpid();
  MPI_Bcast(&pid, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / (prefix + std::to_string(pid));
  std::string path;
  if (world_rank() == 0) path = io::write_checkpoint(dir.string(), c, 2);
  path = distributed::broadcast_text(MPI_COMM_WORLD, path, 0);
  io::Checkpoint back = io::read_checkpoint(path);
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() == 0) std::filesystem::remove_all(dir);
  return back;
}

}  // namespace sph::test
