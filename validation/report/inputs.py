"""The files the report reads beside results.json (run time series and summaries, theory
histories, plate-sinkage samples, analyze_run.py figures): where they are, and when one is
missing, a note naming the file and the command that makes it, for the page and for
make_report.py's warnings. results.json records its paths by result_paths' rule
(verification/common); they are resolved here against where the output root is now.
"""

import json
import os

from verification.common import result_paths
from validation.study import theory
from validation.study import timeseries as tsmod

from . import REPO_ROOT


class Missing(Exception):
    """An input file the report needs is not there (or cannot be read); str() says which and
    how to make it."""


class StudyFiles:
    def __init__(self, res, output_root):
        self.res = res
        self.output_root = os.path.abspath(output_root)
        self.recorded_root = (res.get("study") or {}).get("output_root")
        self.study_file = (res.get("study") or {}).get("file") or "STUDY.yaml"

    def path(self, recorded):
        """The file a path of results.json names, now."""
        return result_paths.resolved(recorded, self.recorded_root, self.output_root)

    def shown(self, path):
        """A path as the page and the warnings show it (relative to the repository root)."""
        return result_paths.recorded(path, REPO_ROOT)

    def _missing(self, path, what, how):
        return Missing(f"missing input {self.shown(path)} ({what}; make it: {how})")

    def _run_how(self, name):
        return f"run the case, a simulation: run_study.py {self.study_file} --only {name}"

    def run_dir(self, name):
        return self.path(self.res["cases"][name]["run_dir"])

    def series(self, name):
        """(TimeSeries, first body name) of a case's run; raises Missing."""
        path = os.path.join(self.run_dir(name), "timeseries.csv")
        try:
            ts = tsmod.read_run(os.path.dirname(path))
        except tsmod.TimeSeriesError as err:
            raise Missing(f"unreadable input {self.shown(path)} ({err})") from err
        if ts is None:
            raise self._missing(path, f"the time series of run {name}", self._run_how(name))
        bodies = ts.bodies()
        if not bodies:
            raise Missing(f"input {self.shown(path)} has no body columns")
        try:
            ts.body(bodies[0])
        except tsmod.TimeSeriesError as err:
            raise Missing(f"unreadable input {self.shown(path)} ({err})") from err
        return ts, bodies[0]

    def summary(self, name):
        """The summary.json of a case's run; raises Missing."""
        path = os.path.join(self.run_dir(name), "summary.json")
        try:
            with open(path, encoding="utf-8") as f:
                return json.load(f)
        except FileNotFoundError:
            raise self._missing(path, f"the summary of run {name}", self._run_how(name)) from None
        except (OSError, json.JSONDecodeError) as err:
            raise Missing(f"unreadable input {self.shown(path)} ({err})") from err

    def _postprocess_how(self):
        return (f"run_study.py {self.study_file} --no-runs --no-analysis with sph-theory built "
                "and the runs' outputs present")

    def theory_histories(self, entry, name, set_name):
        """The stage-1/2 histories of a case's theory for one Bekker set; raises Missing."""
        recorded = (entry or {}).get("histories_csv")
        if not recorded:
            raise Missing(f"no theory histories for {name} with Bekker set '{set_name}' in "
                          f"results.json (make them: {self._postprocess_how()})")
        path = self.path(recorded)
        h = theory.read_histories(path)
        if h is None:
            raise self._missing(path, f"the theory histories of {name}, set '{set_name}'",
                                self._postprocess_how())
        return h

    def plate_samples(self, recorded, what):
        """A plate-sinkage CSV the study wrote (every row, or the fit window); raises Missing."""
        if not recorded:
            raise Missing(f"results.json names no file for {what}")
        path = self.path(recorded)
        if not os.path.isfile(path):
            raise self._missing(path, what, self._postprocess_how())
        return path

    def analysis_figure(self, name, recorded):
        """A PNG of analyze_run.py for a case; raises Missing."""
        path = self.path(recorded)
        if not os.path.isfile(path):
            raise self._missing(path, f"an analyze_run.py figure of run {name}",
                                f"analyze_run.py {self.shown(self.run_dir(name))}, which needs "
                                "the run's snapshots")
        return path
