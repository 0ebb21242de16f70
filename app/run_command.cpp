// sph run: a new run (command_run) and what a new run and a restart share (run_and_report).
#include <cstdio>
#include <memory>
#include <new>
#include <string>

#include "commands.hpp"
#include "default_scene.hpp"
#include "engine_choice.hpp"
#include "run_and_report.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/run/command_line.hpp"
#include "sph/run/run_driver.hpp"
#include "sph/scene/scene_loader.hpp"

namespace sph::app {

int run_and_report(const Scene& scene, const EngineChoice& choice, int threads, bool quiet,
                   io::RunDirectory& directory, const io::Checkpoint* resume) {
  const std::string& output = directory.path();
  // A second signal stops the process at once (the run then continues from its last checkpoint).
  install_stop_signal_handlers(
      "\nsph: stop requested: finishing the step, writing a checkpoint (send the signal again to stop at once)\n");
  try {
    const ParticleCounts counts = count_particles(scene);
    std::fprintf(stderr, "sph: %zu particles (%zu soil, %zu wall, %zu body)\n", counts.total(), counts.soil,
                 counts.wall, counts.body);
    std::unique_ptr<Engine> engine;
    if (choice.use_gpu) {
      solver::GpuEngineOptions options;
      options.precision = choice.gpu_precision;
      engine = solver::make_gpu_engine(scene, generate_particles(scene), options);
    } else {
      reference::CpuEngineOptions options;
      options.threads = threads;
      engine = std::make_unique<reference::CpuEngine>(scene, generate_particles(scene), options);
    }
    RunOptions run_options;
    run_options.output_directory = output;
    run_options.quiet = quiet;
    run_options.engine_choice_note = choice.note;
    run_options.resume_from = resume;
    const RunResult r = run_simulation(scene, counts, *engine, directory, run_options);
    switch (r.status) {
      case RunStatus::completed:
        print_run_result("sph", scene.name, "", r.summary, output);
        return 0;
      case RunStatus::interrupted:
        std::fprintf(stderr, "sph: %s\nsph: the run in %s is INTERRUPTED and resumable\n", r.message.c_str(),
                     output.c_str());
        return exit_status::interrupted;
      case RunStatus::refused:
        std::fprintf(stderr, "sph: cannot restart '%s': %s\nsph: %s is left as it was\n", output.c_str(),
                     r.message.c_str(), output.c_str());
        return exit_status::bad_input;
      case RunStatus::failed:
      case RunStatus::unstable:
        break;
    }
    if (r.stop_reason == "directory_lost")
      std::fprintf(stderr, "sph: run FAILED: %s\n", r.message.c_str());
    else
      std::fprintf(stderr, "sph: run FAILED (%s): %s\nsph: partial outputs in %s are marked incomplete (see FAILED)%s\n",
                   r.stop_reason.c_str(), r.message.c_str(), output.c_str(),
                   r.checkpoint.empty() || r.status == RunStatus::unstable
                       ? ""
                       : ("; continue from its last checkpoint with sph run --restart " + output).c_str());
    return r.status == RunStatus::unstable ? exit_status::unstable : exit_status::failed;
  } catch (const std::exception& e) {
    // Setting up the engine (memory, the GPU, the initial state): nothing was computed.
    const bool out_of_memory = dynamic_cast<const std::bad_alloc*>(&e) != nullptr;
    const std::string why = out_of_memory ? "out of memory while setting up the engine" : e.what();
    if (directory.untouched()) {
      std::fprintf(stderr, "sph: cannot restart '%s': %s\nsph: %s is left as it was\n", output.c_str(), why.c_str(),
                   output.c_str());
      return exit_status::bad_input;
    }
    std::string marking;
    try {
      directory.finish_failure(why);
    } catch (const std::exception& m) {
      marking = std::string(" (marking the run failed: ") + m.what() + ")";
    }
    std::fprintf(stderr, "sph: run FAILED: %s%s\n", why.c_str(), marking.c_str());
    return exit_status::failed;
  }
}

int command_run(const RunArguments& a) {
  EngineChoice choice;
  if (const int refused = choose_engine("sph", a.engine, a.precision, choice); refused != 0) return refused;
  Scene scene;
  try {
    if (a.scene_path.empty()) {
      scene = builtin_default_scene(choice.use_gpu, choice.memory_bytes);
      validate_scene(scene);
    } else {
      scene = load_scene(a.scene_path);
    }
    fall_back_to_cpu_if_needed(scene, a.engine, a.precision, choice);
    check_engine_memory(scene, choice);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return exit_status::bad_input;
  }
  if (!choice.use_gpu) {
    if (const std::string problem = thread_start_problem(a.threads > 0 ? a.threads : 0); !problem.empty()) {
      std::fprintf(stderr, "sph: --threads %d: this machine cannot run that many threads at once: %s; allowed: "
                   "--threads 1 up to what it can start, or 0 for one a core\n", a.threads, problem.c_str());
      return exit_status::bad_input;
    }
  }
  std::unique_ptr<io::RunDirectory> directory;
  try {
    directory = std::make_unique<io::RunDirectory>(
        a.output.empty() ? io::RunDirectory::create_unique(default_output_directory(scene.name))
                         : io::RunDirectory::create(a.output));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sph: %s\n", e.what());
    return exit_status::bad_input;
  }
  std::fprintf(stderr, "sph: scene '%s' (%s), engine: %s (%s)\nsph: output: %s\n", scene.name.c_str(),
               scene.source_path.c_str(), choice.note.c_str(), choice.precision_name(), directory->path().c_str());
  return run_and_report(scene, choice, a.threads, a.quiet, *directory, nullptr);
}

}  // namespace sph::app
