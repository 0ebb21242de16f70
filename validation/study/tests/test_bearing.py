"""bearing.py (the quasi-static bearing test's analysis) on synthetic plate runs with known curves.

A plate of B = 83 mm pushed at v from the surface (gap 0), rows every 0.01 mm of settlement s:
- linear p = a + k s: the mean at s_ref = 0.1 B over the +-0.5 mm window is a + k s_ref (a
  symmetric window), the end slope is k, the curve has no clear peak and its maximum is at the end;
- collapses: a piecewise-linear sawtooth's falls of 10 % or more, at its knots (not a 5 % one);
- peaked p = P0 (s/s0) e^{1 - s/s0}: the smoothed peak at s0 within 0.05 mm, its value within
  w^2/(24 s0^2) = 0.5 % of P0 (the window's second-order bias) and a clear peak;
- theory: the run's material through bearing_capacity.py (also a non-default c, phi), the
  ratios measured / theory, rho v^2 and rho c_p v, the wall's distance from the plate's axis;
- the elastic start: the slope over 0..0.5 mm of the linear curve is k, the rigid punch's
  2 E/(pi b (1 - nu^2)) by hand (51.64 kPa/mm for TJ-1 under b = 41.5 mm);
- the last snapshot: a synthetic snapshot with plastic strain and speed set on known particles
  gives their largest distance from the axis and depth (walls and bodies ignored);
- two speeds: the faster run's p and peak relative to the slower's;
- the CLI: exit 0 with --json/--csv-dir/--plot, 2 for a missing run, a free (not prescribed)
  body, a plate that never reaches the surface and a bad option.
"""
import json
import math
import os
import tempfile
import unittest

import numpy as np

from . import synthetic
from validation.study import bearing
from validation.study import bearing_capacity as bc

B = 0.083
AREA = math.pi * (B / 2) ** 2
GAMMA = 1202.0 * 9.81


def write_plate_run(root, name, pressure, v=0.05, s_end=0.015, ds=1e-5, motion="prescribed",
                    material=None, depth_offset=0.0):
    s = np.arange(0, round(s_end / ds) + 1) * ds
    t = s / v
    cols = {"time_s": t, "plate_penetration_depth_m": s + depth_offset,
            "plate_axial_force_n": pressure(s) * AREA, "plate_velocity_z_m_s": np.full(len(s), -v)}
    text = synthetic.scene_yaml(name, v=v, dp=0.01, bed=(0.8, 0.8, 0.25), end=float(t[-1]),
                                motion=motion, gap=0.0, body="plate", height=0.05)
    if material:
        text += "material:\n" + "".join(f"  {k}: {val}\n" for k, val in material.items())
    run = os.path.join(root, name)
    synthetic.write_run(run, text, synthetic.summary(name, body="plate"),
                        synthetic.timeseries_text(cols, body="plate"))
    return run


def linear(a=40e3, k=1.5e6):
    return lambda s: a + k * s


def peaked(p0=60e3, s0=0.003):
    return lambda s: p0 * (s / s0) * np.exp(1 - s / s0)


