"""Reading one `sph run` output directory (docs/OUTPUTS.md).

A finished run directory holds (docs/OUTPUTS.md, core/include/sph/io/run_directory.hpp):

  scene.resolved.yaml          the scene with every default filled in
  summary.json                 written last, only on success (derived constants, among them
                               `derived.bed_surface_z_m`)
  timeseries.csv               one row every `run.timeseries_every_steps` steps; a `#` comment
                               block names each column with its unit: `# name [unit]: text`
  snapshots/snapshot_NNNNNN.h5 particle fields (datasets position N x 3, velocity N x 3,
                               density, stress N x 9 row-major xx xy xz yx yy yz zx zy zz in Pa,
                               tension positive, plastic_strain, kind 0 soil / 1 wall / 2 body,
                               body_id, particle_id, connectivity; attributes time_s, step)
  snapshots.xdmf               XDMF temporal collection naming the snapshot files

A failed run has a FAILED file, result files renamed `*.incomplete` and no summary.json; a
running or crashed one still has RUNNING. `open_run` refuses all of these with a
RunDirectoryError whose message names the offending file.

Coordinates: the bed occupies [0, Lx] x [0, Ly] x [0, Lz] with Lx, Ly, Lz = domain.bed_size_m;
the undisturbed bed surface is z = Lz (data/scenes/README.md), also written to summary.json as
derived.bed_surface_z_m, which this module prefers. Soil particles start on a cell-centred
lattice of spacing dp (first particle at dp/2), and every particle has mass rho0 dp^3
(SPEC.md section 1), rho0 = material.density_kg_m3.
"""

import csv
import dataclasses
import glob
import json
import os
import re
import xml.etree.ElementTree as ET

import numpy as np

from verification.common import run_markers as markers
from verification.common import yaml_io

try:
    import h5py
except ImportError as err:  # pragma: no cover - Debian python3-h5py
    raise ImportError(f"{err}: use Debian's /usr/bin/python3 (python3-h5py)") from err

SOIL, WALL, BODY = 0, 1, 2
REQUIRED_DATASETS = {  # name -> number of columns (None: 1-D)
    "position": 3, "velocity": 3, "density": None, "stress": 9, "plastic_strain": None,
    "kind": None, "body_id": None, "particle_id": None,
}
SNAPSHOT_RE = re.compile(r"^snapshot_(\d{6,})\.h5$")


class RunDirectoryError(RuntimeError):
    """A run directory (or one of its files) that cannot be analysed; the message names the
    file."""


# --------------------------------------------------------------------------- run directory
def check_run_directory(run_dir):
    """Raises RunDirectoryError unless run_dir is a finished, successful run directory.

    Refused, in this order: a missing directory; FAILED (its first line is quoted); RUNNING
    (still running or crashed); INTERRUPTED (stopped, resumable); any `*.incomplete` file; a
    missing summary.json or scene.resolved.yaml; no snapshot at all (the names:
    verification.common.run_markers)."""
    if not os.path.isdir(run_dir):
        raise RunDirectoryError(f"{run_dir}: no such run directory")
    if markers.present(run_dir, markers.FAILED):
        reason = markers.first_line(run_dir, markers.FAILED)
        raise RunDirectoryError(f"{markers.path(run_dir, markers.FAILED)}: the run failed "
                                f"({reason}); a failed run is not analysed")
    if markers.present(run_dir, markers.RUNNING):
        raise RunDirectoryError(f"{markers.path(run_dir, markers.RUNNING)}: the run is still "
                                "running or crashed (no successful finish); not analysed")
    if markers.present(run_dir, markers.INTERRUPTED) and \
            not markers.present(run_dir, markers.SUMMARY):
        raise RunDirectoryError(f"{markers.path(run_dir, markers.INTERRUPTED)}: the run was "
                                "interrupted (sph run --restart continues it); not analysed")
    pattern = "*" + markers.INCOMPLETE_SUFFIX
    incomplete = sorted(glob.glob(os.path.join(run_dir, pattern)) +
                        glob.glob(os.path.join(run_dir, "snapshots", pattern)))
    if incomplete:
        raise RunDirectoryError(f"{incomplete[0]}: incomplete result file(s) "
                                f"({len(incomplete)}); the run did not finish")
    for name in (markers.SUMMARY, markers.RESOLVED_SCENE):
        path = os.path.join(run_dir, name)
        if not os.path.isfile(path):
            raise RunDirectoryError(f"{path}: missing; the run directory is incomplete")
    if not list_snapshots(run_dir):
        raise RunDirectoryError(f"{os.path.join(run_dir, 'snapshots')}: no snapshot files")


# --------------------------------------------------------------------------- snapshots
@dataclasses.dataclass
class SnapshotInfo:
    """One snapshot file of a run: its path, time (s) and step."""
    path: str
    time_s: float
    step: int


