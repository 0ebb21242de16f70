"""A stand-in for the sph executable in the pipeline tests: `validate` and `run` with the
outputs of docs/OUTPUTS.md (summary.json, scene.resolved.yaml, timeseries.csv), whose values
follow known laws of the scene's settings:

  peak axial force      F = (1000 + 2e4 dp) (1 + 0.1 (h/dp - 1.7)) k_kernel + 100 cfl^2
  max penetration depth d = (0.02 - 50 dp^2) k_kernel
  (k_kernel: hyperbolic 1, cubic_spline 1.02, wendland_c2 0.98; bed-size effect 1 + 0.01/x)

so that the spacing ladder converges at order 1 (force) and 2 (depth) to 1000 N and 0.02 m;
a GPU run in float64 (`--precision float64`) gives F (1 - 1e-4), so that a precision ladder has
a known change. `--precision` as sph takes it: float32 (the GPU default) or float64; float32
with `--engine cpu` exits 2 like sph (the CPU engine is float64 only).
Environment: FAKE_SPH_CALLS (a file; one line per run), FAKE_SPH_FAIL (a scene-name substring
that fails), FAKE_SPH_INVALID (a scene-name substring that `validate` rejects),
FAKE_SPH_INTERRUPT (a scene-name substring that stops with INTERRUPTED and a checkpoint, exit
status 4, as SIGINT does); `run --restart DIR` continues such a run to the end.
"""
import json
import os
import stat
import sys

from verification.common import REPO_ROOT, yaml_io
from verification.common import run_markers as markers

KERNEL = {"hyperbolic": 1.0, "cubic_spline": 1.02, "wendland_c2": 0.98}


def write_executable(directory):
    """An executable `sph` in `directory` that runs this stand-in with this interpreter (what a
    test passes as --sph), as the module verification.convergence.tests.fake_sph with the
    repository root on PYTHONPATH; its path."""
    path = os.path.join(directory, "sph")
    with open(path, "w") as f:
        f.write(f"#!/bin/sh\nPYTHONPATH='{REPO_ROOT}'${{PYTHONPATH:+:$PYTHONPATH}} exec "
                f"'{sys.executable}' -m verification.convergence.tests.fake_sph \"$@\"\n")
    os.chmod(path, os.stat(path).st_mode | stat.S_IEXEC)
    return path


def laws(scene):
    num = scene.get("numerics") or {}
    dp = num["particle_spacing_m"]
    hdp = num.get("smoothing_length_ratio", 1.7)
    k = KERNEL[num.get("kernel", "hyperbolic")]
    cfl = num.get("cfl_number", 0.2)
    bed = scene["domain"]["bed_size_m"]
    b = 1.0 + 0.01 / bed[0]
    force = (1000.0 + 2.0e4 * dp) * (1.0 + 0.1 * (hdp - 1.7)) * k * b + 100.0 * cfl ** 2
    depth = (0.02 - 50.0 * dp * dp) * k / b
    return force, depth


