#pragma once
// summary.json: the one file that says a run finished and what it found (SPEC.md section 3).
// It is written only on success, just before RunDirectory::finish_success(), so its presence
// means "finished"; a failed run never has one (RunDirectory::finish_failure renames a stray
// one to summary.json.incomplete).
#include <nlohmann/json.hpp>

#include <string>

namespace sph::io {

/// Writes `summary` to `path` atomically (write_text_file_atomically), pretty-printed with an
/// indent of 2 and a final newline. Strings that are not valid UTF-8 have the bad bytes
/// replaced by U+FFFD rather than failing the run at its very end. Note that JSON has no NaN
/// or infinity: nlohmann writes such doubles as null. Throws std::runtime_error on I/O failure.
void write_summary_json(const std::string& path, const nlohmann::json& summary);

/// What built this binary, for the "build" entry of summary.json and benchmark results:
/// {"version", "git_commit", "compiler", "build_type", "assertions", "cxx_standard", "hostname"}.
/// version and git_commit come from sph_core's compile definitions SPH_VERSION and
/// SPH_GIT_COMMIT, build_type from SPH_BUILD_TYPE when defined (else "unknown"); "unknown"
/// stands in for any that is missing.
nlohmann::json build_info();

/// The git commit this library was built from ("+modified" when the tree had changes).
const char* build_commit();

}  // namespace sph::io
