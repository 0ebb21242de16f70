"""stability.py COMMAND [options]: the stability stress tests of issue 5, part 3.

Commands: cfl, bed, impact, tension (one study each), all (the four in turn).
Exit status: 0 every check passed; 1 a check failed; 2 bad arguments, an invalid scene or no
sph; 77 no sph executable with --skip-if-no-sph (ctest's SKIP_RETURN_CODE).
"""

import argparse
import os
import sys

from verification.common import REPO_ROOT, sph_runs

from . import plots, report, scenes, studies

SKIP = 77


def _floats(text):
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a comma-separated list of numbers: {text!r}")


def parser():
    p = argparse.ArgumentParser(prog="stability.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("command", choices=("cfl", "bed", "impact", "tension", "all"))
    p.add_argument("--sph", help="the sph executable (default: $SPH_EXECUTABLE, "
                                 "build/app/sph, sph on PATH)")
    p.add_argument("--skip-if-no-sph", action="store_true",
                   help="exit 77 (skipped) when there is no sph executable")
    p.add_argument("--root", default=REPO_ROOT, help="repository root (scene paths are "
                                                     "relative to it)")
    p.add_argument("--output-root", default=None,
                   help="where the runs and results go (default: <root>/runs/stability)")
    p.add_argument("--threads", type=int, default=None, help="sph run --threads")
    p.add_argument("--timeout-s", type=float, default=None, help="wall-clock limit per run")
    p.add_argument("--fresh", action="store_true", help="rerun every run (else complete runs "
                                                         "of the same scene are reused)")
    p.add_argument("--no-plots", action="store_true")
    p.add_argument("--scene", action="append", default=None,
                   help="scene file(s) instead of the study's default (repeatable; cfl, "
                        "impact: several; bed, tension: one)")
    p.add_argument("--ladder", type=_floats, default=list(studies.DEFAULT_CFL_LADDER),
                   help="cfl: the CFL values of the ladder (default %(default)s); values above "
                        "the loader's limit are dropped and the limit is added")
    p.add_argument("--tolerance", type=float, default=studies.DEFAULT_CFL_TOLERANCE,
                   help="cfl: bisection stops when the bracket is narrower (default %(default)s)")
    p.add_argument("--reference-cfl", type=float, default=None,
                   help="cfl: the reference run's CFL number (default: half the smallest "
                        "ladder value)")
    p.add_argument("--integrator", action="append", default=None,
                   help="cfl: only these integrators (default: every value the loader allows)")
    p.add_argument("--min-stable-cfl", type=float, default=0.2,
                   help="cfl: the check: the largest stable factor is at least this "
                        "(default %(default)s, the scene format's default cfl_number)")
    return p


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    args = parser().parse_args(argv)
    root = os.path.abspath(args.root)
    try:
        sph = sph_runs.find_sph(args.sph, root)
    except sph_runs.RunnerError as err:
        print(f"stability.py: {err}", file=sys.stderr)
        return SKIP if args.skip_if_no_sph else 2
    output_root = os.path.abspath(args.output_root or os.path.join(root, "runs", "stability"))
    log = (lambda m: print(m, flush=True))
    ctx = studies.Context(sph, root, output_root, threads=args.threads,
                          timeout_s=args.timeout_s, fresh=args.fresh, log=log)
    commands = ("cfl", "bed", "impact", "tension") if args.command == "all" else (args.command,)
    if args.scene and args.command == "all":
        print("stability.py: --scene needs one study, not 'all'", file=sys.stderr)
        return 2
    failed = []
    for cmd in commands:
        log(f"== stability study '{cmd}' (runs under {output_root}/{cmd})")
        try:
            if cmd == "cfl":
                res = studies.cfl(ctx, args.scene, ladder=args.ladder, tolerance=args.tolerance,
                                  integrators=args.integrator, min_expected=args.min_stable_cfl,
                                  reference_cfl=args.reference_cfl)
            elif cmd == "bed":
                res = studies.bed(ctx, args.scene[0] if args.scene else None)
            elif cmd == "impact":
                res = studies.impact(ctx, args.scene)
            else:
                res = studies.tension(ctx, args.scene[0] if args.scene else None)
        except (scenes.SceneError, sph_runs.RunnerError, OSError) as err:
            print(f"stability.py: {cmd}: {err}", file=sys.stderr)
            return 2
        out_dir = os.path.join(output_root, cmd)
        report.write(res, out_dir, report.provenance(ctx, [sys.argv[0]] + list(argv)), root,
                     output_root)
        if not args.no_plots:
            try:
                for f in plots.draw(res, out_dir):
                    log(f"  figure {os.path.join(out_dir, f)}")
            except ImportError as err:
                log(f"  no figures: {err}")
        for c in res["checks"]:
            log(f"  [{'PASS' if c['pass'] else 'FAIL'}] {c['name']}: measured "
                f"{c['measured']}, bound {c['bound']}")
        log(f"  results: {os.path.join(out_dir, 'results.md')} (.json, .csv)")
        if not studies.all_pass(res):
            failed.append(cmd)
    if failed:
        print(f"stability.py: checks failed in: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0
