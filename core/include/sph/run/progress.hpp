#pragma once
// Progress reporting for long runs: one line that redraws in place on a terminal, plain
// lines otherwise (logs, CI). Shows simulated time, step, particle-steps per second and ETA.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace sph {

class ProgressLine {
 public:
  ProgressLine(std::FILE* stream, double interval_seconds, bool enabled);
  /// Called every step; prints at most once per interval.
  void update(double sim_time, double end_time, std::int64_t step, double particle_steps_per_second,
              double wall_seconds, double sim_fraction_done, bool force = false);
  /// Ends the redrawing line.
  void finish();

 private:
  std::FILE* stream_;
  double interval_;
  bool enabled_, terminal_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

std::string format_duration(double seconds);

}  // namespace sph
