// sph: the command-line program.
//   sph run [SCENE] [-o DIR] [--engine cpu|gpu|auto] [--precision float32|float64] [--threads N]
//           [--quiet]
//   sph run --restart DIR [SCENE] [--engine ...] [--precision ...] [--threads N] [--quiet]
//   sph validate SCENE
//
// --precision picks the GPU engine's real type (float32 by default; float64 for checks, the
// GpuEngineT<double> instantiation); the CPU engine is float64 only, so --precision float32 with
// it is bad input, and a restart continues in the checkpoint's precision.
//
// Exit status: 0 success; 1 the run failed (FAILED); 2 bad input (arguments, scene, output
// directory, a refused restart, --precision float32 on the CPU engine), nothing run; 3 --engine
// gpu without a usable GPU; 4 interrupted by SIGINT or SIGTERM after writing a checkpoint
// (INTERRUPTED: continue with --restart); 5 the watchdog stopped an unstable run (FAILED, the
// last checkpoint is the last good state).

#include <cstring>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "default_scene.hpp"
#include "sph/io/checkpoint_writer.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/run/command_line.hpp"
#include "sph/run/run_driver.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/solver/gpu_engine.hpp"

namespace {

using sph::available_memory_bytes;
using sph::default_output_directory;
constexpr int kExitFailed = sph::exit_status::failed, kExitBadInput = sph::exit_status::bad_input,
              kExitNoGpu = sph::exit_status::no_gpu, kExitInterrupted = sph::exit_status::interrupted,
              kExitUnstable = sph::exit_status::unstable;

/// Builds the engine, runs or continues the simulation, reports; the exit status.
int run_and_report(const sph::Scene& scene, bool use_gpu, sph::solver::GpuPrecision precision, int threads,
                   bool quiet, const std::string& note, const std::string& output, sph::io::RunDirectory& directory,
                   const sph::io::Checkpoint* resume) {
  // A second signal stops the process at once (the run then continues from its last checkpoint).
  sph::install_stop_signal_handlers(
      "\nsph: stop requested: finishing the step, writing a checkpoint (send the signal again to stop at once)\n");
  try {
    const sph::ParticleCounts counts = sph::count_particles(scene);
    std::fprintf(stderr, "sph: %zu particles (%zu soil, %zu wall, %zu body)\n", counts.total(), counts.soil,
                 counts.wall, counts.body);
    std::unique_ptr<sph::Engine> engine;
    if (use_gpu) {
      sph::solver::GpuEngineOptions options;
      options.precision = precision;
      engine = sph::solver::make_gpu_engine(scene, sph::generate_particles(scene), options);
    } else {
      sph::reference::CpuEngineOptions options;
      options.threads = threads;
      engine = std::make_unique<sph::reference::CpuEngine>(scene, sph::generate_particles(scene), options);
    }
    sph::RunOptions run_options;
    run_options.output_directory = output;
    run_options.quiet = quiet;
    run_options.engine_choice_note = note;
    run_options.resume_from = resume;
    const sph::RunResult r = sph::run_simulation(scene, counts, *engine, directory, run_options);
    if (r.status == sph::RunStatus::interrupted) {
      std::fprintf(stderr, "sph: %s\nsph: the run in %s is INTERRUPTED and resumable\n", r.message.c_str(),
                   output.c_str());
      return kExitInterrupted;
    }
    if (!r.completed && directory.interrupted()) {  // a continuation that could not set up
      std::fprintf(stderr, "sph: %s\nsph: %s is left INTERRUPTED, as it was\n", r.message.c_str(), output.c_str());
      return kExitBadInput;
    }
    if (!r.completed) {
      std::fprintf(stderr, "sph: run FAILED: %s\nsph: partial outputs in %s are marked incomplete (see FAILED)\n",
                   r.message.c_str(), output.c_str());
      return r.status == sph::RunStatus::unstable ? kExitUnstable : kExitFailed;
    }
    sph::print_run_result("sph", scene.name, "", r.summary, output);
    return 0;
  } catch (const std::exception& e) {
    try {
      directory.finish_failure(e.what());
    } catch (const std::exception& marking) {
      std::fprintf(stderr, "sph: %s\n", marking.what());
    }
    std::fprintf(stderr, "sph: run FAILED: %s\n", e.what());
    return kExitFailed;
  }
}

/// The first line where two texts differ, for the scene-mismatch message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::size_t line = 1, pa = 0, pb = 0;
  for (;;) {
    const std::size_t ea = a.find('\n', pa), eb = b.find('\n', pb);
    const std::string la = a.substr(pa, ea == std::string::npos ? std::string::npos : ea - pa);
    const std::string lb = b.substr(pb, eb == std::string::npos ? std::string::npos : eb - pb);
    if (la != lb) return "line " + std::to_string(line) + ": '" + la + "' here, '" + lb + "' in the checkpoint";
    if (ea == std::string::npos || eb == std::string::npos) return "the ends differ";
    pa = ea + 1;
    pb = eb + 1;
    ++line;
  }
}

