"""ParaView's reading of a run's snapshots.xdmf against the HDF5 files it indexes (h5py).

expected(run_dir) reads the snapshot files themselves (snapshots/snapshot_NNNNNN.h5, or a
decomposed run's snapshot_NNNNNN_rankRRRR.h5; their attributes time_s, step and
particle_count; docs/OUTPUTS.md) and summary.json, never the XDMF index: a damaged index cannot
change what is expected of it. For the first and the last snapshot (by step) it gives the
particle count, the time, and every dataset's shape, dtype, min, max and sum; `position` is
what the readers turn into points and `connectivity` into the Polyvertex cells, every other
dataset must come back as a point array of the same name.

compare(read, want) takes read_xdmf.py's JSON and that expectation and returns the problems
(empty: ParaView reads what was written), one line each, naming the reader, the time and the
array. Checked for every reader, at the first and the last time:
  - the reader's time values: as many as snapshot files, the first and last equal to the
    files' time_s (relative TIME_TOLERANCE);
  - points = cells = the particle count of the files (their `particle_count` attribute and
    dataset lengths) = summary.json particles.total; every cell a polyvertex (VTK type 2);
    a decomposed run: one leaf block per rank file, each with that file's count;
  - the point coordinates: dtype, per-axis min and max, sum against `position`;
  - the point arrays: the same names as the datasets (less position and connectivity); for
    each, tuples x components = the dataset's shape, the same dtype, min and max equal, sum
    equal to SUM_TOLERANCE (relative to the sum of |values|: the order of summation differs).
"""

import glob
import json
import os
import re

import numpy as np

import h5py

from . import xdmf_readers

READ_MODULE = "validation.paraview.read_xdmf"

GEOMETRY, TOPOLOGY = "position", "connectivity"
POLY_VERTEX = 2             # VTK_POLY_VERTEX
TIME_TOLERANCE = 1e-12      # relative
SUM_TOLERANCE = 1e-9        # relative to sum |x|
_SNAPSHOT = re.compile(r"^(snapshot_\d{6,})(?:_rank(\d+))?\.h5$")


def _reason(output, lines=3):
    """The first few lines of pvpython's output that say something (not a stack trace)."""
    keep = []
    for line in output.splitlines():
        text = re.sub(r"\x1b\[[0-9;]*m", "", line).strip()
        if not any(c.isalnum() for c in text) or text[0].isdigit() or "0x" in text or text.startswith(("Stack trace",
                                                                                "Loguru")):
            continue
        keep.append(text)
    return " | ".join(keep[:lines]) or "no output"


class CheckError(RuntimeError):
    """The run directory cannot be checked (no snapshots, no summary.json); str() says why."""


def _summary(values):
    values = np.asarray(values)
    wide = values.astype(np.float64)
    return {"dtype": values.dtype.str, "shape": list(values.shape),
            "min": float(wide.min()) if values.size else None,
            "max": float(wide.max()) if values.size else None,
            "sum": float(wide.sum()) if values.size else None,
            "abs_sum": float(np.abs(wide).sum()) if values.size else 0.0}


def _snapshot_files(run_dir):
    """{snapshot name: [(rank or None, path)]} of run_dir/snapshots/."""
    found = {}
    for path in glob.glob(os.path.join(run_dir, "snapshots", "snapshot_*.h5")):
        m = _SNAPSHOT.match(os.path.basename(path))
        if m:
            rank = int(m.group(2)) if m.group(2) is not None else None
            found.setdefault(m.group(1), []).append((rank, path))
    return {k: sorted(v, key=lambda rp: -1 if rp[0] is None else rp[0])
            for k, v in found.items()}


