// sph run --restart DIR: continue an unfinished run from its newest readable checkpoint. Every
// check is made before the run directory is touched (a refused restart leaves it as it was).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "engine_choice.hpp"
#include "run_and_report.hpp"
#include "sph/io/checkpoint_writer.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/run/command_line.hpp"
#include "sph/run/restart_checks.hpp"
#include "sph/scene/scene_loader.hpp"

namespace sph::app {
namespace {

const char* how_it_stopped(io::RunDirectory::Stopped s) {
  switch (s) {
    case io::RunDirectory::Stopped::interrupted: return "interrupted";
    case io::RunDirectory::Stopped::killed: return "killed (RUNNING without its process)";
    case io::RunDirectory::Stopped::failed: return "failed (FAILED)";
  }
  return "";
}

}  // namespace

int command_restart(const std::string& dir, const RunArguments& a, const std::string& engine_given) {
  constexpr int refused = exit_status::bad_input;
  if (!a.output.empty()) {
    std::fprintf(stderr, "sph: --restart continues the run in its own directory; -o is not allowed with it\n");
    return refused;
  }
  std::unique_ptr<io::RunDirectory> opened;
  try {
    opened = std::make_unique<io::RunDirectory>(io::RunDirectory::open_unfinished(dir));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sph: %s\n", e.what());
    return refused;
  }
  io::RunDirectory& directory = *opened;
  const std::string scene_file = a.scene_path.empty() ? directory.path_of("scene.resolved.yaml") : a.scene_path;
  io::Checkpoint checkpoint;
  Scene scene;
  RestartEngine engine;
  try {
    checkpoint = newest_readable_checkpoint("sph", dir);
    scene = load_scene(scene_file);
    check_restart_scene("sph", dir, scene_file, scene, checkpoint);
    engine = restart_engine("sph", dir, checkpoint, engine_given, a.precision);
    check_restart_ranks("sph", dir, checkpoint, 1);
  } catch (const std::exception& e) {  // io::RestartRefused, SceneError
    std::fprintf(stderr, "%s\n", e.what());
    return refused;
  }
  const bool gpu_checkpoint = engine.gpu;
  std::string why_no_gpu;
  if (gpu_checkpoint && !solver::gpu_usable(&why_no_gpu)) {
    std::fprintf(stderr, "sph: cannot restart '%s': its checkpoint was written by the GPU engine and %s\n",
                 dir.c_str(), why_no_gpu.c_str());
    return exit_status::no_gpu;
  }
  EngineChoice choice;
  const std::string precision = gpu_checkpoint ? engine.precision : "";
  if (const int status = choose_engine("sph", gpu_checkpoint ? "gpu" : "cpu", precision, choice); status != 0)
    return status;
  choice.note = "restart: the " + checkpoint.engine.engine + " engine that wrote the checkpoint";
  try {
    check_engine_memory(scene, choice);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return refused;
  }
  if (!gpu_checkpoint && a.threads > 0) {
    if (const std::string problem = thread_start_problem(a.threads); !problem.empty()) {
      std::fprintf(stderr, "sph: --threads %d: this machine cannot run that many threads at once: %s\n", a.threads,
                   problem.c_str());
      return refused;
    }
  }
  std::fprintf(stderr, "sph: continuing '%s', %s, from %s (step %lld, run time %.9g s), engine: %s\n", dir.c_str(),
               how_it_stopped(directory.stopped()), checkpoint.path.c_str(),
               static_cast<long long>(checkpoint.engine.step), checkpoint.engine.time_s,
               checkpoint.engine.engine.c_str());
  return run_and_report(scene, choice, a.threads, a.quiet, directory, &checkpoint);
}

}  // namespace sph::app
