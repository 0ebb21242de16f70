"""CI smoke test: the smoke study (data/studies/smoke.yaml: tiny runs on the CPU engine) end to end
through the real programs, then the report.

    python3 -m validation.report.tests.test_smoke --sph PATH --sph-theory PATH
        [--source-dir DIR] [--keep DIR]     (from the repository root)

(ctest passes $<TARGET_FILE:sph> and $<TARGET_FILE:sph_theory_cli>.) Exit status 77 (ctest's
SKIP_RETURN_CODE) when an executable is missing.

Checked against the runs' own outputs: run_study.py exits 0 and every case is complete; the
fit of the tiny plate's rising branch succeeded and wrote a Bekker set that sph-theory read
back (each case's 'fitted' theory JSON carries that k_eq); report.html has the tables (cases,
case table, theory per set, brackets, fit, stages, energy partition, craters, health,
provenance); each case table row has the peak force of its summary.json; every <img> points
to an existing PNG, and the figures with data exist (histories, comparisons, plate sinkage,
stages, hemisphere, craters, the analysis PNGs; where pvpython is installed the ParaView
sections of every run, else the note saying why not); provenance names every run's commit, engine
and precision from summary.json; no case is marked as a gap and make_report.py warns of none;
results.json names the runs relative to the output root (outside the repository), not by
this machine's absolute paths.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

from verification.common import REPO_ROOT, result_paths

HERE = os.path.dirname(os.path.abspath(__file__))
REPORT_DIR = os.path.dirname(HERE)
SOURCE_DIR = REPO_ROOT
SPH = os.environ.get("SPH_EXECUTABLE")
SPH_THEORY = os.environ.get("SPH_THEORY_EXECUTABLE")
KEEP = None
SKIP = 77


def _exe(p):
    return bool(p) and os.path.isfile(p) and os.access(p, os.X_OK)


class Smoke(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not (_exe(SPH) and _exe(SPH_THEORY)):
            raise unittest.SkipTest(f"needs sph ({SPH}) and sph-theory ({SPH_THEORY}) built")
        cls.tmp = KEEP or tempfile.mkdtemp(prefix="sph-report-smoke-")
        cls.out = os.path.join(cls.tmp, "runs")
        cls.study = os.path.join(SOURCE_DIR, "data", "studies", "smoke.yaml")
        env = dict(os.environ, MPLBACKEND="Agg")
        t0 = time.time()
        cls.study_proc = subprocess.run(
            [sys.executable, "-B", os.path.join(SOURCE_DIR, "validation", "study", "run_study.py"),
             cls.study, "--output-root", cls.out, "--sph", SPH, "--sph-theory", SPH_THEORY],
            capture_output=True, text=True, timeout=900, env=env)
        t1 = time.time()
        cls.report_dir = os.path.join(cls.tmp, "report")
        cls.rep = subprocess.run(
            [sys.executable, "-B", os.path.join(REPORT_DIR, "make_report.py"), cls.study,
             "--output-root", cls.out, "--sph-theory", SPH_THEORY, "--out", cls.report_dir],
            capture_output=True, text=True, timeout=900, env=env)
        print(f"smoke: study {t1 - t0:.1f} s, report {time.time() - t1:.1f} s", file=sys.stderr)
        html_path = os.path.join(cls.report_dir, "report.html")
        cls.html = ""
        if os.path.isfile(html_path):
            with open(html_path, encoding="utf-8") as f:
                cls.html = f.read()
        with open(os.path.join(cls.out, "study", "results.json")) as f:
            cls.res = json.load(f)

    @classmethod
    def tearDownClass(cls):
        if not KEEP and hasattr(cls, "tmp"):
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def table(self, table_id):
        m = re.search(rf'<table id="{re.escape(table_id)}">(.*?)</table>', self.html, re.S)
        self.assertIsNotNone(m, f"no table '{table_id}' in report.html")
        return m.group(1)

    def run_dir(self, c):
        return result_paths.resolved(c["run_dir"], self.res["study"]["output_root"], self.out)

    def test_study_ran(self):
        self.assertEqual(self.study_proc.returncode, 0, self.study_proc.stdout + self.study_proc.stderr)
        for name, c in self.res["cases"].items():
            self.assertEqual(c["status"]["state"], "complete", name)
            self.assertTrue(os.path.isfile(os.path.join(self.run_dir(c), "analysis",
                                                        "crater.json")), name)
            self.assertEqual(c["run_dir"], name)       # relative to the output root
        with open(os.path.join(self.out, "study", "results.json")) as f:
            self.assertNotIn(self.out + os.sep, f.read())

    def test_fit_and_theory(self):
        fit = self.res["fit"]
        self.assertEqual(fit["status"], "ok", fit)
        self.assertGreater(fit["fit"]["exponent_n"], 0)
        keq = fit["fit"]["k_eq_n_per_m_pow_n_plus_2"]
        for name, c in self.res["cases"].items():
            if c["role"] == "plate_sinkage":
                continue
            with open(os.path.join(self.out, "study", "theory", f"{name}--fitted.json")) as f:
                th = json.load(f)
            self.assertAlmostEqual(th["bekker"]["k_eq_n_per_m_pow_n_plus_2"] / keq, 1.0, delta=1e-9)
            self.assertIsNotNone(c["comparison"]["apollo"]["rel_diff_peak_force"], name)

    def test_report_tables(self):
        self.assertEqual(self.rep.returncode, 0, self.rep.stdout + self.rep.stderr)
        for tid in ("study", "cases", "case-table", "theory-apollo", "theory-fitted", "brackets",
                    "fit", "stages", "energy-partition", "craters", "health", "provenance",
                    "hemisphere-tiny-hemisphere"):
            self.table(tid)
        rows = self.table("case-table")
        for name, c in self.res["cases"].items():
            if c["role"] == "plate_sinkage":
                continue
            with open(os.path.join(self.run_dir(c), "summary.json")) as f:
                peak = json.load(f)["bodies"][0]["peak_axial_force_n"]
            self.assertIn(f">{peak:.1f}<", rows, name)
        self.assertNotIn('class="gap"', self.table("cases"))
        self.assertNotIn("warning:", self.rep.stderr)

    def test_figures(self):
        imgs = re.findall(r'<img src="([^"]+)"', self.html)
        for src in imgs:
            self.assertTrue(os.path.isfile(os.path.join(self.report_dir, src)), src)
            with open(os.path.join(self.report_dir, src), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", src)
        for key in ("histories_by_velocity", "histories_by_mass", "comparison_velocity",
                    "comparison_mass", "plate_sinkage", "energy_partition", "energy_balance",
                    "stages_tiny-v4-m1.5", "hemisphere_tiny-hemisphere", "craters_by_velocity",
                    "tiny-v4-m1.5-crater_profile", "tiny-v4-m1.5-plastic_strain_midplane",
                    "tiny-v4-m1.5-stress_midplane"):
            self.assertIn(f'<figure id="fig-{key}">', self.html, key)
        self.assertNotIn('class="gapfig"', self.html)

    def test_paraview_sections(self):
        # where pvpython is installed, the final snapshot of every complete run rendered by
        # ParaView (validation/paraview); elsewhere the page says why not
        from validation.paraview import renders
        available, why = renders.paraview_status()
        self.assertIn('<h2 id="sec-paraview">', self.html)
        if not available:
            self.assertIn('id="paraview-absent"', self.html)
            return
        for name, c in self.res["cases"].items():
            for field in ("sigma_zz", "plastic_strain"):
                self.assertIn(f'<figure id="fig-{name}-paraview-{field}">', self.html, name)

    def test_provenance(self):
        prov = self.table("provenance")
        for name, c in self.res["cases"].items():
            with open(os.path.join(self.run_dir(c), "summary.json")) as f:
                s = json.load(f)
            self.assertIn(f"<code>{s['build']['git_commit']}</code>", prov, name)
            self.assertIn(s["engine"]["name"], prov)
            self.assertIn(s["engine"]["precision"], prov)
        self.assertIn("cpu-reference", prov)


def main():
    global SPH, SPH_THEORY, SOURCE_DIR, KEEP
    ap = argparse.ArgumentParser()
    ap.add_argument("--sph", default=SPH)
    ap.add_argument("--sph-theory", default=SPH_THEORY)
    ap.add_argument("--source-dir", default=SOURCE_DIR)
    ap.add_argument("--keep", help="work in this directory and keep it")
    args, rest = ap.parse_known_args()
    SPH, SPH_THEORY, SOURCE_DIR, KEEP = args.sph, args.sph_theory, args.source_dir, args.keep
    if not (_exe(SPH) and _exe(SPH_THEORY)):
        print(f"skipped: needs the sph ({SPH}) and sph-theory ({SPH_THEORY}) executables",
              file=sys.stderr)
        return SKIP
    prog = unittest.main(argv=[sys.argv[0]] + rest, exit=False, verbosity=2)
    return 0 if prog.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
