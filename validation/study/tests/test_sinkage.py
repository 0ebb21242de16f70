"""sinkage.py and theory.py's fit glue on a synthetic plate sinkage with a known law.

The synthetic plate: depth z = v (t - t_c) after a 1 mm gap at v = 0.25 m/s, force
F = pi b^2 k z^n plus a contact transient A exp(-(t - t_c)/tau). Checked: p = F/(pi b^2)
sample by sample; the window's low end = max(min_depth, min_depth_dp dp, v N L_z/c_s)
(hand-computed for each of the three binding in turn); max_depth; at most max_samples, evenly
spread; only rows below the surface; refusals. With the sph-theory executable (ctest passes
SPH_THEORY_EXECUTABLE): the fit of the windowed samples of an exact power law returns k and n
to 1e-6, and the fitted Bekker YAML is accepted by `sph-theory impact --bekker` with the same
k_eq at the footpad radius.
"""
import math
import os
import tempfile
import unittest

import numpy as np

from . import _paths
from . import synthetic
from validation.study import sinkage, theory
from validation.study import timeseries as T

B = 0.0415
K, N = 3.0e6, 0.8


def plate_ts(v=0.25, gap=0.001, t_end=0.2, dt=2e-5, transient=(2e4, 0.002)):
    t = np.arange(0.0, t_end, dt)
    t_c = gap / v
    z = -gap + v * t
    area = math.pi * B ** 2
    f = np.where(z > 0, area * K * np.maximum(z, 0) ** N +
                 transient[0] * np.exp(-np.maximum(t - t_c, 0) / transient[1]), 0.0)
    cols = {"time_s": t, "footpad_penetration_depth_m": z, "footpad_axial_force_n": f,
            "footpad_velocity_z_m_s": np.full(len(t), -v)}
    return T.parse(synthetic.timeseries_text(cols).splitlines(True)), cols


class Extract(unittest.TestCase):
    def test_pressure_and_window(self):
        ts, cols = plate_ts()
        cs, lz, dp = 60.81, 0.12, 0.005
        # min_depth binds: 12 mm > 2 dp = 10 mm > transient 0.25 x 4 x 0.12 / 60.81 = 2 mm
        r = sinkage.extract(ts, "footpad", B, dp, lz, 0.25, cs, min_depth_m=0.012,
                            transient_wave_transits=4, max_samples=100000)
        self.assertAlmostEqual(r["window_m"][0], 0.012)
        self.assertEqual(r["window_low_set_by"], "min_depth_m")
        self.assertAlmostEqual(r["window_m"][1], cols["footpad_penetration_depth_m"].max())
        self.assertAlmostEqual(r["transient_depth_m"], 0.25 * 4 * lz / cs, delta=1e-15)
        z = cols["footpad_penetration_depth_m"]
        f = cols["footpad_axial_force_n"]
        sel = (z >= 0.012)
        np.testing.assert_array_equal(r["fit_z_m"], z[sel])
        np.testing.assert_allclose(r["fit_p_pa"], f[sel] / (math.pi * B ** 2), rtol=1e-15)
        self.assertTrue(np.all(r["z_m"] > 0))
        self.assertEqual(r["rows_below_surface"], int(np.sum(z > 0)))
        # the resolution floor binds
        r = sinkage.extract(ts, "footpad", B, 0.008, lz, 0.25, cs, min_depth_m=0.005,
                            transient_wave_transits=0)
        self.assertAlmostEqual(r["window_m"][0], 0.016)
        self.assertEqual(r["window_low_set_by"], "2 dp")
        r = sinkage.extract(ts, "footpad", B, 0.008, lz, 0.25, cs, min_depth_m=0.005,
                            transient_wave_transits=0, min_depth_dp=0.5)
        self.assertAlmostEqual(r["window_m"][0], 0.005)
        # the transient binds: 40 transits of 0.12 m at 0.25 m/s = 19.7 mm
        r = sinkage.extract(ts, "footpad", B, dp, lz, 0.25, cs, min_depth_m=0.005,
                            transient_wave_transits=40)
        self.assertAlmostEqual(r["window_m"][0], 0.25 * 40 * lz / cs)
        self.assertEqual(r["window_low_set_by"], "transient")
        self.assertTrue(np.all(r["fit_z_m"] >= r["window_m"][0]))

    def test_max_depth_and_subsampling(self):
        ts, _ = plate_ts()
        r = sinkage.extract(ts, "footpad", B, 0.005, 0.12, 0.25, 60.81, min_depth_m=0.01,
                            max_depth_m=0.03, max_samples=50)
        self.assertEqual(r["window_m"][1], 0.03)
        self.assertLessEqual(len(r["fit_z_m"]), 50)
        self.assertGreaterEqual(len(r["fit_z_m"]), 49)
        self.assertTrue(np.all((r["fit_z_m"] >= 0.01) & (r["fit_z_m"] <= 0.03)))
        gaps = np.diff(r["fit_z_m"])
        self.assertLess(gaps.max() / gaps.min(), 1.1)  # evenly spread

    def test_refusals(self):
        ts, _ = plate_ts(t_end=0.02)    # 4 mm deep at most, the window starts at 10 mm
        with self.assertRaisesRegex(sinkage.SinkageError, "samples in the fit window"):
            sinkage.extract(ts, "footpad", B, 0.005, 0.12, 0.25, 60.81)
        ts, _ = plate_ts(t_end=0.003)   # never below the surface
        with self.assertRaisesRegex(sinkage.SinkageError, "never goes below the bed surface"):
            sinkage.extract(ts, "footpad", B, 0.005, 0.12, 0.25, 60.81)

    def test_quasi_static_numbers(self):
        q = sinkage.quasi_static_numbers(0.25, 1202.0, 60.81)
        self.assertAlmostEqual(q["inertial_pressure_pa"], 1202 * 0.0625)
        self.assertAlmostEqual(q["impedance_pressure_pa"], 1202 * 60.81 * 0.25)

    def test_csv_round_trip(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "s.csv")
            z = np.array([0.01, 0.02])
            pr = np.array([1.5e4, 2.75e4])
            sinkage.write_csv(p, z, pr, ["a comment"])
            with open(p) as f:
                self.assertEqual(f.readline(), "# a comment\n")
                self.assertEqual(f.readline(), "z_m,p_pa\n")
            z2, p2 = sinkage.read_csv(p)
            np.testing.assert_array_equal(z2, z)
            np.testing.assert_array_equal(p2, pr)


