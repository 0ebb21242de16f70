"""Command line of converge.py and pareto.py (see verification/convergence/README.md).

Exit status: 0 success; 1 a check failed, a run failed or is missing, or no run meets the
tolerance; 2 an invalid study file or invalid arguments.
"""

import argparse
import os
import sys

from verification.common import sph_runs

from . import pareto_front as paretomod
from . import plan as planmod
from . import plots, report, results, runner, studyfile

COMMANDS = ("all", "plan", "run", "analyze", "check", "pareto", "cheapest")
_HELP = {
    "all": "generate and validate the scenes, run the missing ones, analyse, draw, write the "
           "Pareto front (the default)",
    "plan": "list the runs of the study and their states (nothing is run)",
    "run": "generate and validate the scenes and run the missing ones (no analysis)",
    "analyze": "analyse and draw the existing runs (nothing is run)",
    "check": "run what is missing (unless --no-run), analyse, and check the study file's "
             "expectations: exit status 1 when one fails",
    "pareto": "write the run-time/error Pareto front of the existing runs to the results folder",
    "cheapest": "print the cheapest existing run whose error meets --tolerance",
}


def _parser(prog, default_command):
    p = argparse.ArgumentParser(
        prog=prog, formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Convergence studies of sph runs: observed order, Richardson extrapolation, "
                    "GCI (Roache; Celik et al. 2008), sensitivity, and run time against error.",
        epilog="commands:\n" + "\n".join(f"  {c:9s} {_HELP[c]}" for c in COMMANDS) +
               f"\n\nWith no command: {default_command}.")
    p.add_argument("study", help="study file (YAML), e.g. data/studies/convergence-ci.yaml")
    p.add_argument("--sph", help="the sph executable (default: $SPH_EXECUTABLE, "
                   "build/app/sph, sph on PATH)")
    p.add_argument("--engine", choices=studyfile.ENGINES,
                   help="engine of the runs (overrides the study file's engine)")
    p.add_argument("--threads", type=int, help="CPU threads per run (sph run --threads)")
    p.add_argument("--output-root", help="where the runs and the analysis go (overrides "
                   "output_root)")
    p.add_argument("--results-dir", help="where the Pareto front goes (overrides results_dir)")
    p.add_argument("--retry", action="store_true",
                   help="remove and rerun failed, interrupted and incomplete runs")
    p.add_argument("--fresh", action="store_true",
                   help="remove the study's run directories first and run everything again")
    p.add_argument("--rerun-stale", action="store_true",
                   help="remove and rerun complete runs of another configuration")
    p.add_argument("--dry-run", action="store_true",
                   help="generate and validate the scenes, say what would run, run nothing")
    p.add_argument("--no-run", action="store_true", help="check: do not run missing runs")
    p.add_argument("--no-pareto", action="store_true", help="all: skip the Pareto front")
    p.add_argument("--no-plots", action="store_true", help="write the tables, not the figures")
    p.add_argument("--ladder", action="append",
                   help="run only the runs of this ladder (repeatable)")
    p.add_argument("--quantity", action="append", choices=list(studyfile.QUANTITIES),
                   help="pareto/cheapest: the quantity whose error counts (repeatable; "
                        "default: the largest error over the study's quantities)")
    p.add_argument("--cost", choices=list(paretomod.COSTS), default="wall_seconds",
                   help="pareto/cheapest: cost axis (default wall_seconds; particle_steps is "
                        "machine-independent)")
    p.add_argument("--tolerance", type=float,
                   help="relative error tolerance (0.05 = 5 %%) for cheapest (and drawn by "
                        "pareto)")
    return p


def _load(args):
    try:
        study = studyfile.load_study(args.study)
    except studyfile.StudyError as err:
        print(str(err), file=sys.stderr)
        sys.exit(2)
    if args.engine:
        study.engine = args.engine
    if args.output_root:
        study.output_root = os.path.abspath(args.output_root)
    if args.results_dir:
        study.results_dir = os.path.abspath(args.results_dir)
    try:
        plan = planmod.make_plan(study)
    except planmod.PlanError as err:
        print(str(err), file=sys.stderr)
        sys.exit(2)
    return study, plan


def _only(plan, ladders):
    if not ladders:
        return None
    labels = set()
    for name in ladders:
        if name not in plan.levels:
            print(f"{plan.study.path}: --ladder {name}: no such ladder (ladders: "
                  f"{', '.join(plan.levels)})", file=sys.stderr)
            sys.exit(2)
        labels.update(lv.run.label for lv in plan.levels[name])
    return labels


def _analysis_dir(study):
    return os.path.join(study.output_root, "analysis", study.name)