int command_restart(const std::string& dir, const std::string& scene_path, const std::string& output,
                    const std::string& engine_choice, const std::string& precision_choice, int threads,
                    bool quiet) {
  if (!output.empty()) {
    std::fprintf(stderr, "sph: --restart continues the run in its own directory; -o is not allowed with it\n");
    return kExitBadInput;
  }
  std::unique_ptr<sph::io::RunDirectory> opened;
  try {
    opened = std::make_unique<sph::io::RunDirectory>(sph::io::RunDirectory::open_unfinished(dir));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sph: %s\n", e.what());
    return kExitBadInput;
  }
  sph::io::RunDirectory& directory = *opened;
  // The newest checkpoint that reads back (a damaged newest one: the one before, with a warning).
  const std::vector<std::string> checkpoints = sph::io::list_checkpoints(dir);
  if (checkpoints.empty()) {
    std::fprintf(stderr, "sph: cannot restart '%s': it has no checkpoint (%s/checkpoints/ is empty or missing): the "
                 "run was stopped before its first one, written once the initial state is set up (step 0), so nothing "
                 "was computed yet; remove the directory and start the run again\n", dir.c_str(), dir.c_str());
    return kExitBadInput;
  }
  sph::io::Checkpoint checkpoint;
  bool found = false;
  for (auto it = checkpoints.rbegin(); it != checkpoints.rend() && !found; ++it) {
    try {
      checkpoint = sph::io::read_checkpoint(*it);
      found = true;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sph: warning: %s; trying an older checkpoint\n", e.what());
    }
  }
  if (!found) {
    std::fprintf(stderr, "sph: cannot restart '%s': none of its %zu checkpoints can be read\n", dir.c_str(),
                 checkpoints.size());
    return kExitBadInput;
  }
  const std::string scene_file = scene_path.empty() ? directory.path_of("scene.resolved.yaml") : scene_path;
  sph::Scene scene;
  try {
    scene = sph::load_scene(scene_file);
  } catch (const sph::SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  const std::string text = sph::resolved_scene_yaml(scene);
  if (text != checkpoint.scene_yaml) {
    std::fprintf(stderr,
                 "sph: cannot restart '%s': the scene '%s' (hash %s) is not the one checkpoint '%s' was written with "
                 "(hash %s): %s. A run continues only with its own scene\n",
                 dir.c_str(), scene_file.c_str(), sph::io::text_hash(text).c_str(), checkpoint.path.c_str(),
                 checkpoint.scene_hash.c_str(), first_difference(text, checkpoint.scene_yaml).c_str());
    return kExitBadInput;
  }
  // The engine that wrote the checkpoint continues it.
  const bool gpu_checkpoint = checkpoint.engine.engine == "gpu";
  if (!gpu_checkpoint && checkpoint.engine.engine != "cpu-reference") {
    std::fprintf(stderr, "sph: cannot restart '%s': its checkpoint was written by an unknown engine '%s'\n",
                 dir.c_str(), checkpoint.engine.engine.c_str());
    return kExitBadInput;
  }
  if ((engine_choice == "cpu" && gpu_checkpoint) || (engine_choice == "gpu" && !gpu_checkpoint)) {
    std::fprintf(stderr, "sph: cannot restart '%s' with --engine %s: its checkpoint was written by the %s engine (%s), "
                 "which must continue it; leave out --engine\n",
                 dir.c_str(), engine_choice.c_str(), checkpoint.engine.engine.c_str(),
                 checkpoint.engine.precision.c_str());
    return kExitBadInput;
  }
  // Likewise its precision (the engine's real type is part of its state); "" = not given.
  if (!precision_choice.empty() && precision_choice != checkpoint.engine.precision) {
    std::fprintf(stderr, "%s\n",
                 sph::restart_precision_refusal("sph", dir, precision_choice, checkpoint.engine.engine,
                                                checkpoint.engine.precision)
                     .c_str());
    return kExitBadInput;
  }
  std::string why_no_gpu;
  if (gpu_checkpoint && !sph::solver::gpu_usable(&why_no_gpu)) {
    std::fprintf(stderr, "sph: cannot restart '%s': its checkpoint was written by the GPU engine and %s\n",
                 dir.c_str(), why_no_gpu.c_str());
    return kExitNoGpu;
  }
  const auto precision = checkpoint.engine.precision == "float64" ? sph::solver::GpuPrecision::float64
                                                                  : sph::solver::GpuPrecision::float32;
  try {
    const double memory = gpu_checkpoint ? sph::solver::gpu_free_memory_bytes() : available_memory_bytes();
    const double per_particle = gpu_checkpoint ? sph::solver::gpu_bytes_per_particle(precision)
                                               : sph::reference::CpuEngine::bytes_per_particle(
                                                     scene.numerics.smoothing_length_ratio);
    sph::check_memory(scene, per_particle, memory > 0 ? 0.9 * memory : 1e18, gpu_checkpoint ? "gpu" : "cpu-reference");
  } catch (const sph::SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  try {
    directory.resume();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sph: cannot restart '%s': %s\n", dir.c_str(), e.what());
    return kExitBadInput;
  }
  const std::string note = "restart: the " + checkpoint.engine.engine + " engine that wrote the checkpoint";
  std::fprintf(stderr, "sph: continuing '%s' from %s (step %lld, run time %.9g s), engine: %s\n", dir.c_str(),
               checkpoint.path.c_str(), static_cast<long long>(checkpoint.engine.step), checkpoint.engine.time_s,
               checkpoint.engine.engine.c_str());
  return run_and_report(scene, gpu_checkpoint, precision, threads, quiet, note, dir, directory, &checkpoint);
}

int command_validate(const std::string& path) {
  try {
    const sph::Scene scene = sph::load_scene(path);
    const sph::ParticleCounts c = sph::count_particles(scene);
    std::printf("%s: valid scene '%s': %zu particles (%zu soil, %zu wall, %zu body)\n", path.c_str(),
                scene.name.c_str(), c.total(), c.soil, c.wall, c.body);
    return 0;
  } catch (const sph::SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
}

/// The message for --precision float32 on the CPU engine (it has no float32 arithmetic).
void print_cpu_precision_refusal(const std::string& how_chosen) {
  std::fprintf(stderr, "%s\n", sph::cpu_float32_refusal("sph", how_chosen).c_str());
}

int command_run(const std::string& path, std::string output, const std::string& engine_choice,
                const std::string& precision_choice, int threads, bool quiet) {
  // precision_choice: "" (not given: the engine's default), "float32" or "float64" (CLI11 checks).
  if (engine_choice == "cpu" && precision_choice == "float32") {  // refused before probing a GPU
    print_cpu_precision_refusal("--engine cpu is the CPU reference engine");
    return kExitBadInput;
  }
  const double memory = available_memory_bytes();
  sph::Scene scene;
  std::string note;
  std::string why_no_gpu;
  const bool gpu_ok = engine_choice != "cpu" && sph::solver::gpu_usable(&why_no_gpu);
  if (engine_choice == "gpu" && !gpu_ok) {
    std::fprintf(stderr, "sph: --engine gpu: %s; use --engine cpu or auto\n", why_no_gpu.c_str());
    return kExitNoGpu;
  }
  const bool use_gpu = gpu_ok;
  if (!use_gpu && precision_choice == "float32") {  // --engine auto fell back to the CPU engine
    print_cpu_precision_refusal("--engine auto chose the CPU reference engine (" + why_no_gpu + ")");
    return kExitBadInput;
  }
  // The GPU engine's real type: float32 unless float64 is asked for (unused on the CPU engine).
  const sph::solver::GpuPrecision gpu_precision = sph::solver::gpu_precision_from_option(precision_choice);
  if (engine_choice == "auto")
    note = use_gpu ? "auto: using the GPU (" + sph::solver::gpu_description() + ")"
                   : "auto: " + why_no_gpu + "; using the CPU reference engine";
  else
    note = engine_choice + ": requested";
  if (!precision_choice.empty()) note += "; --precision " + precision_choice;
  const double engine_memory = use_gpu ? sph::solver::gpu_free_memory_bytes() : memory;
  const double bytes_per_particle = use_gpu ? sph::solver::gpu_bytes_per_particle(gpu_precision)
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
    return kExitBadInput;
  }
  if (output.empty()) output = default_output_directory(scene.name);
  std::unique_ptr<sph::io::RunDirectory> directory;
  try {
    directory = std::make_unique<sph::io::RunDirectory>(sph::io::RunDirectory::create(output));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sph: %s\n", e.what());
    return kExitBadInput;
  }
  const char* precision_name = !use_gpu || gpu_precision == sph::solver::GpuPrecision::float64 ? "float64" : "float32";
  std::fprintf(stderr, "sph: scene '%s' (%s), engine: %s (%s)\nsph: output: %s\n", scene.name.c_str(),
               scene.source_path.c_str(), note.c_str(), precision_name, output.c_str());
  return run_and_report(scene, use_gpu, gpu_precision, threads, quiet, note, output, *directory, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Footpad-on-regolith SPH: elastoplastic (Drucker-Prager) soil and rigid bodies"};
  app.require_subcommand(1);

  std::string scene_path, output, engine = "auto", precision, restart;  // precision "": not given
  int threads = 0;
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "Run a scene (default: the built-in footpad case sized for this machine)");
  run->add_option("scene", scene_path, "Scene file (YAML); see data/scenes/README.md");
  run->add_option("-o,--output", output, "New output directory (default: runs/<scene>-<time>)");
  run->add_option("--engine", engine, "Engine: auto (GPU if usable, else CPU), cpu, gpu")
      ->check(CLI::IsMember({"auto", "cpu", "gpu"}));
  run->add_option("--precision", precision,
                  "Real type: float32 (the GPU engine's default) or float64 (GPU check runs); the CPU engine is "
                  "float64 only (float32 is refused); with --restart it must be the checkpoint's")
      ->check(CLI::IsMember({"float32", "float64"}));
  run->add_option("--threads", threads, "CPU threads (default: all)")->check(CLI::Range(0, 4096));
  run->add_flag("-q,--quiet", quiet, "No progress line");
  run->add_option("--restart", restart,
                  "Continue the unfinished run in DIR from its last checkpoint (interrupted, or killed); "
                  "SCENE, if given, must be the run's scene; no -o");
  run->footer("Exit status: 0 done; 1 failed; 2 bad input (including --precision float32 on the CPU engine) or refused "
              "restart; 3 no usable GPU for --engine gpu; "
              "4 interrupted by SIGINT/SIGTERM after a checkpoint (resume with --restart DIR); 5 stopped by the "
              "watchdog (the simulation became unstable).");

  std::string validate_path;
  CLI::App* validate = app.add_subcommand("validate", "Check a scene file without running it");
  validate->add_option("scene", validate_path, "Scene file (YAML)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // app.exit prints the help or the error; a bad argument (e.g. a value outside a check, CLI11's
    // status 105) is bad input, so it gets the documented status 2 rather than CLI11's own codes.
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  if (*run && !restart.empty()) {
    const std::string engine_given = run->count("--engine") > 0 ? engine : "auto";
    return command_restart(restart, scene_path, output, engine_given, precision, threads, quiet);
  }
  if (*run) return command_run(scene_path, output, engine, precision, threads, quiet);
  if (*validate) return command_validate(validate_path);
  return 0;
}