@unittest.skipUnless(_paths.have(_paths.SPH_THEORY), "no sph-theory (SPH_THEORY_EXECUTABLE)")
class FitWithTheoryCli(unittest.TestCase):
    def test_fit_exact_law_and_fitted_set(self):
        ts, _ = plate_ts(transient=(0.0, 1.0))
        r = sinkage.extract(ts, "footpad", B, 0.005, 0.12, 0.25, 60.81, min_depth_m=0.01)
        with tempfile.TemporaryDirectory() as d:
            csv = os.path.join(d, "fit.csv")
            sinkage.write_csv(csv, r["fit_z_m"], r["fit_p_pa"])
            fr = theory.fit(_paths.SPH_THEORY, csv)
            self.assertAlmostEqual(fr["k_eq_n_per_m_pow_n_plus_2"] / K, 1.0, delta=1e-6)
            self.assertAlmostEqual(fr["exponent_n"], N, delta=1e-6)
            yml = os.path.join(d, "fitted.yaml")
            s = theory.write_fitted_bekker(yml, fr, B, "RUN", "scene.yaml", r["window_m"])
            self.assertEqual(s["k_c_n_per_m_pow_n_plus_1"], 0.0)
            out = theory.run_cli(_paths.SPH_THEORY, ["impact", "--radius-m", B, "--mass-kg", 1.5,
                                                     "--velocity-m-s", 4, "--bekker", yml])
            self.assertAlmostEqual(out["bekker"]["k_eq_n_per_m_pow_n_plus_2"] /
                                   fr["k_eq_n_per_m_pow_n_plus_2"], 1.0, delta=1e-11)
            self.assertAlmostEqual(out["bekker"]["exponent_n"], fr["exponent_n"], delta=1e-11)
            self.assertIn("plate-sinkage", out["bekker"]["source"])

    def test_out_of_range_exponent_refused(self):
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaisesRegex(theory.TheoryRunError, "outside the Bekker loader's range"):
                theory.write_fitted_bekker(os.path.join(d, "x.yaml"), {
                    "exponent_n": -0.4, "k_eq_n_per_m_pow_n_plus_2": 1e5, "points": 3,
                    "k_eq_standard_error": 1, "exponent_n_standard_error": 1, "r_squared": 0.1},
                    B, "RUN", "s.yaml", [0.01, 0.02])
            self.assertFalse(os.path.exists(os.path.join(d, "x.yaml")))


if __name__ == "__main__":
    unittest.main()