class Curve(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_linear_reference_slope_no_peak(self):
        r = bearing.analyse_run(write_plate_run(self.root, "lin", linear()))
        s_ref = 0.1 * B
        self.assertAlmostEqual(r["reference"]["settlement_m"], s_ref, places=15)
        self.assertAlmostEqual(r["reference"]["pressure_pa"], 40e3 + 1.5e6 * s_ref, delta=1e-3)
        self.assertEqual(r["reference"]["rows_averaged"], 101)
        self.assertAlmostEqual(r["end_slope_pa_per_m"], 1.5e6, delta=1e-3)
        self.assertFalse(r["peak"]["clear_peak"])
        self.assertTrue(r["peak"]["at_end"])
        self.assertAlmostEqual(r["max_settlement_m"], 0.015, places=12)

    def test_peaked_curve(self):
        r = bearing.analyse_run(write_plate_run(self.root, "peak", peaked()))
        self.assertTrue(r["peak"]["clear_peak"])
        self.assertFalse(r["peak"]["at_end"])
        self.assertAlmostEqual(r["peak"]["settlement_m"], 0.003, delta=5e-5)
        self.assertLess(abs(r["peak"]["pressure_pa"] / 60e3 - 1), 0.005)
        self.assertAlmostEqual(r["peak"]["unsmoothed_max_pa"], 60e3, delta=1.0)
        # the smallest smoothed p after the peak: the (one-sided) end of the decaying curve
        self.assertAlmostEqual(r["peak"]["settlement_of_min_after_m"], 0.015, places=9)
        self.assertLess(r["peak"]["smoothed_min_after_pa"], peaked()(0.0145))
        self.assertGreater(r["peak"]["smoothed_min_after_pa"], peaked()(0.015))
        sel = np.arange(0, 1501) * 1e-5 >= 0.1 * B
        self.assertAlmostEqual(r["mean_from_reference_to_end_pa"],
                               float(np.mean(peaked()(np.arange(0, 1501)[sel] * 1e-5))), delta=1e-6)

    def test_collapses(self):
        s = np.linspace(0, 0.015, 1501)
        # a sawtooth: rise to 50 kPa at 3 mm, fall to 20 at 4 mm, rise to 120 at 9 mm, fall to
        # 30 at 10 mm, rise to 100 at the end; a 5 % wiggle at 6 mm is no collapse
        knots = ([0, 0.003, 0.004, 0.006, 0.0062, 0.009, 0.010, 0.015],
                 [0, 50e3, 20e3, 70e3, 67e3, 120e3, 30e3, 100e3])
        ps = np.interp(s, *knots)
        c = bearing.collapses(s, ps)
        self.assertEqual(len(c), 2)
        self.assertAlmostEqual(c[0]["max_settlement_m"], 0.003, places=12)
        self.assertAlmostEqual(c[0]["max_pressure_pa"], 50e3, places=6)
        self.assertAlmostEqual(c[0]["min_settlement_m"], 0.004, places=12)
        self.assertAlmostEqual(c[0]["min_pressure_pa"], 20e3, places=6)
        self.assertAlmostEqual(c[1]["max_pressure_pa"], 120e3, places=6)
        self.assertAlmostEqual(c[1]["min_settlement_m"], 0.010, places=12)
        falling = bearing.collapses(s, np.interp(s, [0, 0.005, 0.015], [0, 60e3, 10e3]))
        self.assertEqual(len(falling), 1)  # a fall to the end counts, its minimum the end
        self.assertAlmostEqual(falling[0]["min_settlement_m"], 0.015, places=12)
        self.assertEqual(bearing.collapses(s, 1e3 + s), [])

    def test_reference_window_and_ratio(self):
        r = bearing.analyse_run(write_plate_run(self.root, "lin", linear()), settlement_ratio=0.05,
                                window_m=0.002)
        s_ref = 0.05 * B
        self.assertAlmostEqual(r["reference"]["pressure_pa"], 40e3 + 1.5e6 * s_ref, delta=1e-3)
        self.assertEqual(r["reference"]["rows_averaged"], 201)
        self.assertTrue(r["reference"]["reached"])
        far = bearing.analyse_run(write_plate_run(self.root, "short", linear(), s_end=0.005))
        self.assertFalse(far["reference"]["reached"])  # 0.1 B = 8.3 mm not reached
        self.assertTrue(math.isnan(far["reference"]["pressure_pa"]))


class Theory(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_tj1_theory_and_ratios(self):
        r = bearing.analyse_run(write_plate_run(self.root, "lin", linear()))
        s_ref = 0.1 * B
        t_surf = bc.terzaghi_circular(700.0, 40.0, GAMMA, B)["q_ult_pa"]
        v_emb = bc.vesic_circular(700.0, 40.0, GAMMA, B, s_ref)["q_ult_pa"]
        v_dep = bc.vesic_circular(700.0, 40.0, GAMMA, B, s_ref, depth_factors=True)["q_ult_pa"]
        self.assertAlmostEqual(r["theory_pa"]["surface"]["terzaghi"], t_surf, places=6)
        self.assertAlmostEqual(r["theory_pa"]["embedded_at_reference"]["vesic"], v_emb, places=6)
        self.assertAlmostEqual(r["theory_pa"]["embedded_at_reference"]["vesic_hansen_depth"], v_dep, places=6)
        p = 40e3 + 1.5e6 * s_ref
        self.assertAlmostEqual(r["ratio_measured_over_theory"]["reference_vs_surface"]["terzaghi"], p / t_surf, places=6)
        self.assertAlmostEqual(r["ratio_measured_over_theory"]["reference_vs_embedded"]["vesic"], p / v_emb, places=6)
        q = r["quasi_static"]
        c_p = math.sqrt((3e6 / (3 * (1 - 0.66)) + 4 / 3 * 3e6 / 2.66) / 1202.0)
        self.assertAlmostEqual(q["inertial_pressure_pa"], 1202.0 * 0.05 ** 2, places=9)
        self.assertAlmostEqual(q["impedance_pressure_pa"], 1202.0 * c_p * 0.05, places=6)
        self.assertAlmostEqual(r["mechanism"]["wall_from_axis_m"], 0.4, places=12)
        self.assertAlmostEqual(r["mechanism"]["floor_below_surface_m"], 0.25, places=12)
        d = bc.davis_reduced_strength(700.0, 40.0, 0.0)
        self.assertAlmostEqual(r["davis_non_associated"]["friction_angle_deg"], d["friction_angle_deg"], places=12)

    def test_elastic_start(self):
        r = bearing.analyse_run(write_plate_run(self.root, "lin", linear()))
        e = r["elastic_start"]
        self.assertAlmostEqual(e["slope_pa_per_m"], 1.5e6, delta=1e-3)
        punch = 2 * 3e6 / (math.pi * 0.0415 * (1 - 0.33 ** 2))
        self.assertAlmostEqual(e["rigid_punch_slope_pa_per_m"], punch, places=3)
        self.assertAlmostEqual(punch / 1e6, 51.64, places=2)
        self.assertAlmostEqual(e["ratio"], 1.5e6 / punch, places=9)

    def test_last_snapshot_zone(self):
        import h5py
        run = write_plate_run(self.root, "snap", linear())
        os.makedirs(os.path.join(run, "snapshots"))
        # soil (0), wall (1), body (2); axis at (0.4, 0.4), surface z = 0.25
        pos = np.array([[0.40, 0.40, 0.24], [0.50, 0.40, 0.20], [0.40, 0.46, 0.10],
                        [0.70, 0.70, 0.05], [0.75, 0.40, 0.00]])
        kind = np.array([0, 0, 0, 0, 1], dtype=np.uint8)
        eps = np.array([0.5, 0.05, 0.01, 0.0, 0.9])
        vel = np.zeros((5, 3))
        vel[3, 2] = 0.006  # 0.12 v_plate
        vel[4, 0] = 1.0    # a wall particle: ignored
        for name, step in (("snapshot_000000.h5", 0), ("snapshot_000100.h5", 100)):
            with h5py.File(os.path.join(run, "snapshots", name), "w") as f:
                f["kind"], f["position"] = kind, pos
                f["plastic_strain"] = eps if step else np.zeros(5)
                f["velocity"] = vel
                f.attrs["time_s"] = 0.1 * step / 100
        z = bearing.analyse_run(run)["mechanism"]["last_snapshot"]
        self.assertEqual(z["snapshot"], os.path.join("snapshots", "snapshot_000100.h5"))
        self.assertEqual(z["plastic_strain_1pct"]["count"], 3)
        self.assertAlmostEqual(z["plastic_strain_1pct"]["max_radius_m"], 0.10, places=12)
        self.assertAlmostEqual(z["plastic_strain_1pct"]["max_depth_m"], 0.15, places=12)
        self.assertEqual(z["plastic_strain_10pct"]["count"], 1)
        self.assertAlmostEqual(z["plastic_strain_10pct"]["max_depth_m"], 0.01, places=12)
        self.assertEqual(z["moving_10pct_of_plate"]["count"], 1)
        self.assertAlmostEqual(z["moving_10pct_of_plate"]["max_radius_m"], math.hypot(0.3, 0.3), places=12)
        self.assertIsNone(bearing.analyse_run(write_plate_run(self.root, "nosnap", linear()))["mechanism"]["last_snapshot"])

    def test_other_material(self):
        r = bearing.analyse_run(write_plate_run(self.root, "m", linear(),
                                                material={"cohesion_pa": 0.0, "friction_angle_deg": 30.0,
                                                          "density_kg_m3": 1500.0}))
        g = 1500.0 * 9.81
        self.assertAlmostEqual(r["theory_pa"]["surface"]["vesic"],
                               0.5 * g * B * bc.factors(30.0)["n_gamma"] * 0.6, places=6)
        self.assertAlmostEqual(r["embedment_slope_pa_per_m"]["terzaghi"], g * bc.factors(30.0)["n_q"], places=6)

    def test_two_speeds(self):
        slow = bearing.analyse_run(write_plate_run(self.root, "slow", linear(), v=0.05, s_end=0.005))
        fast = bearing.analyse_run(write_plate_run(self.root, "fast", lambda s: 1.1 * linear()(s), v=0.1))
        cmp_ = bearing.compare_speeds([fast, slow])
        self.assertEqual(cmp_["slowest"], "slow")
        zs = cmp_["settlements_m"]
        slow_row, fast_row = cmp_["runs"]
        self.assertEqual(slow_row["scene"], "slow")
        for z, p_slow, p_fast, r in zip(zs, slow_row["pressure_pa"], fast_row["pressure_pa"],
                                        fast_row["relative_to_slowest"]):
            # the window is one-sided at a curve's end: the mean at 15 mm is p(14.75 mm)
            z_mean = z if z <= 0.0145 else 0.5 * (z - 0.0005 + 0.015)
            self.assertAlmostEqual(p_fast, 1.1 * (40e3 + 1.5e6 * z_mean), delta=1e-3)
            if z <= 0.0045:  # the slow run's window reaches only 5 mm: +-0.5 mm inside it
                self.assertAlmostEqual(p_slow, 40e3 + 1.5e6 * z, delta=1e-3)
                self.assertAlmostEqual(r, 0.1, places=9)
            elif z > 0.005:
                self.assertTrue(math.isnan(p_slow))
                self.assertTrue(math.isnan(r))
        self.assertTrue(math.isnan(fast_row["reference_relative"]))  # slow never reaches 0.1 B
        # both maxima at their curve's end, one-sided means: p(s_end - 0.25 mm)
        self.assertAlmostEqual(fast_row["peak_relative"],
                               1.1 * (40e3 + 1.5e6 * 0.01475) / (40e3 + 1.5e6 * 0.00475) - 1, delta=1e-6)
        self.assertIsNone(bearing.compare_speeds([slow]))
        text = bearing.markdown([slow, fast], cmp_)
        self.assertIn("(+10 %)", text)


class Cli(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_outputs(self):
        a = write_plate_run(self.root, "a", linear(), v=0.05)
        b = write_plate_run(self.root, "b", peaked(), v=0.1)
        out = os.path.join(self.root, "out.json")
        png = os.path.join(self.root, "p.png")
        csvd = os.path.join(self.root, "csv")
        with _quiet():
            self.assertEqual(bearing.main([a, b, "--json", out, "--csv-dir", csvd, "--plot", png]), 0)
        with open(out) as f:
            doc = json.load(f)
        self.assertEqual([r["scene"] for r in doc["runs"]], ["a", "b"])
        self.assertEqual(doc["speed_sensitivity"]["slowest"], "a")
        self.assertTrue(os.path.getsize(png) > 1000)
        data = np.loadtxt(os.path.join(csvd, "a.csv"), delimiter=",", skiprows=1)
        self.assertEqual(data.shape, (1501, 2))
        self.assertAlmostEqual(data[100, 1], 40e3 + 1.5e6 * 0.001, delta=1e-6)

    def test_refusals(self):
        with _quiet():
            self.assertEqual(bearing.main([os.path.join(self.root, "missing")]), 2)
            free = write_plate_run(self.root, "free", linear(), motion="vertical")
            self.assertEqual(bearing.main([free]), 2)
            above = write_plate_run(self.root, "above", linear(), depth_offset=-0.1)
            self.assertEqual(bearing.main([above]), 2)
            ok = write_plate_run(self.root, "ok", linear())
            self.assertEqual(bearing.main([ok, "--settlement-ratio", "0"]), 2)


class _quiet:
    """Silence stdout/stderr of the CLI in the refusal tests."""
    def __enter__(self):
        import contextlib
        import io
        self._stack = contextlib.ExitStack()
        self._stack.enter_context(contextlib.redirect_stderr(io.StringIO()))
        self._stack.enter_context(contextlib.redirect_stdout(io.StringIO()))
        return self

    def __exit__(self, *exc):
        self._stack.close()
        return False


if __name__ == "__main__":
    unittest.main()
