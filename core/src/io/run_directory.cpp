// Run directory markers, its lock, identity and space reserve. See run_directory.hpp for the
// life cycle.
#include "sph/io/run_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace fs = std::filesystem;

namespace sph::io {
namespace {

[[noreturn]] void throw_errno(const std::string& path, const std::string& step, int err) {
  throw std::runtime_error("cannot write '" + path + "': " + step + " failed: " + std::strerror(err));
}

std::string first_line_of(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

/// The run that exit() would leave RUNNING (mark_failed_at_exit).
RunDirectory* g_current_run = nullptr;

std::string with_newline(const std::string& text) {
  return text + (text.empty() || text.back() != '\n' ? "\n" : "");
}

/// Removes `name` from the open directory `dir_fd`; "" or the error (a missing file is none).
std::string remove_at(int dir_fd, const std::string& name, const std::string& shown) {
  if (::unlinkat(dir_fd, name.c_str(), 0) == 0 || errno == ENOENT) return "";
  return "cannot remove '" + shown + "': " + std::strerror(errno);
}

}  // namespace

RunDirectory RunDirectory::create(const std::string& path) {
  if (path.empty()) throw std::runtime_error("run directory path is empty: choose an -o");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status)) {
    // An existing non-empty directory may hold an older run (or anything else): refuse rather
    // than mix files or overwrite results.
    if (!fs::is_directory(status))
      throw std::runtime_error("run directory '" + path + "' exists and is not a directory; choose another -o");
    if (!fs::is_empty(path, ec) || ec)
      throw std::runtime_error("run directory '" + path + "' already exists and is not empty; choose another -o");
  } else {
    fs::create_directories(path, ec);
    if (ec)
      throw std::runtime_error("cannot create run directory '" + path + "': " + ec.message() + "; choose another -o");
  }
  RunDirectory dir(path);
  dir.lock();
  // Another process may have taken the empty directory between the checks and the lock.
  if (!fs::is_empty(path, ec) || ec)
    throw std::runtime_error("run directory '" + path + "' was filled by another process; choose another -o");
  dir.write_running_marker();
  dir.write_space_reserve();
  g_current_run = &dir;  // moved on by the move constructor
  return dir;
}

RunDirectory RunDirectory::create_unique(const std::string& base) {
  std::error_code ec;
  const fs::path parent = fs::path(base).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create '" + parent.string() + "': " + ec.message() + "; choose an -o");
  for (int n = 1; n <= 1000; ++n) {
    const std::string path = n == 1 ? base : base + "-" + std::to_string(n);
    if (::mkdir(path.c_str(), 0755) == 0) return create(path);
    if (errno != EEXIST)
      throw std::runtime_error("cannot create run directory '" + path + "': " + std::strerror(errno) + "; choose an -o");
  }
  throw std::runtime_error("cannot create run directory '" + base + "': it and " + base + "-2 to " + base +
                           "-1000 exist; choose an -o");
}

RunDirectory RunDirectory::open_unfinished(const std::string& path) {
  std::error_code ec;
  if (path.empty() || !fs::is_directory(path, ec))
    throw RestartRefused("cannot restart '" + path + "': no such run directory");
  RunDirectory dir(path);
  dir.state_ = State::opened;
  try {
    dir.lock();
  } catch (const std::exception&) {
    const std::string running = first_line_of(dir.path_of(kRunningMarker));
    throw RestartRefused("cannot restart '" + path + "': the run is still going (" +
                         (running.empty() ? std::string("its lock is held") : running) +
                         "); stop it first (SIGINT or SIGTERM make it write a checkpoint and stop)");
  }
  if (fs::exists(dir.path_of("summary.json"), ec))
    throw RestartRefused("cannot restart '" + path + "': the run has completed (it has a summary.json); nothing to continue");
  if (fs::exists(dir.path_of(kFailedMarker), ec)) {
    // A failed run continues from its last checkpoint (a full disk, a killed node, ...), but not
    // one the watchdog stopped: with the same scene it would take the same steps and stop again.
    std::ifstream failed(dir.path_of(kFailedMarker));
    for (std::string line; std::getline(failed, line);)
      if (line == "stop_reason watchdog")
        throw RestartRefused("cannot restart '" + path + "': the run failed (FAILED: " +
                             first_line_of(dir.path_of(kFailedMarker)) +
                             ") because the watchdog stopped it; continued with the same scene it would take the same "
                             "steps and stop there again: start a new run with a changed scene (e.g. a smaller "
                             "numerics.cfl_number)");
    const fs::path checkpoints = dir.path_of("checkpoints");
    bool any = false;
    for (const fs::directory_entry& e : fs::directory_iterator(checkpoints, ec))
      any = any || e.path().extension() == ".h5";
    if (!any)
      throw RestartRefused("cannot restart '" + path + "': the run failed (FAILED: " +
                           first_line_of(dir.path_of(kFailedMarker)) +
                           ") before its first checkpoint, so there is nothing to continue from: start a new run");
    dir.stopped_ = Stopped::failed;
  } else if (fs::exists(dir.path_of(kInterruptedMarker), ec)) {
    dir.stopped_ = Stopped::interrupted;
  } else if (fs::exists(dir.path_of(kRunningMarker), ec)) {
    dir.stopped_ = Stopped::killed;
  } else {
    throw RestartRefused("cannot restart '" + path + "': it has none of RUNNING, INTERRUPTED or FAILED, so it is not "
                         "an unfinished run directory");
  }
  return dir;
}

