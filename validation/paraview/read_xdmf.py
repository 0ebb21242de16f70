#!/usr/bin/env pvpython
"""What ParaView's XDMF readers read from a run's snapshots.xdmf, as JSON (pvpython only).

Usage: pvpython -m validation.paraview.read_xdmf XDMF --out JSON [--reader NAME ...]
           [--time first|last|all ...]
(from the repository root, or pvpython validation/paraview/read_xdmf.py ... by its path)

For every reader (default: each of xdmf_readers.READERS this ParaView has) and
chosen time (default the first and the last of the reader's time values), the reader's output
with a decomposed run's blocks merged (MergeBlocks): the number of points and cells, the cell
types, the points (dtype, per-axis min and max, sum), and for every point array its number of
tuples and components, dtype, min, max and sum (numpy, float64), plus the point count of every
leaf block. Nothing is compared here: xdmf_check.py compares the JSON with the
HDF5 files. No X server is needed (nothing is rendered).

Exit status 0 when the JSON was written (a reader that raised is recorded with its error, one
this ParaView lacks as unavailable), 2 for a bad argument. A damaged index can abort pvpython
itself (the Xdmf3 readers throw through ParaView on a truncated file: SIGABRT, no JSON), which
is why xdmf_check runs one pvpython per reader.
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
    os.execvp(_python[0], _python + ["-m", "validation.paraview.read_xdmf"] + sys.argv[1:])

import argparse
import json
import os
import sys
import traceback

import numpy as np
from paraview import simple
from vtkmodules.util.numpy_support import vtk_to_numpy

from validation.paraview import xdmf_readers


def summarise(values):
    """dtype, shape, min, max and sum of a numpy array (float64 arithmetic)."""
    values = np.asarray(values)
    shape = list(values.shape)
    if values.size == 0:
        return {"dtype": values.dtype.str, "shape": shape, "min": None, "max": None, "sum": None}
    wide = values.astype(np.float64)
    return {"dtype": values.dtype.str, "shape": shape, "min": float(wide.min()),
            "max": float(wide.max()), "sum": float(wide.sum())}


def describe(data):
    """The description of one merged dataset (vtkUnstructuredGrid)."""
    out = {"points": int(data.GetNumberOfPoints()), "cells": int(data.GetNumberOfCells()),
           "cell_types": sorted({int(data.GetCellType(i))
                                 for i in range(data.GetNumberOfCells())}) if
           data.GetNumberOfCells() else []}
    if data.GetPoints() is not None and data.GetNumberOfPoints():
        xyz = vtk_to_numpy(data.GetPoints().GetData())
        out["coordinates"] = summarise(xyz)
        out["coordinates"]["axis_min"] = [float(v) for v in xyz.min(axis=0)]
        out["coordinates"]["axis_max"] = [float(v) for v in xyz.max(axis=0)]
    arrays = {}
    pd = data.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        array = pd.GetAbstractArray(i)
        name = array.GetName()
        entry = {"tuples": int(array.GetNumberOfTuples()),
                 "components": int(array.GetNumberOfComponents()),
                 "vtk_type": array.GetClassName()}
        if array.IsNumeric():
            entry.update(summarise(vtk_to_numpy(array)))
        arrays[name] = entry
    out["arrays"] = arrays
    return out


def read(path, reader_name, which):
    proxy = xdmf_readers.open_xdmf(path, reader_name)
    times = xdmf_readers.times(proxy)
    entry = {"times": times, "at": []}
    if not times:
        chosen = []
    elif "all" in which:
        chosen = list(times)
    else:
        chosen = []
        for w in which:
            t = times[0] if w == "first" else times[-1]
            if t not in chosen:
                chosen.append(t)
    merged = simple.MergeBlocks(Input=proxy)
    for t in chosen:
        data = xdmf_readers.fetch(merged, t)
        raw = xdmf_readers.fetch(proxy, t)
        item = describe(data)
        item["time"] = t
        item["leaf_points"] = [int(leaf.GetNumberOfPoints())
                               for leaf in xdmf_readers.leaves(raw)]
        entry["at"].append(item)
    simple.Delete(merged)
    simple.Delete(proxy)
    return entry


def main(argv=None):
    ap = argparse.ArgumentParser(prog="read_xdmf.py", description=__doc__.split("\n")[1])
    ap.add_argument("xdmf")
    ap.add_argument("--out", required=True)
    ap.add_argument("--reader", action="append", default=[],
                    choices=list(xdmf_readers.READERS))
    ap.add_argument("--time", action="append", default=[], choices=["first", "last", "all"])
    args = ap.parse_args(argv)
    path = os.path.abspath(args.xdmf)
    if not os.path.isfile(path):
        print(f"read_xdmf.py: {path}: no such file", file=sys.stderr)
        return 2
    available = xdmf_readers.available_readers()
    names = args.reader or available
    report = {"xdmf": path, "available_readers": available, "readers": {}}
    for name in names:
        if name not in available:
            report["readers"][name] = {"unavailable": f"this ParaView has no {name}"}
            continue
        try:
            report["readers"][name] = read(path, name, args.time or ["first", "last"])
        except Exception as err:   # recorded: the comparison reports it as a failure
            report["readers"][name] = {"error": f"{type(err).__name__}: {err}",
                                       "traceback": traceback.format_exc()}
    with open(args.out, "w", encoding="utf-8") as f:
        json.dump(report, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
