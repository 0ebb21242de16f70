#pragma once
// sph::RunGroup (core/include/sph/run/run_group.hpp) over an MPI communicator: what keeps the
// run driver's ranks in step (the same errors, the same stop, the snapshot pieces' counts).
#include <mpi.h>

#include "sph/run/run_group.hpp"

namespace sph::distributed {

class MpiRunGroup final : public RunGroup {
 public:
  explicit MpiRunGroup(MPI_Comm comm);
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string first_error(const std::string& local_error) override;
  bool any(bool flag) override;
  std::vector<std::int64_t> gather(std::int64_t value) override;
  [[noreturn]] void abort(const std::string& message) override;

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
};

}  // namespace sph::distributed
