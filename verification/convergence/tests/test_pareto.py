"""Pareto front and cheapest-run query on hand-made sets."""
import unittest

from verification.convergence import pareto_front as P


def pts(*pairs):
    return [{"label": f"r{i}", "cost": c, "error": e} for i, (c, e) in enumerate(pairs)]


class Front(unittest.TestCase):
    def test_hand_made_set(self):
        # (cost, error):      r0        r1        r2        r3        r4         r5
        points = pts((10, 0.20), (20, 0.10), (15, 0.30), (40, 0.02), (30, 0.10), (5, 0.50))
        front = P.pareto_front(points)
        # r2 is dominated by r0 (cheaper and better); r4 by r1 (cheaper, equal error)
        self.assertEqual([p["label"] for p in front], ["r5", "r0", "r1", "r3"])
        errors = [p["error"] for p in front]
        self.assertEqual(errors, sorted(errors, reverse=True))

    def test_every_dominated_point_is_dominated_by_a_front_point(self):
        points = pts((1, 0.9), (2, 0.5), (3, 0.6), (4, 0.1), (5, 0.1), (2, 0.7), (6, 0.05))
        front = P.pareto_front(points)
        labels = {p["label"] for p in front}
        for p in points:
            if p["label"] in labels:
                self.assertFalse(any(P.dominates(q, p) for q in points))
            else:
                self.assertTrue(any(P.dominates(q, p) for q in front))

    def test_ties(self):
        points = pts((10, 0.1), (10, 0.1), (10, 0.2), (20, 0.1))
        front = P.pareto_front(points)
        self.assertEqual(sorted(p["label"] for p in front), ["r0", "r1"])

    def test_empty(self):
        self.assertEqual(P.pareto_front([]), [])


class Cheapest(unittest.TestCase):
    points = pts((10, 0.20), (20, 0.10), (15, 0.30), (40, 0.02), (30, 0.04), (5, 0.50))

    def test_tolerance(self):
        self.assertEqual(P.cheapest(self.points, 0.05)["label"], "r4")
        self.assertEqual(P.cheapest(self.points, 0.10)["label"], "r1")
        self.assertEqual(P.cheapest(self.points, 0.02)["label"], "r3")
        self.assertEqual(P.cheapest(self.points, 1.0)["label"], "r5")

    def test_none_meets_it(self):
        self.assertIsNone(P.cheapest(self.points, 0.01))

    def test_cheapest_is_on_the_front(self):
        front = {p["label"] for p in P.pareto_front(self.points)}
        for tol in (0.5, 0.3, 0.2, 0.1, 0.05, 0.02):
            self.assertIn(P.cheapest(self.points, tol)["label"], front)


class Points(unittest.TestCase):
    def analysis(self):
        run = {"state": "complete", "wall_seconds": 100.0, "particle_steps": 1000,
               "particle_steps_per_second": 10.0, "quantities": {"a": 110.0, "b": 0.95},
               "resolved": {"dp_m": 0.004}}
        slow = dict(run, wall_seconds=400.0, quantities={"a": 101.0, "b": 0.99})
        failed = {"state": "failed", "quantities": {}}
        return {"reference": {"a": {"value": 100.0}, "b": {"value": 1.0}},
                "runs": {"fast": run, "slow": slow, "bad": failed},
                "ladders": {"spacing": {"levels": [{"label": "fast"}, {"label": "slow"}]}}}

    def study(self):
        class S:
            quantities = ["a", "b"]
        return S()

    def test_errors_against_the_reference(self):
        points, skipped = P.build_points(self.study(), self.analysis())
        by = {p["label"]: p for p in points}
        self.assertAlmostEqual(by["fast"]["errors"]["a"], 0.10)
        self.assertAlmostEqual(by["fast"]["errors"]["b"], 0.05)
        self.assertAlmostEqual(by["fast"]["error"], 0.10)            # the max
        self.assertAlmostEqual(by["slow"]["error"], 0.01)
        self.assertEqual(by["fast"]["ladders"], ["spacing"])
        self.assertEqual(skipped, [("bad", "failed")])
        one, _ = P.build_points(self.study(), self.analysis(), quantities=["b"])
        self.assertAlmostEqual({p["label"]: p for p in one}["fast"]["error"], 0.05)
        steps, _ = P.build_points(self.study(), self.analysis(), cost="particle_steps")
        self.assertEqual({p["label"]: p for p in steps}["fast"]["cost"], 1000.0)

    def test_no_reference(self):
        a = self.analysis()
        a["reference"]["a"]["value"] = None
        points, skipped = P.build_points(self.study(), a)
        self.assertEqual(points, [])
        self.assertIn("no reference value", skipped[0][1])


if __name__ == "__main__":
    unittest.main()


class Reference(unittest.TestCase):
    """The reference values the errors are against (results.reference_values)."""

    def analysis(self, extrapolated, fit):
        ref = {"extrapolated": extrapolated, "fit": fit, "levels": [{"f": 9.0}],
               "order": 1.0, "gci_fine": 0.01,
               "finest": {"gci_fine21_fit_order": 0.02}}
        return {"ladders": {"sp": {"quantities": {"a": {"refinement": ref}}}}}

    def study(self, method):
        class S:
            quantities = ["a"]
            reference_ladder = "sp"
            reference_at = None
            reference_method = method
        return S()

    def test_methods_and_fallbacks(self):
        from verification.convergence import results
        good_fit = {"f0": 11.0, "order": 1.5, "at_bound": False}
        r = results.reference_values(self.study("finest_triplet"), self.analysis(10.0, good_fit))
        self.assertEqual(r["a"]["value"], 10.0)
        self.assertIn("Richardson", r["a"]["source"])
        r = results.reference_values(self.study("least_squares"), self.analysis(10.0, good_fit))
        self.assertEqual(r["a"]["value"], 11.0)
        self.assertEqual(r["a"]["gci_fine"], 0.02)
        r = results.reference_values(self.study("finest_triplet"), self.analysis(None, good_fit))
        self.assertEqual(r["a"]["value"], 11.0)          # no Richardson: the fit's f0
        bad_fit = {"f0": 11.0, "order": 8.0, "at_bound": True}
        r = results.reference_values(self.study("finest_triplet"), self.analysis(None, bad_fit))
        self.assertEqual(r["a"]["value"], 9.0)           # neither: the finest level, flagged
        self.assertIn("NOT converged", r["a"]["source"])
