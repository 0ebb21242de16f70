#!/usr/bin/env bash
# Several convergence studies on the GPU machine (the `device` tool) in one call, in the order
# given, within one time budget:
#   bash scripts/gpu-studies.sh SECONDS 'STUDY.yaml [converge.py options]' ['STUDY2.yaml ...' ...]
# e.g.
#   bash scripts/gpu-studies.sh 560 'data/studies/convergence-spacing-paper.yaml --ladder spacing' \
#     data/studies/convergence-hdp.yaml
# Each study goes through scripts/gpu-convergence.sh (build once, run the missing runs with
# --retry, analyse, pack $OUT/convergence-<name>.tar.gz) with CONVERGE_SECONDS set to what is
# left of SECONDS (minus 25 s for its analysis and packing); a study that the budget cuts short
# leaves its running level INTERRUPTED at a checkpoint, and the same command in the next call on
# the same warm machine continues it and skips what is complete. Studies that share an output
# root (convergence-spacing-paper, -hdp, -kernel) share their common runs: each runs once.
# The log of the whole call is $OUT/gpu-studies.log. Environment: SPH_COMMIT, PYTHON as in
# scripts/gpu-convergence.sh; SEED_RUNS=FROM:ROOT (optional) first copies the run directories of
# FROM/runs/ that ROOT/runs/ lacks (committed raw outputs, e.g.
# verification/convergence/results/convergence-paper-case2:runs/convergence-paper-case2), so a
# fresh machine runs only what those lack; copied runs are complete (summary.json) and are
# checked like any other (a stale one is reported, not rerun).
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-$PWD/gpu-out}
mkdir -p "$OUT"
budget=${1:?usage: gpu-studies.sh SECONDS 'STUDY.yaml [options]' ...}
shift
[[ $# -gt 0 ]] || { echo "gpu-studies.sh: no study given" >&2; exit 2; }
deadline=$(( $(date +%s) + budget ))
if [[ -n "${SEED_RUNS:-}" ]]; then
  from=${SEED_RUNS%%:*} root=${SEED_RUNS#*:}
  [[ -d "$from/runs" && "$root" != "$SEED_RUNS" ]] || { echo "gpu-studies.sh: SEED_RUNS=$SEED_RUNS: want FROM:ROOT with FROM/runs/ a directory" >&2; exit 2; }
  mkdir -p "$root/runs"
  cp -rn "$from/runs/." "$root/runs/"
  echo "== gpu-studies: seeded $root/runs from $from/runs ($(ls "$from/runs" | wc -l) entries)" | tee -a "$OUT/gpu-studies.log"
fi
reserve=25   # seconds kept per study for converge.py analyze, pareto and tar
status=0
for spec in "$@"; do
  left=$(( deadline - $(date +%s) - reserve ))
  if (( left < 30 )); then
    echo "== gpu-studies: budget spent; not started: $spec" | tee -a "$OUT/gpu-studies.log"
    status=4
    continue
  fi
  read -r -a words <<< "$spec"
  echo "== gpu-studies: ${words[*]} with ${left} s left" | tee -a "$OUT/gpu-studies.log"
  CONVERGE_SECONDS=$left bash scripts/gpu-convergence.sh "${words[@]}" 2>&1 | tee -a "$OUT/gpu-studies.log"
  rc=${PIPESTATUS[0]}
  (( rc == 0 )) || status=$rc
done
echo "== gpu-studies: done, exit $status" | tee -a "$OUT/gpu-studies.log"
exit $status
