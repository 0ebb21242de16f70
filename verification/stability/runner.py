"""Running `sph run` and classifying what it left (docs/OUTPUTS.md).

Outcomes of one run:
  complete   exit 0, summary.json present
  watchdog   exit 5 (or, for a run found on disk, FAILED saying the simulation became
             unstable): the engine's watchdog stopped it at a NaN/Inf or a runaway speed
  failed     any other FAILED / non-zero exit
  invalid    exit 2 (bad input; nothing run)
  timeout    killed by this tool's wall-clock limit (SIGINT, then SIGKILL)

A run directory is `<dir>/<label>/`, its scene `<dir>/<label>.yaml` beside it, sph's output
`<dir>/<label>.log` and its exit status `<dir>/<label>.rc`. A complete run whose scene file is
the one asked for now is reused; anything else is removed and run again.
"""

import os

from verification.common import run_markers as markers
from verification.common import sph_runs

from . import snapshots

COMPLETE, WATCHDOG, FAILED, INVALID, TIMEOUT, MISSING = (
    "complete", "watchdog", "failed", "invalid", "timeout", "missing")
# The .rc file of a run stopped by the wall-clock limit: sph's own exit status then (4,
# interrupted) would not say that it was this tool that stopped it.
TIMEOUT_RC = -9999
# The wall-clock limit's SIGINT gives sph this long to write its checkpoint; a Ctrl-C waits
# for it as long as it takes (a second Ctrl-C stops sph at once).
TIMEOUT_GRACE_S = 120


class Run:
    def __init__(self, directory, label):
        self.label = label
        self.run_dir = os.path.join(directory, label)
        self.scene_path = os.path.join(directory, label + ".yaml")
        self.log_path = os.path.join(directory, label + ".log")
        self.rc_path = os.path.join(directory, label + ".rc")


def _read_rc(run):
    try:
        with open(run.rc_path, encoding="utf-8") as f:
            return int(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def outcome(run):
    """(outcome, reason) of a run directory as it is on disk."""
    d = run.run_dir
    if not os.path.isdir(d):
        return MISSING, "no run directory"
    rc = _read_rc(run)
    failed = snapshots.read_failed(d)
    if failed is not None:
        first = failed.splitlines()[0] if failed else ""
        if rc == sph_runs.EXIT_WATCHDOG or "became unstable" in first:
            return WATCHDOG, first
        return FAILED, first
    if rc == TIMEOUT_RC:
        return TIMEOUT, "stopped by the wall-clock limit"
    if rc == sph_runs.EXIT_BAD_INPUT:
        return INVALID, "sph refused the scene"
    if os.path.isfile(markers.path(d, markers.SUMMARY)) and \
            not markers.present(d, markers.RUNNING) and not markers.present(d, markers.INTERRUPTED):
        return COMPLETE, f"{markers.SUMMARY} present"
    return FAILED, f"no {markers.SUMMARY} (exit status {rc})"


def ensure(sph, run, scene_text, threads=None, timeout_s=None, fresh=False, log=print):
    """Runs `sph run` for the scene unless a finished run of exactly this scene is there
    (complete or watchdog: both are results); returns (outcome, reason, wall seconds of this
    invocation or None when reused)."""
    same = False
    if os.path.isfile(run.scene_path):
        with open(run.scene_path, encoding="utf-8") as f:
            same = f.read() == scene_text
    if same and not fresh:
        state, why = outcome(run)
        if state in (COMPLETE, WATCHDOG):
            log(f"  {run.label}: {state} (reused: {why})")
            return state, why, None
    sph_runs.remove_run_directory(run.run_dir)
    os.makedirs(os.path.dirname(run.scene_path), exist_ok=True)
    with open(run.scene_path, "w", encoding="utf-8") as f:
        f.write(scene_text)
    cmd = [sph, "run", run.scene_path, "-o", run.run_dir, "--engine", "cpu", "-q"]
    if threads:
        cmd += ["--threads", str(threads)]
    done = sph_runs.run_logged(cmd, run.log_path, timeout_s=timeout_s, tool="stability.py",
                               grace_s=TIMEOUT_GRACE_S, interrupt_grace_s=None, log=log)
    rc = TIMEOUT_RC if done.timed_out else done.returncode
    wall = done.wall_s
    with open(run.rc_path, "w", encoding="utf-8") as f:
        f.write(f"{rc}\n")
    state, why = outcome(run)
    log(f"    {state} in {wall:.1f} s (exit status {rc}){'' if state == COMPLETE else ': ' + why}")
    return state, why, wall
