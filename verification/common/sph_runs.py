"""Running the `sph` program as a subprocess and reading what it leaves in a run directory
(docs/OUTPUTS.md), for the Python tools under verification/ that drive it: convergence
(verification.convergence) and stability (verification.stability).

One copy, so that the tools find sph, stop it on a wall-clock limit or a Ctrl-C, read its
exit statuses and tell a run directory from anything else in the same way. What each tool
makes of a run (its states, its reuse rules, what it logs) stays in its own runner.
"""

import collections
import json
import os
import shutil
import signal
import subprocess
import time

from . import run_markers as markers

# Exit statuses of `sph run` (docs/OUTPUTS.md, "Exit status of `sph run`").
EXIT_BAD_INPUT = 2      # bad input or a refused restart: nothing run, nothing changed
EXIT_WATCHDOG = 5       # stopped by the watchdog (FAILED says where)


# How long sph may take, after SIGINT, to write its checkpoint and INTERRUPTED before it is
# killed.
DEFAULT_GRACE_S = 300


class RunnerError(RuntimeError):
    pass


def find_sph(explicit=None, root=None):
    """The sph executable: --sph PATH (explicit), $SPH_EXECUTABLE, <root>/build/app/sph, or
    sph on PATH."""
    candidates = []
    if explicit:
        candidates.append(explicit)
    elif os.environ.get("SPH_EXECUTABLE"):
        candidates.append(os.environ["SPH_EXECUTABLE"])
    else:
        if root:
            candidates.append(os.path.join(root, "build", "app", "sph"))
        on_path = shutil.which("sph")
        if on_path:
            candidates.append(on_path)
    for c in candidates:
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return os.path.abspath(c)
    raise RunnerError("no sph executable: looked for " + (", ".join(candidates) or "nothing") +
                      " (build it, or pass --sph PATH or set SPH_EXECUTABLE)")


def is_run_directory(d):
    """True when d holds one of the files only `sph run` writes (run_markers.RUN_FILES)."""
    return markers.is_run_directory(d)


def remove_run_directory(d):
    """Removes a run directory written by sph run (or an empty directory); refuses anything
    else, so that a wrong --output-root cannot delete someone's files."""
    if not os.path.isdir(d):
        return
    if os.listdir(d) and not is_run_directory(d):
        raise RunnerError(f"{d}: not removed: it holds none of {', '.join(markers.RUN_FILES)}, so it "
                          "is not a run directory")
    shutil.rmtree(d)


def validate_scene(sph, scene_path, timeout_s=300):
    """(ok, message) of `sph validate SCENE --engine none`: its output, or why it could not run.
    The scene's own checks only: a study plans runs for machines other than this one, and each
    run checks its engine's memory when it starts."""
    try:
        p = subprocess.run([sph, "validate", scene_path, "--engine", "none"], capture_output=True, text=True,
                           timeout=timeout_s)
    except (OSError, subprocess.TimeoutExpired) as err:
        return False, f"sph validate could not run: {err}"
    return p.returncode == 0, (p.stdout + p.stderr).strip()


def read_summary(run_dir):
    """summary.json of a run directory as a dict; None when there is none (sph run writes it
    last, and only on success). A summary.json that cannot be read raises (OSError,
    json.JSONDecodeError)."""
    path = os.path.join(run_dir, markers.SUMMARY)
    if not os.path.isfile(path):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def stop(process, grace_s=DEFAULT_GRACE_S):
    """SIGINT to a running sph (it then writes a checkpoint and INTERRUPTED, so the run can be
    continued with `sph run --restart`), up to grace_s for it to exit (None: as long as it
    takes), then SIGKILL. Returns its exit status."""
    if process.poll() is None:
        try:
            process.send_signal(signal.SIGINT)
        except OSError:
            pass
    try:
        return process.wait(timeout=grace_s)
    except subprocess.TimeoutExpired:
        process.kill()
        return process.wait()


# How one `sph` invocation ended: its exit status (after the SIGINT when timed_out) and its
# wall time in seconds.
Finished = collections.namedtuple("Finished", "returncode timed_out wall_s")


def run_logged(cmd, log_path, timeout_s=None, append=False, tool="sph_runs",
               grace_s=DEFAULT_GRACE_S, interrupt_grace_s=DEFAULT_GRACE_S, log=print):
    """Runs cmd (an `sph` command line) with its stdout and stderr in log_path, after a line
    `$ cmd` (appended to the log with append, as a continued run does); the command is shown
    through log too. Past timeout_s seconds sph is stopped (stop(), grace_s) and a line
    naming the tool that stopped it goes to the log. A Ctrl-C here reaches sph as well (the
    same process group): it is given interrupt_grace_s to write its checkpoint, then the
    KeyboardInterrupt goes on. Returns a Finished."""
    log("  $ " + " ".join(cmd))
    t0 = time.monotonic()
    timed_out = False
    with open(log_path, "a" if append else "w", encoding="utf-8") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        p = subprocess.Popen(cmd, stdout=f, stderr=subprocess.STDOUT)
        try:
            rc = p.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            f.write(f"\n{tool}: timeout after {timeout_s} s: SIGINT sent\n")
            f.flush()
            timed_out = True
            rc = stop(p, grace_s)
        except KeyboardInterrupt:
            stop(p, interrupt_grace_s)
            raise
    return Finished(rc, timed_out, time.monotonic() - t0)
