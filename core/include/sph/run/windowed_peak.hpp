#pragma once
// The peak of a signal's trailing moving average (issue 17 item 2: the paper does not say how it
// sampled its force, so the peak axial force is also reported after a 0.5 ms and a 1 ms moving
// average). The signal is a step function: each step's value held over that step,
//   avg(t) = (1/w) * integral over [t - w, t] of f,
// with f = 0 before the first sample (the bodies' release), evaluated at every step's end. The
// window's samples are kept (a few hundred at most) and the integral is summed afresh each step,
// so that a state saved and restored continues bit for bit.
#include <deque>
#include <string>

#include "sph/run/engine_state.hpp"

namespace sph {

class WindowedPeak {
 public:
  explicit WindowedPeak(double window_s = 0) : window_(window_s) {}
  /// The value f held over [t_start, t_end].
  void add(double t_start, double t_end, double f);
  double window_s() const { return window_; }
  double peak() const { return peak_; }
  double peak_time() const { return peak_time_; }  ///< end of the window of the peak
  /// Saved under `prefix` (arrays `prefix`_samples: t_start, t_end, f; reals for the rest).
  void save(StateRecord& r, const std::string& prefix) const;
  static WindowedPeak restore(const StateRecord& r, const std::string& prefix);

 private:
  struct Sample {
    double t_start, t_end, value;
  };
  double window_ = 0;
  std::deque<Sample> samples_;
  double peak_ = -1e300, peak_time_ = 0;
  bool has_peak_ = false;
};

}  // namespace sph
