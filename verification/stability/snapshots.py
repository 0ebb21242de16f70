"""Reading a run directory's outputs (docs/OUTPUTS.md): snapshots (h5py), timeseries.csv,
scene.resolved.yaml and FAILED (summary.json: sph_runs.read_summary)."""

import glob
import os
import re

import numpy as np

from verification.common import run_markers as markers
from verification.common import yaml_io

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
            self.position = _in_id_order(f, "position", order)
            self.velocity = _in_id_order(f, "velocity", order)
            self.kind = _in_id_order(f, "kind", order)
            self.density = _in_id_order(f, "density", order, optional=True)
            stress = _in_id_order(f, "stress", order, optional=True)
            self.stress = stress.reshape(-1, 3, 3) if stress is not None else None
            self.body_id = _in_id_order(f, "body_id", order, optional=True)
            self.plastic_strain = _in_id_order(f, "plastic_strain", order, optional=True)
            self.time_s = float(f.attrs["time_s"])
            self.step = int(f.attrs["step"])
        self.path = path

    @property
    def soil(self):
        return np.nonzero(self.kind == SOIL)[0]

    def speed(self):
        return np.linalg.norm(self.velocity, axis=1)


def _in_id_order(f, name, order, optional=False):
    """Dataset `name` of an open snapshot with its rows in particle_id order, so that it lines
    up with the other datasets; None for an optional one that is not in the file (a scene's
    output fields can leave it out), where a missing required one raises KeyError."""
    if optional and name not in f:
        return None
    return f[name][:][order]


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


def _read_run_file(run_dir, name, read, errors="strict"):
    """read(open file) of the file `name` of a run directory; None when the run has not
    written it (each of these files tells something by being there or not)."""
    path = os.path.join(run_dir, name)
    if not os.path.isfile(path):
        return None
    with open(path, encoding="utf-8", errors=errors) as f:
        return read(f)


def read_resolved_scene(run_dir):
    return _read_run_file(run_dir, markers.RESOLVED_SCENE,
                          lambda f: yaml_io.loads(f.read(), f.name))


def read_failed(run_dir):
    """The text of FAILED, or None. Read whatever its bytes: it is written when things go
    wrong."""
    return _read_run_file(run_dir, markers.FAILED, lambda f: f.read().strip(), errors="replace")
