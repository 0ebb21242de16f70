#!/usr/bin/python3
"""Crater and failure-surface analysis of one finished `sph run` directory.

Usage:
  analyze_run.py RUN_DIR [--out DIR] [--snapshot N|PATH] [--body NAME] [--level 0.1]
                 [--no-plots] [--no-contours]

Reads RUN_DIR (scene.resolved.yaml, summary.json, timeseries.csv, snapshots; the last
snapshot unless --snapshot says otherwise) and writes into --out (default RUN_DIR/analysis):

  crater.json                   profile z(r), crater depth, rim-to-rim width, failure-surface
                                metrics and bowl/urn classification, detached blocks, stress
                                extremes in the mid-plane, and every definition used
  crater_profile.png            z(r) (paper Figs. 15, 17)
  plastic_strain_midplane.png   eps_p with its 10 % contour (Figs. 10, 13, 14)
  stress_midplane.png           sigma_zz, mean stress, von Mises (Fig. 7)
  blocks.png                    detached clusters (Fig. 16)

Exit status: 0 on success; 2 when RUN_DIR is missing, failed (FAILED, *.incomplete),
unfinished (RUNNING) or incomplete (no summary.json, scene.resolved.yaml or snapshot): the
message names the file; 1 when the analysis itself fails. Run with Debian's /usr/bin/python3
(numpy, h5py, matplotlib). Definitions: validation/analysis/README.md.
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
    os.execvp(_python[0], _python + ["-m", "validation.analysis.analyze_run"] + sys.argv[1:])

import argparse
import json
import math
import os
import sys

try:
    import numpy as np
    from validation.analysis import report, snapshots
    from verification.common import REPO_ROOT, result_paths
except ImportError as err:
    sys.exit(f"analyze_run.py: {err}: run with Debian's /usr/bin/python3 "
             "(python3-numpy, python3-h5py, python3-matplotlib)")


def _json_safe(obj):
    if isinstance(obj, dict):
        return {str(k): _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.ndarray):
        return _json_safe(obj.tolist())
    return obj


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", metavar="RUN_DIR")
    ap.add_argument("--out", help="output directory (default RUN_DIR/analysis)")
    ap.add_argument("--snapshot", default="-1",
                    help="snapshot index in step order (default -1: the last) or a file path")
    ap.add_argument("--body", help="body name (default: the scene's first body)")
    ap.add_argument("--level", type=float, default=0.10,
                    help="plastic-strain level of the failure surface (default 0.10)")
    ap.add_argument("--no-plots", action="store_true", help="write crater.json only")
    ap.add_argument("--no-contours", action="store_true",
                    help="leave the contour polylines out of crater.json")
    args = ap.parse_args(argv)

    try:
        run = snapshots.open_run(args.run_dir)
    except snapshots.RunDirectoryError as err:
        print(f"analyze_run.py: {err}", file=sys.stderr)
        return 2
    try:
        which = int(args.snapshot)
    except ValueError:
        which = args.snapshot
        if not os.path.isfile(which):
            print(f"analyze_run.py: {which}: no such snapshot file", file=sys.stderr)
            return 2
    if isinstance(which, int) and not -len(run.snapshots) <= which < len(run.snapshots):
        print(f"analyze_run.py: --snapshot {which}: the run has {len(run.snapshots)} snapshots",
              file=sys.stderr)
        return 2
    out = args.out or os.path.join(args.run_dir, "analysis")
    try:
        os.makedirs(out, exist_ok=True)
        analysis = report.analyze_snapshot(run, which, body_name=args.body, level=args.level)
        data = analysis.data
        if args.no_contours:
            data["failure_surface"]["contours"] = []
        figures = {}
        if not args.no_plots:
            from validation.analysis import plots
            figures = plots.all_figures(analysis, out)
        data["figures"] = {k: os.path.basename(v) for k, v in figures.items()}
        # the run as result_paths writes it: relative to the repository root, or "." (itself)
        data["run_dir"] = result_paths.recorded(data["run_dir"], REPO_ROOT, data["run_dir"])
        path = os.path.join(out, "crater.json")
        tmp = path + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(_json_safe(data), f, indent=1)
            f.write("\n")
        os.replace(tmp, path)
    except snapshots.RunDirectoryError as err:
        print(f"analyze_run.py: {err}", file=sys.stderr)
        return 2
    except (KeyError, ValueError) as err:
        print(f"analyze_run.py: {args.run_dir}: {err}", file=sys.stderr)
        return 1
    c, fsurf, b = data["crater"], data["failure_surface"], data["blocks"]

    def mm(v):
        return "None" if v is None else f"{1e3 * v:.2f} mm"
    print(f"analyze_run.py: {data['snapshot']['file']} (t = {data['snapshot']['time_s']:.6g} s)"
          f": crater depth {mm(c['depth_m'])}{'' if c['has_crater'] else ' (no crater)'}"
          f", rim-to-rim width {mm(c['rim_to_rim_width_m'])}"
          f"; failure surface {fsurf['classification']} (opening {mm(fsurf['opening_width_m'])}"
          f", max width {mm(fsurf['max_width_m'])}, depth {mm(fsurf['failure_depth_m'])})"
          f"; {b['n_detached']} detached clusters ({b['n_blocks']} blocks)")
    print(f"analyze_run.py: wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
