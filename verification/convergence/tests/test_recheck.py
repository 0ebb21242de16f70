"""recheck.py, the independent recomputation of committed results: its own formulas against
Celik et al. (2008) Table 1 and a power law with a known answer, the committed paper-case
results (they must agree), and copies of them with one value changed (each change must be
caught and named)."""
import copy
import io
import json
import os
import shutil
import tempfile
import unittest
from contextlib import redirect_stdout

from verification.convergence import recheck

from . import _paths

COMMITTED = os.path.join(_paths.REPO_ROOT, "verification", "convergence", "results", "convergence-paper-case2")
PARETO = [os.path.join(_paths.REPO_ROOT, "benchmarks", "results", "convergence-" + s)
          for s in ("spacing-paper", "hdp", "kernel", "bed-size-paper")]
STUDY = "convergence-spacing-paper"


class Formulas(unittest.TestCase):
    def test_celik_table1_column1(self):
        # Celik et al. (2008) Table 1, column 1: h = (1/N)^(1/2), published p = 1.53, phi_ext 6.1685.
        h = [(1.0 / n) ** 0.5 for n in (18000, 8000, 4500)]
        f = (6.063, 5.972, 5.863)
        eps21, eps32 = f[1] - f[0], f[2] - f[1]
        self.assertEqual(recheck.classify(eps21, eps32), "monotone convergence")
        p = recheck.celik_order(eps21, eps32, h[1] / h[0], h[2] / h[1])
        self.assertAlmostEqual(p, 1.53, delta=0.005)
        rp = (h[1] / h[0]) ** p
        self.assertAlmostEqual((rp * f[0] - f[1]) / (rp - 1), 6.1685, delta=0.00005)
        # GCI_fine = 1.25 e_a21/(r21^p - 1): published 2.2 %
        self.assertAlmostEqual(recheck.FS * abs((f[1] - f[0]) / f[0]) / (rp - 1), 0.022, delta=0.0005)

    def test_power_law_with_a_non_constant_ratio(self):
        h = [0.001, 0.0015, 0.0024]
        f = [3.0 + 7.0 * x ** 1.6 for x in h]
        p = recheck.celik_order(f[1] - f[0], f[2] - f[1], h[1] / h[0], h[2] / h[1])
        self.assertAlmostEqual(p, 1.6, places=9)

    def test_a_diverging_power_law_has_its_negative_order(self):
        h = [1.0, 1.5, 2.4]
        f = [x ** -0.5 for x in h]
        self.assertEqual(recheck.classify(f[1] - f[0], f[2] - f[1]), "monotone divergence")
        self.assertAlmostEqual(recheck.celik_order(f[1] - f[0], f[2] - f[1], 1.5, 1.6), -0.5, places=9)

    def test_classification(self):
        self.assertEqual(recheck.classify(-1.0, -2.0), "monotone convergence")
        self.assertEqual(recheck.classify(-2.0, -1.0), "monotone divergence")
        self.assertEqual(recheck.classify(1.0, -2.0), "oscillatory convergence")
        self.assertEqual(recheck.classify(2.0, -1.0), "oscillatory divergence")
        self.assertEqual(recheck.classify(0.0, 0.0), recheck.CONVERGED)
        self.assertEqual(recheck.classify(0.0, -1.0), recheck.DEGENERATE)
        self.assertEqual(recheck.classify(-1.0, 0.0), recheck.DEGENERATE)

    def test_linear_fit_recovers_a_power_law(self):
        h = [0.002, 0.0028, 0.004, 0.0057]
        f0, c, rms = recheck.linear_fit(h, [0.02 - 0.5 * x ** 0.7 for x in h], 0.7)
        self.assertAlmostEqual(f0, 0.02, places=12)
        self.assertAlmostEqual(c, -0.5, places=9)
        self.assertLess(rms, 1e-15)


def run_recheck(*args):
    out = io.StringIO()
    with redirect_stdout(out):
        status = recheck.main(list(args))
    return status, out.getvalue()


@unittest.skipUnless(os.path.isdir(COMMITTED), "the committed paper-case results are not in this tree")
class CommittedResults(unittest.TestCase):
    def test_the_committed_paper_case_results_agree_with_their_raw_outputs(self):
        args = [COMMITTED]
        for directory in PARETO:
            args += ["--pareto", directory]
        status, out = run_recheck(*args)
        self.assertEqual(status, 0, out)
        self.assertIn(" 0 differ", out)
        for study in ("spacing-paper", "hdp", "kernel", "bed-size-paper"):
            self.assertIn(f"convergence-{study}: ", out)


@unittest.skipUnless(os.path.isfile(os.path.join(COMMITTED, "analysis", STUDY, "results.json")),
                     "the committed paper-case results are not in this tree")
