"""Writing the derived scenes, validating them with `sph validate`, running the missing ones
with `sph run`, and the state of each run directory.

States of a run directory (docs/OUTPUTS.md: `sph run` writes summary.json last and only on
success; a failed run writes FAILED and renames its files *.incomplete):

  missing     no directory               -> run
  empty       an empty directory         -> run
  failed      FAILED present             -> reported; rerun only with --retry
  interrupted INTERRUPTED present (SIGINT/SIGTERM after a checkpoint) -> continued with
              `sph run --restart DIR` (its results are those of an uninterrupted run)
  running     RUNNING present            -> still running, or killed; with --retry continued
              with `sph run --restart DIR` (refused by sph while the run's lock is held),
              removed and rerun only when it has no checkpoint to continue from
  incomplete  no summary.json, or *.incomplete files -> rerun only with --retry
  stale       complete, but of another configuration (its scene file or its resolved scene
              differs from what the study asks now, or its summary.json engine.precision is not
              the precision the run asks) -> reported; rerun only with --rerun-stale
  complete    summary.json present, no FAILED, no RUNNING
"""

import glob
import json
import os
import sys

from verification.common import run_markers as markers
from verification.common import sph_runs, yaml_io

from . import plan as planmod

MISSING, EMPTY, FAILED, RUNNING, INCOMPLETE, STALE, COMPLETE, INTERRUPTED = (
    "missing", "empty", "failed", "running", "incomplete", "stale", "complete", "interrupted")


def _expected_matches(run, resolved):
    """Differences between a run's resolved scene and what the study asks of it (keys set by
    the study and the bed); [] when none."""
    from . import studyfile
    diffs = []
    checks = {}
    for kind in studyfile.KINDS.values():     # the keys ladders set, with their defaults
        key = kind["key"]
        if key is not None:
            v = planmod.get_path(run.scene_doc, key)
            checks[key] = kind["default"] if v is None else v
    checks.update(run.settings)
    checks["numerics.particle_spacing_m"] = run.dp
    checks["domain.bed_size_m"] = run.bed_snapped
    for key, want in checks.items():
        got = planmod.get_path(resolved, key)
        if not planmod._same(got, want):
            diffs.append(f"{key}: resolved {got!r}, study {want!r}")
    return diffs


def run_state(run, scene_text=None):
    """(state, reason) of a run directory; scene_text: the scene file the study asks for now."""
    d = run.run_dir
    if not os.path.isdir(d):
        return MISSING, "no run directory"
    if not os.listdir(d):
        return EMPTY, "empty directory"
    if markers.present(d, markers.FAILED):
        return FAILED, f"{markers.FAILED}: {markers.first_line(d, markers.FAILED)}"
    if markers.present(d, markers.INTERRUPTED) and not markers.present(d, markers.SUMMARY):
        reason = " ".join((markers.text(d, markers.INTERRUPTED) or "").split())[:160]
        resolved_path = markers.path(d, markers.RESOLVED_SCENE)
        if os.path.isfile(resolved_path):
            try:
                diffs = _expected_matches(run, yaml_io.load_file(resolved_path))
            except yaml_io.YamlError:
                diffs = []
            if diffs:
                return STALE, "interrupted, and its scene.resolved.yaml differs: " + \
                    "; ".join(diffs)
        return INTERRUPTED, f"{markers.INTERRUPTED} ({reason}): resumable with sph run --restart"
    if markers.present(d, markers.RUNNING):
        return RUNNING, f"{markers.RUNNING} present: still running, or it was killed"
    pattern = "*" + markers.INCOMPLETE_SUFFIX
    inc = glob.glob(os.path.join(d, pattern)) + glob.glob(os.path.join(d, "snapshots", pattern))
    if inc:
        return INCOMPLETE, f"{len(inc)} *.incomplete file(s)"
    try:
        doc = sph_runs.read_summary(d)
    except (OSError, json.JSONDecodeError) as err:
        return INCOMPLETE, f"summary.json unreadable ({err})"
    if doc is None:
        return INCOMPLETE, "no summary.json"
    got_name = (doc.get("scene") or {}).get("name") if isinstance(doc, dict) else None
    if got_name != run.scene_doc.get("name"):
        return STALE, (f"summary.json is of scene '{got_name}', the study asks for "
                       f"'{run.scene_doc.get('name')}'")
    if run.precision is not None:
        got = (doc.get("engine") or {}).get("precision")
        if got != run.precision:
            return STALE, (f"summary.json engine.precision is {got or 'missing'}, the study asks "
                           f"for {run.precision}")
    if scene_text is not None and os.path.isfile(run.scene_path):
        try:
            on_disk = yaml_io.load_file(run.scene_path)
        except yaml_io.YamlError:
            on_disk = None
        if on_disk != run.scene_doc:
            return STALE, (f"{os.path.basename(run.scene_path)} differs from the scene the "
                           "study asks for now")
    resolved_path = markers.path(d, markers.RESOLVED_SCENE)
    if os.path.isfile(resolved_path):
        try:
            resolved = yaml_io.load_file(resolved_path)
        except yaml_io.YamlError as err:
            return INCOMPLETE, f"scene.resolved.yaml unreadable ({err})"
        diffs = _expected_matches(run, resolved)
        if diffs:
            return STALE, "scene.resolved.yaml differs: " + "; ".join(diffs)
    return COMPLETE, "summary.json present"


