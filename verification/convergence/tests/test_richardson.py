"""The convergence mathematics on synthetic data with known answers, and Celik et al. (2008)
Table 1."""
import math
import unittest

from verification.convergence import richardson as R


def power_law(f0, C, p):
    return lambda h: f0 + C * h ** p


class PowerLawConstantRatio(unittest.TestCase):
    """f(h) = f0 + C h^p on h, h r, h r^2: the observed order is p, Richardson gives f0, and the
    GCI and the asymptotic ratio follow from their definitions."""

    def check(self, f0, C, p, h1, r):
        f = power_law(f0, C, p)
        hs = [h1, h1 * r, h1 * r * r]
        t = R.analyze_triplet(hs, [f(h) for h in hs])
        self.assertEqual(t.convergence, R.MONOTONE)
        self.assertEqual(t.order_method, "closed form")
        self.assertAlmostEqual(t.order, p, places=9)
        self.assertAlmostEqual(t.extrapolated, f0, delta=1e-9 * abs(f0))
        f1, f2, f3 = (f(h) for h in hs)
        # GCI_fine = 1.25 |(f1 - f2)/f1| / (r^p - 1); GCI_32 likewise; ratio = f1/f2 exactly
        self.assertAlmostEqual(t.gci_fine21, 1.25 * abs((f1 - f2) / f1) / (r ** p - 1), places=12)
        self.assertAlmostEqual(t.gci_32, 1.25 * abs((f2 - f3) / f2) / (r ** p - 1), places=12)
        self.assertAlmostEqual(t.asymptotic_ratio, f1 / f2, places=9)
        self.assertAlmostEqual(t.e_ext21, abs((f0 - f1) / f0), delta=1e-9)
        self.assertIsNone(t.oscillation_half_range)

    def test_first_order(self):
        self.check(1000.0, 2.0e4, 1.0, 0.002, 2 ** 0.5)

    def test_second_order_decreasing(self):
        self.check(0.02, -50.0, 2.0, 0.0015, 2 ** (1 / 3))

    def test_fractional_order_ratio_two(self):
        self.check(-3.5, 0.8, 1.37, 0.01, 2.0)

    def test_formula_of_the_issue(self):
        # p = ln((f3 - f2)/(f2 - f1))/ln r; f_exact = f1 + (f1 - f2)/(r^p - 1)
        f1, f2, f3, r = 1.0, 1.04, 1.2, 2.0
        t = R.analyze_triplet([1.0, 2.0, 4.0], [f1, f2, f3])
        self.assertAlmostEqual(t.order, math.log((f3 - f2) / (f2 - f1)) / math.log(r), places=12)
        self.assertAlmostEqual(t.order, 2.0, places=12)
        self.assertAlmostEqual(t.extrapolated, f1 + (f1 - f2) / (r ** 2 - 1), places=12)
        # hand computation: f_ext = 1 - 0.04/3 = 0.986667; GCI_fine = 1.25 * 0.04 / 3
        self.assertAlmostEqual(t.extrapolated, 0.9866666666666667, places=12)
        self.assertAlmostEqual(t.gci_fine21, 0.016666666666666666, places=12)
        self.assertAlmostEqual(t.gci_32, 1.25 * (0.16 / 1.04) / 3.0, places=12)
        self.assertAlmostEqual(t.asymptotic_ratio, 1.0 / 1.04, places=12)

    def test_input_order_does_not_matter(self):
        a = R.analyze_triplet([4.0, 1.0, 2.0], [1.2, 1.0, 1.04])
        self.assertAlmostEqual(a.order, 2.0, places=12)
        self.assertEqual(a.h, (1.0, 2.0, 4.0))


class PowerLawVaryingRatio(unittest.TestCase):
    def test_celik_root_recovers_the_order(self):
        f = power_law(5.0, 3.0, 1.6)
        hs = [0.01, 0.015, 0.02]      # r21 = 1.5, r32 = 1.333
        t = R.analyze_triplet(hs, [f(h) for h in hs])
        self.assertEqual(t.order_method, "root of Celik Eq. 3")
        self.assertAlmostEqual(t.order, 1.6, places=9)
        self.assertAlmostEqual(t.extrapolated, 5.0, places=9)

    def test_nearly_constant_ratio(self):
        # the rounded sqrt-2 ladder of the paper study (8, 5.6568542, 4 mm)
        f = power_law(1.0, 10.0, 1.2)
        hs = [0.004, 0.0056568542, 0.008]
        t = R.analyze_triplet(hs, [f(h) for h in hs])
        self.assertAlmostEqual(t.order, 1.2, places=7)
        self.assertAlmostEqual(t.extrapolated, 1.0, places=9)


