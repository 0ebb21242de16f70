// Atomic files (atomic_file.hpp).
#include "sph/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace fs = std::filesystem;

namespace sph::io {
namespace {

[[noreturn]] void throw_errno(const std::string& path, const std::string& step, int err) {
  throw std::runtime_error("cannot write '" + path + "': " + step + " failed: " +
                           std::strerror(err));
}

// Best effort: after a rename, fsync the directory so that the new name itself survives a
// power loss. Failure here does not make the file unreadable, so it is not an error.
void sync_parent_directory(const fs::path& file) {
  fs::path dir = file.parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  (void)::close(fd);
}

}  // namespace

void write_text_file_atomically_at(int dir_fd, const std::string& name, const std::string& text,
                                   const std::string& shown_path) {
  const std::string& path = shown_path;
  const std::string tmp = name + ".tmp";
  const int fd = ::openat(dir_fd, tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw_errno(path, "open '" + tmp + "'", errno);

  // On any failure: close, remove the temporary, report. The target is left untouched.
  auto abandon = [&](const std::string& step, int err) {
    (void)::close(fd);
    (void)::unlinkat(dir_fd, tmp.c_str(), 0);
    throw_errno(path, step, err);
  };
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("write", errno);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  // fsync before rename: otherwise a crash can leave the new name pointing at empty data.
  if (::fsync(fd) != 0) abandon("fsync", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    (void)::unlinkat(dir_fd, tmp.c_str(), 0);
    throw_errno(path, "close", err);
  }
  if (::renameat(dir_fd, tmp.c_str(), dir_fd, name.c_str()) != 0) {
    const int err = errno;
    (void)::unlinkat(dir_fd, tmp.c_str(), 0);
    throw_errno(path, "rename from '" + tmp + "'", err);
  }
  if (dir_fd == AT_FDCWD)
    sync_parent_directory(name);
  else
    (void)::fsync(dir_fd);  // best effort, as sync_parent_directory
}

void write_text_file_atomically(const std::string& path, const std::string& text) {
  write_text_file_atomically_at(AT_FDCWD, path, text, path);
}

void commit_file_atomically(const std::string& tmp, const std::string& path) {
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    (void)::unlink(tmp.c_str());
    throw_errno(path, "open '" + tmp + "'", err);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    (void)::close(fd);
    (void)::unlink(tmp.c_str());
    throw_errno(path, "fsync '" + tmp + "'", err);
  }
  (void)::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    (void)::unlink(tmp.c_str());
    throw_errno(path, "rename from '" + tmp + "'", err);
  }
  sync_parent_directory(path);
}

std::string iso8601_utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace sph::io
