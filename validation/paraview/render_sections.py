#!/usr/bin/env pvpython
"""Mid-plane sections of a run's snapshots, rendered by ParaView from its snapshots.xdmf.

Usage, from the repository root (or by the file's path: validation/paraview/render_sections.py),
under pvpython with an X server (Debian's ParaView 5.11 renders only through one:
`xvfb-run -a -s "-screen 0 1920x1080x24 -noreset" pvpython -m ...`), or from any Python, which
then runs it so itself:
  python3 -m validation.paraview.render_sections RUN_DIR [--out DIR]
      [--snapshot N ...] [--field sigma_zz|plastic_strain ...] [--size W H]
      [--plane-y Y] [--body NAME] [--reader Xdmf3ReaderS|Xdmf3ReaderT|XDMFReader]

For every chosen snapshot (default all; N is an index in step order, -1 the last) and field
(default both) one PNG, DIR/<snapshot>_<field>.png (default DIR: RUN_DIR/paraview): the
particles with y >= the vertical plane through the body axis (the scene's first body, or
--body, or the bed centre without a body; --plane-y overrides), seen from -y; the soil
(`kind` 0) coloured by sigma_zz (the 9th component of the row-major 3x3 stress, kPa, tension
positive) or by the plastic strain, the walls light grey, the body particles grey and the body
outlined (body_outline.py, at each snapshot's time); a colour bar, the time, step
and snapshot name. One colour range per field for all the chosen snapshots
(fields.py). DIR/renders.json lists the files with their snapshot,
step, time, field and body outline (loops, bounds), and the ranges.

A decomposed run (sph-mpi: one file per rank and snapshot) renders the same way: its ranks'
grids are merged first.

Run without an X server (no DISPLAY) or by a Python without ParaView (`python3 -m
validation.paraview.render_sections ...`), it runs itself under pvpython and xvfb-run
(validation/paraview/launcher.py). Exit status 0 when every
PNG was written; 2 for a run directory without snapshots.xdmf or a readable
scene.resolved.yaml, or a bad argument; 1 when ParaView failed; 3 when ParaView (pvpython, or
the X server for the render) is not installed. See
validation/paraview/README.md.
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
    os.execvp(_python[0], _python + ["-m", "validation.paraview.render_sections"] + sys.argv[1:])

import argparse
import json
import os
import sys

from validation.analysis import snapshots as run_snapshots
from validation.paraview import colour_range, fields, snapshot_times

USAGE_ERROR, RENDER_ERROR, NO_PARAVIEW = 2, 1, 3
TIME_TOLERANCE = 1e-9   # relative, between the reader's time values and the index's


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="render_sections.py", description=__doc__.split("\n")[1])
    ap.add_argument("run_dir")
    ap.add_argument("--out", help="where the PNG files go (default RUN_DIR/paraview)")
    ap.add_argument("--snapshot", type=int, action="append", default=[],
                    help="snapshot index in step order (-1: the last); repeatable; default all")
    ap.add_argument("--field", action="append", choices=sorted(fields.FIELDS), default=[],
                    help="repeatable; default sigma_zz and plastic_strain")
    ap.add_argument("--size", type=int, nargs=2, default=[1280, 720], metavar=("W", "H"))
    ap.add_argument("--plane-y", type=float, help="the section's plane y (m)")
    ap.add_argument("--body", help="the body whose axis the plane goes through")
    ap.add_argument("--reader", default="Xdmf3ReaderS")
    args = ap.parse_args(argv)
    if min(args.size) < 64:
        ap.error("--size: at least 64 x 64 pixels")
    return args


class UsageError(Exception):
    pass


def plane_y(scene, args):
    if args.plane_y is not None:
        return args.plane_y
    try:
        body = scene.body(args.body)
    except KeyError as err:
        raise UsageError(str(err).strip("'\"")) from err
    return body.position_xy_m[1] if body is not None else 0.5 * scene.bed_size_m[1]


def reader_time(reader_times, snapshot):
    """The reader's time value of a snapshot (the XDMF Time the index gives it)."""
    best = min(reader_times, key=lambda t: abs(t - snapshot.time_s))
    if abs(best - snapshot.time_s) > TIME_TOLERANCE * max(1.0, abs(snapshot.time_s)):
        raise RuntimeError(f"{snapshot.name}: time {snapshot.time_s} s is not among the "
                           f"reader's times {reader_times}")
    return best


