#!/usr/bin/python3
"""A stand-in for the sph program, for the pipeline tests: `validate` and `run` with the
files of docs/OUTPUTS.md (summary.json, timeseries.csv, snapshots/*.h5, FAILED), produced
from known laws so that the tests know the answers.

  validate: numerics.integrator must be one of $FAKE_SPH_INTEGRATORS (default
            kick_drift_kick), 0 < numerics.cfl_number <= 1; the messages are the real
            loader's (`<file>: <key>: ...; allowed: ...`), exit 2.
  run:      the soil lattice of the scene (bed / dp, cell-centred; no walls, no body
            particles). A CFL number above $FAKE_SPH_CFL_LIMIT (default 0.7) is "unstable":
            FAILED with the watchdog's wording, exit 5. Otherwise the final snapshot is the
            lattice plus jitter of (C - 0.05) * $FAKE_SPH_JITTER_PER_CFL (default 0.05) dp per
            coordinate (the same pattern at every C; scenes with a body); energy-balance error
            $FAKE_SPH_ENERGY (default 0.01). A body with motion `prescribed` and upward
            velocity is a tension test: every soil stress is +1 kPa (tensile) after t = 0 and
            the final snapshot has 4 clumped pairs (0.3 dp) with artificial stress, 10 without
            ($FAKE_SPH_AS_HELPS=0: 10 with it too). Without bodies the top layer sinks by
            $FAKE_SPH_DRIFT_M (default 1e-6 m) per second and the largest speed is
            $FAKE_SPH_SPEED (default 1e-6 m/s).
Every invocation is appended to $FAKE_SPH_LOG if set.
"""
import json
import math
import os
import sys

import numpy as np
import yaml

CS = 60.81


def env(name, default):
    return type(default)(os.environ.get(name, default))


def fail(msg):
    print(msg, file=sys.stderr)
    return 2


def validate(path, doc):
    problems = []
    allowed = env("FAKE_SPH_INTEGRATORS", "kick_drift_kick").split(",")
    num = doc.get("numerics") or {}
    integ = num.get("integrator", "kick_drift_kick")
    if integ not in allowed:
        problems.append(f"{path}: numerics.integrator: unknown value '{integ}'; allowed: "
                        + " | ".join(allowed))
    c = num.get("cfl_number", 0.2)
    if not (isinstance(c, (int, float)) and 0 < c <= 1):
        problems.append(f"{path}: numerics.cfl_number: value {c:g} is out of range; allowed: "
                        "0 < cfl_number <= 1")
    return problems


def lattice(doc):
    dp = float(doc["numerics"]["particle_spacing_m"])
    bx, by, bz = doc["domain"]["bed_size_m"]
    n = [int(round(v / dp)) for v in (bx, by, bz)]
    g = np.stack(np.meshgrid(*[np.arange(k) for k in n], indexing="ij"), -1).reshape(-1, 3)
    return (g + 0.5) * dp, dp, n[2]


def write_snapshot(run_dir, k, pos, stress, t, step):
    import h5py
    os.makedirs(os.path.join(run_dir, "snapshots"), exist_ok=True)
    n = len(pos)
    with h5py.File(os.path.join(run_dir, "snapshots", f"snapshot_{k:06d}.h5"), "w") as f:
        perm = np.arange(n)[::-1]                  # stored in another order than generated
        f["position"] = pos[perm]
        f["velocity"] = np.zeros((n, 3))
        f["density"] = np.full(n, 1202.0)
        f["stress"] = stress[perm].reshape(n, 9)
        f["kind"] = np.zeros(n, dtype=np.uint8)
        f["body_id"] = np.full(n, -1, dtype=np.int32)
        f["particle_id"] = perm.astype(np.int64)
        f.attrs["time_s"] = t
        f.attrs["step"] = step


