"""The report of a matrix study (validation/study/README.md, "Scene overrides"): every variant
combination its own series. Synthetic run outputs of three footpad runs, two variants of the
same (v, m) case and one of another velocity; the report is made first as a study without a
matrix (no variant in results.json), then from the same results.json with each case's
base_case and variant filled in, as pipeline.postprocess writes them for a matrix study.
Checked: with variants, the cases and case tables have a variant column and one row per run,
each with its variant label (base variant names included); the figures against the theory
draw one marker set per variant combination, the legend naming it, and the relative
differences tell the Bekker set; the histories and crater profiles label each run by its case
name. Without variants: no variant column, one "SPH" series, runs labelled by v and m."""
import copy
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

from . import _paths

synthetic = _paths.synthetic

CASES = {"pad-v2-m1.5--adami": (2.0, 1.5, "pad-v2-m1.5", "adami"),
         "pad-v2-m1.5--mirror": (2.0, 1.5, "pad-v2-m1.5", "mirror"),
         "pad-v4-m1.5--adami": (4.0, 1.5, "pad-v4-m1.5", "adami")}
LABELS = {"adami": "boundary=adami, initial_state=geostatic",
          "mirror": "boundary=mirror, initial_state=geostatic"}


def make_report(*args):
    return subprocess.run([sys.executable, "-B", _paths.MAKE_REPORT, *args, "--no-paraview"],
                          capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, MPLBACKEND="Agg"))


def build_study(d):
    os.makedirs(os.path.join(d, "scenes"))
    with open(os.path.join(d, "study.yaml"), "w") as f:
        f.write("name: variants\nroot: .\noutput_root: out\ncases:\n" +
                "".join(f"  - name: {n}\n    scene: scenes/{n}.yaml\n" for n in CASES))
    for i, (n, (v, m, _, _)) in enumerate(CASES.items()):
        scene = synthetic.scene_yaml(n, mass=m, v=v)
        with open(os.path.join(d, "scenes", f"{n}.yaml"), "w") as f:
            f.write(scene)
        osc = synthetic.Oscillator(m=m, k=2e5 * (1 + 0.2 * i), c=300.0, v0=v)
        cols, _ = synthetic.oscillator_columns(osc, t_end=0.03)
        run = os.path.join(d, "out", n)
        synthetic.write_run(run, scene, synthetic.summary(n, peak=(100.0 + 10 * i, 0.004),
                                                          depth=(0.011 + 0.001 * i, 0.006)),
                            synthetic.timeseries_text(cols))
        os.makedirs(os.path.join(run, "analysis"))
        with open(os.path.join(run, "analysis", "crater.json"), "w") as f:
            json.dump({"crater": {"depth_m": 0.004, "has_crater": True},
                       "profile": {"r_m": [0.0, 0.01, 0.02], "z_m": [0.096, 0.099, 0.1]},
                       "bed_surface_z_m": 0.1}, f)
    return os.path.join(d, "study.yaml"), os.path.join(d, "out")


def with_variants(res):
    """results.json as a matrix study writes it: base_case and variant of each case."""
    res = copy.deepcopy(res)
    for n, (_, _, base, boundary) in CASES.items():
        res["cases"][n]["base_case"] = base
        res["cases"][n]["variant"] = {"boundary": boundary, "initial_state": "geostatic"}
    return res


def with_comparison(res):
    """A relative difference against one Bekker set for each case (no sph-theory here)."""
    res = copy.deepcopy(res)
    for c in res["cases"].values():
        c["comparison"] = {"apollo": {"rel_diff_peak_force": 0.1, "rel_diff_max_depth": -0.05}}
    return res


def legends(draw, *args):
    """draw(*args) with the figure's legend labels and SPH point colours recorded per axes."""
    from validation.report import figures as F
    seen = []
    save = F._save

    def record(fig, path):
        seen.append([{"labels": a.get_legend_handles_labels()[1],
                      "points": sorted({(ln.get_color(), ln.get_marker()) for ln in a.get_lines()
                                        if len(ln.get_xdata()) == 1})} for a in fig.axes])
        return save(fig, path)
    F._save = record
    try:
        fig = draw(*args)
    finally:
        F._save = save
    return fig, seen[0]