class CelikTable1(unittest.TestCase):
    """Celik et al. (2008), J. Fluids Eng. 130, 078001, Table 1: three 2-D grids, h = (1/N)^(1/2).
    Published (rounded): column 1 p = 1.53, phi_ext = 6.1685, e_a = 1.5 %, e_ext = 1.7 %,
    GCI = 2.2 %; column 2 p = 0.75, phi_ext = 10.8801, e_a = 0.6 %, GCI = 1.1 %; column 3
    (oscillatory) p = 1.51, phi_ext = 6.0269, e_a = 0.7 %, e_ext = 0.4 %, GCI = 0.5 %."""

    @staticmethod
    def run_column(cells, phi):
        return R.analyze_triplet([(1.0 / n) ** 0.5 for n in cells], phi)

    def test_column1_monotone(self):
        t = self.run_column((18000, 8000, 4500), (6.063, 5.972, 5.863))
        self.assertEqual(t.convergence, R.MONOTONE)
        self.assertAlmostEqual(t.r21, 1.5, places=12)
        self.assertAlmostEqual(t.r32, 1.3333, places=4)
        self.assertEqual(round(t.order, 2), 1.53)
        self.assertEqual(round(t.extrapolated, 4), 6.1685)
        self.assertEqual(round(100 * t.e_a21, 1), 1.5)
        self.assertEqual(round(100 * t.e_ext21, 1), 1.7)
        self.assertEqual(round(100 * t.gci_fine21, 1), 2.2)

    def test_column2_low_order(self):
        t = self.run_column((18000, 4500, 980), (10.7880, 10.7250, 10.6050))
        self.assertEqual(t.convergence, R.MONOTONE)
        self.assertAlmostEqual(t.r21, 2.0, places=12)
        self.assertEqual(round(t.r32, 3), 2.143)
        self.assertEqual(round(t.order, 2), 0.75)
        self.assertEqual(round(t.extrapolated, 4), 10.8801)
        self.assertEqual(round(100 * t.e_a21, 1), 0.6)
        self.assertEqual(round(100 * t.gci_fine21, 1), 1.1)

    def test_column3_oscillatory(self):
        t = self.run_column((18000, 4500, 980), (6.0042, 5.9624, 6.0909))
        self.assertEqual(t.convergence, R.OSCILLATORY)
        self.assertEqual(round(t.order, 2), 1.51)
        self.assertEqual(round(t.extrapolated, 4), 6.0269)
        self.assertEqual(round(100 * t.e_a21, 1), 0.7)
        self.assertEqual(round(100 * t.e_ext21, 1), 0.4)
        self.assertEqual(round(100 * t.gci_fine21, 1), 0.5)


class Classification(unittest.TestCase):
    def test_oscillatory_is_reported_not_nan(self):
        # eps21 = 0.2, eps32 = -0.4: R = -0.5; p = ln 2 / ln 2 = 1; f_ext = 10 - 0.2 = 9.8
        t = R.analyze_triplet([1.0, 2.0, 4.0], [10.0, 10.2, 9.8])
        self.assertEqual(t.convergence, R.OSCILLATORY)
        self.assertAlmostEqual(t.convergence_ratio, -0.5)
        self.assertAlmostEqual(t.order, 1.0, places=12)
        self.assertAlmostEqual(t.extrapolated, 9.8, places=12)
        self.assertAlmostEqual(t.oscillation_half_range, 0.2, places=12)
        for v in (t.order, t.extrapolated, t.gci_fine21, t.asymptotic_ratio):
            self.assertTrue(v is not None and math.isfinite(v))
        self.assertTrue(any("oscillatory" in n for n in t.notes))

    def test_monotone_divergence_has_no_extrapolation(self):
        t = R.analyze_triplet([1.0, 2.0, 4.0], [1.0, 1.2, 1.3])   # differences grow
        self.assertEqual(t.convergence, R.MONOTONE_DIVERGENCE)
        self.assertAlmostEqual(t.order, -1.0, places=12)
        self.assertIsNone(t.extrapolated)
        self.assertIsNone(t.gci_fine21)
        self.assertTrue(t.notes)

    def test_monotone_divergence_with_unequal_ratios_has_its_negative_order(self):
        # f = h^-0.5 on h = 1, 1.5, 2.4: the differences grow under refinement; Celik Eq. 3 is
        # exact for a power law, and r21^p - 1, r32^p - 1 are both negative for p < 0.
        hs = [1.0, 1.5, 2.4]
        t = R.analyze_triplet(hs, [h ** -0.5 for h in hs])
        self.assertEqual(t.convergence, R.MONOTONE_DIVERGENCE)
        self.assertEqual(t.order_method, "root of Celik Eq. 3")
        self.assertAlmostEqual(t.order, -0.5, places=9)
        self.assertIsNone(t.extrapolated)

    def test_oscillatory_divergence(self):
        t = R.analyze_triplet([1.0, 2.0, 4.0], [1.0, 1.4, 1.2])
        self.assertEqual(t.convergence, R.OSCILLATORY_DIVERGENCE)
        self.assertIsNone(t.extrapolated)
        self.assertAlmostEqual(t.oscillation_half_range, 0.2, places=12)

    def test_converged_and_degenerate(self):
        t = R.analyze_triplet([1.0, 2.0, 4.0], [3.0, 3.0, 3.0])
        self.assertEqual(t.convergence, R.CONVERGED)
        self.assertEqual(t.extrapolated, 3.0)
        self.assertEqual(t.gci_fine21, 0.0)
        t = R.analyze_triplet([1.0, 2.0, 4.0], [3.0, 3.0, 3.5])
        self.assertEqual(t.convergence, R.DEGENERATE)
        self.assertIsNone(t.order)
        self.assertIsNone(t.extrapolated)

    def test_classify(self):
        self.assertEqual(R.classify(0.5, 1.0), R.MONOTONE)
        self.assertEqual(R.classify(-0.5, 1.0), R.OSCILLATORY)
        self.assertEqual(R.classify(2.0, 1.0), R.MONOTONE_DIVERGENCE)
        self.assertEqual(R.classify(-2.0, 1.0), R.OSCILLATORY_DIVERGENCE)

    def test_bad_input(self):
        with self.assertRaises(ValueError):
            R.analyze_triplet([1.0, 1.0, 2.0], [1.0, 2.0, 3.0])
        with self.assertRaises(ValueError):
            R.analyze_triplet([1.0, 2.0, 4.0], [1.0, float("nan"), 3.0])


