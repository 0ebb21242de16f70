#!/usr/bin/python3
"""Checks that ParaView reads a run's snapshots.xdmf as the HDF5 files hold it.

Usage: /usr/bin/python3 -m validation.paraview.check_xdmf RUN_DIR [--reader NAME ...]
           [--json FILE] [-q]
(from the repository root; validation/paraview/check_xdmf.py by its path does the same)

Each of ParaView's XDMF readers (Xdmf3ReaderS, Xdmf3ReaderT, XDMFReader; one pvpython each,
read_xdmf.py) opens RUN_DIR/snapshots.xdmf at its first and last time; the particle count,
the point coordinates and every point array (shape as tuples x components, dtype, min, max,
sum) are compared with the first and last snapshot files read with h5py and with summary.json's
particle count (xdmf_check.py says exactly what). pvpython is the one on PATH or
$SPH_PVPYTHON; nothing is rendered, so no X server is needed.

Exit status 0 when every reader read what the files hold; 1 when one did not (each problem
printed); 2 for a run directory that cannot be checked or a bad argument; 3 when pvpython is
not installed (the reason printed).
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
    os.execvp(_python[0], _python + ["-m", "validation.paraview.check_xdmf"] + sys.argv[1:])

import argparse
import json
import os
import sys
import tempfile

from validation.paraview import launcher, xdmf_check, xdmf_readers

MISMATCH, USAGE_ERROR, NO_PARAVIEW = 1, 2, 3


def main(argv=None):
    ap = argparse.ArgumentParser(prog="check_xdmf.py", description=__doc__.split("\n")[1])
    ap.add_argument("run_dir")
    ap.add_argument("--reader", action="append", default=[], choices=list(xdmf_readers.READERS))
    ap.add_argument("--json", help="write what ParaView read, the expectation and the problems")
    ap.add_argument("-q", "--quiet", action="store_true")
    args = ap.parse_args(argv)
    xdmf = os.path.join(args.run_dir, "snapshots.xdmf")
    if not os.path.isfile(xdmf):
        print(f"check_xdmf.py: {xdmf}: no such file", file=sys.stderr)
        return USAGE_ERROR
    try:
        want = xdmf_check.expected(args.run_dir)
    except xdmf_check.CheckError as err:
        print(f"check_xdmf.py: {err}", file=sys.stderr)
        return USAGE_ERROR
    try:
        pv = launcher.find_launcher(display=False)
    except launcher.ParaViewMissing as err:
        print(f"check_xdmf.py: {err}", file=sys.stderr)
        return NO_PARAVIEW
    with tempfile.TemporaryDirectory(prefix="sph-xdmf-check-") as work:
        read = xdmf_check.read_with_paraview(pv, xdmf, work, args.reader or None)
    problems = xdmf_check.compare(read, want)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"read": read, "expected": want, "problems": problems}, f, indent=1)
    if not args.quiet:
        for line in xdmf_check.checked_items(read, want):
            print(f"check_xdmf.py: {line}")
    for p in problems:
        print(f"check_xdmf.py: problem: {p}", file=sys.stderr)
    print(f"check_xdmf.py: {os.path.abspath(xdmf)}: "
          + ("read as written" if not problems else f"{len(problems)} problems"))
    return MISMATCH if problems else 0


if __name__ == "__main__":
    sys.exit(main())