def _xdmf_snapshots(run_dir):
    """Snapshots named by snapshots.xdmf (with the Time and step it gives), or None."""
    path = os.path.join(run_dir, "snapshots.xdmf")
    if not os.path.isfile(path):
        return None
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        raise RunDirectoryError(f"{path}: not valid XML ({err})") from err
    out = []
    for grid in root.iter("Grid"):
        if grid.get("GridType") != "Uniform":
            continue
        time_el = grid.find("Time")
        step = None
        for info in grid.findall("Information"):
            if info.get("Name") == "step":
                step = int(info.get("Value"))
        h5 = None
        for item in grid.iter("DataItem"):
            ref = (item.text or "").strip()
            if ":/" in ref:
                h5 = ref.split(":/", 1)[0]
                break
        if h5 is None:
            continue
        out.append(SnapshotInfo(os.path.normpath(os.path.join(run_dir, h5)),
                                float(time_el.get("Value")) if time_el is not None else np.nan,
                                step if step is not None else -1))
    return out


def list_snapshots(run_dir):
    """The run's snapshots sorted by step: from snapshots.xdmf when it exists (every file it
    names must exist), else from the files snapshots/snapshot_NNNNNN.h5 (their attributes)."""
    listed = _xdmf_snapshots(run_dir)
    if listed is not None:
        for s in listed:
            if not os.path.isfile(s.path):
                raise RunDirectoryError(f"{s.path}: named by snapshots.xdmf but missing")
        return sorted(listed, key=lambda s: (s.step, s.time_s))
    out = []
    for path in glob.glob(os.path.join(run_dir, "snapshots", "snapshot_*.h5")):
        m = SNAPSHOT_RE.match(os.path.basename(path))
        if not m:
            continue
        try:
            with h5py.File(path, "r") as f:
                out.append(SnapshotInfo(path, float(f.attrs.get("time_s", np.nan)),
                                        int(f.attrs.get("step", int(m.group(1))))))
        except OSError as err:
            raise RunDirectoryError(f"{path}: cannot be read as HDF5 ({err})") from err
    return sorted(out, key=lambda s: (s.step, s.time_s))


def last_snapshot(run_dir):
    """The SnapshotInfo with the largest step (the final snapshot of a finished run)."""
    snaps = list_snapshots(run_dir)
    if not snaps:
        raise RunDirectoryError(f"{os.path.join(run_dir, 'snapshots')}: no snapshot files")
    return snaps[-1]


class Snapshot:
    """The particle fields of one snapshot file, read on demand and cached.

    `snap["position"]` returns the whole dataset as a numpy array; `snap.rows(name, mask)`
    returns the rows selected by a boolean mask, reading the file in blocks (for large runs,
    where the N x 9 stress would not be loaded whole). Shapes are checked when the file is
    opened; a missing dataset or a wrong shape raises RunDirectoryError naming the file."""

    BLOCK_ROWS = 1 << 20

    def __init__(self, path):
        self.path = path
        self._cache = {}
        try:
            with h5py.File(path, "r") as f:
                self.time_s = float(f.attrs["time_s"]) if "time_s" in f.attrs else np.nan
                self.step = int(f.attrs["step"]) if "step" in f.attrs else -1
                self.attrs = {k: (v.item() if hasattr(v, "item") else v)
                              for k, v in f.attrs.items()}
                missing = [d for d in REQUIRED_DATASETS if d not in f]
                if missing:
                    raise RunDirectoryError(f"{path}: missing dataset(s) {', '.join(missing)}")
                self.n = int(f["position"].shape[0])
                for name, cols in REQUIRED_DATASETS.items():
                    shape = f[name].shape
                    want = (self.n,) if cols is None else (self.n, cols)
                    if tuple(shape) != want:
                        raise RunDirectoryError(f"{path}: dataset {name} has shape {shape}, "
                                                f"expected {want}")
        except OSError as err:
            raise RunDirectoryError(f"{path}: cannot be read as HDF5 ({err})") from err

    def __getitem__(self, name):
        if name not in self._cache:
            with h5py.File(self.path, "r") as f:
                if name not in f:
                    raise RunDirectoryError(f"{self.path}: no dataset {name}")
                self._cache[name] = f[name][...]
        return self._cache[name]

    def rows(self, name, mask):
        """Rows of dataset `name` where the boolean mask (length N) is true."""
        mask = np.asarray(mask, dtype=bool)
        if name in self._cache:
            return self._cache[name][mask]
        idx_blocks = []
        with h5py.File(self.path, "r") as f:
            dset = f[name]
            for start in range(0, self.n, self.BLOCK_ROWS):
                stop = min(self.n, start + self.BLOCK_ROWS)
                sel = mask[start:stop]
                if sel.any():
                    idx_blocks.append(dset[start:stop][sel])
            if not idx_blocks:
                return np.empty((0,) + dset.shape[1:], dtype=dset.dtype)
        return np.concatenate(idx_blocks)

    def mask(self, kind):
        """Boolean mask of the particles of one kind (SOIL, WALL or BODY)."""
        return self["kind"] == kind