def cmd_plan(study, plan, args):
    print(f"study {study.name}: {len(plan.runs)} run(s) under "
          f"{os.path.relpath(study.output_root)}/runs/")
    for label, run in plan.runs.items():
        state, reason = runner.run_state(run)
        ladders = [n for n, lvs in plan.levels.items() if any(lv.run is run for lv in lvs)]
        snap = f", bed snapped {100 * run.bed_snap_change:.2g} %" if run.bed_snap_change else ""
        print(f"  {label:40s} {state:10s} engine {run.engine:4s} "
              f"{run.precision or 'default':7s} ladders {','.join(ladders)}"
              f"{snap}  ({reason})")
    return 0


def cmd_run(study, plan, args, log=print):
    try:
        sph = sph_runs.find_sph(args.sph, study.root)
    except sph_runs.RunnerError as err:
        print(f"converge.py: {err}", file=sys.stderr)
        return 2
    log(f"study {study.name}: {len(plan.runs)} run(s), sph = {sph}")
    if args.fresh and not args.dry_run:
        for label, run in plan.runs.items():
            if os.path.isdir(run.run_dir):
                log(f"  --fresh: removing {run.run_dir}")
                sph_runs.remove_run_directory(run.run_dir)
    states, problems = runner.execute(plan, sph, threads=args.threads, retry=args.retry,
                                      rerun_stale=args.rerun_stale, dry_run=args.dry_run,
                                      log=log, only=_only(plan, args.ladder))
    for p in problems:
        print(f"converge.py: {p}", file=sys.stderr)
    if states is None:
        print("converge.py: invalid scene(s): nothing was run", file=sys.stderr)
        return 2
    return 1 if problems else 0


def do_analyze(study, plan, log=print, draw=True):
    analysis = results.analyze(study, plan)
    checks = results.check_expectations(study, analysis) if study.expectations else []
    analysis["checks"] = [{"ok": ok, "message": msg} for ok, msg in checks]
    out = _analysis_dir(study)
    os.makedirs(out, exist_ok=True)
    figures = plots.draw_all(study, plan, analysis, out) if draw else []
    analysis["figures"] = [os.path.basename(f) for f in figures]
    report.write_json(study, analysis, os.path.join(out, "results.json"))
    report.write_csv(study, plan, analysis, os.path.join(out, "results.csv"))
    report.write_markdown(study, plan, analysis, checks, figures,
                          os.path.join(out, "results.md"))
    log(f"analysis: {os.path.relpath(out)}/results.md, results.json, results.csv, "
        f"{len(figures)} figure(s)")
    for ld in study.ladders:
        la = analysis["ladders"][ld.name]
        for q in study.quantities:
            qa = la["quantities"][q]
            ref = qa.get("refinement")
            if ref and ref.get("finest"):
                fin = ref["finest"]
                log(f"  {ld.name}/{q}: finest triplet {fin['convergence']}, p = "
                    f"{_f(fin['order'])}, f_ext = {_f(fin['extrapolated'])}, GCI_fine = "
                    f"{_pct(fin['gci_fine21'])}, GCI_32/(r^p GCI_21) = "
                    f"{_f(fin['asymptotic_ratio'])} (with the least-squares p: "
                    f"{_f(fin.get('asymptotic_ratio_fit_order'))}); least squares over "
                    f"{len(ref['levels'])} levels p = {_f((ref.get('fit') or {}).get('order'))}")
                for t in ref["triplets"][1:]:
                    log(f"    coarser triplet h1 = {t['h'][0]:.4g}: {t['convergence']}, p = "
                        f"{_f(t['order'])}")
            elif ref:
                log(f"  {ld.name}/{q}: {ref.get('note', 'no order')}")
            for v, r in (qa.get("refinement_per_value") or {}).items():
                if r.get("finest"):
                    log(f"  {ld.name}/{q} at {v}: {r['finest']['convergence']}, p = "
                        f"{_f(r['order'])}, f_ext = {_f(r['extrapolated'])}")
            sens = qa.get("sensitivity")
            if sens and ld.kind not in ("particle_spacing", "cfl_number"):
                log(f"  {ld.name}/{q}: spread {_pct(sens['relative_spread'])} against "
                    f"{results._key_text(sens['reference_value'])}")
    for ok, msg in checks:
        log(f"  {'PASS' if ok else 'FAIL'}: {msg}")
    return analysis, checks


def _f(x):
    return "none" if x is None else f"{x:.4g}"


def _pct(x):
    return "none" if x is None else f"{100 * x:.3g} %"


