#pragma once
// Files that a reader sees either whole or not at all, and what their writers share.
#include <string>

namespace sph::io {

/// Writes `text` to `path` so that a reader sees either the old file or the whole new one,
/// never a partial one: write `path + ".tmp"`, fsync, rename over `path`. Used for the
/// JSON/YAML/XDMF files that are rewritten while a run goes on. Throws std::runtime_error
/// naming the path and the failed step (then the temporary is removed and `path` untouched).
void write_text_file_atomically(const std::string& path, const std::string& text);

/// The same for the file `name` in the open directory `dir_fd` (openat, renameat): it reaches
/// that directory wherever it now is, never another one at its old path. `shown_path` names the
/// file in messages. dir_fd = AT_FDCWD: `name` is a path, as for write_text_file_atomically.
void write_text_file_atomically_at(int dir_fd, const std::string& name, const std::string& text,
                                   const std::string& shown_path);

/// Makes the complete file `tmp` durable and gives it the name `path` atomically: fsync `tmp`,
/// rename it over `path`, fsync the directory. Throws std::runtime_error naming the path and the
/// failed step (then `tmp` is removed and `path` is untouched).
void commit_file_atomically(const std::string& tmp, const std::string& path);

/// Current time as ISO 8601 UTC with a 'Z' suffix, e.g. "2026-12-01T09:30:00Z".
std::string iso8601_utc_now();

}  // namespace sph::io
