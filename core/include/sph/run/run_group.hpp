#pragma once
// The processes of one decomposed run as the run driver sees them (run_driver.hpp,
// RunOptions::group). distributed/ implements it over MPI; a run of one process has none.
//
// Every call is collective: each process of the group makes it at the same point. The driver
// uses it so that every process takes the same branch: an error on one process (e.g. a
// snapshot it cannot write) becomes the error of all, a stop request on one stops all, and no
// process is left waiting in a collective that the others never reach.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sph {

class RunGroup {
 public:
  virtual ~RunGroup() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// The error text of the lowest rank whose `local_error` is not empty ("" on every rank if none).
  virtual std::string first_error(const std::string& local_error) = 0;
  /// Whether `flag` is true on any rank.
  virtual bool any(bool flag) = 0;
  /// Every rank's `value`, in rank order, on every rank.
  virtual std::vector<std::int64_t> gather(std::int64_t value) = 0;
  /// Ends every process of the group now (an error one process met alone, in the middle of
  /// work the others may be waiting on): prints `message` and does not return.
  [[noreturn]] virtual void abort(const std::string& message) = 0;
};

/// An error every process of a group met together (RunGroup::first_error): each one handles it
/// the same way, with no process left waiting.
class GroupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sph
