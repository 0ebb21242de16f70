#pragma once
// What the two programs (app/main.cpp: sph; distributed/app/sph_mpi_main.cpp: sph-mpi) share
// around a run: their exit statuses (docs/OUTPUTS.md), the default output directory, the host's
// available memory, and the SIGINT/SIGTERM handler that asks the run driver to stop.
#include <string>

#include <nlohmann/json.hpp>

namespace sph {

/// Exit statuses of `sph run` and `sph-mpi run` (docs/OUTPUTS.md).
namespace exit_status {
constexpr int failed = 1;       ///< the run failed (partial outputs marked incomplete)
constexpr int bad_input = 2;    ///< bad input or a refused restart: nothing run
constexpr int no_gpu = 3;       ///< `--engine gpu` without a usable GPU (sph)
constexpr int interrupted = 4;  ///< stopped by SIGINT/SIGTERM after a checkpoint (resumable)
constexpr int unstable = 5;     ///< stopped by the watchdog
}  // namespace exit_status

/// MemAvailable from /proc/meminfo (bytes); 0 if unknown.
double available_memory_bytes();

/// runs/<scene name>-<local time YYYYmmdd-HHMMSS>.
std::string default_output_directory(const std::string& scene_name);

/// The closing lines of a completed run on stdout: "<program>: finished '<scene>'<where> in W s
/// (R particle-steps/s)", why it stopped (summary.json stop_reason and stop_detail), each body's
/// peak axial force, maximum and final penetration depth, the energy-balance error and where
/// summary.json is (from `summary`, the run's summary.json).
void print_run_result(const std::string& program, const std::string& scene_name, const std::string& where,
                      const nlohmann::json& summary, const std::string& output_directory);

/// The refusal of `--precision float32` with the CPU engine, which computes in float64 only:
/// "<program>: --precision float32: <how_chosen>, which computes in float64 only; ..."
/// (how_chosen: how the CPU engine came to run, e.g. "--engine cpu is the CPU reference engine").
std::string cpu_float32_refusal(const std::string& program, const std::string& how_chosen);

/// The refusal of a restart of `dir` with `--precision asked` where its checkpoint was written
/// by `engine` in `precision` (a run continues in the real type of its engine state).
std::string restart_precision_refusal(const std::string& program, const std::string& dir, const std::string& asked,
                                      const std::string& engine, const std::string& precision);

/// SIGPIPE and SIGXFSZ ignored: a run piped into `head` keeps running (its later writes to the
/// closed pipe just fail), and a write beyond a file-size limit fails with EFBIG, which the
/// writers report, instead of killing the process with a stale RUNNING.
void ignore_pipe_and_file_size_signals();

/// Whether `threads` threads can run at once here: starts threads - 1 threads of the default
/// stack size (as OpenMP's runtime does), all alive together, then ends them. "" if they all
/// started, else what failed ("thread 1235 of 4096 could not start (Resource temporarily
/// unavailable)"). Called before a run creates its directory, so that a thread count the
/// machine cannot start (libgomp would end the process) is refused as bad input.
std::string thread_start_problem(int threads);

/// SIGINT and SIGTERM call request_stop (run_driver.hpp) and write `message` to stderr (it
/// must outlive the program: a string literal); the handler resets itself, so a second signal
/// ends the process at once (the run then continues from its last checkpoint).
void install_stop_signal_handlers(const char* message);

}  // namespace sph
