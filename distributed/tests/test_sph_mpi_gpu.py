#!/usr/bin/env python3
"""sph-mpi --engine gpu end to end, on 2 MPI ranks sharing this host's GPU (ctest label gpu):

- float32 (the default) and `--precision float64`: each exits 0 and its summary.json records
  the GPU engine on every rank (`distributed.engine_per_rank`) and the precision asked;
- each agrees with `sph run --engine gpu` in the same precision on the peak axial force and the
  maximum penetration depth: float64 within kRankCountRoundOff (1e-10; the same sums in another
  order, derived in verification/support/tolerances.hpp), float32 within kGpuHeadline (0.5 %,
  the bound test_gpu_ranks uses for GPU ranks against one GPU over an impact).

Without a usable GPU it is skipped (exit 77) with the reason, and fails instead when
SPH_REQUIRE_GPU=1 (as scripts/gpu-check.sh sets). Standard library only.

Usage: test_sph_mpi_gpu.py MPIEXEC SPH SPH_MPI SOURCE_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

MPIEXEC, SPH, SPH_MPI, SOURCE = sys.argv[1:5]
SCENE = os.path.join(SOURCE, "data", "scenes", "tiny", "footpad-impact.yaml")
# verification/support/tolerances.hpp: kRankCountRoundOff, kGpuHeadline.
BOUND = {"float64": 1e-10, "float32": 5e-3}
TIMEOUT = 600
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)
    return condition


def summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


tmp = tempfile.mkdtemp(prefix="sph-mpi-gpu-test-")
try:
    probe = subprocess.run([SPH, "run", SCENE, "-o", os.path.join(tmp, "probe"), "--engine", "gpu", "-q"],
                           capture_output=True, text=True, timeout=TIMEOUT)
    if probe.returncode == 3:
        why = probe.stderr.strip().splitlines()[-1] if probe.stderr.strip() else "sph run --engine gpu exited 3"
        if os.environ.get("SPH_REQUIRE_GPU") == "1":
            print(f"FAIL: SPH_REQUIRE_GPU=1 but there is no usable GPU: {why}")
            sys.exit(1)
        print(f"skipped: no usable GPU ({why})")
        sys.exit(77)
    check(probe.returncode == 0, "sph run --engine gpu: " + probe.stderr[-500:])
    # float32 as the default of sph and asked of sph-mpi; float64 asked of both.
    for precision in ("float32", "float64"):
        flag = [] if precision == "float32" else ["--precision", "float64"]
        one = os.path.join(tmp, f"one-{precision}")
        ranks = os.path.join(tmp, f"np2-{precision}")
        r = subprocess.run([SPH, "run", SCENE, "-o", one, "--engine", "gpu", "-q", *flag],
                           capture_output=True, text=True, timeout=TIMEOUT)
        if not check(r.returncode == 0, f"sph run --engine gpu {' '.join(flag)}: {r.stderr[-500:]}"):
            continue
        r = subprocess.run([MPIEXEC, "-np", "2", SPH_MPI, "run", SCENE, "-o", ranks, "--engine", "gpu", "-q",
                            "--precision", precision],
                           env=ENV, capture_output=True, text=True, timeout=TIMEOUT)
        if not check(r.returncode == 0, f"sph-mpi on 2 ranks, {precision}: {r.stdout[-300:]} {r.stderr[-500:]}"):
            continue
        s, t = summary(one), summary(ranks)
        check(s["engine"]["precision"] == precision, f"sph run: summary.json precision {s['engine']}")
        check(t["engine"]["name"] == "gpu" and t["engine"]["precision"] == precision,
              f"sph-mpi: summary.json engine {t['engine']}")
        check(t["distributed"]["ranks"] == 2 and t["distributed"]["engine_per_rank"] == "gpu",
              f"sph-mpi: summary.json distributed {t['distributed'].get('ranks')} {t['distributed'].get('engine_per_rank')}")
        for key in ("peak_axial_force_n", "max_penetration_depth_m"):
            a, b = s["bodies"][0][key], t["bodies"][0][key]
            check(abs(a - b) <= BOUND[precision] * abs(a),
                  f"{precision} {key}: one GPU {a!r}, 2 GPU ranks {b!r} (bound {BOUND[precision]} relative)")
            print(f"{precision} {key}: one GPU {a!r}, 2 GPU ranks {b!r}, relative difference "
                  f"{abs(a - b) / abs(a):.2e}")
finally:
    shutil.rmtree(tmp, ignore_errors=True)
print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)
