"""Opens a run's snapshots.xdmf in ParaView and prints, per time, the particle count and arrays
(every reader that takes XDMF 3: Xdmf3ReaderS, Xdmf3ReaderT, XDMFReader), merging the ranks'
blocks of a decomposed run. Not part of CI (ParaView is 1.2 GiB: scripts/install-deps.sh
--with-paraview).

Usage: xvfb-run -a pvpython distributed/tools/paraview_check.py /ABSOLUTE/PATH/RUN_DIR/snapshots.xdmf
(pvpython needs an absolute path, TOOLCHAIN.md.)
"""
import sys

from paraview.simple import MergeBlocks, XDMFReader, Xdmf3ReaderS, Xdmf3ReaderT, Delete

path = sys.argv[1]
readers = {"Xdmf3ReaderS": lambda: Xdmf3ReaderS(FileName=[path]), "Xdmf3ReaderT": lambda: Xdmf3ReaderT(FileName=[path]),
           "XDMFReader": lambda: XDMFReader(FileNames=[path])}
for name, make in readers.items():
    r = make()
    times = list(r.TimestepValues) if hasattr(r.TimestepValues, "__len__") else [r.TimestepValues]
    print(f"{name}: {len(times)} times")
    for t in times:
        m = MergeBlocks(Input=r)
        m.UpdatePipeline(t)
        info = m.GetDataInformation()
        print(f"  t = {t:.6g} s: {info.GetNumberOfPoints()} points, {info.GetNumberOfCells()} cells, "
              f"particle_id {m.PointData['particle_id'].GetRange()}, stress {m.PointData['stress'].GetNumberOfComponents()} "
              f"components, arrays {sorted(m.PointData.keys())}")
        Delete(m)
    Delete(r)
