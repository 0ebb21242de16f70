// GPU engine speed, end to end: one full time step (sorting when needed, both neighbour
// passes, constitutive update, integration, body reduction and the one device-to-host copy
// of the step's reductions) on a footpad impact at h/dp = 1.7, float32 unless stated.
// Reports particle-steps per second (soil + wall + body particles x steps / wall seconds),
// device bytes per particle, the GPU, commit and precision.
//
//   ./build/benchmarks/bench_gpu_engine --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <string>

#include "sph/particles/generate.hpp"
#include "sph/scene/scene.hpp"
#include "sph/solver/gpu_engine.hpp"

namespace {

/// Footpad (paper case 2: 1.5 kg, 4 m/s) on a bed of the given size at dp.
sph::Scene footpad_scene(double dp, double lx, double ly, double lz) {
  sph::Scene s;
  s.name = "bench-footpad";
  s.numerics.particle_spacing_m = dp;
  s.domain.bed_size_m = {lx, ly, lz};
  sph::BodyParams pad;
  pad.position_xy_m = {0.5 * lx, 0.5 * ly};
  pad.initial_gap_m = 0.0;
  s.bodies.push_back(pad);
  return s;
}

void run_steps(benchmark::State& state, const sph::Scene& scene, sph::solver::GpuPrecision precision) {
  std::string why;
  if (!sph::solver::gpu_usable(&why)) {
    state.SkipWithError(("no usable GPU: " + why).c_str());
    return;
  }
  const sph::ParticleSet particles = sph::generate_particles(scene);
  sph::solver::GpuEngineOptions options;
  options.precision = precision;
  auto engine = sph::solver::make_gpu_engine(scene, particles, options);
  engine->release_bodies();
  for (int s = 0; s < 10; ++s) engine->step();  // into contact, first sorts done
  for (auto _ : state) engine->step();          // step() ends with a device-to-host copy: synchronous
  const double n = static_cast<double>(engine->particle_count());
  state.counters["particles"] = n;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["device_bytes_per_particle"] = sph::solver::gpu_bytes_per_particle(precision);
  state.SetLabel(sph::solver::gpu_description() + " | " + engine->precision() + " h/dp=1.7 commit " + SPH_GIT_COMMIT);
}

void BM_GpuStepFootpadPaperSize(benchmark::State& state) {
  // The paper's bed, 0.6 x 0.6 x 0.35 m, at dp = 2 mm: 15.75 M soil particles.
  run_steps(state, footpad_scene(0.002, 0.6, 0.6, 0.35), sph::solver::GpuPrecision::float32);
}
BENCHMARK(BM_GpuStepFootpadPaperSize)->Unit(benchmark::kMillisecond)->MinTime(5.0)->UseRealTime();

void BM_GpuStepFootpadSmall(benchmark::State& state) {
  const auto precision = state.range(0) == 32 ? sph::solver::GpuPrecision::float32 : sph::solver::GpuPrecision::float64;
  run_steps(state, footpad_scene(0.004, 0.2, 0.2, 0.08), precision);
}
BENCHMARK(BM_GpuStepFootpadSmall)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
