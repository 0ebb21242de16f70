#pragma once
// The run driver: advances an Engine through settling and impact, writes the time series,
// snapshots, resolved scene and summary into a run directory, and reports progress.
// It owns no physics and no time integration (those are the engine's).
#include <string>

#include <nlohmann/json.hpp>

#include "sph/particles/generate.hpp"
#include "sph/run/engine.hpp"
#include "sph/scene/scene.hpp"

namespace sph {

namespace io {
class RunDirectory;
}

struct RunOptions {
  std::string output_directory;
  bool quiet = false;               ///< no progress line
  std::string engine_choice_note;   ///< e.g. "auto: no usable GPU, using the CPU engine"
};

struct RunResult {
  bool completed = false;           ///< false: failed or interrupted (see message)
  std::string message;
  nlohmann::json summary;           ///< what summary.json holds (on success)
};

/// Runs the scene on the engine. Never throws for simulation failures: they are reported in
/// RunResult, and the run directory is marked failed (no summary.json).
RunResult run_simulation(const Scene& scene, const ParticleCounts& counts, Engine& engine, io::RunDirectory& directory,
                         const RunOptions& options);

/// Requests a clean stop of a running simulation (e.g. from a SIGINT handler).
void request_stop();

}  // namespace sph
