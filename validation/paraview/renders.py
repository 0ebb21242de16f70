"""Rendering a run's mid-plane sections from Debian's /usr/bin/python3 (the report, the tests):
render_sections.py under pvpython, headless (launcher: xvfb-run), its renders.json read back.

render(run_dir, out_dir, ...) returns a Renders: `available` False with `reason` when ParaView
(or the X server it renders through) is not installed, or when the run has no snapshots.xdmf;
else `ok` with the PNG files, or not ok with the reason ParaView gave.
"""

import dataclasses
import json
import os

from . import launcher

RENDER_MODULE = "validation.paraview.render_sections"


@dataclasses.dataclass
class Renders:
    available: bool          # ParaView and the run's snapshots.xdmf are there
    ok: bool = False         # every PNG was written
    reason: str = ""         # why not (not available, or ParaView's error)
    out_dir: str = None
    index: dict = None       # renders.json
    files: list = dataclasses.field(default_factory=list)   # absolute PNG paths, in order


def paraview_status(environ=None):
    """(True, pvpython) when sections can be rendered here, else (False, the reason)."""
    try:
        found = launcher.find_launcher(display=True, environ=environ)
    except launcher.ParaViewMissing as err:
        return False, str(err)
    return True, found.pvpython


def render(run_dir, out_dir, snapshots=(-1,), fields=(), size=None, timeout=900,
           environ=None):
    """The sections of run_dir's chosen snapshots (indices in step order, -1 the last; empty:
    all) coloured by the chosen fields (default sigma_zz and plastic_strain) into out_dir."""
    xdmf = os.path.join(run_dir, "snapshots.xdmf")
    if not os.path.isfile(xdmf):
        return Renders(False, reason=f"{xdmf}: no such file")
    try:
        pv = launcher.find_launcher(display=True, environ=environ)
    except launcher.ParaViewMissing as err:
        return Renders(False, reason=str(err))
    args = [os.path.abspath(run_dir), "--out", os.path.abspath(out_dir)]
    for s in snapshots:
        args += ["--snapshot", str(int(s))]
    for f in fields:
        args += ["--field", f]
    if size:
        args += ["--size", str(int(size[0])), str(int(size[1]))]
    try:
        proc = pv.run(RENDER_MODULE, args, timeout=timeout)
    except (OSError, ValueError) as err:
        return Renders(True, reason=f"pvpython could not be started: {err}")
    except Exception as err:  # subprocess.TimeoutExpired
        return Renders(True, reason=f"render_sections.py: {err}")
    index_path = os.path.join(out_dir, "renders.json")
    if proc.returncode != 0 or not os.path.isfile(index_path):
        lines = [x for x in (proc.stderr or proc.stdout or "").splitlines() if x.strip()]
        return Renders(True, reason=f"render_sections.py exit status {proc.returncode}: "
                                    + (lines[-1] if lines else "no output"))
    with open(index_path, encoding="utf-8") as f:
        index = json.load(f)
    files = [os.path.join(out_dir, r["file"]) for r in index.get("renders", [])]
    missing = [p for p in files if not os.path.isfile(p)]
    if missing or not files:
        return Renders(True, reason=f"render_sections.py wrote no {missing[0] if missing else 'PNG'}",
                       out_dir=out_dir, index=index)
    return Renders(True, ok=True, out_dir=out_dir, index=index, files=files)
