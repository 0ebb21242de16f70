#pragma once
// Which engine a run gets (--engine, --precision) and whether its scene fits that engine's
// memory: one definition for `sph run` and `sph validate`, so that validate says what run will.
#include <string>

#include "sph/scene/scene.hpp"
#include "sph/solver/gpu_engine.hpp"

namespace sph::app {

struct EngineChoice {
  bool use_gpu = false;
  solver::GpuPrecision gpu_precision = solver::GpuPrecision::float32;  ///< the GPU engine's real type
  std::string note;          ///< how it was chosen, e.g. "auto: no GPU here ...; using the CPU reference engine"
  std::string why_no_gpu;    ///< "" when a GPU is usable
  double memory_bytes = 0;   ///< free memory of the chosen engine's device (host or GPU); 0 unknown
  const char* engine_name() const { return use_gpu ? "gpu" : "cpu-reference"; }
  const char* precision_name() const {
    return !use_gpu || gpu_precision == solver::GpuPrecision::float64 ? "float64" : "float32";
  }
};

/// Picks the engine for `--engine` (auto, cpu, gpu) and `--precision` ("" = the engine's
/// default, float32, float64) as `sph run` does. Returns 0, or the exit status of a refusal
/// (--engine gpu without a usable GPU: 3; --precision float32 on the CPU engine: 2) after
/// printing why on stderr, prefixed with `program`.
int choose_engine(const std::string& program, const std::string& engine, const std::string& precision,
                  EngineChoice& out);

/// --engine auto chose the GPU for a scene that asks for what only the CPU engine has
/// (solver::gpu_unsupported): the CPU engine then, and the note says why; with --precision
/// float32, which the CPU engine does not have, a SceneError says so. Other choices stay.
void fall_back_to_cpu_if_needed(const Scene& scene, const std::string& engine_option,
                                const std::string& precision_option, EngineChoice& choice);

/// Whether the scene fits the chosen engine: what the GPU engine cannot run
/// (solver::gpu_unsupported), and check_memory with the engine's bytes per particle (the CPU
/// engine's depend on the scene's h/dp) against 90 % of its free memory. Throws SceneError
/// naming the key.
void check_engine_memory(const Scene& scene, const EngineChoice& choice);

/// What the run will need: "needs about X GiB (B bytes a particle) of the Y GiB free".
std::string memory_line(const Scene& scene, const EngineChoice& choice);

}  // namespace sph::app
