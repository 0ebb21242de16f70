#!/usr/bin/env bash
# GPU ranks sharing one GPU (issue 6), on the GPU machine after scripts/gpu-check.sh built
# build-gpu/: the paper's case 2 (data/scenes/paper/footpad-case2-v4-m1.5.yaml) at dp = DP_M
# (default 0.005 m: about 1.2 M particles) for RANK_SECONDS (default 40) of wall time each with
# `sph run --engine gpu` and `mpirun -np N sph-mpi run --engine gpu` for N in RANKS (default
# "1 2 4"); writes the last progress line of each (particle-steps/s since the start, setup
# included) to $OUT/gpu-ranks.txt. What it measures is the cost of the decomposition on one
# GPU (halo copies through the host, the ranks time-sharing the device), not scaling.
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-$PWD/gpu-out}
mkdir -p "$OUT"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
dp=${DP_M:-0.005}
seconds=${RANK_SECONDS:-40}
scene=/tmp/gpu-ranks-scene.yaml
sed -E "s/^(  particle_spacing_m:).*/\1 $dp/; s/^(  snapshot_every_steps:).*/\1 0/" \
  data/scenes/paper/footpad-case2-v4-m1.5.yaml > "$scene"
report() { echo "$*" | tee -a "$OUT/gpu-ranks.txt"; }
report "== GPU ranks on one GPU: $(nvidia-smi --query-gpu=name --format=csv,noheader | head -1); paper case 2 at dp = $dp m, $seconds s each"
rm -rf /tmp/gpu-ranks-sph && timeout -s INT "$seconds" ./build-gpu/app/sph run "$scene" -o /tmp/gpu-ranks-sph --engine gpu \
  > /tmp/gpu-ranks-sph.log 2>&1
report "sph run (one process): $(grep -E '^sph: [0-9]+ particles' /tmp/gpu-ranks-sph.log | head -1)"
report "  $(grep -E '^t = ' /tmp/gpu-ranks-sph.log | tail -1)"
for np in ${RANKS:-1 2 4}; do
  rm -rf /tmp/gpu-ranks-np$np && timeout -s INT "$seconds" mpirun -np "$np" ./build-gpu/app/sph-mpi run "$scene" \
    -o /tmp/gpu-ranks-np$np --engine gpu > /tmp/gpu-ranks-np$np.log 2>&1
  report "sph-mpi, $np ranks: $(grep -E '^t = ' /tmp/gpu-ranks-np$np.log | tail -1)"
  grep -E "rank|error|FAILED" /tmp/gpu-ranks-np$np.log | head -3 >> "$OUT/gpu-ranks.txt"
done