class ReportOfVariants(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = cls.tmp.name
        cls.study, cls.out = build_study(d)
        cls.plain = make_report(cls.study, "--out", os.path.join(d, "plain"), "--build-dir", d,
                                "--no-analyze")
        path = os.path.join(cls.out, "study", "results.json")
        with open(path, encoding="utf-8") as f:
            cls.res_plain = json.load(f)
        cls.res_var = with_variants(cls.res_plain)
        with open(path, "w", encoding="utf-8") as f:
            json.dump(cls.res_var, f)
        cls.var = make_report(cls.out, "--out", os.path.join(d, "var"))
        cls.html = {}
        for k in ("plain", "var"):
            with open(os.path.join(d, k, "report.html"), encoding="utf-8") as f:
                cls.html[k] = f.read()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def rows(self, which, table_id):
        t = re.search(rf'<table id="{table_id}">(.*?)</table>', self.html[which], re.S).group(1)
        return [re.findall(r"<t[hd][^>]*>(.*?)</t[hd]>", r, re.S)
                for r in re.findall(r"<tr[^>]*>(.*?)</tr>", t, re.S)]

    def test_reports_written(self):
        self.assertEqual(self.plain.returncode, 0, self.plain.stderr)
        self.assertEqual(self.var.returncode, 0, self.var.stderr)
        self.assertEqual(self.res_plain["cases"]["pad-v2-m1.5--adami"]["variant"], {})

    def test_variant_column_and_rows(self):
        for table in ("case-table", "cases"):
            rows = self.rows("var", table)
            self.assertEqual(rows[0][:2], ["case", "variant"], table)
            body = {r[0]: r for r in rows[1:]}
            self.assertEqual(len(rows) - 1, 3, table)
            for n, (_, _, _, boundary) in CASES.items():
                self.assertEqual(body[n][1], LABELS[boundary], (table, n))
                self.assertEqual(len(body[n]), len(rows[0]), (table, n))
        table = {r[0]: r for r in self.rows("var", "case-table")[1:]}
        self.assertEqual(table["pad-v2-m1.5--adami"][5], "100.0")     # peak force (N)
        self.assertEqual(table["pad-v2-m1.5--mirror"][5], "110.0")
        self.assertIn("boundary: adami, mirror; initial_state: geostatic",
                      self.html["var"])

    def test_no_variant_column_without_a_matrix(self):
        for table in ("case-table", "cases"):
            rows = self.rows("plain", table)
            self.assertNotIn("variant", rows[0], table)
            self.assertEqual(rows[0][:2], ["case", "status"], table)
        self.assertNotIn("matrix variants", self.html["plain"])
        table = {r[0]: r for r in self.rows("plain", "case-table")[1:]}
        self.assertEqual(table["pad-v2-m1.5--mirror"][4], "110.0")

    def figures(self, res, draw, *args):
        from validation.report import figures as F
        from validation.report.inputs import StudyFiles
        files = StudyFiles(res, self.out)
        return legends(getattr(F, draw), files, os.path.join(self.tmp.name, "figs"), *args)

    def test_comparison_one_series_per_variant(self):
        fig, axes = self.figures(with_comparison(self.res_var), "comparison", "velocity")
        self.assertFalse(fig.gap, fig.reason)
        force, depth, rel_f, rel_h = axes
        for a in (force, depth):
            self.assertEqual(a["labels"], [LABELS["adami"], LABELS["mirror"]])
            self.assertEqual(len(a["points"]), 2)         # two styles: one per variant
        for a in (rel_f, rel_h):
            self.assertEqual(a["labels"], ["vs 'apollo'"])
            self.assertEqual(len(a["points"]), 2)
        self.assertIn("one colour and marker per variant combination", fig.caption)
        fig, axes = self.figures(with_comparison(self.res_var), "comparison", "mass")
        self.assertEqual(axes[0]["labels"], [LABELS["adami"], LABELS["mirror"]])

    def test_comparison_without_variants_unchanged(self):
        fig, axes = self.figures(with_comparison(self.res_plain), "comparison", "velocity")
        self.assertEqual(axes[0]["labels"], ["SPH"])
        self.assertEqual(axes[0]["points"], [("C0", "o")])
        self.assertEqual(axes[2]["labels"], ["vs 'apollo'"])
        self.assertNotIn("variant", fig.caption)

    def test_time_series_labelled_by_case_name(self):
        fig, axes = self.figures(self.res_var, "histories", "by_velocity")
        self.assertFalse(fig.gap, fig.reason)
        self.assertEqual(axes[0]["labels"], list(CASES))
        self.assertIn("labelled by its case name", fig.caption)
        fig, axes = self.figures(self.res_var, "craters", "by_mass")
        self.assertEqual(axes[0]["labels"], ["pad-v2-m1.5--adami", "pad-v2-m1.5--mirror"])
        fig, axes = self.figures(self.res_plain, "histories", "by_velocity")
        self.assertEqual(axes[0]["labels"], ["2 m/s, 1.5 kg", "2 m/s, 1.5 kg", "4 m/s, 1.5 kg"])
        self.assertNotIn("case name", fig.caption)

    def test_figures_drawn(self):
        with open(os.path.join(self.tmp.name, "var", "figures.json"), encoding="utf-8") as f:
            figs = json.load(f)
        for key in ("histories_by_velocity", "histories_by_mass", "comparison_velocity",
                    "comparison_mass", "craters_by_velocity", "craters_by_mass"):
            self.assertFalse(figs[key]["gap"], (key, figs[key]["reason"]))


if __name__ == "__main__":
    unittest.main()
