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

bool gpu_engine_built() {
#ifdef SPH_WITH_CUDA
  return true;
#else
  return false;
#endif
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
  const bool gpu_available = false;  // the GPU engine arrives with issue 3
  if (engine_choice == "gpu") {
    std::fprintf(stderr,
                 "sph: --engine gpu: this build has no GPU engine (it is %s); use --engine cpu or auto\n",
                 gpu_engine_built() ? "built but no usable GPU was found" : "not built yet");
    return 3;
  }
  note = engine_choice == "auto" ? "auto: no GPU engine in this build, using the CPU reference engine"
                                 : "cpu: requested";
  try {
    if (path.empty()) {
      scene = sph::app::builtin_default_scene(gpu_available, memory);
      sph::validate_scene(scene);
    } else {
      scene = sph::load_scene(path);
    }
    sph::check_memory(scene, sph::reference::CpuEngine::bytes_per_particle(scene.numerics.smoothing_length_ratio),
                      memory > 0 ? 0.9 * memory : 1e18, "cpu-reference");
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
    sph::reference::CpuEngineOptions options;
    options.threads = threads;
    sph::reference::CpuEngine engine(scene, sph::generate_particles(scene), options);
    sph::RunOptions run_options;
    run_options.output_directory = output;
    run_options.quiet = quiet;
    run_options.engine_choice_note = note;
    const sph::RunResult r = sph::run_simulation(scene, counts, engine, *directory, run_options);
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
