"""The files by which `sph run` tells a reader what state its run directory is in: one list for
every tool (the names core/include/sph/io/run_directory.hpp writes; docs/OUTPUTS.md).

  RUNNING       while the run goes (pid, host, start); left behind by a killed or crashed run
  FAILED        after a failure: the reason (first line), `stop_reason WORD`, the time; the
                result files INCOMPLETE_ON_FAILURE are then renamed `<name>.incomplete`
  INTERRUPTED   after SIGINT/SIGTERM and a checkpoint: resumable with `sph run --restart`
  summary.json  written last, and only on success

Standard library only.
"""

import os

RUNNING = "RUNNING"
FAILED = "FAILED"
INTERRUPTED = "INTERRUPTED"
MARKERS = (RUNNING, FAILED, INTERRUPTED)
SUMMARY = "summary.json"
RESOLVED_SCENE = "scene.resolved.yaml"
SPACE_RESERVE = ".space-reserve"
INCOMPLETE_SUFFIX = ".incomplete"
#: renamed `<name>.incomplete` when a run fails (RunDirectory::kIncompleteOnFailure)
INCOMPLETE_ON_FAILURE = ("timeseries.csv", "timeseries.h5", "snapshots.xdmf", SUMMARY)
#: files that only `sph run` writes in a run directory: a directory holding none of them is not
#: a run directory (and a tool never removes it)
RUN_FILES = (RESOLVED_SCENE, RUNNING, FAILED, INTERRUPTED, SUMMARY, "timeseries.csv",
             "timeseries.csv" + INCOMPLETE_SUFFIX)


def path(run_dir, name):
    """The path of marker (or file) `name` in run_dir."""
    return os.path.join(run_dir, name)


def present(run_dir, name):
    return os.path.exists(os.path.join(run_dir, name))


def is_run_directory(run_dir):
    """True when run_dir holds one of RUN_FILES."""
    return any(present(run_dir, m) for m in RUN_FILES)


def first_line(run_dir, name):
    """The first line of a marker (its reason), stripped; '(unreadable)' if it cannot be read."""
    try:
        with open(os.path.join(run_dir, name), encoding="utf-8", errors="replace") as f:
            return f.readline().strip()
    except OSError:
        return "(unreadable)"


def text(run_dir, name):
    """The whole text of a marker; None when absent or unreadable."""
    try:
        with open(os.path.join(run_dir, name), encoding="utf-8", errors="replace") as f:
            return f.read()
    except OSError:
        return None


def stop_reason(marker_text):
    """The WORD of a marker's `stop_reason WORD` line, or None."""
    for line in (marker_text or "").splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0] == "stop_reason":
            return parts[1]
    return None