class LeastSquares(unittest.TestCase):
    def test_five_levels_recover_the_law(self):
        f = power_law(1000.0, 2.0e4, 1.0)
        hs = [0.008 / 2 ** (k / 2) for k in range(5)]
        fit = R.fit_power_law(hs, [f(h) for h in hs])
        self.assertAlmostEqual(fit.order, 1.0, places=6)
        self.assertAlmostEqual(fit.f0, 1000.0, places=4)
        self.assertAlmostEqual(fit.C, 2.0e4, delta=1.0)
        self.assertFalse(fit.at_bound)
        self.assertLess(fit.rms_residual, 1e-6)

    def test_three_levels_equal_the_triplet(self):
        hs, fs = [1.0, 2.0, 4.0], [1.0, 1.04, 1.2]
        fit = R.fit_power_law(hs, fs)
        self.assertAlmostEqual(fit.order, 2.0, places=6)
        self.assertAlmostEqual(fit.f0, R.analyze_triplet(hs, fs).extrapolated, places=6)

    def test_noisy_levels(self):
        f = power_law(2.0, 0.5, 1.5)
        hs = [0.1, 0.2, 0.4, 0.8]
        noise = [1e-4, -1e-4, 1e-4, -1e-4]
        fit = R.fit_power_law(hs, [f(h) + e for h, e in zip(hs, noise)])
        self.assertAlmostEqual(fit.order, 1.5, delta=0.02)
        self.assertAlmostEqual(fit.f0, 2.0, delta=1e-3)

    def test_no_convergent_law(self):
        fit = R.fit_power_law([1.0, 2.0, 4.0, 8.0], [1.0, 1.3, 1.5, 1.6])  # diverging
        self.assertTrue(fit.at_bound)
        self.assertTrue(fit.note)

    def test_too_few_levels(self):
        self.assertIsNone(R.fit_power_law([1.0, 2.0], [1.0, 2.0]).order)


class Refinement(unittest.TestCase):
    def test_all_triplets_finest_first(self):
        f = power_law(1.0, 1.0, 2.0)
        hs = [0.8, 0.4, 0.2, 0.1]
        a = R.analyze_refinement(hs, [f(h) for h in hs])
        self.assertEqual(a["h"], [0.1, 0.2, 0.4, 0.8])
        self.assertEqual(len(a["triplets"]), 2)
        self.assertEqual(a["triplets"][0]["h"], [0.1, 0.2, 0.4])
        self.assertTrue(a["constant_ratio"])
        for t in a["triplets"]:
            self.assertAlmostEqual(t["order"], 2.0, places=9)
            # exact power law: the least-squares p equals p, so the ratio is f1/f2
            self.assertAlmostEqual(t["asymptotic_ratio_fit_order"], t["f"][0] / t["f"][1],
                                   places=5)
            self.assertAlmostEqual(t["gci_fine21_fit_order"], t["gci_fine21"], places=6)

    def test_asymptotic_ratio_with_the_fitted_order(self):
        # a triplet's own p makes Roache's ratio f1/f2 whatever the data; the fitted p does not
        hs = [1.0, 2.0, 4.0, 8.0]
        fs = [1.0 + 0.01 * h ** 1.0 for h in hs]
        fs[0] += 0.004            # a perturbed finest level
        a = R.analyze_refinement(hs, fs)
        t = a["triplets"][0]
        self.assertAlmostEqual(t["asymptotic_ratio"], fs[0] / fs[1], places=12)
        self.assertGreater(abs(t["asymptotic_ratio_fit_order"] - 1.0), 0.1)


class Sensitivity(unittest.TestCase):
    def test_relative_change_against_the_reference(self):
        s = R.sensitivity([0.4, 0.5, 0.6, 0.7], [110.0, 104.0, 101.0, 100.0], 3)
        self.assertEqual(s["reference_f"], 100.0)
        self.assertAlmostEqual(s["levels"][0]["relative_change"], 0.10)
        self.assertAlmostEqual(s["levels"][3]["relative_change"], 0.0)
        self.assertAlmostEqual(s["relative_spread"], 0.10)


if __name__ == "__main__":
    unittest.main()