# --------------------------------------------------------------------------- scene
@dataclasses.dataclass
class BodyInfo:
    """One body of the resolved scene (data/scenes/README.md, `bodies`)."""
    index: int
    name: str
    shape: str
    diameter_m: float
    height_m: float
    mass_kg: float
    initial_gap_m: float
    position_xy_m: tuple
    velocity_m_s: tuple
    motion: str


@dataclasses.dataclass
class SceneInfo:
    """What the analysis needs from scene.resolved.yaml and summary.json."""
    name: str
    dp_m: float
    bed_size_m: tuple           # (Lx, Ly, Lz)
    bed_surface_z_m: float      # summary.json derived.bed_surface_z_m, else Lz
    bed_surface_source: str
    density_kg_m3: float
    smoothing_length_ratio: float
    bodies: list
    raw: dict

    @property
    def particle_mass_kg(self):
        """m = rho0 dp^3 (SPEC.md section 1)."""
        return self.density_kg_m3 * self.dp_m ** 3

    def body(self, name=None):
        """The named body, the first one when name is None, or None for a soil-only scene."""
        if not self.bodies:
            if name is not None:
                raise KeyError(f"scene '{self.name}' has no bodies (asked for '{name}')")
            return None
        if name is None:
            return self.bodies[0]
        for b in self.bodies:
            if b.name == name:
                return b
        raise KeyError(f"scene '{self.name}' has no body '{name}' "
                       f"(bodies: {', '.join(b.name for b in self.bodies)})")


def _num(value, where):
    try:
        return float(value)
    except (TypeError, ValueError) as err:
        raise RunDirectoryError(f"{where}: expected a number, got {value!r}") from err


def read_scene(run_dir, summary=None):
    """SceneInfo from run_dir/scene.resolved.yaml (keys as written by
    core/src/scene/scene_writer.cpp) and, for the bed surface z, summary.json."""
    path = os.path.join(run_dir, markers.RESOLVED_SCENE)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as err:
        raise RunDirectoryError(f"{path}: cannot be read ({err})") from err
    try:
        doc = yaml_io.loads(text, path)
    except yaml_io.YamlError as err:
        raise RunDirectoryError(f"{path}: not valid YAML ({err.where()})") from err
    if not isinstance(doc, dict):
        raise RunDirectoryError(f"{path}: not a YAML mapping")
    try:
        numerics, domain = doc["numerics"], doc["domain"]
        dp = _num(numerics["particle_spacing_m"], f"{path}: numerics.particle_spacing_m")
        bed = tuple(_num(v, f"{path}: domain.bed_size_m") for v in domain["bed_size_m"])
        material = doc.get("material") or {}
        rho0 = _num(material.get("density_kg_m3", 1202.0), f"{path}: material.density_kg_m3")
        h_ratio = _num(numerics.get("smoothing_length_ratio", 1.7),
                       f"{path}: numerics.smoothing_length_ratio")
        bodies = []
        for i, b in enumerate(doc.get("bodies") or []):
            where = f"{path}: bodies[{i}]"
            pos = b.get("position_xy_m", [bed[0] / 2, bed[1] / 2])
            bodies.append(BodyInfo(
                index=i, name=str(b["name"]), shape=str(b.get("shape", "cylinder")),
                diameter_m=_num(b.get("diameter_m", 0.083), where + ".diameter_m"),
                height_m=_num(b.get("height_m", 0.15), where + ".height_m"),
                mass_kg=_num(b.get("mass_kg", 1.5), where + ".mass_kg"),
                initial_gap_m=_num(b.get("initial_gap_m", 0.01), where + ".initial_gap_m"),
                position_xy_m=tuple(_num(v, where + ".position_xy_m") for v in pos),
                velocity_m_s=tuple(_num(v, where + ".velocity_m_s")
                                   for v in b.get("velocity_m_s", [0, 0, -4])),
                motion=str(b.get("motion", "vertical"))))
    except (KeyError, TypeError) as err:
        raise RunDirectoryError(f"{path}: missing or malformed key {err}") from err
    if len(bed) != 3 or dp <= 0:
        raise RunDirectoryError(f"{path}: bad domain.bed_size_m or particle_spacing_m")
    surface, source = bed[2], "scene.resolved.yaml domain.bed_size_m[2]"
    derived = (summary or {}).get("derived", {}) if isinstance(summary, dict) else {}
    if "bed_surface_z_m" in derived:
        surface, source = float(derived["bed_surface_z_m"]), "summary.json derived.bed_surface_z_m"
    return SceneInfo(name=str(doc.get("name", "")), dp_m=dp, bed_size_m=bed,
                     bed_surface_z_m=surface, bed_surface_source=source, density_kg_m3=rho0,
                     smoothing_length_ratio=h_ratio, bodies=bodies, raw=doc)


