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
#include "sph/scene/scene_loader.hpp"

namespace sph::app {
namespace {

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
  // The newest checkpoint that reads back (a damaged newest one: the one before, with a warning).
  const std::vector<std::string> checkpoints = io::list_checkpoints(dir);
  if (checkpoints.empty()) {
    std::fprintf(stderr, "sph: cannot restart '%s': it has no checkpoint (%s/checkpoints/ is empty or missing): the "
                 "run was stopped before its first one, written once the initial state is set up (step 0), so nothing "
                 "was computed yet; remove the directory and start the run again\n", dir.c_str(), dir.c_str());
    return refused;
  }
  io::Checkpoint checkpoint;
  bool found = false;
  for (auto it = checkpoints.rbegin(); it != checkpoints.rend() && !found; ++it) {
    try {
      checkpoint = io::read_checkpoint(*it);
      found = true;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sph: warning: %s; trying an older checkpoint\n", e.what());
    }
  }
  if (!found) {
    std::fprintf(stderr, "sph: cannot restart '%s': none of its %zu checkpoints can be read\n", dir.c_str(),
                 checkpoints.size());
    return refused;
  }
  const std::string scene_file = a.scene_path.empty() ? directory.path_of("scene.resolved.yaml") : a.scene_path;
  Scene scene;
  try {
    scene = load_scene(scene_file);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return refused;
  }
  const std::string text = resolved_scene_yaml(scene);
  if (text != checkpoint.scene_yaml) {
    std::fprintf(stderr,
                 "sph: cannot restart '%s': the scene '%s' (hash %s) is not the one checkpoint '%s' was written with "
                 "(hash %s): %s. A run continues only with its own scene\n",
                 dir.c_str(), scene_file.c_str(), io::text_hash(text).c_str(), checkpoint.path.c_str(),
                 checkpoint.scene_hash.c_str(), first_difference(text, checkpoint.scene_yaml).c_str());
    return refused;
  }
  // The engine that wrote the checkpoint continues it, in its precision.
  const bool gpu_checkpoint = checkpoint.engine.engine == "gpu";
  if (!gpu_checkpoint && checkpoint.engine.engine != "cpu-reference") {
    std::fprintf(stderr, "sph: cannot restart '%s': its checkpoint was written by an unknown engine '%s'\n",
                 dir.c_str(), checkpoint.engine.engine.c_str());
    return refused;
  }
  if ((engine_given == "cpu" && gpu_checkpoint) || (engine_given == "gpu" && !gpu_checkpoint)) {
    std::fprintf(stderr, "sph: cannot restart '%s' with --engine %s: its checkpoint was written by the %s engine (%s), "
                 "which must continue it; leave out --engine\n",
                 dir.c_str(), engine_given.c_str(), checkpoint.engine.engine.c_str(),
                 checkpoint.engine.precision.c_str());
    return refused;
  }
  if (!a.precision.empty() && a.precision != checkpoint.engine.precision) {
    std::fprintf(stderr, "%s\n",
                 restart_precision_refusal("sph", dir, a.precision, checkpoint.engine.engine,
                                           checkpoint.engine.precision)
                     .c_str());
    return refused;
  }
  std::string why_no_gpu;
  if (gpu_checkpoint && !solver::gpu_usable(&why_no_gpu)) {
    std::fprintf(stderr, "sph: cannot restart '%s': its checkpoint was written by the GPU engine and %s\n",
                 dir.c_str(), why_no_gpu.c_str());
    return exit_status::no_gpu;
  }
  EngineChoice choice;
  const std::string precision = gpu_checkpoint ? checkpoint.engine.precision : "";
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
