"""The most an "active region" could save (issue 16 item 4), measured from a run's snapshots.

An active region updates only the soil that a disturbance has reached: a particle joins it the
first time its speed exceeds `speed_fraction` x the impact speed v0 or its stress has moved from
its initial (geostatic) value by more than `stress_fraction` x the impact stress rho0 c_p v0, and
stays in it. Skipping the others costs nothing in this bound (no bookkeeping, no error), so

    ideal speed-up = (steps x soil particles) / (sum over steps of the active soil particles)

with the snapshots (taken every k steps) standing for the steps around them. Walls and body
particles are counted as always active (they are few). A speed-up near 1 means the disturbance
fills the bed before the impact is over and an active region cannot pay for itself.

    python3 -m verification.tools.active_region_bound RUN_DIR [--speed-fraction 1e-3]
        [--stress-fraction 1e-3] [--json OUT.json]
"""
import argparse
import glob
import json
import os
import sys

import h5py
import numpy as np

from verification.common.yaml_io import load_file


def load_snapshots(run_dir):
    files = sorted(glob.glob(os.path.join(run_dir, "snapshots", "snapshot_*.h5")))
    if len(files) < 3:
        raise SystemExit(f"{run_dir}: need at least 3 snapshots (run.snapshot_every_steps), found {len(files)}")
    out = []
    for f in files:
        with h5py.File(f, "r") as h:
            order = np.argsort(h["particle_id"][()])
            out.append({
                "file": f, "step": int(h.attrs["step"]), "time_s": float(h.attrs["time_s"]),
                "kind": h["kind"][()][order], "velocity": h["velocity"][()][order],
                "stress": h["stress"][()][order],
            })
    return out


def bound(run_dir, speed_fraction, stress_fraction):
    summary = json.load(open(os.path.join(run_dir, "summary.json")))
    scene = load_file(os.path.join(run_dir, "scene.resolved.yaml"))
    rho0 = float(scene["material"]["density_kg_m3"])
    c_p = float(summary["derived"]["sound_speed_m_s"])
    v0 = max(abs(float(v)) for b in scene["bodies"] for v in b["velocity_m_s"])
    speed_threshold = speed_fraction * v0
    stress_threshold = stress_fraction * rho0 * c_p * v0
    snaps = load_snapshots(run_dir)
    soil = snaps[0]["kind"] == 0
    n_soil, n_all = int(soil.sum()), soil.size
    initial_stress = snaps[0]["stress"]
    reached = np.zeros(n_all, dtype=bool)
    rows, weighted_active, weighted_all = [], 0.0, 0.0
    for k, s in enumerate(snaps):
        speed = np.linalg.norm(s["velocity"], axis=1)
        change = np.abs(s["stress"] - initial_stress).max(axis=1)
        reached |= soil & ((speed > speed_threshold) | (change > stress_threshold))
        active = int(reached.sum()) + (n_all - n_soil)
        # Steps this snapshot stands for: half the gap to each neighbour.
        lo = snaps[k - 1]["step"] if k > 0 else s["step"]
        hi = snaps[k + 1]["step"] if k + 1 < len(snaps) else s["step"]
        steps = 0.5 * (hi - lo)
        weighted_active += steps * active
        weighted_all += steps * n_all
        rows.append({"step": s["step"], "time_s": s["time_s"], "soil_reached_fraction": float(reached.sum()) / n_soil})
    return {
        "run": run_dir, "speed_threshold_m_s": speed_threshold, "stress_threshold_pa": stress_threshold,
        "speed_fraction": speed_fraction, "stress_fraction": stress_fraction, "particles": n_all, "soil": n_soil,
        "steps": snaps[-1]["step"] - snaps[0]["step"], "ideal_speed_up": weighted_all / weighted_active,
        "history": rows,
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--speed-fraction", type=float, default=1e-3)
    ap.add_argument("--stress-fraction", type=float, default=1e-3)
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    r = bound(a.run_dir, a.speed_fraction, a.stress_fraction)
    for row in r["history"]:
        print(f"t = {row['time_s'] * 1e3:7.2f} ms  step {row['step']:6d}  soil reached {row['soil_reached_fraction']:.3f}")
    print(f"thresholds: speed {r['speed_threshold_m_s']:.3g} m/s, stress change {r['stress_threshold_pa']:.3g} Pa; "
          f"ideal speed-up over {r['steps']} steps: {r['ideal_speed_up']:.3f}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(r, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
