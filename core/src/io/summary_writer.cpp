// summary.json writing and the build description recorded in it.
#include "sph/io/summary_writer.hpp"

#include <unistd.h>

#include <climits>
#include <string>

#include "sph/io/run_directory.hpp"

// The build system defines these on sph_core; the fallbacks keep other builds compiling and
// make the gap visible in the output instead of hiding it.
#ifndef SPH_VERSION
#define SPH_VERSION "unknown"
#endif
#if __has_include("sph_build_commit.h")
#include "sph_build_commit.h"
#endif
#ifndef SPH_GIT_COMMIT
#define SPH_GIT_COMMIT "unknown"
#endif
#ifndef SPH_BUILD_TYPE
#define SPH_BUILD_TYPE "unknown"
#endif

namespace sph::io {

void write_summary_json(const std::string& path, const nlohmann::json& summary) {
  const std::string text =
      summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  write_text_file_atomically(path, text);
}

const char* build_commit() { return SPH_GIT_COMMIT; }

nlohmann::json build_info() {
#if defined(__clang__)
  const std::string compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  const std::string compiler = std::string("gcc ") + __VERSION__;
#else
  const std::string compiler = "unknown";
#endif
#ifdef NDEBUG
  const bool assertions = false;
#else
  const bool assertions = true;
#endif
  char host[HOST_NAME_MAX + 1] = {};
  const std::string hostname =
      ::gethostname(host, sizeof host - 1) == 0 ? std::string(host) : std::string("unknown");

  return nlohmann::json{{"version", SPH_VERSION},
                        {"git_commit", SPH_GIT_COMMIT},
                        {"compiler", compiler},
                        {"build_type", SPH_BUILD_TYPE},
                        {"assertions", assertions},
                        {"cxx_standard", static_cast<long>(__cplusplus)},
                        {"hostname", hostname}};
}

}  // namespace sph::io
