#include "sph/run/windowed_peak.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace sph {

void WindowedPeak::add(double t_start, double t_end, double f) {
  samples_.push_back({t_start, t_end, f});
  const double from = t_end - window_;
  while (!samples_.empty() && samples_.front().t_end <= from) samples_.pop_front();
  double integral = 0;
  for (const Sample& s : samples_) integral += s.value * (s.t_end - std::max(s.t_start, from));
  const double average = integral / window_;
  if (!has_peak_ || average > peak_) {
    peak_ = average;
    peak_time_ = t_end;
    has_peak_ = true;
  }
}

void WindowedPeak::save(StateRecord& r, const std::string& prefix) const {
  std::vector<double> v;
  for (const Sample& s : samples_) v.insert(v.end(), {s.t_start, s.t_end, s.value});
  r.set_array(prefix + "_samples", v.data(), samples_.size(), 3);
  r.set_real(prefix + "_window_s", window_);
  r.set_real(prefix + "_peak", peak_);
  r.set_real(prefix + "_peak_time_s", peak_time_);
  r.set_integer(prefix + "_has_peak", has_peak_ ? 1 : 0);
}

WindowedPeak WindowedPeak::restore(const StateRecord& r, const std::string& prefix) {
  WindowedPeak p(r.real(prefix + "_window_s"));
  if (!(p.window_ > 0)) throw std::runtime_error(r.source + ": " + prefix + "_window_s must be positive");
  const std::size_t n = r.rows_of(prefix + "_samples");
  const std::vector<double> v = r.array<double>(prefix + "_samples", n, 3);
  for (std::size_t k = 0; k < n; ++k) p.samples_.push_back({v[3 * k], v[3 * k + 1], v[3 * k + 2]});
  p.peak_ = r.real(prefix + "_peak");
  p.peak_time_ = r.real(prefix + "_peak_time_s");
  p.has_peak_ = r.integer(prefix + "_has_peak") != 0;
  return p;
}

}  // namespace sph
