"""ParaView's XDMF readers on a run's snapshots.xdmf (pvpython only).

ParaView 5.11 has three readers of .xdmf files (sources proxies):
  Xdmf3ReaderT   "Xdmf3 Reader": XDMF 3, what the GUI offers first; a decomposed run's
                 spatial collection is a multiblock of the ranks' grids
  Xdmf3ReaderS   "Xdmf3 Reader (Top Level Partition)": the same reader, a spatial collection
                 one block deeper (a multiblock holding the multiblock of the ranks)
  XDMFReader     "XDMF Reader": the legacy XDMF 2 reader (property FileNames, not FileName)
Every one is opened by absolute path: the Xdmf3 readers abort pvpython 5.11 (SIGABRT) on a
relative one; the legacy reader copes, but the same rule is kept for all.

The names (READERS, DEFAULT_READER) import without ParaView; the functions need pvpython.
"""

import os

READERS = ("Xdmf3ReaderS", "Xdmf3ReaderT", "XDMFReader")
FILE_PROPERTY = {"Xdmf3ReaderS": "FileName", "Xdmf3ReaderT": "FileName",
                 "XDMFReader": "FileNames"}
DEFAULT_READER = "Xdmf3ReaderS"


def available_readers():
    """The readers of READERS this ParaView has."""
    from paraview import simple
    return [name for name in READERS if hasattr(simple, name)]


def open_xdmf(path, reader=DEFAULT_READER):
    """The reader proxy on path (made absolute)."""
    if reader not in FILE_PROPERTY:
        raise ValueError(f"unknown XDMF reader {reader} (known: {', '.join(READERS)})")
    from paraview import simple
    make = getattr(simple, reader, None)
    if make is None:
        raise ValueError(f"this ParaView has no {reader}")
    return make(**{FILE_PROPERTY[reader]: [os.path.abspath(path)]})


def times(proxy):
    """The reader's time values (the XDMF Time of every snapshot), sorted."""
    return sorted(float(t) for t in proxy.TimestepValues)


def fetch(proxy, time):
    """A copy of the data object proxy produces at time (pvpython's built-in session: the
    pipeline runs in this process). Not servermanager.Fetch: it updates its own reduction
    filter without the time, so every time gave the reader's first."""
    proxy.UpdatePipeline(time)
    data = proxy.GetClientSideObject().GetOutputDataObject(0)
    copy = data.NewInstance()
    copy.DeepCopy(data)
    return copy


def leaves(data):
    """The non-composite datasets of data: data itself, or a multiblock's leaves in order."""
    if not data.IsA("vtkCompositeDataSet"):
        return [data]
    out = []
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        out.append(it.GetCurrentDataObject())
        it.GoToNextItem()
    return out
