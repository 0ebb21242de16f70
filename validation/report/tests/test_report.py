"""The report from synthetic run outputs with gaps (no sph-theory, no snapshots): two complete
footpad runs, one failed, one missing, a hemisphere run still RUNNING, a missing plate sinkage.
Checked: make_report.py exits 0; report.html has the case table with the complete runs' numbers
(from their summary.json) and every other run marked as a gap with its state; the figures that
have data exist as PNG files and every <img> in the page points to an existing file; the
figures without data are marked gaps (plate sinkage); provenance rows carry the runs' commits
and engine; the page has no script or external resource; the report over an output root
(results.json alone) gives the same tables; without pvpython (or with --no-paraview) the
ParaView section says it is not drawn, with no gap or warning."""
import os
import re
import subprocess
import sys
import tempfile
import textwrap
import unittest

from . import _paths

synthetic = _paths.synthetic


def build_inputs(d):
    os.makedirs(os.path.join(d, "scenes"))
    spec = {"a-v2-m1.5": (2.0, 1.5, "complete"), "b-v4-m1.5": (4.0, 1.5, "complete"),
            "c-v2-m3.0": (2.0, 3.0, "failed"), "d-v2-m6.0": (2.0, 6.0, "missing")}
    for n, (v, m, _) in spec.items():
        with open(os.path.join(d, "scenes", f"{n}.yaml"), "w") as f:
            f.write(synthetic.scene_yaml(n, mass=m, v=v))
    with open(os.path.join(d, "scenes", "hemi.yaml"), "w") as f:
        f.write(synthetic.scene_yaml("hemi", shape="hemisphere_nosed", diameter=0.04, mass=2.0,
                                     v=4.0, body="hemisphere"))
    with open(os.path.join(d, "scenes", "plate.yaml"), "w") as f:
        f.write(synthetic.scene_yaml("plate", motion="prescribed", v=0.25))
    with open(os.path.join(d, "study.yaml"), "w") as f:
        f.write("name: gaps\nroot: .\noutput_root: out\ncases:\n" +
                "".join(f"  - name: {n}\n    scene: scenes/{n}.yaml\n" for n in spec) +
                "  - name: hemi\n    scene: scenes/hemi.yaml\n"
                "  - name: plate\n    scene: scenes/plate.yaml\n"
                "theory:\n  fit:\n    case: plate\n")
    out = os.path.join(d, "out")
    for i, (n, (v, m, state)) in enumerate(spec.items()):
        if state == "missing":
            continue
        run = os.path.join(out, n)
        scene = synthetic.scene_yaml(n, mass=m, v=v)
        if state == "failed":
            synthetic.write_run(run, scene, failed="NaN in stress")
            continue
        osc = synthetic.Oscillator(m=m, k=2e5, c=300.0, v0=v)
        cols, _ = synthetic.oscillator_columns(osc, t_end=0.03)
        synthetic.write_run(run, scene, synthetic.summary(n, commit=f"feedbeef{i:04d}",
                                                          peak=(123.4 + i, 0.0042),
                                                          depth=(0.0111 + i * 0.001, 0.0061)),
                            synthetic.timeseries_text(cols))
    synthetic.write_run(os.path.join(out, "hemi"), "name: hemi\n", running=True)
    return os.path.join(d, "study.yaml"), out


