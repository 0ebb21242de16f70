#!/usr/bin/python3
"""Runs a validation study: every case of a study file, their analysis and the theory.

Usage:
  run_study.py STUDY.yaml [--engine auto|cpu|gpu] [--only CASE ...] [--dry-run] [--rerun]
               [--write-scenes] [--reanalyze] [--threads N] [--output-root DIR] [--build-dir DIR]
               [--sph PATH] [--sph-theory PATH] [--no-runs] [--no-analysis] [--no-theory]

Steps, in order (each skips what is already done):
  0. scenes: a case with scene overrides runs its derived scene OUTPUT_ROOT/scenes/CASE.yaml
     (base + overrides), written (atomically) and checked with `sph validate` before anything
     runs; a refused one is a study-file error (exit 2). --dry-run checks them in a temporary
     folder; --write-scenes writes and checks them, then stops;
  1. runs: `sph run SCENE -o OUTPUT_ROOT/CASE --engine E -q` for each case that has no run
     directory yet; a complete run (summary.json, no FAILED/RUNNING/*.incomplete) is kept; a
     failed, running/crashed, incomplete or stale one is reported and re-run only with --rerun
     (which removes its directory first);
  2. analysis: validation/analysis/analyze_run.py on each complete run (crater, failure
     surface, stress mid-plane; RUN/analysis/), unless up to date;
  3. theory and results: the plate-sinkage fit (sph-theory fit), the fitted Bekker set, the
     two-stage model for every case with every Bekker set (sph-theory impact), the theory
     curves, the case table, the two-stage split and the comparisons, all in
     OUTPUT_ROOT/study/results.json (what validation/report/make_report.py reads).

Exit status: 0 when every selected case is complete (or --dry-run); 1 when a case failed or was
left incomplete; 2 for a bad study file or command line (the message names the file and key).
Definitions and outputs: validation/study/README.md.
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
    os.execvp(_python[0], _python + ["-m", "validation.study.run_study"] + sys.argv[1:])

import argparse
import os
import sys
import tempfile

try:
    from validation.study import overrides, pipeline, studyfile, tools as toolsmod
except ImportError as err:
    sys.exit(f"run_study.py: {err}: run with Debian's /usr/bin/python3 (python3-numpy, "
             "python3-h5py, python3-matplotlib)")


def _derived_scenes(study, tools, chosen, args):
    """Step 0: writes (not in a dry run) and checks the derived scenes of the chosen cases.
    Returns an exit status to stop with, or None to go on."""
    derived = [c for c in chosen if c.overrides]
    check = tools.sph and (not args.no_runs or args.write_scenes)
    problems = []
    if derived and args.dry_run and not args.write_scenes:
        if check:
            with tempfile.TemporaryDirectory(prefix="run_study-scenes-") as tmp:
                problems = overrides.validate(study, derived, tools.sph, tmp)
    elif derived:
        # Every case's derived scene is written (cheap), not only the chosen ones': the theory
        # step reads the scene of every case, --only or not.
        overrides.write_scenes([c for c in study.cases if c.overrides], log=print)
        if check:
            problems = overrides.validate(study, derived, tools.sph)
    if problems:
        print("run_study.py: invalid study file (a derived scene refused by sph validate):\n"
              + "\n".join(problems), file=sys.stderr)
        return 2
    if derived:
        print(f"derived scenes: {len(derived)} " + (
            f"valid (sph validate {tools.sph})" if check else
            "not checked (sph not found)" if not tools.sph else "not checked (--no-runs)")
            + ("" if args.dry_run and not args.write_scenes else
               f", in {os.path.join(study.output_root, 'scenes')}"))
    if args.write_scenes:
        for c in derived:
            print(f"  {c.name:36s} {c.scene_path}")
        return 0
    return None


def main(argv=None):
    ap = argparse.ArgumentParser(prog="run_study.py", description=__doc__.split("\n")[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__[__doc__.index("Steps"):])
    ap.add_argument("study", metavar="STUDY.yaml")
    ap.add_argument("--engine", choices=studyfile.ENGINES,
                    help="override the study file's engine")
    ap.add_argument("--only", nargs="+", metavar="CASE", help="only these cases")
    ap.add_argument("--dry-run", action="store_true",
                    help="say what would be run and analysed; run nothing")
    ap.add_argument("--rerun", action="store_true",
                    help="remove and re-run failed, crashed, incomplete or stale runs")
    ap.add_argument("--write-scenes", action="store_true",
                    help="write the derived scenes (OUTPUT_ROOT/scenes/CASE.yaml), check them "
                    "with sph validate, and stop")
    ap.add_argument("--reanalyze", action="store_true", help="re-run analyze_run.py")
    ap.add_argument("--threads", type=int, help="sph run --threads N (default: the study's)")
    ap.add_argument("--output-root", help="override the study file's output_root")
    ap.add_argument("--build-dir", help="CMake build directory (default: build/ of the "
                    "repository) holding app/sph and validation/theory/sph-theory")
    ap.add_argument("--sph", help="the sph executable (default: BUILD_DIR/app/sph)")
    ap.add_argument("--sph-theory", help="the sph-theory executable (default: "
                    "BUILD_DIR/validation/theory/sph-theory)")
    ap.add_argument("--no-runs", action="store_true", help="skip step 1 (runs)")
    ap.add_argument("--no-analysis", action="store_true", help="skip step 2 (analyze_run.py)")
    ap.add_argument("--no-theory", action="store_true", help="skip step 3 (results.json)")
    args = ap.parse_args(argv)

    try:
        study = studyfile.load_study(args.study, os.path.abspath(args.output_root)
                                     if args.output_root else None)
    except studyfile.StudyError as err:
        print(f"run_study.py: invalid study file:\n{err}", file=sys.stderr)
        return 2
    try:
        tools = toolsmod.find_tools(args.build_dir, args.sph, args.sph_theory)
        chosen = pipeline.selected(study, args.only)
    except (FileNotFoundError, KeyError) as err:
        print(f"run_study.py: {err.args[0] if err.args else err}", file=sys.stderr)
        return 2
    only = [c.name for c in chosen]
    print(f"study '{study.name}' ({study.file}): {len(chosen)} case(s), output root "
          f"{study.output_root}, engine {args.engine or study.engine}")
    rc = _derived_scenes(study, tools, chosen, args)
    if rc is not None:
        return rc
    failed = []
    if not args.no_runs:
        try:
            rep = pipeline.run_cases(study, tools, args.engine, only, args.rerun, args.dry_run,
                                     args.threads)
        except (FileNotFoundError, ValueError) as err:
            print(f"run_study.py: {err}", file=sys.stderr)
            return 1
        failed += [(n, d) for n, a, d in rep if a in ("failed", "skipped")]
    if not args.no_analysis:
        rep = pipeline.analyze_cases(study, only, args.reanalyze, args.dry_run)
        failed += [(n, "analysis: " + d) for n, a, d in rep if a == "failed"]
    if args.dry_run:
        width = max([28] + [len(c.name) for c in chosen])
        for c in chosen:
            st = pipeline.status_of(c)
            print(f"  {c.name:{width}s} {st.state:10s} {c.run_dir}")
        return 0
    if not args.no_theory:
        res = pipeline.postprocess(study, tools)
        fit = res.get("fit") or {}
        print(f"results: {os.path.join(study.study_dir, 'results.json')}")
        if fit.get("status") == "ok":
            f = fit["fit"]
            print(f"plate-sinkage fit: k_eq = {f['k_eq_n_per_m_pow_n_plus_2']:.4g} +- "
                  f"{f['k_eq_standard_error']:.2g} N/m^(n+2), n = {f['exponent_n']:.4f} +- "
                  f"{f['exponent_n_standard_error']:.2g} over "
                  f"{fit['window_m'][0] * 1e3:.1f}-{fit['window_m'][1] * 1e3:.1f} mm")
        elif study.fit is not None:
            print(f"plate-sinkage fit: {fit.get('status')}: {fit.get('reason', '')}")
        for name in only:
            c = res["cases"][name]
            row = c.get("row")
            if row:
                print(f"  {name:28s} peak F {row['peak_axial_force_n']:9.2f} N at "
                      f"{row['peak_axial_force_time_s'] * 1e3:7.2f} ms; max depth "
                      f"{row['max_penetration_depth_m'] * 1e3:7.2f} mm at "
                      f"{row['max_penetration_depth_time_s'] * 1e3:7.2f} ms")
            else:
                print(f"  {name:28s} {c['status']['state']}: {c['status']['reason']}")
    for c in chosen:
        st = pipeline.status_of(c)
        if not st.complete and all(n != c.name for n, _ in failed):
            failed.append((c.name, f"{st.state}: {st.reason}"))
    if failed:
        print("not complete:", file=sys.stderr)
        for n, d in failed:
            print(f"  {n}: {d}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
