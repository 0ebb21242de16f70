// sph: the command-line program.
//   sph run [SCENE] [-o DIR] [--engine cpu|gpu|auto] [--threads N] [--quiet]
//   sph validate SCENE
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "default_scene.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/run/run_driver.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/solver/gpu_engine.hpp"

namespace {

/// MemAvailable from /proc/meminfo (bytes); 0 if unknown.
double available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  double value = 0;
  std::string unit;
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

void on_signal(int) { sph::request_stop(); }

int command_validate(const std::string& path) {
  try {
    const sph::Scene scene = sph::load_scene(path);
    const sph::ParticleCounts c = sph::count_particles(scene);
    std::printf("%s: valid scene '%s': %zu particles (%zu soil, %zu wall, %zu body)\n", path.c_str(),
                scene.name.c_str(), c.total(), c.soil, c.wall, c.body);
    return 0;
  } catch (const sph::SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}

int command_run(const std::string& path, std::string output, const std::string& engine_choice, int threads,
                bool quiet) {
  const double memory = available_memory_bytes();
  sph::Scene scene;
  std::string note;
  std::string why_no_gpu;
  const bool gpu_ok = engine_choice != "cpu" && sph::solver::gpu_usable(&why_no_gpu);
  if (engine_choice == "gpu" && !gpu_ok) {
    std::fprintf(stderr, "sph: --engine gpu: %s; use --engine cpu or auto\n", why_no_gpu.c_str());
    return 3;
  }
  const bool use_gpu = gpu_ok;
  if (engine_choice == "auto")
    note = use_gpu ? "auto: using the GPU (" + sph::solver::gpu_description() + ")"
                   : "auto: " + why_no_gpu + "; using the CPU reference engine";
  else
    note = engine_choice + ": requested";
  const double engine_memory = use_gpu ? sph::solver::gpu_free_memory_bytes() : memory;
  const double bytes_per_particle =
      use_gpu ? sph::solver::gpu_bytes_per_particle(sph::solver::GpuPrecision::float32)
              : sph::reference::CpuEngine::bytes_per_particle(1.7);
  try {
    if (path.empty()) {
      scene = sph::app::builtin_default_scene(use_gpu, engine_memory);
      sph::validate_scene(scene);
    } else {
      scene = sph::load_scene(path);
    }
    const double per_particle = use_gpu ? bytes_per_particle
                                        : sph::reference::CpuEngine::bytes_per_particle(
                                              scene.numerics.smoothing_length_ratio);
    sph::check_memory(scene, per_particle, engine_memory > 0 ? 0.9 * engine_memory : 1e18,
                      use_gpu ? "gpu" : "cpu-reference");
  } catch (const sph::SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  if (output.empty()) output = default_output_directory(scene.name);
  std::unique_ptr<sph::io::RunDirectory> directory;
  try {
    directory = std::make_unique<sph::io::RunDirectory>(sph::io::RunDirectory::create(output));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sph: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "sph: scene '%s' (%s), engine: %s\nsph: output: %s\n", scene.name.c_str(),
               scene.source_path.c_str(), note.c_str(), output.c_str());
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const sph::ParticleCounts counts = sph::count_particles(scene);
    std::fprintf(stderr, "sph: %zu particles (%zu soil, %zu wall, %zu body)\n", counts.total(), counts.soil,
                 counts.wall, counts.body);
    std::unique_ptr<sph::Engine> engine;
    if (use_gpu) {
      engine = sph::solver::make_gpu_engine(scene, sph::generate_particles(scene));
    } else {
      sph::reference::CpuEngineOptions options;
      options.threads = threads;
      engine = std::make_unique<sph::reference::CpuEngine>(scene, sph::generate_particles(scene), options);
    }
    sph::RunOptions run_options;
    run_options.output_directory = output;
    run_options.quiet = quiet;
    run_options.engine_choice_note = note;
    const sph::RunResult r = sph::run_simulation(scene, counts, *engine, *directory, run_options);
    if (!r.completed) {
      std::fprintf(stderr, "sph: run FAILED: %s\nsph: partial outputs in %s are marked incomplete (see FAILED)\n",
                   r.message.c_str(), output.c_str());
      return 1;
    }
    std::printf("sph: finished '%s' in %.1f s (%.3g particle-steps/s)\n", scene.name.c_str(),
                r.summary["performance"]["wall_seconds"].get<double>(),
                r.summary["performance"]["particle_steps_per_second"].get<double>());
    for (const auto& b : r.summary["bodies"]) {
      std::printf("  %s: peak axial force %.2f N at t = %.2f ms; max penetration depth %.2f mm at t = %.2f ms; "
                  "final depth %.2f mm\n",
                  b["name"].get<std::string>().c_str(), b["peak_axial_force_n"].get<double>(),
                  1e3 * b["peak_axial_force_time_s"].get<double>(), 1e3 * b["max_penetration_depth_m"].get<double>(),
                  1e3 * b["max_penetration_depth_time_s"].get<double>(),
                  1e3 * b["final_penetration_depth_m"].get<double>());
    }
    std::printf("  energy-balance error: %.3g (relative)\n  summary: %s/summary.json\n",
                r.summary["energy"]["balance_error_relative"].get<double>(), output.c_str());
    return 0;
  } catch (const std::exception& e) {
    directory->finish_failure(e.what());
    std::fprintf(stderr, "sph: run FAILED: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Footpad-on-regolith SPH: elastoplastic (Drucker-Prager) soil and rigid bodies"};
  app.require_subcommand(1);

  std::string scene_path, output, engine = "auto";
  int threads = 0;
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "Run a scene (default: the built-in footpad case sized for this machine)");
  run->add_option("scene", scene_path, "Scene file (YAML); see data/scenes/README.md");
  run->add_option("-o,--output", output, "New output directory (default: runs/<scene>-<time>)");
  run->add_option("--engine", engine, "Engine: auto (GPU if usable, else CPU), cpu, gpu")
      ->check(CLI::IsMember({"auto", "cpu", "gpu"}));
  run->add_option("--threads", threads, "CPU threads (default: all)")->check(CLI::Range(0, 4096));
  run->add_flag("-q,--quiet", quiet, "No progress line");

  std::string validate_path;
  CLI::App* validate = app.add_subcommand("validate", "Check a scene file without running it");
  validate->add_option("scene", validate_path, "Scene file (YAML)")->required();

  CLI11_PARSE(app, argc, argv);
  if (*run) return command_run(scene_path, output, engine, threads, quiet);
  if (*validate) return command_validate(validate_path);
  return 0;
}