class ReportWithGaps(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.study, cls.out = build_inputs(cls.tmp.name)
        cls.report_dir = os.path.join(cls.tmp.name, "rep")
        # no sph-theory: --build-dir points at an empty directory
        cls.proc = subprocess.run([sys.executable, "-B", _paths.MAKE_REPORT, cls.study, "--out",
                                   cls.report_dir, "--build-dir", cls.tmp.name, "--no-analyze"],
                                  capture_output=True, text=True, timeout=600,
                                  env=dict(os.environ, MPLBACKEND="Agg"))
        with open(os.path.join(cls.report_dir, "report.html"), encoding="utf-8") as f:
            cls.html = f.read()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def table(self, table_id):
        m = re.search(rf'<table id="{table_id}">(.*?)</table>', self.html, re.S)
        self.assertIsNotNone(m, f"no table {table_id}")
        return m.group(1)

    def rows(self, table_id):
        return re.findall(r"<tr(?: class=\"(\w+)\")?>(.*?)</tr>", self.table(table_id), re.S)

    def test_exit_and_files(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertIn("report:", self.proc.stdout)

    def test_case_table_values_and_gaps(self):
        rows = {re.sub("<.*?>", "", r[1].split("</td>")[0]): r for r in self.rows("case-table")[1:]}
        self.assertEqual(rows["a-v2-m1.5"][0], "")
        self.assertIn(">123.4<", rows["a-v2-m1.5"][1])         # peak force (N)
        self.assertIn(">4.20<", rows["a-v2-m1.5"][1])          # its time (ms)
        self.assertIn(">11.10<", rows["a-v2-m1.5"][1])         # max depth (mm)
        self.assertIn(">124.4<", rows["b-v4-m1.5"][1])
        for n, state in (("c-v2-m3.0", "failed: FAILED: NaN in stress"),
                         ("d-v2-m6.0", "missing: no run directory"),
                         ("hemi", "running: RUNNING present")):
            self.assertEqual(rows[n][0], "gap", n)
            self.assertIn(f"gap: {state}", rows[n][1])
        self.assertNotIn("plate", rows)     # the plate sinkage is not an impact case

    def test_figures_exist_or_are_marked(self):
        imgs = re.findall(r'<img src="([^"]+)"', self.html)
        self.assertGreaterEqual(len(imgs), 5)
        for src in imgs:
            self.assertTrue(os.path.isfile(os.path.join(self.report_dir, src)), src)
        for key in ("histories_by_velocity", "histories_by_mass", "comparison_velocity",
                    "energy_balance", "energy_partition", "stages_a-v2-m1.5"):
            self.assertIn(f'<figure id="fig-{key}">', self.html, key)
        self.assertIn('<div class="gapfig" id="fig-plate_sinkage">', self.html)
        self.assertIn('<div class="gapfig" id="fig-stages_c-v2-m3.0">', self.html)
        self.assertIn('<div class="gapfig" id="fig-hemisphere_hemi">', self.html)

    def test_provenance_and_fit_gap(self):
        prov = self.table("provenance")
        self.assertIn("feedbeef0000", prov)
        self.assertIn("feedbeef0001", prov)
        self.assertIn("cpu-reference", prov)
        self.assertIn("float64", prov)
        self.assertIn("gap: missing", prov)
        self.assertTrue("gap: plate-sinkage run missing: no run directory" in self.html)
        self.assertNotIn("<script", self.html)
        self.assertNotIn("http://", self.html)
        self.assertNotIn("https://", self.html)

    def test_report_from_output_root(self):
        d2 = os.path.join(self.tmp.name, "rep2")
        p = subprocess.run([sys.executable, "-B", _paths.MAKE_REPORT, self.out, "--out", d2],
                           capture_output=True, text=True, timeout=600,
                           env=dict(os.environ, MPLBACKEND="Agg"))
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(d2, "report.html"), encoding="utf-8") as f:
            html2 = f.read()
        self.assertEqual(re.search(r'<table id="case-table">.*?</table>', html2, re.S).group(0),
                         self.table("case-table").join(['<table id="case-table">', "</table>"]))

    def test_paraview_sections_said_absent_or_not_asked(self):
        # ParaView is optional: without pvpython, or with --no-paraview, the section says so,
        # and that is no gap and no warning (the synthetic runs have no snapshots.xdmf either)
        for extra, env, needle in (
                ([], {"SPH_PVPYTHON": os.path.join(self.tmp.name, "no-pvpython")},
                 '<p class="note" id="paraview-absent">Not drawn here: SPH_PVPYTHON='),
                (["--no-paraview"], {}, "Not drawn: make_report.py --no-paraview.")):
            d = os.path.join(self.tmp.name, "rep-paraview-" + str(len(extra)))
            p = subprocess.run([sys.executable, "-B", _paths.MAKE_REPORT, self.out, "--out", d]
                               + extra, capture_output=True, text=True, timeout=600,
                               env=dict(os.environ, MPLBACKEND="Agg", **env))
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(d, "report.html"), encoding="utf-8") as f:
                html = f.read()
            self.assertIn('<h2 id="sec-paraview">', html)
            self.assertIn(needle, html)
            self.assertNotIn("paraview", "\n".join(ln for ln in p.stderr.splitlines()
                                                   if "warning:" in ln).lower())


if __name__ == "__main__":
    unittest.main()