def cmd_pareto(study, plan, args, analysis=None, log=print):
    if analysis is None:
        analysis = results.analyze(study, plan)
    front, points, skipped, paths = paretomod.write_pareto(
        study, analysis, study.results_dir, args.quantity, args.cost, args.tolerance)
    log(f"pareto: {len(front)} of {len(points)} run(s) on the front; "
        f"{os.path.relpath(study.results_dir)}/pareto.md, pareto.csv, pareto.png, runs.csv, "
        "provenance.json")
    for p in front:
        log(f"  {p['label']:40s} {paretomod.COSTS[args.cost]} {p['cost']:.4g}  error "
            f"{100 * p['error']:.3g} %")
    if not points:
        for a, b in skipped[:5]:
            log(f"  not included: {a} ({b})")
    return 0 if points else 1


def cmd_cheapest(study, plan, args):
    if args.tolerance is None or not args.tolerance > 0:
        print("converge.py: cheapest needs --tolerance X (relative, e.g. 0.05)", file=sys.stderr)
        return 2
    analysis = results.analyze(study, plan)
    points, skipped = paretomod.build_points(study, analysis, args.quantity, args.cost)
    if not points:
        print("converge.py: no run has an error against a reference value: " +
              "; ".join(f"{a} ({b})" for a, b in skipped[:5]), file=sys.stderr)
        return 1
    best = paretomod.cheapest(points, args.tolerance)
    qs = args.quantity or study.quantities
    refs = analysis["reference"]
    for q in qs:
        r = refs[q]
        g = f", its GCI_fine {100 * r['gci_fine']:.3g} %" if r.get("gci_fine") else ""
        print(f"reference {q} = {r['value']:.6g} ({r['source']}{g})")
        if r.get("gci_fine") and args.tolerance < r["gci_fine"]:
            print(f"  warning: the tolerance {args.tolerance:g} is below the reference's own "
                  f"GCI ({r['gci_fine']:.3g}): errors that small are not resolved")
    if best is None:
        lowest = min(points, key=lambda p: p["error"])
        print(f"no run meets the tolerance {args.tolerance:g}; the most accurate is "
              f"{lowest['label']} with error {100 * lowest['error']:.3g} %")
        return 1
    print(f"cheapest run with error <= {args.tolerance:g}: {best['label']}")
    print(f"  {paretomod.COSTS[args.cost]}: {best['cost']:.6g}; particle-steps/s "
          f"{best['particle_steps_per_second']:.4g}; engine {best['engine']} "
          f"({best['precision']}) on {best['device']}")
    for q in qs:
        print(f"  {q}: {best['values'][q]:.6g}, error {100 * best['errors'][q]:.3g} %")
    print(f"  scene: {os.path.relpath(best['scene_file'])}")
    run = plan.runs[best["label"]]
    precision = f" --precision {run.precision_option}" if run.precision_option else ""
    print(f"  rerun: sph run {os.path.relpath(best['scene_file'])} --engine {run.engine}"
          f"{precision}")
    return 0


def main(argv=None, prog="converge.py", default_command="all"):
    try:
        return _main(argv, prog, default_command)
    except KeyboardInterrupt:
        print(f"{prog}: interrupted; run the same command again to continue", file=sys.stderr)
        return 130


def _main(argv, prog, default_command):
    argv = list(sys.argv[1:] if argv is None else argv)
    command = default_command
    if argv and argv[0] in COMMANDS:
        command = argv.pop(0)
    args = _parser(prog, default_command).parse_args(argv)
    study, plan = _load(args)
    if command == "plan":
        return cmd_plan(study, plan, args)
    if command == "run":
        return cmd_run(study, plan, args)
    if command == "analyze":
        do_analyze(study, plan, draw=not args.no_plots)
        return 0
    if command == "check":
        rc = 0
        if not args.no_run:
            rc = cmd_run(study, plan, args)
            if rc == 2:
                return 2
        _, checks = do_analyze(study, plan, draw=not args.no_plots)
        if not checks:
            print("converge.py: the study file has no expectations to check", file=sys.stderr)
            return 2
        failed = [m for ok, m in checks if not ok]
        if failed:
            print(f"converge.py: {len(failed)} of {len(checks)} expectation(s) failed",
                  file=sys.stderr)
            return 1
        print(f"converge.py: all {len(checks)} expectation(s) met")
        return rc
    if command == "pareto":
        return cmd_pareto(study, plan, args)
    if command == "cheapest":
        return cmd_cheapest(study, plan, args)
    # all
    rc = cmd_run(study, plan, args)
    if rc == 2 or args.dry_run:
        return rc
    analysis, checks = do_analyze(study, plan, draw=not args.no_plots)
    if not args.no_pareto:
        cmd_pareto(study, plan, args, analysis)
    if any(not ok for ok, _ in checks):
        return 1
    return rc
