// The checks of a restart (restart_checks.hpp).
#include "sph/run/restart_checks.hpp"

#include <cstdio>
#include <vector>

#include "sph/run/command_line.hpp"
#include "sph/scene/scene_loader.hpp"

namespace sph {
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

std::string cannot(const std::string& program, const std::string& dir) {
  return program + ": cannot restart '" + dir + "': ";
}

}  // namespace

io::Checkpoint newest_readable_checkpoint(const std::string& program, const std::string& dir) {
  const std::vector<std::string> checkpoints = io::list_checkpoints(dir);
  if (checkpoints.empty())
    throw io::RestartRefused(cannot(program, dir) + "it has no checkpoint (" + dir +
                             "/checkpoints/ is empty or missing): the run was stopped before its first one, written "
                             "once the initial state is set up (step 0), so nothing was computed yet; remove the "
                             "directory and start the run again");
  for (auto it = checkpoints.rbegin(); it != checkpoints.rend(); ++it) {
    try {
      return io::read_checkpoint(*it);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: warning: %s; trying an older checkpoint\n", program.c_str(), e.what());
    }
  }
  throw io::RestartRefused(cannot(program, dir) + "none of its " + std::to_string(checkpoints.size()) +
                           " checkpoints can be read");
}

void check_restart_scene(const std::string& program, const std::string& dir, const std::string& scene_file,
                         const Scene& scene, const io::Checkpoint& checkpoint) {
  const std::string text = resolved_scene_yaml(scene);
  if (text == checkpoint.scene_yaml) return;
  throw io::RestartRefused(cannot(program, dir) + "the scene '" + scene_file + "' (hash " + io::text_hash(text) +
                           ") is not the one checkpoint '" + checkpoint.path + "' was written with (hash " +
                           checkpoint.scene_hash + "): " + first_difference(text, checkpoint.scene_yaml) +
                           ". A run continues only with its own scene");
}

RestartEngine restart_engine(const std::string& program, const std::string& dir, const io::Checkpoint& checkpoint,
                             const std::string& engine_given, const std::string& precision_given) {
  const std::string& engine = checkpoint.engine.engine;
  RestartEngine out;
  out.gpu = engine == "gpu";
  out.precision = checkpoint.engine.precision;
  if (!out.gpu && engine != "cpu-reference")
    throw io::RestartRefused(cannot(program, dir) + "its checkpoint was written by an unknown engine '" + engine + "'");
  if ((engine_given == "cpu" && out.gpu) || (engine_given == "gpu" && !out.gpu))
    throw io::RestartRefused(program + ": cannot restart '" + dir + "' with --engine " + engine_given +
                             ": its checkpoint was written by the " + engine + " engine (" + out.precision +
                             "), which must continue it; leave out --engine (or give --engine " +
                             (out.gpu ? "gpu" : "cpu") + ")");
  // The real type is part of the engine state.
  if (!precision_given.empty() && precision_given != out.precision)
    throw io::RestartRefused(restart_precision_refusal(program, dir, precision_given, engine, out.precision));
  return out;
}

void check_restart_ranks(const std::string& program, const std::string& dir, const io::Checkpoint& checkpoint,
                         int ranks) {
  const auto& ints = checkpoint.engine.data.integers;
  const std::int64_t written = ints.count("ranks") > 0 ? ints.at("ranks") : 1;
  if (written == ranks) return;
  if (ints.count("ranks") == 0)
    throw io::RestartRefused(cannot(program, dir) + "its checkpoint was written by one process (" +
                             checkpoint.engine.engine + " engine); continue it with sph run --restart " + dir);
  const std::string n = std::to_string(written);
  throw io::RestartRefused(cannot(program, dir) + "its checkpoint was written by " + n + " MPI ranks (the run is "
                           "decomposed over " + n + " MPI ranks), this is " +
                           (ranks == 1 ? std::string("one process") : std::to_string(ranks) + " ranks") +
                           "; continue it with mpirun -np " + n + " sph-mpi run --restart " + dir);
}

}  // namespace sph