RunDirectory::RunDirectory(RunDirectory&& other) noexcept { adopt(other); }

RunDirectory& RunDirectory::operator=(RunDirectory&& other) noexcept {
  if (this != &other) {
    release_lock();
    if (g_current_run == this) g_current_run = nullptr;
    adopt(other);
  }
  return *this;
}

void RunDirectory::adopt(RunDirectory& other) noexcept {
  path_ = std::move(other.path_);
  state_ = std::exchange(other.state_, State::moved_from);
  stopped_ = other.stopped_;
  lock_fd_ = std::exchange(other.lock_fd_, -1);
  device_ = other.device_;
  inode_ = other.inode_;
  if (g_current_run == &other) g_current_run = this;
}

RunDirectory::~RunDirectory() {
  if (g_current_run == this) g_current_run = nullptr;
  release_lock();
}

void RunDirectory::resume() {
  require_owned("resume");
  if (state_ != State::opened) throw std::logic_error("RunDirectory::resume without open_unfinished");
  check_still_ours();
  write_running_marker();
  state_ = State::running;
  g_current_run = this;
  for (const char* name : {kInterruptedMarker, kFailedMarker, "summary.json.incomplete"})
    if (const std::string error = remove_at(lock_fd_, name, path_of(name)); !error.empty())
      throw std::runtime_error(error);
  write_space_reserve();
}

// The markers are written, renamed and removed relative to the directory's descriptor: they
// reach this run's directory wherever it is, never another one made at its old path.
void RunDirectory::write_marker(const char* name, const std::string& text) const {
  write_text_file_atomically_at(lock_fd_, name, text, path_of(name));
}

void RunDirectory::write_running_marker() const {
  char host[HOST_NAME_MAX + 1] = {};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  write_marker(kRunningMarker, "pid " + std::to_string(::getpid()) + "\nhost " + host + "\nstarted " +
                                   iso8601_utc_now() + "\n");
}

