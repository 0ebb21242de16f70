#include "sph/distributed/mpi_run_group.hpp"

#include "sph/distributed/mpi_session.hpp"

namespace sph::distributed {

MpiRunGroup::MpiRunGroup(MPI_Comm comm) : comm_(comm) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

std::string MpiRunGroup::first_error(const std::string& local_error) {
  const std::vector<std::int64_t> failed = all_gather(comm_, local_error.empty() ? 0 : 1);
  for (int r = 0; r < size_; ++r)
    if (failed[static_cast<std::size_t>(r)] != 0) {
      const std::string text = broadcast_text(comm_, local_error, r);
      return r > 0 ? text + " (rank " + std::to_string(r) + ")" : text;
    }
  return "";
}

bool MpiRunGroup::any(bool flag) {
  int f = flag ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &f, 1, MPI_INT, MPI_LOR, comm_);
  return f != 0;
}

std::vector<std::int64_t> MpiRunGroup::gather(std::int64_t value) { return all_gather(comm_, value); }

void MpiRunGroup::abort(const std::string& message) { MpiSession::abort(message, 1); }

}  // namespace sph::distributed
