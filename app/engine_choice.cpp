// Engine choice and memory check of `sph run` and `sph validate` (engine_choice.hpp).
#include "engine_choice.hpp"

#include <cstdio>

#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/run/command_line.hpp"
#include "sph/scene/scene_loader.hpp"

namespace sph::app {

int choose_engine(const std::string& program, const std::string& engine, const std::string& precision,
                  EngineChoice& out) {
  if (engine == "cpu" && precision == "float32") {  // refused before probing a GPU
    std::fprintf(stderr, "%s\n", cpu_float32_refusal(program, "--engine cpu is the CPU reference engine").c_str());
    return exit_status::bad_input;
  }
  const bool gpu_ok = engine != "cpu" && solver::gpu_usable(&out.why_no_gpu);
  if (engine == "gpu" && !gpu_ok) {
    std::fprintf(stderr, "%s: --engine gpu: %s; use --engine cpu or auto\n", program.c_str(), out.why_no_gpu.c_str());
    return exit_status::no_gpu;
  }
  out.use_gpu = gpu_ok;
  if (!out.use_gpu && precision == "float32") {  // --engine auto fell back to the CPU engine
    std::fprintf(stderr, "%s\n",
                 cpu_float32_refusal(program, "--engine auto chose the CPU reference engine (" + out.why_no_gpu + ")")
                     .c_str());
    return exit_status::bad_input;
  }
  out.gpu_precision = solver::gpu_precision_from_option(precision);
  if (engine == "auto")
    out.note = out.use_gpu ? "auto: using the GPU (" + solver::gpu_description() + ")"
                           : "auto: " + out.why_no_gpu + "; using the CPU reference engine";
  else
    out.note = engine + ": requested";
  if (!precision.empty()) out.note += "; --precision " + precision;
  out.memory_bytes = out.use_gpu ? solver::gpu_free_memory_bytes() : available_memory_bytes();
  return 0;
}

namespace {

double bytes_per_particle(const Scene& scene, const EngineChoice& choice) {
  return choice.use_gpu ? solver::gpu_bytes_per_particle(choice.gpu_precision)
                        : reference::CpuEngine::bytes_per_particle(scene.numerics.smoothing_length_ratio);
}

/// 90 % of the free memory (the rest for the program, the writers, the CUDA context); no limit
/// when unknown.
double budget(const EngineChoice& choice) { return choice.memory_bytes > 0 ? 0.9 * choice.memory_bytes : 1e18; }

}  // namespace

void fall_back_to_cpu_if_needed(const Scene& scene, const std::string& engine_option,
                                const std::string& precision_option, EngineChoice& choice) {
  if (!choice.use_gpu || engine_option != "auto") return;
  const std::string unsupported = solver::gpu_unsupported(scene);
  if (unsupported.empty()) return;
  if (precision_option == "float32")
    throw SceneError(scene.source_path, {{"numerics.neighbour_search",
                                          "brute_force needs the CPU reference engine, which computes in float64 "
                                          "only; allowed with --precision float32: cell_list (or leave out "
                                          "--precision)"}});
  choice.use_gpu = false;
  choice.note = "auto: the scene needs the CPU reference engine (" + unsupported.substr(0, unsupported.find(';')) +
                ")";
  choice.memory_bytes = available_memory_bytes();
}

void check_engine_memory(const Scene& scene, const EngineChoice& choice) {
  if (choice.use_gpu) {
    const std::string unsupported = solver::gpu_unsupported(scene);
    if (!unsupported.empty()) {
      const std::size_t colon = unsupported.find(": ");
      throw SceneError(scene.source_path.empty() ? "<built-in>" : scene.source_path,
                       {{unsupported.substr(0, colon), unsupported.substr(colon + 2)}});
    }
  }
  check_memory(scene, bytes_per_particle(scene, choice), budget(choice), choice.engine_name());
}

std::string memory_line(const Scene& scene, const EngineChoice& choice) {
  const double per = bytes_per_particle(scene, choice);
  const double need = static_cast<double>(count_particles(scene).total()) * per;
  char text[256];
  std::snprintf(text, sizeof text, "needs about %.3g GiB (%.0f bytes a particle) of the %.3g GiB free",
                need / 1073741824.0, per, choice.memory_bytes / 1073741824.0);
  return text;
}

}  // namespace sph::app
