#!/usr/bin/python3
"""Regenerates every figure and one HTML report of a validation study from existing run outputs.

Usage:
  make_report.py STUDY.yaml [--out DIR] [--output-root DIR] [--build-dir DIR]
                 [--sph-theory PATH] [--no-analyze] [--no-paraview]
  make_report.py OUTPUT_ROOT [--out DIR] [--no-paraview]   (an output root with study/results.json)

With a study file: analyze_run.py on complete runs that have no crater.json yet (unless
--no-analyze), the study's post-processing (case table, stages, plate-sinkage fit, theory with
sph-theory; validation/study), then the figures (matplotlib, Agg) and DIR/report.html (default
OUTPUT_ROOT/report/) with the figures as PNG files beside it. Nothing is re-run: missing,
failed or unfinished runs appear as marked gaps. Without sph-theory the theory results of a
previous results.json are used (or are gaps). Where pvpython is installed (Debian: paraview,
python3-paraview, xvfb), ParaView renders the final snapshot of every complete run as mid-plane
sections (validation/paraview); elsewhere, or with --no-paraview, the page says they are not
drawn.

With an output root: the figures and report from its study/results.json alone.

A missing input (a run's time series, a theory history, an analyze_run.py figure, a key of
results.json) is a marked gap on the page, named with the command that makes it, and a
warning on stderr (one line per gap); the rest of the report is drawn.

Exit status 0 when the report was written (gaps included); 2 for a bad study file, a file that
is not a study's results.json, or bad arguments; 1 when writing failed. See
validation/report/README.md.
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
    os.execvp(_python[0], _python + ["-m", "validation.report.make_report"] + sys.argv[1:])

import argparse
import json
import os
import sys

try:
    from validation.report import build
    from validation.study import studyfile, tools as toolsmod
except ImportError as err:
    sys.exit(f"make_report.py: {err}: run with Debian's /usr/bin/python3 (python3-numpy, "
             "python3-h5py, python3-matplotlib)")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="make_report.py", description=__doc__.split("\n")[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study", metavar="STUDY.yaml|OUTPUT_ROOT")
    ap.add_argument("--out", help="report directory (default OUTPUT_ROOT/report)")
    ap.add_argument("--output-root", help="override the study file's output_root")
    ap.add_argument("--build-dir", help="CMake build directory holding validation/theory/sph-theory")
    ap.add_argument("--sph-theory", help="the sph-theory executable")
    ap.add_argument("--no-analyze", action="store_true",
                    help="do not run analyze_run.py on runs without crater.json")
    ap.add_argument("--no-paraview", action="store_true",
                    help="do not render the ParaView mid-plane sections (pvpython)")
    args = ap.parse_args(argv)

    if os.path.isdir(args.study):
        path = os.path.join(args.study, "study", "results.json")
        try:
            with open(path, encoding="utf-8") as f:
                res = json.load(f)
        except (OSError, json.JSONDecodeError) as err:
            print(f"make_report.py: {path}: cannot be read ({err})", file=sys.stderr)
            return 2
        if not (isinstance(res, dict) and isinstance(res.get("study"), dict)
                and isinstance(res.get("cases"), dict)):
            print(f"make_report.py: {path}: not a study's results.json (no 'study' and 'cases' "
                  "objects)", file=sys.stderr)
            return 2
        out = args.out or os.path.join(args.study, "report")
        report, figs, warnings = build.write_report(res, out, args.study,
                                                    paraview=not args.no_paraview)
    else:
        try:
            study = studyfile.load_study(args.study, os.path.abspath(args.output_root)
                                         if args.output_root else None)
        except studyfile.StudyError as err:
            print(f"make_report.py: invalid study file:\n{err}", file=sys.stderr)
            return 2
        try:
            tools = toolsmod.find_tools(args.build_dir, None, args.sph_theory)
        except FileNotFoundError as err:
            print(f"make_report.py: {err}", file=sys.stderr)
            return 2
        report, figs, warnings = build.build(study, tools, args.out, analyze=not args.no_analyze,
                                             paraview=not args.no_paraview)
    for w in warnings:
        print(f"make_report.py: warning: {w}", file=sys.stderr)
    gaps = [k for k, v in figs.items() if v.gap]
    print(f"report: {report}")
    print(f"figures: {len(figs) - len(gaps)} drawn, {len(gaps)} gaps"
          + (f" ({', '.join(gaps)})" if gaps else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
