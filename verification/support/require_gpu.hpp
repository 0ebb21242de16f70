#pragma once
// SPH_SKIP_WITHOUT_GPU(): a GPU test skips loudly where no GPU can be used, and fails instead
// when the environment demands one (SPH_REQUIRE_GPU=1, as scripts/gpu-check.sh sets).
#include <cstdlib>
#include <string>

#include "sph/solver/gpu_engine.hpp"

namespace sph::test {

/// Why no GPU can be used ("" if one can).
inline std::string no_gpu_reason() {
  std::string why;
  return sph::solver::gpu_usable(&why) ? std::string() : why;
}

inline bool gpu_required() {
  const char* require = std::getenv("SPH_REQUIRE_GPU");
  return require != nullptr && std::string(require) == "1";
}

}  // namespace sph::test

// A macro, not a function: GTEST_SKIP and FAIL return from the function they are written in.
#define SPH_SKIP_WITHOUT_GPU()                                                        \
  do {                                                                                \
    const std::string why_no_gpu = sph::test::no_gpu_reason();                        \
    if (!why_no_gpu.empty()) {                                                        \
      if (sph::test::gpu_required()) FAIL() << "SPH_REQUIRE_GPU=1 but " << why_no_gpu; \
      GTEST_SKIP() << "no usable GPU: " << why_no_gpu;                                \
    }                                                                                 \
  } while (0)
