#pragma once
// What a new run (run_command.cpp) and a restart (restart_command.cpp) share: build the engine,
// run or continue the simulation, report the result; the exit status.
#include "engine_choice.hpp"
#include "sph/io/checkpoint_writer.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/scene/scene.hpp"

namespace sph::app {

/// `directory` is a new run's (created), or a restart's as open_unfinished() left it (the run
/// driver resumes it once the checkpoint and the files agree; `resume` is the checkpoint).
int run_and_report(const Scene& scene, const EngineChoice& choice, int threads, bool quiet,
                   io::RunDirectory& directory, const io::Checkpoint* resume);

}  // namespace sph::app
