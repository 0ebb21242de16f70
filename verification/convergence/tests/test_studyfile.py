"""Study-file validation: the shipped study files load; each kind of bad input is rejected with
a message naming the file, the key and what is allowed; the CLI exits with status 2."""
import glob
import os
import subprocess
import sys
import tempfile
import unittest

from . import _paths
from verification.convergence import studyfile

GOOD = """\
name: t
root: {root}
base_scene: data/scenes/tiny/footpad-impact.yaml
engine: cpu
ladders:
  - name: spacing
    kind: particle_spacing
    values: [0.008, 0.0056568542, 0.004]
"""


class Base(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def write(self, text, name="study.yaml"):
        path = os.path.join(self.tmp.name, name)
        with open(path, "w") as f:
            f.write(text.format(root=_paths.REPO_ROOT))
        return path

    def problems(self, text):
        path = self.write(text)
        with self.assertRaises(studyfile.StudyError) as cm:
            studyfile.load_study(path)
        for p in cm.exception.problems:
            self.assertTrue(p.startswith(path + ": ") or p.startswith(path + ":"), p)
        return cm.exception.problems


class Shipped(Base):
    def test_shipped_convergence_studies_load(self):
        files = sorted(glob.glob(os.path.join(_paths.REPO_ROOT, "data", "studies",
                                              "convergence-*.yaml")))
        self.assertGreaterEqual(len(files), 5)
        for f in files:
            s = studyfile.load_study(f)
            self.assertTrue(os.path.isfile(s.base_scene), f)
            self.assertTrue(s.output_root.startswith(_paths.REPO_ROOT), f)

    def test_paper_spacing_ladder(self):
        s = studyfile.load_study(os.path.join(_paths.REPO_ROOT, "data", "studies",
                                              "convergence-spacing-paper.yaml"))
        dp = s.ladder("spacing").values
        self.assertEqual(len(dp), 5)
        ratios = [dp[i] / dp[i + 1] for i in range(4)]
        for r in ratios:
            self.assertAlmostEqual(r, 2 ** 0.5, places=6)
        self.assertEqual(s.engine, "gpu")
        self.assertEqual(s.reference_ladder, "spacing")

    def test_ci_ladder_has_a_band(self):
        s = studyfile.load_study(os.path.join(_paths.REPO_ROOT, "data", "studies",
                                              "convergence-ci.yaml"))
        dp = s.ladder("spacing").values
        self.assertGreaterEqual(len(dp), 4)
        for i in range(len(dp) - 1):
            self.assertAlmostEqual(dp[i] / dp[i + 1], 2 ** (1 / 3), places=6)
        self.assertEqual(s.engine, "cpu")
        self.assertTrue(any(e.observed_order or e.fit_order for e in s.expectations))

    def test_hdp_and_bed_size_values(self):
        s = studyfile.load_study(os.path.join(_paths.REPO_ROOT, "data", "studies",
                                              "convergence-hdp.yaml"))
        self.assertEqual(s.ladder("hdp").values, [1.2, 1.3, 1.5, 1.7, 2.0])
        b = studyfile.load_study(os.path.join(_paths.REPO_ROOT, "data", "studies",
                                              "convergence-bed-size-paper.yaml"))
        widths = sorted({v[0] for ld in b.ladders for v in ld.values})
        depths = sorted({v[2] for ld in b.ladders for v in ld.values})
        self.assertEqual((widths[0], widths[-1]), (0.4, 0.7))
        self.assertEqual((depths[0], depths[-1]), (0.2, 0.35))

    def test_good_minimal(self):
        s = studyfile.load_study(self.write(GOOD))
        self.assertEqual(s.quantities, studyfile.DEFAULT_QUANTITIES)
        self.assertEqual(s.output_root, os.path.join(_paths.REPO_ROOT, "runs", "t"))
        self.assertEqual(s.safety_factor, 1.25)


class Rejected(Base):
    def test_unknown_top_key_with_suggestion(self):
        p = self.problems(GOOD + "quantites: [peak_axial_force_n]\n")
        self.assertTrue(any("quantites: unknown key" in x and "did you mean 'quantities'" in x
                            for x in p), p)

    def test_unknown_ladder_key(self):
        p = self.problems(GOOD + "    valuez: [1]\n")
        self.assertTrue(any("ladders[0].valuez: unknown key" in x and "values" in x for x in p), p)

    def test_bad_kind(self):
        p = self.problems(GOOD.replace("kind: particle_spacing", "kind: spacing"))
        self.assertTrue(any("ladders[0].kind: 'spacing' is not allowed; allowed: "
                            "particle_spacing" in x for x in p), p)

    def test_values_out_of_range(self):
        p = self.problems(GOOD.replace("[0.008, 0.0056568542, 0.004]", "[0.008, 0, 1.5]"))
        self.assertTrue(any("ladders[0].values[1]: value 0 is out of range; allowed: "
                            "0 < dp <= 1" in x for x in p), p)
        self.assertTrue(any("ladders[0].values[2]" in x for x in p), p)

    def test_hdp_range_and_kernel_names(self):
        text = GOOD + ("  - name: hdp\n    kind: smoothing_length_ratio\n"
                       "    values: [0.9, 1.7]\n  - name: k\n    kind: kernel\n"
                       "    values: [hyperbolic, gaussian]\n")
        p = self.problems(text)
        self.assertTrue(any("values[0]: value 0.9 is out of range; allowed: 1 <= h/dp <= 3"
                            in x for x in p), p)
        self.assertTrue(any("'gaussian' is not allowed; allowed: hyperbolic, cubic_spline, "
                            "wendland_c2" in x for x in p), p)

    def test_too_few_spacings(self):
        p = self.problems(GOOD.replace("[0.008, 0.0056568542, 0.004]", "[0.008, 0.004]"))
        self.assertTrue(any("needs at least 3" in x for x in p), p)

    def test_missing_required(self):
        p = self.problems("root: {root}\nengine: cpu\n")
        joined = "\n".join(p)
        for key in ("name: required key missing", "base_scene: required key missing",
                    "ladders: required key missing"):
            self.assertIn(key, joined)

    def test_missing_base_scene_file(self):
        p = self.problems(GOOD.replace("tiny/footpad-impact.yaml", "tiny/nope.yaml"))
        self.assertTrue(any("base_scene: no such file" in x for x in p), p)

    def test_engine_and_quantity(self):
        p = self.problems(GOOD.replace("engine: cpu", "engine: tpu") +
                          "quantities: [peak_force]\n")
        self.assertTrue(any("engine: value 'tpu' is not allowed; allowed: cpu, gpu, auto" in x
                            for x in p), p)
        self.assertTrue(any("quantities[0]: 'peak_force' is not allowed" in x for x in p), p)

    def test_override_paths(self):
        p = self.problems(GOOD + "overrides:\n  solver.x: 1\n  run..y: 2\n")
        self.assertTrue(any("overrides.solver.x: unknown scene block 'solver'" in x for x in p), p)
        self.assertTrue(any("overrides.run..y: not a scene key path" in x for x in p), p)

    def test_duplicates(self):
        p = self.problems(GOOD + "  - name: spacing\n    kind: kernel\n    values: [hyperbolic, "
                          "hyperbolic]\n")
        self.assertTrue(any("ladder 'spacing' is defined twice" in x for x in p), p)
        self.assertTrue(any("a value is listed twice" in x for x in p), p)

    def test_expectations(self):
        p = self.problems(GOOD + "expect:\n  - ladder: nope\n    quantity: peak_axial_force_n\n"
                          "    observed_order: [2.5, 0.5]\n  - ladder: spacing\n"
                          "    quantity: max_penetration_depth_m\n")
        joined = "\n".join(p)
        self.assertIn("expect[0].ladder: 'nope' is not a ladder", joined)
        self.assertIn("expect[0].observed_order: low 2.5 is above high 0.5", joined)
        self.assertIn("expect[1]: nothing to check", joined)

    def test_duplicate_yaml_key(self):
        p = self.problems(GOOD + "engine: gpu\n")
        self.assertTrue(any("'engine' given twice" in x for x in p), p)

    def test_all_problems_reported_together(self):
        p = self.problems(GOOD.replace("engine: cpu", "engine: x").replace(
            "kind: particle_spacing", "kind: y") + "bogus: 1\n")
        self.assertGreaterEqual(len(p), 3)

    def test_cli_exit_status_and_message(self):
        path = self.write(GOOD.replace("engine: cpu", "engine: tpu"))
        script = os.path.join(_paths.PACKAGE_DIR, "converge.py")
        r = subprocess.run([sys.executable, script, "plan", path], capture_output=True,
                           text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn(f"{path}: engine: value 'tpu' is not allowed", r.stderr)


if __name__ == "__main__":
    unittest.main()