def _read_snapshot(name, pieces):
    """The expectation of one snapshot (its pieces concatenated in rank order)."""
    data, steps, times, counts = {}, set(), set(), []
    for _, path in pieces:
        try:
            with h5py.File(path, "r") as f:
                steps.add(int(f.attrs["step"]))
                times.add(float(f.attrs["time_s"]))
                count = int(f.attrs["particle_count"]) if "particle_count" in f.attrs else None
                for key in f:
                    data.setdefault(key, []).append(f[key][...])
        except (OSError, KeyError) as err:
            raise CheckError(f"{path}: cannot be read ({err})") from err
        lengths = {key: len(arrays[-1]) for key, arrays in data.items()}
        if count is not None and any(n != count for n in lengths.values()):
            raise CheckError(f"{path}: datasets of {sorted(set(lengths.values()))} rows, "
                             f"attribute particle_count {count}")
        counts.append(lengths.get(GEOMETRY, count or 0))
    if len(steps) != 1 or len(times) != 1:
        raise CheckError(f"{name}: its pieces disagree on the step or the time")
    arrays = {key: _summary(np.concatenate(parts)) for key, parts in data.items()}
    if GEOMETRY in data:
        xyz = np.concatenate(data[GEOMETRY]).reshape(-1, 3)
        arrays[GEOMETRY]["axis_min"] = [float(v) for v in xyz.min(axis=0)] if len(xyz) else None
        arrays[GEOMETRY]["axis_max"] = [float(v) for v in xyz.max(axis=0)] if len(xyz) else None
    return {"name": name, "step": steps.pop(), "time_s": times.pop(),
            "particles": int(sum(counts)), "pieces": counts,
            "files": [p for _, p in pieces], "arrays": arrays}


def expected(run_dir):
    """What ParaView should read from run_dir (see the module docstring); CheckError when the
    run has no snapshot file or no summary.json."""
    files = _snapshot_files(run_dir)
    if not files:
        raise CheckError(f"{os.path.join(run_dir, 'snapshots')}: no snapshot files")
    summary_path = os.path.join(run_dir, "summary.json")
    try:
        with open(summary_path, encoding="utf-8") as f:
            total = int(json.load(f)["particles"]["total"])
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise CheckError(f"{summary_path}: no particles.total ({err})") from err
    order = []
    for name, pieces in files.items():
        with h5py.File(pieces[0][1], "r") as f:
            order.append((int(f.attrs.get("step", -1)), name))
    order.sort()
    first, last = order[0][1], order[-1][1]
    return {"run_dir": os.path.abspath(run_dir), "summary_particles": total,
            "snapshot_count": len(order),
            "first": _read_snapshot(first, files[first]),
            "last": _read_snapshot(last, files[last])}


def _close(a, b, tolerance, scale=None):
    if a is None or b is None:
        return a is b
    return abs(a - b) <= tolerance * max(abs(scale) if scale is not None else 0.0,
                                         abs(a), abs(b), 1e-300)


def _compare_values(where, got, want, problems):
    if got.get("dtype") != want["dtype"]:
        problems.append(f"{where}: dtype {got.get('dtype')}, the file has {want['dtype']}")
    for key in ("min", "max"):
        if got.get(key) != want[key]:
            problems.append(f"{where}: {key} {got.get(key)!r}, the file has {want[key]!r}")
    if not _close(got.get("sum"), want["sum"], SUM_TOLERANCE, want["abs_sum"]):
        problems.append(f"{where}: sum {got.get('sum')!r}, the file has {want['sum']!r}")


def _compare_time(reader, got, want, problems):
    where = f"{reader} at t = {got.get('time')} s ({want['name']})"
    n = want["particles"]
    if got.get("points") != n:
        problems.append(f"{where}: {got.get('points')} points, the files hold {n} particles")
    if got.get("cells") != n:
        problems.append(f"{where}: {got.get('cells')} cells, expected {n} polyvertices")
    if got.get("cell_types") not in ([POLY_VERTEX], [] if n == 0 else [POLY_VERTEX]):
        problems.append(f"{where}: cell types {got.get('cell_types')}, expected "
                        f"[{POLY_VERTEX}] (polyvertex)")
    if len(want["pieces"]) > 1 and got.get("leaf_points") != want["pieces"]:
        problems.append(f"{where}: blocks of {got.get('leaf_points')} points, the rank files "
                        f"hold {want['pieces']}")
    geometry = want["arrays"].get(GEOMETRY)
    coordinates = got.get("coordinates")
    if geometry is not None:
        if coordinates is None:
            problems.append(f"{where}: no point coordinates")
        else:
            if coordinates.get("shape") != geometry["shape"]:
                problems.append(f"{where}: points of shape {coordinates.get('shape')}, "
                                f"{GEOMETRY} has {geometry['shape']}")
            _compare_values(f"{where}: points", coordinates, geometry, problems)
            for key in ("axis_min", "axis_max"):
                if coordinates.get(key) != geometry.get(key):
                    problems.append(f"{where}: points' {key} {coordinates.get(key)}, "
                                    f"{GEOMETRY} has {geometry.get(key)}")
    arrays = got.get("arrays") or {}
    names = sorted(set(want["arrays"]) - {GEOMETRY, TOPOLOGY})
    missing = [a for a in names if a not in arrays]
    extra = sorted(set(arrays) - set(names))
    if missing:
        problems.append(f"{where}: arrays {missing} of the files not read")
    if extra:
        problems.append(f"{where}: arrays {extra} that the files do not hold")
    for name in names:
        if name not in arrays:
            continue
        a, w = arrays[name], want["arrays"][name]
        shape = [a["tuples"]] + ([a["components"]] if len(w["shape"]) > 1 else
                                 ([] if a["components"] == 1 else [a["components"]]))
        if shape != w["shape"]:
            problems.append(f"{where}: array {name} of shape {shape} (tuples x components), "
                            f"the dataset's is {w['shape']}")
            continue
        _compare_values(f"{where}: array {name}", a, w, problems)


