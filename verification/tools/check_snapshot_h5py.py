#!/usr/bin/python3
"""Summarise the snapshots of one run directory with h5py.

For every snapshots/snapshot_NNNNNN.h5 (the files written by sph::io::SnapshotWriter) this
prints the snapshot's time and step, its particle count, the count per kind (0 soil, 1 wall,
2 body) and a few sanity checks: required datasets present, every dataset N rows long,
connectivity equal to 0..N-1, stress stored as N x 9 and symmetric (the file stores the full
row-major 3x3 tensor xx xy xz yx yy yz zx zy zz). It also reports the run's state marker
(RUNNING / FAILED / finished) and whether snapshots.xdmf lists the same files.

Usage:  python3 -m verification.tools.check_snapshot_h5py RUN_DIR [--last]   (repository root)
        verification/tools/check_snapshot_h5py.py RUN_DIR [--last]         (the same, by path)
Exit status: 0 if every check passed, 1 otherwise, 2 for bad usage.
"""
if __name__ == "__main__" and not __package__:
    # Run by its path: run as the module named below, with the repository root (the import
    # root of the tools, pyproject.toml) on PYTHONPATH: same interpreter, options and process.
    import os
    import sys
    _root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    _path = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = _root + (os.pathsep + _path if _path else "")
    _python = sys.orig_argv[:len(sys.orig_argv) - len(sys.argv)]
    os.execvp(_python[0], _python + ["-m", "verification.tools.check_snapshot_h5py"] + sys.argv[1:])

import argparse
import os
import re
import sys
import xml.etree.ElementTree as ET

try:
    import h5py
    import numpy as np
except ImportError as err:  # h5py/numpy come from Debian (python3-h5py), not PyPI
    sys.exit(f"{err}: run with Debian's /usr/bin/python3 (apt install python3-h5py)")

from verification.common import run_markers  # noqa: E402

KIND_NAMES = {0: "soil", 1: "wall", 2: "body"}
REQUIRED = ("position", "kind", "particle_id", "connectivity")
SNAPSHOT_RE = re.compile(r"^snapshot_(\d{6,})\.h5$")


def run_state(run_dir):
    m = run_markers
    if m.present(run_dir, m.FAILED):
        return f"{m.FAILED}: " + (m.text(run_dir, m.FAILED) or "").strip().replace("\n", " | ")
    if m.present(run_dir, m.RUNNING):
        return f"{m.RUNNING} (or crashed: check the pid in {m.RUNNING})"
    if m.present(run_dir, m.INTERRUPTED):
        return f"{m.INTERRUPTED} (resumable: sph run --restart)"
    if m.present(run_dir, m.SUMMARY):
        return f"finished ({m.SUMMARY} present)"
    return f"unknown (no {m.RUNNING}, {m.FAILED}, {m.INTERRUPTED} or {m.SUMMARY})"


def xdmf_files(run_dir):
    """Snapshot files named by snapshots.xdmf (relative paths), or None without one."""
    path = os.path.join(run_dir, "snapshots.xdmf")
    if not os.path.exists(path):
        return None
    root = ET.parse(path).getroot()
    names = set()
    for item in root.iter("DataItem"):
        ref = (item.text or "").strip()
        if ":/" in ref:
            names.add(os.path.normpath(ref.split(":/", 1)[0]))
    return names


def check_snapshot(path):
    """Prints one snapshot's summary; returns a list of problems."""
    problems = []
    with h5py.File(path, "r") as f:
        missing = [d for d in REQUIRED if d not in f]
        if missing:
            return ["missing datasets: " + ", ".join(missing)]
        n = f["position"].shape[0]
        time_s = float(f.attrs.get("time_s", float("nan")))
        step = int(f.attrs.get("step", -1))
        kind = f["kind"][...]
        counts = np.bincount(kind.astype(np.int64), minlength=3) if n else np.zeros(3, int)
        parts = ", ".join(f"{KIND_NAMES.get(k, 'kind ' + str(k))} {int(c)}"
                          for k, c in enumerate(counts) if c or k in KIND_NAMES)
        print(f"{os.path.basename(path)}  t = {time_s:.9g} s  step {step}  N = {n}:  {parts}")

        for name, dset in f.items():
            if isinstance(dset, h5py.Dataset) and dset.shape[:1] != (n,):
                problems.append(f"{name} has shape {dset.shape}, expected {n} rows")
        if f["position"].shape != (n, 3):
            problems.append(f"position has shape {f['position'].shape}, expected ({n}, 3)")
        if not np.array_equal(f["connectivity"][...], np.arange(n)):
            problems.append("connectivity is not 0..N-1")
        if int(f.attrs.get("particle_count", n)) != n:
            problems.append("particle_count attribute differs from the dataset length")
        if "stress" in f:
            s = f["stress"][...]
            if s.shape != (n, 9):
                problems.append(f"stress has shape {s.shape}, expected ({n}, 9)")
            elif n and not np.array_equal(s.reshape(n, 3, 3), s.reshape(n, 3, 3).swapaxes(1, 2)):
                problems.append("stress is not symmetric")
        if "body_id" in f and n:
            body_id = f["body_id"][...]
            if np.any((kind == 2) & (body_id < 0)):
                problems.append("body particles with body_id < 0")
        bad = set(np.unique(kind)) - set(KIND_NAMES)
        if bad:
            problems.append(f"unknown kind values {sorted(int(b) for b in bad)}")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", help="a run directory (the app's -o)")
    parser.add_argument("--last", action="store_true", help="check only the last snapshot")
    args = parser.parse_args()

    snap_dir = os.path.join(args.run_dir, "snapshots")
    if not os.path.isdir(snap_dir):
        print(f"{args.run_dir}: no snapshots/ directory", file=sys.stderr)
        return 2
    print(f"run: {os.path.abspath(args.run_dir)}  state: {run_state(args.run_dir)}")
    files = sorted(n for n in os.listdir(snap_dir) if SNAPSHOT_RE.match(n))
    if not files:
        print("no snapshot files")
        return 1
    if args.last:
        files = files[-1:]

    failed = False
    for name in files:
        problems = check_snapshot(os.path.join(snap_dir, name))
        for p in problems:
            print(f"  PROBLEM: {p}")
        failed = failed or bool(problems)

    listed = xdmf_files(args.run_dir)
    if listed is None:
        renamed = os.path.exists(os.path.join(args.run_dir, "snapshots.xdmf.incomplete"))
        print("snapshots.xdmf: absent" + (" (renamed .incomplete: the run failed)" if renamed else ""))
    elif not args.last:
        on_disk = {os.path.normpath(os.path.join("snapshots", n)) for n in files}
        if listed != on_disk:
            print(f"  PROBLEM: snapshots.xdmf lists {len(listed)} files, {len(on_disk)} on disk; "
                  f"differing: {sorted(listed ^ on_disk)}")
            failed = True
        else:
            print(f"snapshots.xdmf: lists all {len(listed)} snapshot files")
    print("all checks passed" if not failed else "checks FAILED")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
