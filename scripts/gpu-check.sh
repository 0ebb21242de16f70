#!/usr/bin/env bash
# One call on the GPU machine (the `device` tool): build, GPU tests, the program's tests with a
# GPU part, sanitizers, benchmarks.
#   bash scripts/gpu-check.sh [quick|full]
# Writes logs and results under $OUT (default ./gpu-out). Prints a short table last.
# Environment: SPH_COMMIT (the commit, for copies without .git), BENCH_FILTER (benchmark regex),
# SANITIZERS=0 / SANITIZER_TOOLS="memcheck racecheck", RANKS=0 (no GPU-rank runs), HEADLINE_SECONDS=N (the paper's headline
# case through `sph run` for N seconds of wall time; HEADLINE_SCENE another scene file).
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-$PWD/gpu-out}
mkdir -p "$OUT"
mode=${1:-full}   # quick: skip the CPU-only unit tests; focus: below
export PATH=/usr/local/cuda/bin:$PATH
log() { echo "== $*" | tee -a "$OUT/summary.txt"; }
nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.sm,clocks.mem --format=csv > "$OUT/gpu.txt" 2>&1
# The device copy has no .git: the caller passes the commit in SPH_COMMIT.
commit=${SPH_COMMIT:-$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)}
echo "$commit" > "$OUT/commit.txt"
log "GPU: $(tail -1 "$OUT/gpu.txt"); commit $(cat "$OUT/commit.txt")"
t0=$(date +%s)
source scripts/gpu-build.sh
sph_gpu_configure build-gpu "$commit" "$OUT/configure.log" || { log "configure FAILED"; tail -30 "$OUT/configure.log"; exit 1; }
# focus: only the program, the GPU tests and the engine benchmark are built, and only the GPU
# tests matching FOCUS_TESTS (a ctest regex, default every GPU test) run; no sanitizers, no ranks.
if [[ "$mode" == focus ]]; then
  focus_targets=(sph test_gpu_vs_cpu test_gpu_symmetry bench_gpu_engine)
  SANITIZERS=0 RANKS=0
else
  focus_targets=()
fi
sph_gpu_build build-gpu "$OUT/build.log" "${focus_targets[@]}" || { log "build FAILED"; grep -E "error" "$OUT/build.log" | head -30; exit 1; }
log "build: $(( $(date +%s) - t0 )) s"
awk "/Compiling entry function/ {f=\$4} /spill stores/ {sp=\$0} /Used [0-9]+ registers/ {print f, \$0, sp}" "$OUT/build.log" \
  | grep -E "velocity_gradient|momentum" | sed -E "s/ptxas info *: //; s/'_ZN3sph6solver[0-9]*//; s/ParticleView.*sm_90'//" > "$OUT/ptxas.txt"
if [[ "$mode" == focus ]]; then
  (cd build-gpu && SPH_REQUIRE_GPU=1 ctest -L "^gpu$" -R "${FOCUS_TESTS:-.}" -V > "$OUT/ctest-gpu.log" 2>&1)
else
  (cd build-gpu && SPH_REQUIRE_GPU=1 ctest -L "^gpu$" -V > "$OUT/ctest-gpu.log" 2>&1)
fi
log "gpu tests: $(grep -E 'tests passed|tests failed' "$OUT/ctest-gpu.log")"
grep -E "^(half|quarter)|relative L2|peak axial force|bit-identical" "$OUT/ctest-gpu.log" | tee -a "$OUT/summary.txt"
if [[ "$mode" == full ]]; then
  (cd build-gpu && ctest -L '^unit$' -j 8 > "$OUT/ctest-unit.log" 2>&1); log "unit tests: $(grep -E 'tests passed' "$OUT/ctest-unit.log")"
fi
# The program's tests with a GPU part (`--engine gpu`, `--precision`): labelled verification,
# so not in the two runs above; SPH_REQUIRE_GPU=1 turns a GPU part that skips into a failure.
if [[ "$mode" != focus ]]; then
  (cd build-gpu && SPH_REQUIRE_GPU=1 ctest -R '^cli_(end_to_end|precision)$' -j 2 --output-on-failure > "$OUT/ctest-cli.log" 2>&1)
  log "cli tests with their GPU parts: $(grep -E 'tests passed|tests failed' "$OUT/ctest-cli.log")"