def write_scenes(plan, only=None):
    """Writes each run's scene file (beside its run directory) unless the run is complete or
    stale (whose scene file documents what was run). Returns {label: scene text}."""
    texts = {}
    for label, run in plan.runs.items():
        if only is not None and label not in only:
            continue
        text = planmod.scene_text(plan, run)
        texts[label] = text
        state, _ = run_state(run, None)
        if state in (COMPLETE, STALE, RUNNING):
            continue
        os.makedirs(os.path.dirname(run.scene_path), exist_ok=True)
        with open(run.scene_path, "w", encoding="utf-8") as f:
            f.write(text)
    return texts


def has_checkpoint(run_dir):
    return bool(glob.glob(os.path.join(run_dir, "checkpoints", "checkpoint_*.h5")))


def run_command(sph, run, threads=None, restart=False):
    """The command line of a run: `sph run SCENE -o DIR --engine E [--precision P] -q`, with
    --precision only where the run has one to pass (Run.precision_option: never on the CPU
    engine); or, restart, `sph run --restart DIR -q`, which continues an unfinished run with the
    engine and precision that wrote its checkpoint."""
    if restart:
        cmd = [sph, "run", "--restart", run.run_dir, "-q"]
    else:
        cmd = [sph, "run", run.scene_path, "-o", run.run_dir, "--engine", run.engine]
        if run.precision_option is not None:
            cmd += ["--precision", run.precision_option]
        cmd.append("-q")
    if threads is not None:
        cmd += ["--threads", str(threads)]
    return cmd


def run_one(sph, run, threads=None, timeout_s=None, log=print, restart=False):
    """Runs run_command(...); output to the run's log file (appended to on a restart). Returns
    the return code (None on timeout)."""
    os.makedirs(os.path.dirname(run.run_dir), exist_ok=True)
    cmd = run_command(sph, run, threads, restart)
    try:
        done = sph_runs.run_logged(cmd, run.log_path, timeout_s=timeout_s, append=restart,
                                   tool="converge.py", log=log)
    except KeyboardInterrupt:
        log(f"    interrupted: {run.label} stopped at a checkpoint; rerun to continue it")
        raise
    log(f"    finished in {done.wall_s:.1f} s, exit status {done.returncode}")
    return done.returncode


def execute(plan, sph, threads=None, retry=False, rerun_stale=False, dry_run=False,
            log=print, only=None):
    """Generates the scenes, validates all of them (before running any), and runs the missing
    ones. Returns a dict label -> (state, reason) after running, and a list of problems
    (invalid scenes, failed runs)."""
    study = plan.study
    texts = write_scenes(plan, only)
    problems = []
    todo = []
    for label, run in plan.runs.items():
        if only is not None and label not in only:
            continue
        state, reason = run_state(run, texts[label])
        if state == COMPLETE:
            continue
        if state in (FAILED, RUNNING, INCOMPLETE) and not retry:
            hint = ("continue it with --retry (sph run --restart)" if state == RUNNING
                    else "rerun with --retry")
            problems.append(f"{label}: {state} ({reason}); {hint}")
            continue
        if state == STALE and not rerun_stale:
            problems.append(f"{label}: stale ({reason}); remove {run.run_dir} or rerun with "
                            "--rerun-stale")
            continue
        todo.append((label, run, state))
    # Validate every scene first: a bad configuration is found before hours of runs.
    invalid = []
    for label, run, state in todo:
        if state == STALE:
            with open(run.scene_path, "w", encoding="utf-8") as f:
                f.write(texts[label])
        ok, msg = sph_runs.validate_scene(sph, run.scene_path)
        if not ok:
            invalid.append(f"{label}: sph validate {run.scene_path}:\n    " +
                           msg.replace("\n", "\n    "))
    if invalid:
        return None, problems + invalid
    if dry_run:
        for label, run, state in todo:
            log(f"  would run {label} ({state}) on engine {run.engine}" +
                (f", precision {run.precision}" if run.precision else ""))
        return {}, problems
    for i, (label, run, state) in enumerate(todo, 1):
        if state in (MISSING, EMPTY):
            now, why = run_state(run, texts[label])   # another process may have started it
            if now not in (MISSING, EMPTY):
                log(f"[{i}/{len(todo)}] {label}: skipped, it is now {now} ({why})")
                if now != COMPLETE:
                    problems.append(f"{label}: {now} ({why}), started elsewhere meanwhile")
                continue
        log(f"[{i}/{len(todo)}] {label} (was {state})")
        nthreads = threads if threads is not None else study.threads
        if state in (INTERRUPTED, RUNNING) and has_checkpoint(run.run_dir):
            rc = run_one(sph, run, threads=nthreads, timeout_s=study.timeout_s, log=log,
                         restart=True)
            if rc == sph_runs.EXIT_BAD_INPUT and state == RUNNING:
                problems.append(f"{label}: sph run --restart refused it (still running, or "
                                f"see {run.log_path}); left as it is")
                continue
        else:
            if state in (FAILED, RUNNING, INCOMPLETE, STALE, INTERRUPTED):
                sph_runs.remove_run_directory(run.run_dir)
            rc = run_one(sph, run, threads=nthreads, timeout_s=study.timeout_s, log=log)
        new_state, reason = run_state(run, texts[label])
        if new_state != COMPLETE:
            tail = ""
            try:
                with open(run.log_path, encoding="utf-8", errors="replace") as f:
                    tail = "".join(f.readlines()[-5:]).strip()
            except OSError:
                pass
            problems.append(f"{label}: {new_state} after sph run (exit status {rc}): {reason}"
                            + (f"\n    {tail}" if tail else ""))
    states = {label: run_state(run, texts.get(label)) for label, run in plan.runs.items()}
    return states, problems


def log_stderr(msg):
    print(msg, file=sys.stderr)
