#include "sph/run/command_line.hpp"

#include <unistd.h>

#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>

#include "sph/run/run_driver.hpp"

namespace sph {

namespace {

const char* stop_message = "";

void on_stop_signal(int signal) {
  request_stop(signal);
  (void)!::write(STDERR_FILENO, stop_message, std::strlen(stop_message));  // write(2) is async-signal-safe
}

}  // namespace

double available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string key, unit;
  double value = 0;
  while (f >> key >> value >> unit)
    if (key == "MemAvailable:") return value * 1024.0;
  return 0;
}

std::string default_output_directory(const std::string& scene_name) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return "runs/" + scene_name + "-" + stamp;
}

void install_stop_signal_handlers(const char* message) {
  stop_message = message;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace sph