class ChangedCopies(unittest.TestCase):
    """A copy of the spacing study's results and raw outputs with one value changed."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="recheck-test-")
        self.root = os.path.join(self.tmp, "root")
        os.makedirs(os.path.join(self.root, "analysis", STUDY))
        with open(os.path.join(COMMITTED, "analysis", STUDY, "results.json")) as f:
            self.results = json.load(f)
        labels = {lv["label"] for ladder in self.results["ladders"].values() for lv in ladder["levels"]}
        for label in labels:
            os.makedirs(os.path.join(self.root, "runs", label))
            shutil.copy(os.path.join(COMMITTED, "runs", label, "summary.json"),
                        os.path.join(self.root, "runs", label, "summary.json"))

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def recheck_with(self, change):
        results = copy.deepcopy(self.results)
        change(results)
        with open(os.path.join(self.root, "analysis", STUDY, "results.json"), "w") as f:
            json.dump(results, f)
        return run_recheck(self.root)

    def assert_caught(self, change, named):
        """recheck.py exits 1 on the copy changed by `change` and names `named` in its report."""
        status, out = self.recheck_with(change)
        self.assertEqual(status, 1)
        self.assertIn(named, out)

    def finest(self, results, quantity):
        return results["ladders"]["spacing"]["quantities"][quantity]["refinement"]

    def test_unchanged_copy_agrees(self):
        status, out = self.recheck_with(lambda r: None)
        self.assertEqual(status, 0, out)

    def test_a_changed_order_is_caught(self):
        def change(r):
            self.finest(r, "max_penetration_depth_m")["triplets"][0]["order"] *= 1.0001
        self.assert_caught(change, "order p")

    def test_a_changed_gci_is_caught(self):
        def change(r):
            self.finest(r, "peak_axial_force_n")["triplets"][0]["gci_fine21"] *= 1.001
        self.assert_caught(change, "GCI_fine")

    def test_a_changed_classification_is_caught(self):
        def change(r):
            self.finest(r, "peak_axial_force_n")["triplets"][1]["convergence"] = "monotone convergence"
        self.assert_caught(change, "classification")

    def test_a_level_value_that_is_not_the_runs_is_caught(self):
        def change(r):
            r["ladders"]["spacing"]["levels"][2]["quantities"]["peak_axial_force_n"] += 0.01
        self.assert_caught(change, "dp-4mm peak_axial_force_n (raw)")

    def test_a_fit_that_is_not_the_least_squares_one_is_caught(self):
        def change(r):
            fit = self.finest(r, "max_penetration_depth_m")["fit"]
            fit["order"] += 0.01
        self.assert_caught(change, "fit")

    def test_a_gci_from_the_wrong_ratio_is_caught(self):
        def change(r):
            t = self.finest(r, "peak_axial_force_n")["triplets"][0]
            t["gci_fine21"] = 1.25 * t["e_a21"] / (t["r32"] ** t["order"] - 1)   # r32 for r21
        self.assert_caught(change, "GCI_fine")

    def test_a_changed_divergent_order_is_caught(self):
        def change(r):
            self.finest(r, "peak_axial_force_n")["triplets"][1]["order"] = None
        self.assert_caught(change, "triplet 1 order p")

    def test_a_summary_that_is_not_the_finest_triplets_is_caught(self):
        def change(r):
            self.finest(r, "peak_axial_force_n")["order"] = 9.0
        self.assert_caught(change, "summary order")

    def test_a_triplet_of_other_levels_is_caught(self):
        def change(r):
            t = self.finest(r, "max_penetration_depth_m")["triplets"][1]
            t["f"] = [v * 1.01 for v in t["f"]]
        self.assert_caught(change, "triplet 1 levels")

    def test_a_changed_reference_is_caught(self):
        def change(r):
            r["reference"]["peak_axial_force_n"]["value"] = 1700.0
        self.assert_caught(change, "reference peak_axial_force_n")

    def test_a_sensitivity_value_that_is_not_a_runs_is_caught(self):
        def change(r):
            s = r["ladders"]["engine"]["quantities"]["peak_axial_force_n"]["sensitivity"]
            s["levels"][0]["f"] *= 1.05
            s["levels"][0]["relative_change"] = (s["levels"][0]["f"] - s["reference_f"]) / abs(s["reference_f"])
            s["relative_spread"] = abs(s["levels"][0]["relative_change"])
        self.assert_caught(change, "is a run's")

    def test_a_missing_summary_is_exit_status_2(self):
        os.remove(os.path.join(self.root, "runs", "dp-4mm", "summary.json"))
        status, out = self.recheck_with(lambda r: None)
        self.assertEqual(status, 2)

    def test_a_changed_sensitivity_is_caught(self):
        def change(r):
            r["ladders"]["engine"]["quantities"]["peak_axial_force_n"]["sensitivity"]["relative_spread"] *= 2
        self.assert_caught(change, "spread")

    def test_a_changed_raw_output_is_caught(self):
        path = os.path.join(self.root, "runs", "dp-2mm", "summary.json")
        with open(path) as f:
            summary = json.load(f)
        summary["bodies"][0]["max_penetration_depth_m"] *= 1.000001
        with open(path, "w") as f:
            json.dump(summary, f)
        self.assert_caught(lambda r: None, "dp-2mm")


if __name__ == "__main__":
    unittest.main()
