#!/usr/bin/env python3
"""Merges the per-rank snapshots of a decomposed run (sph-mpi) into the single-rank layout.

Usage: merge_snapshots.py RUN_DIR OUT_DIR

OUT_DIR (new, or empty) receives RUN_DIR's files (scene.resolved.yaml, timeseries.csv/.h5,
summary.json, markers) and, for every snapshot N, snapshots/snapshot_NNNNNN.h5 holding the
particles of all its pieces snapshots/snapshot_NNNNNN_rankRRRR.h5, sorted by particle_id, with
the datasets and attributes of a single-rank snapshot (docs/OUTPUTS.md; connectivity 0..N-1;
an extra attribute merged_from_ranks), indexed by a single-rank snapshots.xdmf. The tools that
read run directories (validation/analysis/analyze_run.py, verification/tools/
check_snapshot_h5py.py) then read it as a run of one rank. Needs python3-h5py and numpy.
"""
import os
import re
import shutil
import sys

import h5py
import numpy as np

PIECE_RE = re.compile(r"^snapshot_(\d{6,})_rank(\d{4,})\.h5$")
# (dataset, XDMF AttributeType, NumberType, Precision, columns) in the order of the single-rank writer.
FIELDS = [("velocity", "Vector", "Float", 8, 3), ("density", "Scalar", "Float", 8, 1),
          ("stress", "Tensor", "Float", 8, 9), ("plastic_strain", "Scalar", "Float", 8, 1),
          ("kind", "Scalar", "UChar", 1, 1), ("body_id", "Scalar", "Int", 4, 1),
          ("particle_id", "Scalar", "Int", 8, 1)]
DATASETS = ["position"] + [f[0] for f in FIELDS]


def pieces_by_snapshot(run_dir):
    out = {}
    for name in os.listdir(os.path.join(run_dir, "snapshots")):
        m = PIECE_RE.match(name)
        if m:
            out.setdefault(int(m.group(1)), []).append((int(m.group(2)), os.path.join(run_dir, "snapshots", name)))
    return {k: [p for _, p in sorted(v)] for k, v in sorted(out.items())}


def merge(files, out_path):
    """Writes the merged snapshot; returns (time_s, step, count, datasets present)."""
    parts = {d: [] for d in DATASETS}
    attrs = None
    for path in files:
        with h5py.File(path, "r") as f:
            ranks = int(f.attrs["ranks"])
            if attrs is None:
                attrs = {k: f.attrs[k] for k in f.attrs if k not in ("rank", "ranks", "particle_count")}
                attrs["merged_from_ranks"] = ranks
            for d in DATASETS:
                if d in f:
                    parts[d].append(f[d][()])
    if len(files) != attrs["merged_from_ranks"]:
        raise SystemExit(f"{files[0]}: {len(files)} pieces found, the files say {attrs['merged_from_ranks']} ranks")
    present = [d for d in DATASETS if len(parts[d]) == len(files)]
    data = {d: np.concatenate(parts[d]) for d in present}
    order = np.argsort(data["particle_id"], kind="stable")
    n = len(order)
    tmp = out_path + ".tmp"
    with h5py.File(tmp, "w") as f:
        units = {"position": "m", "velocity": "m/s", "density": "kg/m^3", "stress": "Pa"}
        for d in present:
            ds = f.create_dataset(d, data=data[d][order])
            ds.attrs["unit"] = units.get(d, "1")
        f.create_dataset("connectivity", data=np.arange(n, dtype=np.int64)).attrs["unit"] = "1"
        for k, v in attrs.items():
            f.attrs[k] = v
        f.attrs["particle_count"] = np.int64(n)
    os.replace(tmp, out_path)
    return float(attrs["time_s"]), int(attrs["step"]), n, present


def xdmf(entries):
    x = ['<?xml version="1.0" encoding="utf-8"?>',
         '<!-- Written by distributed/tools/merge_snapshots.py from the pieces of a decomposed run. -->',
         '<Xdmf xmlns:xi="http://www.w3.org/2001/XInclude" Version="3.0">', '  <Domain>',
         '    <Grid Name="particles" GridType="Collection" CollectionType="Temporal">']
    for name, time_s, step, n, present in entries:
        item = lambda dims, t, p, ds: (f'          <DataItem Dimensions="{dims}" NumberType="{t}" Precision="{p}" '
                                       f'Format="HDF">{name}:/{ds}</DataItem>')
        x += [f'      <Grid Name="{os.path.splitext(os.path.basename(name))[0]}" GridType="Uniform">',
              f'        <Time Value="{time_s!r}"/>', f'        <Information Name="step" Value="{step}"/>',
              f'        <Topology TopologyType="Polyvertex" NumberOfElements="{n}" NodesPerElement="1">',
              item(n, "Int", 8, "connectivity"), '        </Topology>', '        <Geometry GeometryType="XYZ">',
              item(f"{n} 3", "Float", 8, "position"), '        </Geometry>']
        for ds, kind, t, p, cols in FIELDS:
            if ds in present:
                x += [f'        <Attribute Name="{ds}" AttributeType="{kind}" Center="Node">',
                      item(n if cols == 1 else f"{n} {cols}", t, p, ds), '        </Attribute>']
        x.append('      </Grid>')
    x += ['    </Grid>', '  </Domain>', '</Xdmf>', '']
    return "\n".join(x)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    run_dir, out_dir = argv[1], argv[2]
    pieces = pieces_by_snapshot(run_dir) if os.path.isdir(os.path.join(run_dir, "snapshots")) else {}
    if not pieces:
        print(f"merge_snapshots: {run_dir}: no snapshots/snapshot_NNNNNN_rankRRRR.h5 (not a decomposed run?)",
              file=sys.stderr)
        return 2
    if os.path.exists(out_dir) and os.listdir(out_dir):
        print(f"merge_snapshots: {out_dir} exists and is not empty", file=sys.stderr)
        return 2
    os.makedirs(os.path.join(out_dir, "snapshots"), exist_ok=True)
    for name in os.listdir(run_dir):
        src = os.path.join(run_dir, name)
        if os.path.isfile(src) and not name.startswith("snapshots.xdmf"):
            shutil.copy2(src, os.path.join(out_dir, name))
    entries = []
    for index, files in pieces.items():
        name = f"snapshots/snapshot_{index:06d}.h5"
        entries.append((name,) + merge(files, os.path.join(out_dir, name)))
    with open(os.path.join(out_dir, "snapshots.xdmf"), "w") as f:
        f.write(xdmf(entries))
    print(f"merge_snapshots: {len(entries)} snapshots of {len(pieces[min(pieces)])} ranks merged into {out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