fi
rm -rf /tmp/sph-tiny && ./build-gpu/app/sph run data/scenes/tiny/footpad-impact.yaml -o /tmp/sph-tiny --engine gpu -q > "$OUT/run-tiny-gpu.log" 2>&1; log "tiny run (gpu): rc=$? $(grep -E 'peak axial' "$OUT/run-tiny-gpu.log")"
rm -rf /tmp/sph-tiny-cpu && ./build-gpu/app/sph run data/scenes/tiny/footpad-impact.yaml -o /tmp/sph-tiny-cpu --engine cpu -q > "$OUT/run-tiny-cpu.log" 2>&1; log "tiny run (cpu): $(grep -E 'peak axial' "$OUT/run-tiny-cpu.log")"
# GPU ranks (issue 6): sph-mpi --engine gpu, 2 and 3 MPI ranks sharing this GPU, on the tiny
# footpad (compare the peak axial force and maximum penetration with the one-GPU run above).
if [[ "${RANKS:-1}" == 1 && -x build-gpu/app/sph-mpi ]] && command -v mpirun > /dev/null; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  for np in 2 3; do
    rm -rf /tmp/sph-tiny-np$np && mpirun -np $np ./build-gpu/app/sph-mpi run data/scenes/tiny/footpad-impact.yaml \
      -o /tmp/sph-tiny-np$np --engine gpu -q > "$OUT/run-tiny-gpu-np$np.log" 2>&1
    log "tiny run (gpu, $np MPI ranks sharing the GPU): rc=$? $(grep -E 'peak axial|finished' "$OUT/run-tiny-gpu-np$np.log" | tr '\n' ' ')"
  done
  # The full lander (four pads on one rigid body), one GPU and 2 GPU ranks.
  rm -rf /tmp/sph-lander && ./build-gpu/app/sph run data/scenes/tiny/lander-four-pads.yaml -o /tmp/sph-lander --engine gpu -q \
    > "$OUT/run-lander-gpu.log" 2>&1; log "tiny lander (gpu): rc=$? $(grep -E 'peak axial' "$OUT/run-lander-gpu.log")"
  rm -rf /tmp/sph-lander-np2 && mpirun -np 2 ./build-gpu/app/sph-mpi run data/scenes/tiny/lander-four-pads.yaml \
    -o /tmp/sph-lander-np2 --engine gpu -q > "$OUT/run-lander-gpu-np2.log" 2>&1
  log "tiny lander (gpu, 2 MPI ranks sharing the GPU): rc=$? $(grep -E 'peak axial' "$OUT/run-lander-gpu-np2.log")"
fi
if [[ "${SANITIZERS:-1}" == 1 ]] && command -v compute-sanitizer > /dev/null; then
  for tool in ${SANITIZER_TOOLS:-memcheck racecheck}; do
    rm -rf /tmp/sph-san && compute-sanitizer --tool $tool --error-exitcode 9 ./build-gpu/app/sph run data/scenes/tiny/footpad-impact.yaml \
      -o /tmp/sph-san --engine gpu -q > "$OUT/sanitizer-$tool.log" 2>&1
    log "compute-sanitizer $tool: rc=$? $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY' "$OUT/sanitizer-$tool.log" | head -1)"
  done
fi
# BENCH_FILTER (a Google Benchmark regex) picks benchmarks; default: all.
./build-gpu/benchmarks/bench_gpu_engine --benchmark_filter="${BENCH_FILTER:-.}" --benchmark_counters_tabular=true --benchmark_out="$OUT/bench_gpu_engine.json" \
  --benchmark_out_format=json > "$OUT/bench_gpu_engine.txt" 2>&1
./build-gpu/benchmarks/bench_gpu_kernels --benchmark_filter="${BENCH_FILTER:-.}" --benchmark_counters_tabular=true \
  --benchmark_out="$OUT/bench_gpu_kernels.json" --benchmark_out_format=json > "$OUT/bench_gpu_kernels.txt" 2>&1
log "benchmarks:"; grep -hE "BM_" "$OUT/bench_gpu_engine.txt" "$OUT/bench_gpu_kernels.txt" | tee -a "$OUT/summary.txt"
# The paper's headline case (footpad 1.5 kg at 4 m/s, 0.6 x 0.6 x 0.35 m, dp = 2 mm) for
# HEADLINE_SECONDS of wall time; the progress lines give the projected time for its 0.15 s.
if [[ "${HEADLINE_SECONDS:-0}" -gt 0 ]]; then
  rm -rf /tmp/sph-headline
  timeout -s INT "${HEADLINE_SECONDS}" ./build-gpu/app/sph run "${HEADLINE_SCENE:-data/scenes/paper/footpad-case2-v4-m1.5.yaml}" \
    -o /tmp/sph-headline --engine gpu > "$OUT/headline.log" 2>&1
  log "headline case: $(grep -E '^sph: [0-9]+ particles' "$OUT/headline.log")"
  log "headline progress: $(grep -E '^t = ' "$OUT/headline.log" | tail -1)"
fi
log "total: $(( $(date +%s) - t0 )) s"
# At most 8 files come back from the device machine: keep summary.txt, the benchmark JSONs,
# the GPU test log, the headline log and ptxas.txt; bundle the rest in logs.tar.gz.
keep="summary.txt bench_gpu_engine.json bench_gpu_kernels.json ctest-gpu.log headline.log ptxas.txt"
(cd "$OUT" && bundle=() && for f in *; do [[ " $keep " == *" $f "* || "$f" == logs.tar.gz ]] || bundle+=("$f"); done &&
  if [[ ${#bundle[@]} -gt 0 ]]; then tar czf logs.tar.gz "${bundle[@]}" && rm -f "${bundle[@]}"; fi)
