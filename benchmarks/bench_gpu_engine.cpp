// GPU engine speed, end to end: one full time step (sorting when needed, both neighbour
// passes, constitutive update, integration, body reduction and the one device-to-host copy
// of the step's reductions) on a footpad impact at h/dp = 1.7, float32 unless stated.
// Reports particle-steps per second (soil + wall + body particles x steps / wall seconds),
// device bytes per particle, the GPU, commit and precision.
//
//   ./build/benchmarks/bench_gpu_engine --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

#include "sph/io/summary_writer.hpp"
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

/// The engine's neighbour-loop strategy: benchmark argument 0 packs it as decimal digits
/// a b o c = pass A warp per particle, pass B warp per particle, octant sort, cells per search
/// radius; 1 is the first version (threads per particle, cell order only, cells of 2h + skin)
/// and 3 the default (threads per particle, cells of (2h + skin) / 3).
sph::solver::GpuEngineOptions strategy_options(std::int64_t code) {
  using sph::solver::NeighbourLoop;
  sph::solver::GpuEngineOptions o;
  o.strain_rate_loop = (code / 1000) % 10 == 1 ? NeighbourLoop::warp_per_particle : NeighbourLoop::thread_per_particle;
  o.force_loop = (code / 100) % 10 == 1 ? NeighbourLoop::warp_per_particle : NeighbourLoop::thread_per_particle;
  o.sort_by_octant = (code / 10) % 10 == 1;
  o.cells_per_search_radius = static_cast<int>(code % 10);
  return o;
}

std::string strategy_label(const sph::solver::GpuEngineOptions& o) {
  using sph::solver::NeighbourLoop;
  auto loop = [](NeighbourLoop l) { return l == NeighbourLoop::warp_per_particle ? "warp" : "thread"; };
  return std::string("passA=") + loop(o.strain_rate_loop) + " passB=" + loop(o.force_loop) +
         (o.sort_by_octant ? " octant" : "") + " cells/radius=" + std::to_string(o.cells_per_search_radius);
}

/// Particles of the paper-size bed, generated once for all the benchmarks that use it.
const sph::ParticleSet& paper_size_particles(const sph::Scene& scene) {
  static const sph::ParticleSet particles = sph::generate_particles(scene);
  return particles;
}

void run_steps(benchmark::State& state, const sph::Scene& scene, const sph::ParticleSet& particles,
               sph::solver::GpuEngineOptions options) {
  std::string why;
  if (!sph::solver::gpu_usable(&why)) {
    state.SkipWithError(("no usable GPU: " + why).c_str());
    return;
  }
  // Device memory actually taken by the engine (cudaMemGetInfo before and after), beside the
  // engine's own per-particle estimate.
  const double free_before = sph::solver::gpu_free_memory_bytes();
  auto engine = sph::solver::make_gpu_engine(scene, particles, options);
  const double taken = free_before - sph::solver::gpu_free_memory_bytes();
  engine->release_bodies();
  for (int s = 0; s < 10; ++s) engine->step();  // into contact, first sorts done
  for (auto _ : state) engine->step();          // step() ends with a device-to-host copy: synchronous
  const double n = static_cast<double>(engine->particle_count());
  state.counters["particles"] = n;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["device_bytes_per_particle"] = taken / n;
  state.counters["estimated_bytes_per_particle"] = sph::solver::gpu_bytes_per_particle(options.precision);
  state.SetLabel(sph::solver::gpu_description() + " | " + engine->precision() + " h/dp=1.7 " + strategy_label(options) +
                 " commit " + sph::io::build_commit());
}

void BM_GpuStepFootpadPaperSize(benchmark::State& state) {
  // The paper's bed, 0.6 x 0.6 x 0.35 m, at dp = 2 mm: 15.75 M soil particles.
  const sph::Scene scene = footpad_scene(0.002, 0.6, 0.6, 0.35);
  run_steps(state, scene, paper_size_particles(scene), strategy_options(state.range(0)));
}
BENCHMARK(BM_GpuStepFootpadPaperSize)
    ->ArgName("strategy")
    ->Arg(1)->Arg(11)->Arg(2)->Arg(12)->Arg(3)->Arg(13)->Arg(101)->Arg(102)->Arg(1101)->Arg(1102)->Arg(1103)->Arg(1112)
    ->Unit(benchmark::kMillisecond)->Iterations(25)->UseRealTime();  // fixed: one engine per strategy

/// Issue 16 item 3: the paper-size step without the artificial stress (epsilon = 0), with the
/// kernels specialised for it (argument 1: no R loaded, no F^n) and with the general ones
/// (argument 0: R = 0 loaded and tested per pair), the default strategy.
void BM_GpuStepPaperSizeWithoutArtificialStress(benchmark::State& state) {
  sph::Scene scene = footpad_scene(0.002, 0.6, 0.6, 0.35);
  scene.numerics.artificial_stress_epsilon = 0.0;
  sph::solver::GpuEngineOptions options;
  options.specialise_terms = state.range(0) == 1;
  run_steps(state, scene, paper_size_particles(scene), options);
}
BENCHMARK(BM_GpuStepPaperSizeWithoutArtificialStress)
    ->ArgName("specialised")->Arg(0)->Arg(1)
    ->Unit(benchmark::kMillisecond)->Iterations(25)->UseRealTime();