def render(args):
    from vtkmodules.util.numpy_support import vtk_to_numpy

    from validation.paraview import body_outline, section_pipeline, section_view, xdmf_readers

    run_dir = os.path.abspath(args.run_dir)
    xdmf = os.path.join(run_dir, "snapshots.xdmf")
    if not os.path.isfile(xdmf):
        hint = (" (the run failed: its index is snapshots.xdmf.incomplete)"
                if os.path.isfile(xdmf + ".incomplete") else "")
        raise UsageError(f"{xdmf}: no such file{hint}")
    if args.reader not in xdmf_readers.available_readers():
        raise UsageError(f"--reader {args.reader}: this ParaView has "
                         f"{', '.join(xdmf_readers.available_readers())}")
    try:
        scene = run_snapshots.read_scene(run_dir)
        chosen = snapshot_times.select(snapshot_times.snapshot_times(run_dir), args.snapshot)
    except (run_snapshots.RunDirectoryError, IndexError) as err:
        raise UsageError(str(err)) from err
    y_plane = plane_y(scene, args)
    chosen_fields = [fields.FIELDS[f] for f in (args.field or ["sigma_zz", "plastic_strain"])]
    out = os.path.abspath(args.out or os.path.join(run_dir, "paraview"))
    os.makedirs(out, exist_ok=True)

    reader = xdmf_readers.open_xdmf(xdmf, args.reader)
    known = xdmf_readers.times(reader)
    times = [reader_time(known, s) for s in chosen]
    section = section_pipeline.build_section(reader, y_plane)

    samples = {f.name: [] for f in chosen_fields}
    bounds = None
    outlines = []
    y_front = y_plane - scene.dp_m      # the outline in front of every particle drawn
    for t in times:
        body = xdmf_readers.fetch(section.body, t)
        xz = (vtk_to_numpy(body.GetPoints().GetData())[:, [0, 2]]
              if body.GetNumberOfPoints() else [])
        outlines.append(body_outline.contour(xz, scene.dp_m, y_front))
        soil = xdmf_readers.fetch(section.soil, t)
        for f in chosen_fields:
            array = soil.GetPointData().GetArray(f.array)
            if array is not None:
                samples[f.name].append(vtk_to_numpy(array))
        section.clip.UpdatePipeline(t)
        b = section.clip.GetDataInformation().GetBounds()
        if b[0] <= b[1]:
            bounds = list(b) if bounds is None else [
                min(bounds[i], b[i]) if i % 2 == 0 else max(bounds[i], b[i]) for i in range(6)]
    if bounds is None:
        raise RuntimeError(f"no particle with y >= {y_plane} m in {xdmf}")
    ranges = {f.name: colour_range.colour_range(f, samples[f.name]) for f in chosen_fields}

    view = section_view.SectionView(section, scene.dp_m, args.size)
    renders = []
    try:
        view.frame(bounds)
        for f in chosen_fields:
            view.colour(f, ranges[f.name])
            for s, t, outline in zip(chosen, times, outlines):
                view.set_outline(outline)
                view.annotate(f"{scene.name}: {f.title}, soil in the plane y = "
                              f"{y_plane * 1e3:.1f} mm (walls light grey, body grey, outlined)",
                              f"t = {s.time_s * 1e3:.3f} ms  (step {s.step}, {s.name})")
                name = snapshot_times.render_file_name(s, f.name)
                view.save(os.path.join(out, name), t)
                renders.append({"snapshot": s.name, "step": s.step, "time_s": s.time_s,
                                "field": f.name, "file": name,
                                "body_outline": {"loops": outline.GetNumberOfLines(),
                                                 "bounds_m": list(outline.GetBounds())
                                                 if outline.GetNumberOfPoints() else None}})
    finally:
        view.close()
    index = {"run_dir": run_dir, "xdmf": xdmf, "reader": args.reader, "plane_y_m": y_plane,
             "dp_m": scene.dp_m, "size": args.size,
             "fields": {f.name: {"array": f.array, "title": f.title,
                                 "range": list(ranges[f.name])} for f in chosen_fields},
             "renders": renders}
    with open(os.path.join(out, "renders.json"), "w", encoding="utf-8") as fh:
        json.dump(index, fh, indent=1)
    return out, renders


RELAUNCHED = "SPH_RENDER_SECTIONS_RELAUNCHED"


def _can_render_here():
    """True with ParaView importable and an X server to render through (DISPLAY)."""
    try:
        import paraview  # noqa: F401  (pvpython's; Debian's python3-paraview too)
    except ImportError:
        return False
    return bool(os.environ.get("DISPLAY"))


def _under_pvpython(argv):
    """The same command under pvpython and xvfb-run (launcher.run), its output passed on and its
    exit status returned: for a Python without ParaView, or without an X server (Debian's
    ParaView then crashes in its first render); 3 when ParaView or xvfb-run is missing."""
    from validation.paraview import launcher
    try:
        pv = launcher.find_launcher(display=True)
    except launcher.ParaViewMissing as err:
        print(f"render_sections.py: {err}", file=sys.stderr)
        return NO_PARAVIEW
    proc = pv.run("validation.paraview.render_sections", argv, timeout=None,
                  extra_env={RELAUNCHED: "1"})
    sys.stdout.write(proc.stdout)
    sys.stderr.write(proc.stderr)
    return proc.returncode if proc.returncode >= 0 else 128 - proc.returncode


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parse_args(argv)
    if not _can_render_here() and not os.environ.get(RELAUNCHED):
        return _under_pvpython(argv)
    try:
        out, renders = render(args)
    except UsageError as err:
        print(f"render_sections.py: {err}", file=sys.stderr)
        return USAGE_ERROR
    except RuntimeError as err:
        print(f"render_sections.py: ParaView failed: {err}", file=sys.stderr)
        return RENDER_ERROR
    print(f"render_sections.py: {len(renders)} PNG files in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
