#include "sph/run/progress.hpp"

#include <cmath>

#include <unistd.h>

namespace sph {

ProgressLine::ProgressLine(std::FILE* stream, double interval_seconds, bool enabled)
    : stream_(stream), interval_(interval_seconds), enabled_(enabled),
      terminal_(isatty(fileno(stream)) != 0), last_(std::chrono::steady_clock::now()) {}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--";
  const long s = static_cast<long>(seconds + 0.5);
  char buf[64];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

void ProgressLine::update(double sim_time, double end_time, std::int64_t step, double particle_steps_per_second,
                          double wall_seconds, double fraction, bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  const double eta = fraction > 1e-9 ? wall_seconds * (1.0 - fraction) / fraction : NAN;
  char line[256];
  std::snprintf(line, sizeof line, "t = %.5f / %.5f s  step %lld  %.3g particle-steps/s  elapsed %s  ETA %s",
                sim_time, end_time, static_cast<long long>(step), particle_steps_per_second,
                format_duration(wall_seconds).c_str(), format_duration(eta).c_str());
  if (terminal_) {
    std::fprintf(stream_, "\r\033[K%s", line);
    drawn_ = true;
  } else {
    std::fprintf(stream_, "%s\n", line);
  }
  std::fflush(stream_);
}

void ProgressLine::finish() {
  if (enabled_ && terminal_ && drawn_) std::fprintf(stream_, "\n");
  drawn_ = false;
}

}  // namespace sph