/// Issue 16 item 1: the paper-size footpad in a quarter domain (domain.symmetry: quarter), the
/// default strategy: a quarter of the particles plus the mirror ghosts; particle_steps_per_s
/// counts the computed particles (times 4 for the whole domain's equivalent).
void BM_GpuStepPaperSizeQuarterDomain(benchmark::State& state) {
  sph::Scene scene = footpad_scene(0.002, 0.6, 0.6, 0.35);
  scene.domain.symmetry = sph::DomainSymmetry::quarter;
  run_steps(state, scene, sph::generate_particles(scene), sph::solver::GpuEngineOptions{});
}
BENCHMARK(BM_GpuStepPaperSizeQuarterDomain)->Unit(benchmark::kMillisecond)->Iterations(50)->UseRealTime();

void BM_GpuStepFootpadSmall(benchmark::State& state) {
  const auto precision = state.range(0) == 32 ? sph::solver::GpuPrecision::float32 : sph::solver::GpuPrecision::float64;
  const sph::Scene scene = footpad_scene(0.004, 0.2, 0.2, 0.08);
  sph::solver::GpuEngineOptions options;  // the default strategy
  options.precision = precision;
  run_steps(state, scene, sph::generate_particles(scene), options);
}
BENCHMARK(BM_GpuStepFootpadSmall)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

/// Per-phase device times (CUDA events) on the paper-size footpad, with the achieved rates
/// against the H100's measured ceilings (SPEC.md 5: 2.8 TB/s, 49 TFLOP/s fp32 FMA). Bytes
/// and flops per particle are the counting model of solver/PERFORMANCE.md (own state read
/// and written once per kernel; flops of the candidate scan, pair terms and pointwise
/// update), not hardware counters.
void BM_GpuPhasesPaperSize(benchmark::State& state) {
  std::string why;
  if (!sph::solver::gpu_usable(&why)) {
    state.SkipWithError(("no usable GPU: " + why).c_str());
    return;
  }
  const sph::Scene scene = footpad_scene(0.002, 0.6, 0.6, 0.35);
  sph::solver::GpuEngineOptions options = strategy_options(state.range(0));
  options.profile_phases = true;
  auto engine = sph::solver::make_gpu_engine(scene, paper_size_particles(scene), options);
  engine->release_bodies();
  for (int s = 0; s < 10; ++s) engine->step();
  engine->reset_phase_times();
  for (auto _ : state) engine->step();
  const sph::solver::GpuPhaseTimes t = engine->phase_times();
  const double n = static_cast<double>(engine->particle_count());
  const double steps = static_cast<double>(t.steps);
  constexpr double kBytesIntegration = 240, kBytesPassA = 130, kBytesPassB = 110, kBytesSort = 310;
  constexpr double kFlopsPassA = 17.8e3, kFlopsPassB = 30e3;
  constexpr double kBandwidth = 2.8e12, kFlopRate = 49e12;
  auto per_step = [&](double ms) { return ms / steps; };
  state.counters["sort_ms_per_step"] = per_step(t.sort_ms);
  state.counters["sorts_per_step"] = static_cast<double>(t.sorts) / steps;
  state.counters["integration_ms"] = per_step(t.integration_ms);
  state.counters["passA_strain_stress_ms"] = per_step(t.strain_rate_and_stress_ms);
  state.counters["passB_force_body_ms"] = per_step(t.force_and_body_ms);
  const double sort_per_sort = t.sorts > 0 ? t.sort_ms / static_cast<double>(t.sorts) : 0;
  state.counters["sort_bw_frac"] = sort_per_sort > 0 ? n * kBytesSort / (sort_per_sort * 1e-3) / kBandwidth : 0;
  state.counters["integration_bw_frac"] = n * kBytesIntegration / (per_step(t.integration_ms) * 1e-3) / kBandwidth;
  state.counters["passA_flop_frac"] = n * kFlopsPassA / (per_step(t.strain_rate_and_stress_ms) * 1e-3) / kFlopRate;
  state.counters["passB_flop_frac"] = n * kFlopsPassB / (per_step(t.force_and_body_ms) * 1e-3) / kFlopRate;
  state.counters["passA_bw_frac"] = n * kBytesPassA / (per_step(t.strain_rate_and_stress_ms) * 1e-3) / kBandwidth;
  state.counters["passB_bw_frac"] = n * kBytesPassB / (per_step(t.force_and_body_ms) * 1e-3) / kBandwidth;
  state.SetLabel(sph::solver::gpu_description() + " | " + engine->precision() + " " + strategy_label(options) +
                 " commit " + sph::io::build_commit());
}
BENCHMARK(BM_GpuPhasesPaperSize)->ArgName("strategy")->Arg(1)->Arg(2)->Arg(3)->Arg(1102)->Unit(benchmark::kMillisecond)->Iterations(30)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
