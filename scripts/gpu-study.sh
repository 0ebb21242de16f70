#!/usr/bin/env bash
# A validation study's runs on the GPU machine (the `device` tool) in one call:
#   bash scripts/gpu-study.sh [STUDY.yaml [CASE ...]]
# (default: data/studies/footpad-table3-coarse.yaml, every case). Builds `sph` in build-gpu/
# (as scripts/gpu-check.sh; kept when the machine is still warm), runs the cases one at a time
# with the GPU engine (validation/study/run_study.py --only CASE --no-theory), analyses them
# (validation/analysis/analyze_run.py, in parallel on the CPU cores) and packs each study's
# run directories without their snapshots and checkpoints into $OUT/study-<name>.tar.gz, the one
# file it leaves there (its logs and summary go into OUTPUT_ROOT/gpu-study/, inside the archive).
# The theory step and the report need sph-theory (GSL), which that machine lacks; back here:
#   tar xzf study-<name>.tar.gz -C runs/
#   /usr/bin/python3 validation/study/run_study.py STUDY.yaml --no-runs --no-analysis
#   /usr/bin/python3 validation/report/make_report.py STUDY.yaml --no-analyze
# Environment: STUDY_SECONDS (default 480): no case is started after this many seconds of the
# script's wall time, and a case still running at STUDY_SECONDS + 60 is stopped with SIGINT
# (it checkpoints and is left INTERRUPTED, to be continued with `sph run --restart DIR`);
# SPH_COMMIT as in gpu-check.sh; STUDY_ENGINE (default gpu) and STUDY_BUILD_DIR (default
# build-gpu, configured here only when it has no CMakeCache.txt) for a trial run elsewhere.
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-$PWD/gpu-out}
mkdir -p "$OUT"
export PATH=/usr/local/cuda/bin:$PATH PYTHONUNBUFFERED=1
study=${1:-data/studies/footpad-table3-coarse.yaml}
shift $(( $# > 0 ? 1 : 0 ))
budget=${STUDY_SECONDS:-480}
py=${PYTHON:-python3}   # one with numpy, h5py, matplotlib, PyYAML (the device image's python3 has them)
t0=$(date +%s)
elapsed() { echo $(( $(date +%s) - t0 )); }
logdir=$(mktemp -d)
log() { echo "== $*" | tee -a "$logdir/summary.txt"; }
commit=${SPH_COMMIT:-$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)}
build=${STUDY_BUILD_DIR:-build-gpu}
source scripts/gpu-build.sh
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  sph_gpu_configure "$build" "$commit" "$logdir/configure.log" || { log "configure FAILED"; exit 1; }
fi
sph_gpu_build "$build" "$logdir/build.log" sph || { log "build FAILED"; tail -30 "$logdir/build.log"; exit 1; }
log "study $study, commit $commit, sph built at $(elapsed) s"
name=$("$py" -c "import yaml,sys; print(yaml.safe_load(open(sys.argv[1]))['name'])" "$study")
root=$("$py" -c "import yaml,sys; print(yaml.safe_load(open(sys.argv[1]))['output_root'])" "$study")
# Logs of earlier calls on a still-warm machine are kept: the summary is appended to.
mkdir -p "$root/gpu-study" && cat "$logdir/summary.txt" >> "$root/gpu-study/summary.txt" &&
  cp "$logdir/build.log" "$root/gpu-study/" && logdir=$root/gpu-study
cases=("$@")
if [[ ${#cases[@]} -eq 0 ]]; then
  # The study's cases as run_study.py names them (a `matrix` expands each case into its variants).
  mapfile -t cases < <("$py" -c "import sys; from validation.study import studyfile; [print(c.name) for c in studyfile.load_study(sys.argv[1]).cases]" "$study")
fi
for c in "${cases[@]}"; do
  if (( $(elapsed) > budget )); then log "$c: not started (budget of $budget s spent)"; continue; fi
  s0=$(date +%s)
  timeout -s INT $(( budget + 60 - $(elapsed) )) "$py" validation/study/run_study.py "$study" --only "$c" \
    --engine "${STUDY_ENGINE:-gpu}" --sph "$build/app/sph" --no-analysis --no-theory > "$logdir/$c.log" 2>&1
  rc=$?
  log "$c: rc=$rc in $(( $(date +%s) - s0 )) s; $(grep -hE 'particles|peak axial|particle-steps' "$root/logs/$c.log" 2>/dev/null | tr -s ' ' | tr '\n' ';')"
done
# analyze_run.py on every complete run, several at a time (each is one process on the CPU).
ls -d "$root"/*/ | grep -vE '/(logs|study|report)/$' | while read -r d; do
  [[ -f "$d/summary.json" && ! -f "$d/RUNNING" ]] && echo "$d"; done |
  xargs -r -P 8 -I{} sh -c '"$0" validation/analysis/analyze_run.py "{}" > "{}/analysis.log" 2>&1 || echo "analysis of {} failed (rc $?)"' "$py" |
  tee -a "$logdir/summary.txt"
log "analysis done at $(elapsed) s"
tar czf "$OUT/study-$name.tar.gz" -C "$(dirname "$root")" --exclude='snapshots/*.h5' --exclude='checkpoints' \
  --exclude='snapshots.xdmf' "$(basename "$root")"
log "packed $OUT/study-$name.tar.gz ($(du -h "$OUT/study-$name.tar.gz" | cut -f1)) at $(elapsed) s"
