#!/usr/bin/env bash
# A convergence study's runs on the GPU machine (the `device` tool) in one call:
#   bash scripts/gpu-convergence.sh STUDY.yaml [converge.py options, e.g. --ladder spacing]
# Builds `sph` in build-gpu/ (as scripts/gpu-check.sh; kept while the machine stays warm), runs
# the study's missing runs with the GPU engine (verification/convergence/converge.py run
# --retry: runs stopped by an earlier call's budget continue from their checkpoint), analyses
# and draws what exists (converge.py analyze, pareto), and packs the output root without
# snapshots and checkpoints, plus the results directory, into $OUT/convergence-<name>.tar.gz.
# Back here: tar xzf convergence-<name>.tar.gz  (it holds runs/<...> and benchmarks/results/<...>
# relative to the repository root), then converge.py analyze STUDY.yaml to redraw.
# Environment: CONVERGE_SECONDS (default 480): converge.py is stopped with SIGINT then (the
# running sph checkpoints and is left INTERRUPTED; the next call on the same warm machine
# continues it); SPH_COMMIT as in gpu-check.sh; PYTHON (default python3) with numpy, matplotlib.
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-$PWD/gpu-out}
mkdir -p "$OUT"
export PATH=/usr/local/cuda/bin:$PATH PYTHONUNBUFFERED=1
study=${1:?usage: gpu-convergence.sh STUDY.yaml [converge.py options]}
shift
py=${PYTHON:-python3}
commit=${SPH_COMMIT:-$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)}
t0=$(date +%s)
source scripts/gpu-build.sh
if [[ ! -f build-gpu/CMakeCache.txt ]]; then
  sph_gpu_configure build-gpu "$commit" /tmp/gpu-convergence-configure.log || { cat /tmp/gpu-convergence-configure.log; exit 1; }
fi
sph_gpu_build build-gpu /tmp/gpu-convergence-build.log sph || { tail -30 /tmp/gpu-convergence-build.log; exit 1; }
echo "== $study, commit $commit, sph built at $(( $(date +%s) - t0 )) s"
read -r name root results < <("$py" -c "
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
print(s['name'], s.get('output_root', 'runs/' + s['name']), s.get('results_dir', 'benchmarks/results/' + s['name']))" "$study")
timeout -s INT "${CONVERGE_SECONDS:-480}" "$py" verification/convergence/converge.py run "$study" --engine gpu \
  --sph build-gpu/app/sph --retry "$@"
echo "== runs: rc=$? at $(( $(date +%s) - t0 )) s"
"$py" verification/convergence/converge.py analyze "$study" "$@"; echo "== analysis: rc=$?"
"$py" verification/convergence/converge.py pareto "$study"; echo "== pareto: rc=$?"
tar czf "$OUT/convergence-$name.tar.gz" --exclude='snapshots/*.h5' --exclude='checkpoints' --exclude='snapshots.xdmf' \
  "$root" "$results" 2>/dev/null
echo "== packed $OUT/convergence-$name.tar.gz ($(du -h "$OUT/convergence-$name.tar.gz" | cut -f1)) at $(( $(date +%s) - t0 )) s"
