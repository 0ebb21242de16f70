"""A run's snapshots by time, and the names of the PNG files rendered from them.

snapshots.xdmf (docs/OUTPUTS.md) indexes one grid per snapshot, or for a decomposed run
(sph-mpi) one spatial collection of the ranks' grids per snapshot; validation.analysis.snapshots
lists its files (snapshots/snapshot_NNNNNN.h5, or snapshot_NNNNNN_rankRRRR.h5 for each rank),
each with the time and step the index gives. Here the pieces of one snapshot are grouped into
one SnapshotTime: its name `snapshot_NNNNNN` (the file name without the rank), step, time and
files, in step order.

A render of a snapshot coloured by a field is the file `<name>_<field>.png`, e.g.
`snapshot_000003_sigma_zz.png`.
"""

import dataclasses
import os
import re

from validation.analysis import snapshots as run_snapshots

_RANK_SUFFIX = re.compile(r"_rank\d+$")


@dataclasses.dataclass
class SnapshotTime:
    name: str        # snapshot_NNNNNN
    step: int
    time_s: float
    files: list      # one file, or a decomposed run's pieces


def snapshot_name(path):
    """snapshot_NNNNNN from snapshots/snapshot_NNNNNN.h5 or snapshot_NNNNNN_rankRRRR.h5."""
    stem = os.path.splitext(os.path.basename(path))[0]
    return _RANK_SUFFIX.sub("", stem)


def snapshot_times(run_dir):
    """Every snapshot of run_dir as a SnapshotTime, in step order (raises
    validation.analysis.snapshots.RunDirectoryError for a file the index names but lacks)."""
    by_name = {}
    for info in run_snapshots.list_snapshots(run_dir):
        name = snapshot_name(info.path)
        entry = by_name.setdefault(name, SnapshotTime(name, info.step, info.time_s, []))
        entry.files.append(info.path)
    return sorted(by_name.values(), key=lambda s: (s.step, s.time_s))


def select(times, indices):
    """The SnapshotTimes at the given indices (Python indexing: -1 is the last), in step order
    without repeats; all of them when indices is empty. IndexError names a bad index."""
    if not indices:
        return list(times)
    chosen = {}
    for i in indices:
        if not -len(times) <= i < len(times):
            raise IndexError(f"snapshot index {i} out of range: the run has {len(times)} "
                             "snapshots")
        chosen[i % len(times)] = times[i]
    return [chosen[k] for k in sorted(chosen)]


def render_file_name(snapshot, field_name):
    """The PNG file of a snapshot (a SnapshotTime or its name) coloured by a field."""
    name = snapshot.name if isinstance(snapshot, SnapshotTime) else snapshot
    return f"{name}_{field_name}.png"