def read_summary(run_dir):
    """summary.json as a dict."""
    path = os.path.join(run_dir, markers.SUMMARY)
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as err:
        raise RunDirectoryError(f"{path}: cannot be read ({err})") from err
    except json.JSONDecodeError as err:
        raise RunDirectoryError(f"{path}: not valid JSON ({err})") from err


# --------------------------------------------------------------------------- time series
@dataclasses.dataclass
class TimeSeries:
    """timeseries.csv: columns (name -> float array), units and descriptions from the `#`
    header lines `# name [unit]: description`."""
    columns: dict
    units: dict
    descriptions: dict

    def __len__(self):
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def body_final(self, name):
        """The last row's state of body `name`: centre of mass (x, y, z), lowest z, vertical
        velocity, penetration depth (SPEC section 3), or None when the columns are absent."""
        key = f"{name}_com_x_m"
        if key not in self.columns or len(self) == 0:
            return None
        row = {k: float(v[-1]) for k, v in self.columns.items() if k.startswith(name + "_")}
        row["time_s"] = float(self.columns["time_s"][-1]) if "time_s" in self.columns else None
        return {
            "time_s": row["time_s"],
            "com_m": [row.get(f"{name}_com_x_m"), row.get(f"{name}_com_y_m"),
                      row.get(f"{name}_com_z_m")],
            "lowest_z_m": row.get(f"{name}_lowest_z_m"),
            "velocity_z_m_s": row.get(f"{name}_velocity_z_m_s"),
            "penetration_depth_m": row.get(f"{name}_penetration_depth_m"),
        }


    def body_at_contact(self, name):
        """Body `name`'s centre-of-mass (x, y) and time at the first row where its penetration
        depth (z_surface - z_lowest) is >= 0, i.e. when it reaches the bed surface; None when
        the columns are absent or it never does."""
        pen = self.columns.get(f"{name}_penetration_depth_m")
        cx = self.columns.get(f"{name}_com_x_m")
        cy = self.columns.get(f"{name}_com_y_m")
        if pen is None or cx is None or cy is None:
            return None
        hit = np.flatnonzero(pen >= 0.0)
        if len(hit) == 0:
            return None
        k = int(hit[0])
        t = float(self.columns["time_s"][k]) if "time_s" in self.columns else None
        return {"xy_m": (float(cx[k]), float(cy[k])), "time_s": t}


_HEADER_RE = re.compile(r"^#\s*(\S+)\s*\[([^\]]*)\]\s*:?\s*(.*)$")


def read_timeseries(run_dir):
    """Parses run_dir/timeseries.csv (docs/OUTPUTS.md); None when the file does not exist."""
    path = os.path.join(run_dir, "timeseries.csv")
    if not os.path.isfile(path):
        return None
    units, descriptions, data_lines = {}, {}, []
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("#"):
                m = _HEADER_RE.match(line.strip())
                if m:
                    units[m.group(1)] = m.group(2)
                    descriptions[m.group(1)] = m.group(3)
            elif line.strip():
                data_lines.append(line)
    if not data_lines:
        raise RunDirectoryError(f"{path}: no column header line")
    reader = csv.reader(data_lines)
    header = next(reader)
    rows = [r for r in reader if r]
    try:
        values = np.array(rows, dtype=float).reshape(len(rows), len(header))
    except ValueError as err:
        raise RunDirectoryError(f"{path}: rows do not match the {len(header)} columns "
                                f"({err})") from err
    return TimeSeries({h: values[:, i] for i, h in enumerate(header)}, units, descriptions)


# --------------------------------------------------------------------------- a whole run
@dataclasses.dataclass
class Run:
    """An opened, checked run directory."""
    run_dir: str
    scene: SceneInfo
    summary: dict
    timeseries: object  # TimeSeries or None
    snapshots: list     # SnapshotInfo, sorted by step

    def snapshot(self, which=-1):
        """Snapshot by list index (default the last), or by file path."""
        if isinstance(which, str):
            return Snapshot(which)
        return Snapshot(self.snapshots[which].path)


def open_run(run_dir):
    """Checks run_dir (check_run_directory) and reads its scene, summary, time series and
    snapshot list."""
    check_run_directory(run_dir)
    summary = read_summary(run_dir)
    scene = read_scene(run_dir, summary)
    return Run(run_dir=run_dir, scene=scene, summary=summary,
               timeseries=read_timeseries(run_dir), snapshots=list_snapshots(run_dir))
