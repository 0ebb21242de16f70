"""Reading a run directory's outputs (docs/OUTPUTS.md): snapshots (h5py), timeseries.csv,
scene.resolved.yaml and FAILED (summary.json: sph_runs.read_summary)."""

import glob
import os
import re

import numpy as np

SOIL, WALL, BODY = 0, 1, 2
SNAPSHOT_RE = re.compile(r"^snapshot_(\d{6,})\.h5$")


class Snapshot:
    """One snapshot, its particles sorted by particle_id (generation index), so that two
    snapshots of a run line up row by row."""

    def __init__(self, path):
        import h5py
        with h5py.File(path, "r") as f:
            pid = f["particle_id"][:]
            order = np.argsort(pid, kind="stable")
            self.particle_id = pid[order]
            self.position = f["position"][:][order]
            self.velocity = f["velocity"][:][order]
            self.kind = f["kind"][:][order]
            self.density = f["density"][:][order] if "density" in f else None
            self.stress = f["stress"][:][order].reshape(-1, 3, 3) if "stress" in f else None
            self.body_id = f["body_id"][:][order] if "body_id" in f else None
            self.plastic_strain = (f["plastic_strain"][:][order] if "plastic_strain" in f
                                   else None)
            self.time_s = float(f.attrs["time_s"])
            self.step = int(f.attrs["step"])
        self.path = path

    @property
    def soil(self):
        return np.nonzero(self.kind == SOIL)[0]

    def speed(self):
        return np.linalg.norm(self.velocity, axis=1)


def snapshot_files(run_dir):
    """The snapshot files of a run, in step order (only complete ones: *.h5, not *.incomplete)."""
    d = os.path.join(run_dir, "snapshots")
    files = [f for f in glob.glob(os.path.join(d, "snapshot_*.h5"))
             if SNAPSHOT_RE.match(os.path.basename(f))]
    return sorted(files, key=lambda f: int(SNAPSHOT_RE.match(os.path.basename(f)).group(1)))


def read_timeseries(run_dir):
    """timeseries.csv (or .csv.incomplete) as {column: numpy array}; {} if there is none."""
    for name in ("timeseries.csv", "timeseries.csv.incomplete"):
        path = os.path.join(run_dir, name)
        if os.path.isfile(path):
            break
    else:
        return {}
    with open(path, encoding="utf-8") as f:
        lines = [ln for ln in f if not ln.startswith("#") and ln.strip()]
    if not lines:
        return {}
    header = lines[0].strip().split(",")
    rows = [ln.strip().split(",") for ln in lines[1:]]
    rows = [r for r in rows if len(r) == len(header)]
    data = np.array(rows, dtype=float) if rows else np.zeros((0, len(header)))
    return {h: data[:, k] for k, h in enumerate(header)}


def read_resolved_scene(run_dir):
    import yaml
    path = os.path.join(run_dir, "scene.resolved.yaml")
    if not os.path.isfile(path):
        return None
    with open(path, encoding="utf-8") as f:
        return yaml.safe_load(f)


def read_failed(run_dir):
    """The text of FAILED, or None."""
    path = os.path.join(run_dir, "FAILED")
    if not os.path.isfile(path):
        return None
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read().strip()
