#include "sph/run/command_line.hpp"

#include <pthread.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <vector>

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

void print_run_result(const std::string& program, const std::string& scene_name, const std::string& where,
                      const nlohmann::json& summary, const std::string& output_directory) {
  std::printf("%s: finished '%s'%s in %.1f s (%.3g particle-steps/s)\n", program.c_str(), scene_name.c_str(),
              where.c_str(), summary["performance"]["wall_seconds"].get<double>(),
              summary["performance"]["particle_steps_per_second"].get<double>());
  std::printf("  stopped (%s): %s\n", summary.value("stop_reason", std::string("?")).c_str(),
              summary.value("stop_detail", std::string("")).c_str());
  for (const auto& b : summary["bodies"])
    std::printf("  %s: peak axial force %.2f N at t = %.2f ms; max penetration depth %.2f mm at t = %.2f ms; "
                "final depth %.2f mm\n",
                b["name"].get<std::string>().c_str(), b["peak_axial_force_n"].get<double>(),
                1e3 * b["peak_axial_force_time_s"].get<double>(), 1e3 * b["max_penetration_depth_m"].get<double>(),
                1e3 * b["max_penetration_depth_time_s"].get<double>(),
                1e3 * b["final_penetration_depth_m"].get<double>());
  std::printf("  energy-balance error: %.3g (relative)\n  summary: %s/summary.json\n",
              summary["energy"]["balance_error_relative"].get<double>(), output_directory.c_str());
}

std::string cpu_float32_refusal(const std::string& program, const std::string& how_chosen) {
  return program + ": --precision float32: " + how_chosen +
         ", which computes in float64 only; allowed with it: --precision float64 (or leave --precision out); "
         "float32 is the GPU engine's (--engine gpu)";
}

std::string restart_precision_refusal(const std::string& program, const std::string& dir, const std::string& asked,
                                      const std::string& engine, const std::string& precision) {
  return program + ": cannot restart '" + dir + "' with --precision " + asked + ": its checkpoint was written by the " +
         engine + " engine in " + precision + ", which must continue it; leave out --precision (or give --precision " +
         precision + ")";
}

void ignore_pipe_and_file_size_signals() {
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);
}

std::string thread_start_problem(int threads) {
  if (threads <= 1) return "";
  // Each thread waits until all have started (or one failed), so that they are alive together.
  struct Gate {
    pthread_mutex_t mutex = PTHREAD_MUTEX_INITIALIZER;
    pthread_cond_t open = PTHREAD_COND_INITIALIZER;
    bool released = false;
  } gate;
  auto wait = [](void* arg) -> void* {
    auto* g = static_cast<Gate*>(arg);
    pthread_mutex_lock(&g->mutex);
    while (!g->released) pthread_cond_wait(&g->open, &g->mutex);
    pthread_mutex_unlock(&g->mutex);
    return nullptr;
  };
  std::vector<pthread_t> started;
  std::string problem;
  for (int i = 1; i < threads; ++i) {
    pthread_t t;
    const int err = pthread_create(&t, nullptr, wait, &gate);
    if (err != 0) {
      problem = "thread " + std::to_string(i + 1) + " of " + std::to_string(threads) + " could not start (" +
                std::strerror(err) + ")";
      break;
    }
    started.push_back(t);
  }
  pthread_mutex_lock(&gate.mutex);
  gate.released = true;
  pthread_cond_broadcast(&gate.open);
  pthread_mutex_unlock(&gate.mutex);
  for (pthread_t t : started) pthread_join(t, nullptr);
  return problem;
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
