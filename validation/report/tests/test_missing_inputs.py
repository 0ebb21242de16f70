"""The report from study/results.json alone, as validation/results/ commits it: complete runs
(a footpad and a hemisphere) whose run directories, time series and analysis figures are not
there. Checked: make_report.py exits 0 without a traceback; every figure that needs a time
series is a marked gap naming the missing timeseries.csv and the command that makes it; the
figures drawn from results.json alone (theory comparison, craters, energy partition) are
drawn; stderr has one warning per gap; the case table keeps its numbers; figures.json names
no absolute path; a file that is not a study's results.json is refused with exit status 2."""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

from . import _paths

synthetic = _paths.synthetic
TIME_SERIES_FIGURES = ("histories_by_velocity", "histories_by_mass", "energy_balance",
                       "stages_pad-v2-m1.5", "stages_hemi", "hemisphere_hemi")


def make_report(*args):
    return subprocess.run([sys.executable, "-B", _paths.MAKE_REPORT, *args], capture_output=True,
                          text=True, timeout=600, env=dict(os.environ, MPLBACKEND="Agg"))


def build_study(d):
    """A study of one footpad and one hemisphere, both complete, with crater profiles."""
    scenes = {"pad-v2-m1.5": synthetic.scene_yaml("pad-v2-m1.5", mass=1.5, v=2.0),
              "hemi": synthetic.scene_yaml("hemi", shape="hemisphere_nosed", diameter=0.04,
                                           mass=1.5, v=2.0, body="hemisphere")}
    os.makedirs(os.path.join(d, "scenes"))
    for n, text in scenes.items():
        with open(os.path.join(d, "scenes", f"{n}.yaml"), "w") as f:
            f.write(text)
    with open(os.path.join(d, "study.yaml"), "w") as f:
        f.write("name: committed-like\nroot: .\noutput_root: out\ncases:\n"
                "  - name: pad-v2-m1.5\n    scene: scenes/pad-v2-m1.5.yaml\n"
                "  - name: hemi\n    scene: scenes/hemi.yaml\n    role: hemisphere\n")
    for n, text in scenes.items():
        body = "hemisphere" if n == "hemi" else "footpad"
        osc = synthetic.Oscillator(m=1.5, k=2e5, c=300.0, v0=2.0)
        cols, _ = synthetic.oscillator_columns(osc, t_end=0.03, body=body)
        run = os.path.join(d, "out", n)
        synthetic.write_run(run, text, synthetic.summary(n, body=body, peak=(150.0, 0.004)),
                            synthetic.timeseries_text(cols, body=body))
        os.makedirs(os.path.join(run, "analysis"))
        with open(os.path.join(run, "analysis", "crater.json"), "w") as f:
            json.dump({"crater": {"depth_m": 0.004, "has_crater": True},
                       "profile": {"r_m": [0.0, 0.01, 0.02], "z_m": [0.096, 0.099, 0.1]},
                       "bed_surface_z_m": 0.1}, f)
    return os.path.join(d, "study.yaml")


class ReportFromResultsAlone(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = cls.tmp.name
        full = make_report(build_study(d), "--out", os.path.join(d, "full"), "--build-dir", d,
                           "--no-analyze")
        assert full.returncode == 0, full.stderr
        cls.committed = os.path.join(d, "committed")      # results.json without the runs
        os.makedirs(os.path.join(cls.committed, "study"))
        shutil.copy(os.path.join(d, "out", "study", "results.json"),
                    os.path.join(cls.committed, "study"))
        cls.report_dir = os.path.join(d, "rep")
        cls.proc = make_report(cls.committed, "--out", cls.report_dir)
        with open(os.path.join(cls.report_dir, "report.html"), encoding="utf-8") as f:
            cls.html = f.read()
        with open(os.path.join(cls.report_dir, "figures.json"), encoding="utf-8") as f:
            cls.figures = json.load(f)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_exit_zero_and_no_traceback(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertNotIn("Traceback", self.proc.stderr + self.proc.stdout)

    def test_time_series_figures_are_gaps_naming_the_file_and_its_command(self):
        for key in TIME_SERIES_FIGURES:
            self.assertTrue(self.figures[key]["gap"], key)
            reason = self.figures[key]["reason"]
            self.assertIn("timeseries.csv", reason, key)
            self.assertIn("run_study.py", reason, key)
            self.assertIn(f'<div class="gapfig" id="fig-{key}">', self.html, key)
        self.assertIn(os.path.join("committed", "hemi", "timeseries.csv"),
                      self.figures["hemisphere_hemi"]["reason"])

    def test_figures_from_results_alone_are_drawn(self):
        for key in ("comparison_velocity", "energy_partition", "craters_by_velocity"):
            self.assertFalse(self.figures[key]["gap"], (key, self.figures[key]["reason"]))
            self.assertIn(f'<figure id="fig-{key}">', self.html, key)

    def test_one_warning_per_gap(self):
        warned = re.findall(r"^make_report\.py: warning: gap: ([^:]+):", self.proc.stderr, re.M)
        gaps = [k for k, v in self.figures.items() if v["gap"]]
        self.assertEqual(sorted(warned), sorted(gaps))

    def test_case_table_keeps_its_numbers(self):
        table = re.search(r'<table id="case-table">(.*?)</table>', self.html, re.S).group(1)
        self.assertEqual(table.count(">150.0<"), 2)

    def test_figures_json_names_no_absolute_path(self):
        for key, v in self.figures.items():
            self.assertFalse(v["path"] and os.path.isabs(v["path"]), (key, v["path"]))

    def test_not_a_results_file_is_refused(self):
        bad = os.path.join(self.tmp.name, "bad")
        os.makedirs(os.path.join(bad, "study"))
        with open(os.path.join(bad, "study", "results.json"), "w") as f:
            json.dump({"cases": []}, f)
        p = make_report(bad, "--out", os.path.join(self.tmp.name, "bad-rep"))
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("not a study's results.json", p.stderr)
        self.assertNotIn("Traceback", p.stderr)


if __name__ == "__main__":
    unittest.main()