def run(scene_path, run_dir, doc):
    num = doc["numerics"]
    c = float(num.get("cfl_number", 0.2))
    pos0, dp, nz = lattice(doc)
    h = float(num.get("smoothing_length_ratio", 1.7)) * dp
    dt = c * h / CS
    end = float(doc["run"]["end_time_s"])
    settle = float(((doc.get("initial_state") or {}).get("settling") or {}).get("duration_s", 0))
    steps = int(math.ceil((end + settle) / dt - 1e-9))
    os.makedirs(run_dir, exist_ok=True)
    with open(os.path.join(run_dir, "scene.resolved.yaml"), "w") as f:
        yaml.safe_dump(doc, f)
    bodies = doc.get("bodies") or []
    if c > env("FAKE_SPH_CFL_LIMIT", 0.7):
        with open(os.path.join(run_dir, "FAILED"), "w") as f:
            f.write("the simulation became unstable at step 12 (run time 0.001 s): soil particle "
                    "7 at (0, 0, 0) m: its velocity is not finite\nfailed 2000-01-01T00:00:00Z\n")
        with open(os.path.join(run_dir, "timeseries.csv.incomplete"), "w") as f:
            f.write("time_s,step\n0,0\n")
        print("sph: run FAILED: the simulation became unstable", file=sys.stderr)
        return 5
    ts_every = int(doc["run"].get("timeseries_every_steps", 10))
    snap_every = int(doc["run"].get("snapshot_every_steps", 0))
    tension = bool(bodies) and bodies[0].get("motion") == "prescribed" and \
        (bodies[0].get("velocity_m_s") or [0, 0, 0])[2] > 0
    eps = float((num.get("artificial_stress") or {}).get("epsilon", 0.3))
    top = pos0[:, 2] > pos0[:, 2].max() - 0.5 * dp
    drift_rate = env("FAKE_SPH_DRIFT_M", 1e-6)
    rng = np.random.default_rng(1)
    noise = rng.normal(0.0, 1.0, pos0.shape)

    def state(step, final):
        t = step * dt - settle
        pos = pos0.copy()
        if not bodies:
            pos[top, 2] -= drift_rate * max(t + settle, 0.0)
        stress = np.zeros((len(pos), 3, 3))
        if tension and t > 0:
            stress[:] = np.eye(3) * 1000.0
        if final and bodies:
            pos += noise * max(c - 0.05, 0.0) * env("FAKE_SPH_JITTER_PER_CFL", 0.05) * dp
            if tension:
                helps = env("FAKE_SPH_AS_HELPS", 1) == 1
                pairs = 4 if (eps > 0 and helps) else 10
                for k in range(pairs):
                    i = 3 * k * nz                 # a column's bottom particle (iz = 0)
                    pos[i] = pos[i + 1] - np.array([0, 0, 0.3 * dp])   # to its +z neighbour
        return t, pos, stress

    snaps = [0] + ([s for s in range(snap_every, steps, snap_every)] if snap_every else []) + [steps]
    for k, s in enumerate(snaps):
        t, pos, stress = state(s, s == steps)
        write_snapshot(run_dir, k, pos, stress, t, s)
    rows = sorted(set(list(range(0, steps, ts_every)) + [steps]))
    name = bodies[0]["name"] if bodies else None
    with open(os.path.join(run_dir, "timeseries.csv"), "w") as f:
        f.write("# fake\n")
        cols = ["time_s", "run_time_s", "step", "dt_s"]
        if name:
            cols += [f"{name}_axial_force_n", f"{name}_penetration_depth_m"]
        cols += ["energy_balance_error_j", "max_speed_m_s"]
        f.write(",".join(cols) + "\n")
        v0 = abs((bodies[0].get("velocity_m_s") or [0, 0, -4])[2]) if bodies else 0.0
        for s in rows:
            t = s * dt - settle
            vals = [t, s * dt, s, dt if s else 0.0]
            if name:
                vals += [100.0 * math.sin(min(t, 0.01) * 300), 0.001 * t]
            vals += [0.0, max(v0, env("FAKE_SPH_SPEED", 1e-6))]
            f.write(",".join(repr(float(v)) for v in vals) + "\n")
    summary = {
        # scene.file relative to the run directory, as sph writes it
        "scene": {"name": doc["name"],
                  "file": os.path.relpath(os.path.abspath(scene_path), run_dir)},
        "engine": {"name": "fake", "precision": "float64", "device": "none", "selection": "fake"},
        "build": {"git_commit": "fake000", "hostname": "fakehost"},
        "particles": {"soil": len(pos0), "wall": 0, "body": 0, "total": len(pos0)},
        "derived": {"sound_speed_m_s": CS, "smoothing_length_m": h},
        "steps": {"total": steps, "impact": steps, "min_dt_s": dt, "max_dt_s": dt},
        "time": {"end_time_s": steps * dt - settle, "settling_s": settle},
        "performance": {"wall_seconds": 0.01, "particle_steps_per_second": 1e6},
        "bodies": [{"name": b["name"], "peak_axial_force_n": 100.0, "peak_axial_force_time_s": 0.005,
                    "max_penetration_depth_m": 0.001, "max_penetration_depth_time_s": 0.006,
                    "final_penetration_depth_m": 0.0009} for b in bodies],
        "energy": {"balance_error_relative": env("FAKE_SPH_ENERGY", 0.01)},
    }
    with open(os.path.join(run_dir, "summary.json"), "w") as f:
        json.dump(summary, f)
    return 0


def main(argv):
    log = os.environ.get("FAKE_SPH_LOG")
    if log:
        with open(log, "a") as f:
            f.write(" ".join(argv) + "\n")
    if len(argv) >= 2 and argv[0] == "validate":
        path = argv[1]
        with open(path) as f:
            doc = yaml.safe_load(f)
        problems = validate(path, doc)
        if problems:
            print("\n".join(problems), file=sys.stderr)
            return 2
        print(f"{path}: valid scene '{doc['name']}'")
        return 0
    if len(argv) >= 4 and argv[0] == "run" and "-o" in argv:
        path = argv[1]
        run_dir = argv[argv.index("-o") + 1]
        with open(path) as f:
            doc = yaml.safe_load(f)
        if validate(path, doc):
            return 2
        return run(path, run_dir, doc)
    return fail("fake_sph: usage: validate FILE | run FILE -o DIR ...")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