void RunDirectory::write_space_reserve() noexcept {
  // Best effort: a disk too full for the reserve is reported by the first output that fails.
  static std::once_flag registered;
  std::call_once(registered, [] { std::atexit(mark_failed_at_exit); });
  const int fd = ::openat(lock_fd_, kSpaceReserve, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return;
  const bool ok = ::posix_fallocate(fd, 0, static_cast<off_t>(kSpaceReserveBytes)) == 0 && ::fsync(fd) == 0;
  (void)::close(fd);
  if (!ok) (void)::unlinkat(lock_fd_, kSpaceReserve, 0);
}

void RunDirectory::release_space_reserve() noexcept {
  if (state_ == State::moved_from || lock_fd_ < 0) return;
  // Relative to the directory itself, so that a lost path is never touched.
  (void)::unlinkat(lock_fd_, kSpaceReserve, 0);
}

void RunDirectory::mark_failed_at_exit() {
  RunDirectory* run = g_current_run;
  if (run == nullptr || run->state_ != State::running) return;
  try {
    run->finish_failure("the process exited during the run, without finishing it (a library called exit(): see the "
                        "messages above); continue it from its last checkpoint with sph run --restart " +
                            run->path_,
                        "exited");
  } catch (...) {
  }
}

void RunDirectory::lock() {
  const int fd = ::open(path_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw_errno(path_, "open (for its lock)", errno);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    (void)::close(fd);
    throw_errno(path_, "lock (another process holds it)", err);
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    (void)::close(fd);
    throw_errno(path_, "fstat", err);
  }
  lock_fd_ = fd;
  device_ = st.st_dev;
  inode_ = st.st_ino;
}

void RunDirectory::release_lock() noexcept {
  if (lock_fd_ >= 0) (void)::close(lock_fd_);  // closing drops the flock
  lock_fd_ = -1;
}

bool RunDirectory::still_ours() const {
  struct stat st {};
  return ::stat(path_.c_str(), &st) == 0 && st.st_dev == device_ && st.st_ino == inode_;
}

void RunDirectory::check_still_ours() const {
  require_owned("check_still_ours");
  if (!still_ours())
    throw DirectoryLost("the run directory '" + path_ + "' is no longer this run's: it was " +
                        (::access(path_.c_str(), F_OK) == 0 ? "replaced by another directory" : "removed or moved") +
                        " while the run was going; the run stopped and wrote nothing more under that path");
}

std::string RunDirectory::path_of(const std::string& name) const { return (fs::path(path_) / name).string(); }

void RunDirectory::require_owned(const char* operation) const {
  if (state_ == State::moved_from)
    throw std::logic_error(std::string("RunDirectory::") + operation + " on a moved-from object");
}

void RunDirectory::finish_success() {
  require_owned("finish_success");
  if (state_ == State::succeeded) return;
  if (state_ == State::failed) throw std::logic_error("run directory '" + path_ + "' was already marked FAILED");
  if (state_ != State::running)
    throw std::logic_error("run directory '" + path_ + "': finish_success on a run that is not running");
  check_still_ours();
  release_space_reserve();
  if (const std::string error = remove_at(lock_fd_, kRunningMarker, path_of(kRunningMarker)); !error.empty())
    throw std::runtime_error(error);
  state_ = State::succeeded;
}

void RunDirectory::finish_interrupted(const std::string& reason) {
  require_owned("finish_interrupted");
  if (state_ != State::running)
    throw std::logic_error("run directory '" + path_ + "': finish_interrupted on a run that is not running");
  check_still_ours();
  release_space_reserve();
  write_marker(kInterruptedMarker,
               with_newline(reason) + "stop_reason interrupted\n" + "interrupted " + iso8601_utc_now() + "\n");
  if (const std::string error = remove_at(lock_fd_, kRunningMarker, path_of(kRunningMarker)); !error.empty())
    throw std::runtime_error(error);
  state_ = State::interrupted;
}

void RunDirectory::finish_failure(const std::string& reason, const std::string& stop_reason) {
  require_owned("finish_failure");
  if (state_ == State::failed) return;  // nested handlers: the first reason stands
  if (state_ == State::opened)
    throw std::logic_error("run directory '" + path_ + "': finish_failure before resume (the run was not touched)");
  state_ = State::failed;  // set first: a retry after a partial failure would not help
  release_space_reserve();  // room for FAILED on a full disk
  // A directory that is no longer at its path (moved, or removed) is marked where it is, through
  // its descriptor; one that was removed cannot be, which is no error of the marking.
  const bool lost = !still_ours();

  // Every step is tried even if an earlier one failed: a half-marked failed run is worse than
  // one whose marking reports an error.
  std::vector<std::string> errors;
  try {
    write_marker(kFailedMarker,
                 with_newline(reason) + "stop_reason " + stop_reason + "\n" + "failed " + iso8601_utc_now() + "\n");
  } catch (const std::exception& e) {
    errors.emplace_back(e.what());
  }
  for (const char* name : kIncompleteOnFailure) {
    const std::string to = std::string(name) + ".incomplete";
    if (::renameat(lock_fd_, name, lock_fd_, to.c_str()) != 0 && errno != ENOENT)
      errors.push_back("cannot rename '" + path_of(name) + "': " + std::strerror(errno));
  }
  // RUNNING goes last: while it is there a reader does not trust the directory's contents.
  for (const char* name : {kInterruptedMarker, kRunningMarker})
    if (const std::string error = remove_at(lock_fd_, name, path_of(name)); !error.empty()) errors.push_back(error);

  if (!errors.empty() && !lost) {
    std::string text = "marking run '" + path_ + "' as failed:";
    for (const std::string& e : errors) text += " " + e + ";";
    throw std::runtime_error(text);
  }
}

}  // namespace sph::io
