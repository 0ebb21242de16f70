"""Completeness of a run directory written by `sph run -o DIR` (docs/OUTPUTS.md).

States, checked in this order:
  missing     no directory
  empty       an empty directory (sph run may write into it)
  failed      a FAILED file (its first line is the reason)
  running     a RUNNING file: still running, or crashed/killed without a FAILED file
  incomplete  result files named *.incomplete, or no summary.json, or a summary.json that is
              not valid JSON
  stale       complete, but of another scene: summary.json's scene name is not the study
              case's, or (with expected_scene) scene.resolved.yaml differs from the case's
              scene in a key the study uses (scenes.differences)
  complete    summary.json readable, no FAILED, no RUNNING, no *.incomplete

`sph run` writes summary.json last (atomically) and only on success, so summary.json with no
FAILED/RUNNING means a finished run.
"""

import dataclasses
import glob
import json
import os
import shutil

from verification.common import run_markers as markers

MISSING, EMPTY, FAILED, RUNNING, INCOMPLETE, STALE, COMPLETE = (
    "missing", "empty", "failed", "running", "incomplete", "stale", "complete")


@dataclasses.dataclass
class RunStatus:
    state: str
    path: str
    reason: str = ""

    @property
    def complete(self):
        return self.state == COMPLETE

    @property
    def needs_run(self):
        """True when `sph run` may simply be started (nothing there yet)."""
        return self.state in (MISSING, EMPTY)


def run_status(run_dir, expected_scene_name=None, expected_scene=None):
    """RunStatus of run_dir (see the module docstring); expected_scene: a scenes.Scene."""
    if not os.path.isdir(run_dir):
        return RunStatus(MISSING, run_dir, "no run directory")
    if not os.listdir(run_dir):
        return RunStatus(EMPTY, run_dir, "empty directory")
    if markers.present(run_dir, markers.FAILED):
        reason = markers.first_line(run_dir, markers.FAILED)
        return RunStatus(FAILED, run_dir, f"{markers.FAILED}: {reason}")
    if markers.present(run_dir, markers.RUNNING):
        return RunStatus(RUNNING, run_dir,
                         f"{markers.RUNNING} present: still running, or it crashed")
    pattern = "*" + markers.INCOMPLETE_SUFFIX
    incomplete = sorted(glob.glob(os.path.join(run_dir, pattern)) +
                        glob.glob(os.path.join(run_dir, "snapshots", pattern)))
    if incomplete:
        return RunStatus(INCOMPLETE, run_dir,
                         f"{len(incomplete)} *.incomplete file(s), e.g. "
                         f"{os.path.basename(incomplete[0])}")
    summary = os.path.join(run_dir, markers.SUMMARY)
    if not os.path.isfile(summary):
        return RunStatus(INCOMPLETE, run_dir, "no summary.json")
    try:
        with open(summary, encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, json.JSONDecodeError) as err:
        return RunStatus(INCOMPLETE, run_dir, f"summary.json unreadable ({err})")
    if expected_scene_name is not None:
        got = (doc.get("scene") or {}).get("name") if isinstance(doc, dict) else None
        if got != expected_scene_name:
            return RunStatus(STALE, run_dir, f"summary.json is of scene '{got}', the study "
                             f"case's scene is '{expected_scene_name}'")
    if expected_scene is not None:
        from . import scenes
        resolved = os.path.join(run_dir, markers.RESOLVED_SCENE)
        try:
            diff = scenes.differences(expected_scene, scenes.load_scene(resolved))
        except scenes.SceneError as err:
            return RunStatus(INCOMPLETE, run_dir, f"scene.resolved.yaml unreadable ({err})")
        if diff:
            return RunStatus(STALE, run_dir, "scene.resolved.yaml differs from the case's scene "
                             f"{expected_scene.path} in " + ", ".join(diff))
    return RunStatus(COMPLETE, run_dir, "summary.json present")


def is_run_directory(run_dir):
    """True when run_dir holds one of the files only `sph run` writes (run_markers.RUN_FILES)."""
    return markers.is_run_directory(run_dir)


def remove_run_directory(run_dir):
    """Removes a previous run's directory before a --rerun. Refuses (ValueError) a directory
    that does not look like one `sph run` wrote, so that a wrong output_root cannot delete
    unrelated files."""
    if not os.path.isdir(run_dir):
        return
    if os.listdir(run_dir) and not is_run_directory(run_dir):
        raise ValueError(f"{run_dir}: not removed: it holds none of "
                         f"{', '.join(markers.RUN_FILES)}, so it is not a run directory")
    shutil.rmtree(run_dir)