def main(argv):
    cmd = argv[0]
    if cmd == "run" and argv[1] == "--restart":
        out = argv[2]
        if not os.path.exists(markers.path(out, markers.INTERRUPTED)) or \
                not os.listdir(os.path.join(out, "checkpoints")):
            print(f"sph: cannot restart '{out}'", file=sys.stderr)
            return 2
        resolved = yaml_io.load_file(markers.path(out, markers.RESOLVED_SCENE))
        os.remove(markers.path(out, markers.INTERRUPTED))
        if os.environ.get("FAKE_SPH_CALLS"):
            with open(os.environ["FAKE_SPH_CALLS"], "a") as f:
                f.write("restart:" + resolved["name"] + "\n")
        with open(os.path.join(out, "engine.txt")) as f:
            engine = f.read().strip()
        finish(out, resolved, resolved["name"], markers.path(out, markers.RESOLVED_SCENE),
               engine)
        return 0
    scene_path = argv[1]
    scene = yaml_io.load_file(scene_path)
    name = scene["name"]
    if cmd == "validate":
        if os.environ.get("FAKE_SPH_INVALID") and os.environ["FAKE_SPH_INVALID"] in name:
            print(f"{scene_path}: numerics.particle_spacing_m: fake rejection")
            return 1
        print(f"{scene_path}: valid scene '{name}'")
        return 0
    out = argv[argv.index("-o") + 1]
    engine = argv[argv.index("--engine") + 1]
    precision = argv[argv.index("--precision") + 1] if "--precision" in argv else None
    if engine == "cpu" and precision == "float32":
        print("sph: --precision float32: the CPU engine computes in float64 only", file=sys.stderr)
        return 2
    precision = precision or ("float64" if engine == "cpu" else "float32")
    engine = f"{engine} {precision}"
    if os.path.isdir(out) and os.listdir(out):
        print(f"sph: {out}: not empty", file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    if os.environ.get("FAKE_SPH_CALLS"):
        with open(os.environ["FAKE_SPH_CALLS"], "a") as f:
            f.write(name + "\n")
    resolved = dict(scene)
    num = dict(resolved["numerics"])
    num.setdefault("smoothing_length_ratio", 1.7)
    num.setdefault("kernel", "hyperbolic")
    num.setdefault("cfl_number", 0.2)
    resolved["numerics"] = num
    with open(markers.path(out, markers.RESOLVED_SCENE), "w") as f:
        f.write(yaml_io.dumps(resolved))
    if os.environ.get("FAKE_SPH_FAIL") and os.environ["FAKE_SPH_FAIL"] in name:
        with open(markers.path(out, markers.FAILED), "w") as f:
            f.write("fake failure\n")
        open(os.path.join(out, "timeseries.csv.incomplete"), "w").close()
        return 1
    with open(os.path.join(out, "engine.txt"), "w") as f:
        f.write(engine)
    if os.environ.get("FAKE_SPH_INTERRUPT") and os.environ["FAKE_SPH_INTERRUPT"] in name:
        os.makedirs(os.path.join(out, "checkpoints"))
        open(os.path.join(out, "checkpoints", "checkpoint_000000000005.h5"), "w").close()
        with open(markers.path(out, markers.INTERRUPTED), "w") as f:
            f.write("SIGINT at step 5\n")
        return 4
    finish(out, resolved, name, scene_path, engine)
    return 0


def finish(out, resolved, name, scene_path, engine_and_precision):
    engine, precision = engine_and_precision.split()
    num = resolved["numerics"]
    force, depth = laws(resolved)
    if engine != "cpu" and precision == "float64":
        force *= 1.0 - 1e-4
    dp = num["particle_spacing_m"]
    end = resolved["run"]["end_time_s"]
    with open(os.path.join(out, "timeseries.csv"), "w") as f:
        f.write("# time_s [s]: impact time\n")
        f.write("time_s,footpad_penetration_depth_m,footpad_axial_force_n\n")
        for i in range(11):
            t = end * i / 10
            f.write(f"{t},{depth * min(1.0, 2 * i / 10)},{force * (1 - abs(i - 5) / 5)}\n")
    particles = int(round(1e-3 / dp ** 3))
    steps = int(round(1.0 / dp))
    wall = particles * steps / (1e6 if engine == "gpu" else 1e5)
    summary = {
        "bodies": [{"name": "footpad", "peak_axial_force_n": force,
                    "peak_axial_force_time_s": 0.5 * end, "max_penetration_depth_m": depth,
                    "max_penetration_depth_time_s": 0.6 * end,
                    "max_displacement_from_start_m": depth + 0.002,
                    "final_penetration_depth_m": depth}],
        "build": {"git_commit": "fakecommit01", "hostname": "fakehost", "compiler": "fake",
                  "build_type": "Release", "version": "0.0"},
        "engine": {"name": "cpu-reference" if engine == "cpu" else "gpu",
                   "precision": precision,
                   "device": "fake device", "selection": engine},
        "particles": {"total": particles, "soil": particles},
        "performance": {"wall_seconds": wall, "particle_steps_per_second": particles * steps / wall},
        # scene.file relative to the run directory, as sph writes it
        "scene": {"name": name, "file": os.path.relpath(os.path.abspath(scene_path), out),
                  "resolved": "scene.resolved.yaml"},
        "steps": {"total": steps},
        "time": {"end_time_s": end},
        "energy": {"balance_error_relative": 0.01},
        "derived": {"smoothing_length_m": num["smoothing_length_ratio"] * dp},
    }
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
