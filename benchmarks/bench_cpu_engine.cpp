// CPU reference engine speed: one full time step (both neighbour passes, constitutive
// update, integration, body reduction, neighbour-list upkeep) on a footpad impact at the
// default h/dp = 1.7, float64, with the default symmetric pair loop and (BM_CpuEngineStepGather)
// the gather loop (CpuEngineOptions::pair_loop). Reports particle-steps per second (soil + wall + body
// particles x steps / wall seconds) and host bytes per particle.
//
//   ./build/benchmarks/bench_cpu_engine --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <omp.h>

#include "sph/io/summary_writer.hpp"
#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/scene/scene.hpp"

namespace {

/// The built-in CPU footpad case (paper case 2 scaled: dp = 5 mm, 0.25 x 0.25 x 0.12 m bed),
/// or a coarser/finer dp for scaling.
sph::Scene footpad_scene(double dp) {
  sph::Scene s;
  s.name = "bench-footpad";
  s.numerics.particle_spacing_m = dp;
  s.domain.bed_size_m = {0.25, 0.25, 0.12};
  sph::BodyParams pad;
  pad.position_xy_m = {0.125, 0.125};
  pad.initial_gap_m = 0.0;
  s.bodies.push_back(pad);
  return s;
}

void engine_step(benchmark::State& state, sph::reference::PairLoop loop) {
  const double dp = static_cast<double>(state.range(0)) * 1e-4;
  const sph::Scene scene = footpad_scene(dp);
  sph::reference::CpuEngineOptions options;
  options.pair_loop = loop;
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene), options);
  engine.release_bodies();
  for (int s = 0; s < 20; ++s) engine.step();  // into contact, neighbour lists warm
  const auto builds0 = engine.neighbour_list_builds();
  for (auto _ : state) engine.step();
  const double n = static_cast<double>(engine.particle_count());
  state.counters["particles"] = n;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bytes_per_particle_est"] = sph::reference::CpuEngine::bytes_per_particle(1.7);
  state.counters["list_builds_per_step"] =
      static_cast<double>(engine.neighbour_list_builds() - builds0) / static_cast<double>(state.iterations());
  state.counters["threads"] = omp_get_max_threads();
  state.SetLabel(std::string("float64 h/dp=1.7 pair loop ") +
                 (loop == sph::reference::PairLoop::symmetric ? "symmetric" : "gather") + " commit " +
                 sph::io::build_commit());
}

/// The default engine (symmetric pair loop); range(0): dp in 0.1 mm.
void BM_CpuEngineStep(benchmark::State& state) { engine_step(state, sph::reference::PairLoop::symmetric); }
/// The gather pair loop (every pair twice), for comparison.
void BM_CpuEngineStepGather(benchmark::State& state) { engine_step(state, sph::reference::PairLoop::gather); }
BENCHMARK(BM_CpuEngineStep)->Arg(50)->Arg(40)->Unit(benchmark::kMillisecond)->MinTime(5.0);
BENCHMARK(BM_CpuEngineStepGather)->Arg(50)->Unit(benchmark::kMillisecond)->MinTime(5.0);

}  // namespace

BENCHMARK_MAIN();