def compare(read, want):
    """The problems of read_xdmf.py's JSON `read` against `want` = expected(run_dir)."""
    problems = []
    first, last = want["first"], want["last"]
    for snap in (first, last):
        if snap["particles"] != want["summary_particles"]:
            problems.append(f"{snap['name']}: {snap['particles']} particles in the files, "
                            f"summary.json particles.total {want['summary_particles']}")
    readers = read.get("readers") or {}
    if not readers:
        problems.append("no XDMF reader was run")
    for reader, entry in readers.items():
        if entry.get("error"):
            problems.append(f"{reader}: failed: {entry['error']}")
            continue
        times = entry.get("times") or []
        if len(times) != want["snapshot_count"]:
            problems.append(f"{reader}: {len(times)} time values, the run has "
                            f"{want['snapshot_count']} snapshot files")
        at = entry.get("at") or []
        if not times or not at:
            problems.append(f"{reader}: read no time")
            continue
        for label, t, snap in (("first", times[0], first), ("last", times[-1], last)):
            if not _close(t, snap["time_s"], TIME_TOLERANCE):
                problems.append(f"{reader}: {label} time {t} s, {snap['name']} has time_s "
                                f"{snap['time_s']} s")
            got = next((x for x in at if x.get("time") == t), None)
            if got is None:
                problems.append(f"{reader}: nothing read at its {label} time {t} s")
                continue
            _compare_time(reader, got, snap, problems)
    return problems


def checked_items(read, want):
    """A few lines saying what was compared (for the logs)."""
    lines = []
    for reader, entry in (read.get("readers") or {}).items():
        for got in entry.get("at") or []:
            lines.append(f"{reader} t = {got.get('time'):.6g} s: {got.get('points')} points, "
                         f"{len(got.get('arrays') or {})} arrays")
    lines.append(f"files: {want['first']['name']} and {want['last']['name']} of "
                 f"{want['snapshot_count']}, {want['summary_particles']} particles "
                 "(summary.json)")
    return lines


def read_with_paraview(launcher, xdmf, work_dir, readers=None, timeout=600):
    """read_xdmf.py's JSON for every reader (default xdmf_readers.READERS), each reader in its
    own pvpython (a damaged index may abort pvpython: that reader's entry is then its exit
    status and the last lines of its output, a failure for compare())."""
    combined = {"xdmf": os.path.abspath(xdmf), "readers": {}}
    for name in readers or xdmf_readers.READERS:
        out = os.path.join(work_dir, f"read_xdmf-{name}.json")
        if os.path.exists(out):
            os.remove(out)
        proc = launcher.run(READ_MODULE, [os.path.abspath(xdmf), "--out", out, "--reader", name],
                            timeout=timeout)
        entry = None
        if proc.returncode == 0 and os.path.isfile(out):
            with open(out, encoding="utf-8") as f:
                entry = json.load(f)["readers"].get(name)
        if entry is None:
            status = (f"killed by signal {-proc.returncode}" if proc.returncode < 0
                      else f"exit status {proc.returncode}")
            entry = {"error": f"pvpython {status}: {_reason(proc.stdout + proc.stderr)}"}
        combined["readers"][name] = entry
    return combined
