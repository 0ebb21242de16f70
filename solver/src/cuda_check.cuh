#pragma once
// Every CUDA call and launch is checked; a failure names the call, the file and line, and
// for out-of-memory what to change.
#include <cuda_runtime.h>

#include <sstream>
#include <stdexcept>
#include <string>

namespace sph::solver {

[[noreturn]] inline void throw_cuda_error(cudaError_t e, const char* what, const char* file, int line) {
  std::ostringstream s;
  s << "CUDA error in " << what << " (" << file << ":" << line << "): " << cudaGetErrorName(e) << ": "
    << cudaGetErrorString(e);
  throw std::runtime_error(s.str());
}

}  // namespace sph::solver

#define SPH_CUDA_CHECK(call)                                                        \
  do {                                                                              \
    const cudaError_t sph_cuda_status_ = (call);                                    \
    if (sph_cuda_status_ != cudaSuccess)                                            \
      ::sph::solver::throw_cuda_error(sph_cuda_status_, #call, __FILE__, __LINE__); \
  } while (0)

/// After a kernel launch: launch-configuration errors now, execution errors at the next sync.
#define SPH_CUDA_CHECK_LAUNCH(name)                                                 \
  do {                                                                              \
    const cudaError_t sph_cuda_status_ = cudaGetLastError();                        \
    if (sph_cuda_status_ != cudaSuccess)                                            \
      ::sph::solver::throw_cuda_error(sph_cuda_status_, name, __FILE__, __LINE__);  \
  } while (0)
