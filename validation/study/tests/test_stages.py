"""stages.py on synthetic histories with known answers.

- contact time: free flight at constant v0 from a known gap: t_c = gap / v0 exactly (the depth
  is linear in the row around it, so the interpolation is exact);
- first stop: the damped oscillator m x'' = m g - k x - c x' (tests/synthetic.py) stops first
  at t* = atan2(P, Q)/w_d (closed form); sampled every 1e-5 s, the interpolated zero crossing
  must be within 1e-7 s (linear interpolation error ~ a dt^2/ (8 v') << dt);
- decay fit: after the stop the same oscillator decays at sigma = c/(2m) with w_d: the fit must
  return both within 0.1 % on exact samples and within 3 % with 2 % noise (fixed seed);
  with a drift added (creep) the drift is recovered; a window shorter than a period is
  refused as not resolved;
- rapid-penetration end: a two-pulse force whose trough is found independently by a dense
  search of the analytic function; a monotone force gives None with its reason; the kinetic
  energy lost by then from the prescribed velocity;
- energy partition: linear energy columns give exact differences and fractions;
- two_stage end to end on the oscillator's time series.
"""
import math
import unittest

import numpy as np

from . import synthetic
from validation.study import stages
from validation.study import timeseries as T


def oscillator_ts(osc, gap=0.002, dt=1e-5, t_end=0.03):
    cols, t_c = synthetic.oscillator_columns(osc, gap=gap, dt=dt, t_end=t_end)
    return T.parse(synthetic.timeseries_text(cols).splitlines(True)), t_c, cols


class ContactAndStop(unittest.TestCase):
    def test_contact_time_exact(self):
        t = np.arange(0.0, 0.002, 1e-5)
        for gap in (0.00213, 0.0021234, 0.0005):
            depth = -gap + 3.0 * t      # free flight, linear through the surface
            self.assertAlmostEqual(stages.contact_time(t, depth), gap / 3.0, delta=1e-15)
        # starting below the surface: the first row's time
        self.assertEqual(stages.contact_time(np.array([0.0, 1.0]), np.array([0.001, 0.002])), 0.0)
        self.assertIsNone(stages.contact_time(np.array([0.0, 1.0]), np.array([-0.1, -0.05])))

    def test_first_stop_closed_form(self):
        for m, k, c, v0 in ((1.5, 2e5, 300.0, 3.0), (6.0, 5e4, 50.0, 2.0), (1.5, 1e5, 600.0, 8.0)):
            osc = synthetic.Oscillator(m=m, k=k, c=c, v0=v0)
            ts, t_c, _ = oscillator_ts(osc, t_end=0.06)
            b = ts.body("footpad")
            t_s = stages.stop_time(b["time"], b["velocity_z"], t_c)
            self.assertAlmostEqual(t_s - t_c, osc.first_stop(), delta=1e-7,
                                   msg=f"m={m} k={k} c={c} v0={v0}")

    def test_force_onset(self):
        t = np.arange(0.0, 0.01, 1e-5)
        f = np.maximum(0.0, 1e5 * (t - 0.00123))    # linear ramp; peak at the last row
        expected = 0.00123 + 0.01 * (1e5 * (t[-1] - 0.00123)) / 1e5
        self.assertAlmostEqual(stages.onset_time(t, f), expected, delta=1e-12)
        self.assertIsNone(stages.onset_time(t, np.zeros_like(t)))

    def test_never_stops(self):
        t = np.linspace(0, 1, 11)
        self.assertIsNone(stages.stop_time(t, -np.ones_like(t), 0.0))


class DecayFit(unittest.TestCase):
    def setUp(self):
        self.osc = synthetic.Oscillator(m=1.5, k=2.0e5, c=300.0, v0=3.0)
        self.t = np.arange(0.0, 0.05, 2e-5)

    def test_exact_samples(self):
        y = self.osc.depth(self.t)
        r = stages.fit_damped_oscillation(self.t, y)
        self.assertTrue(r["resolved"], r["reason"])
        self.assertAlmostEqual(r["angular_frequency_rad_s"] / self.osc.wd, 1.0, delta=1e-3)
        self.assertAlmostEqual(r["decay_rate_per_s"] / self.osc.s, 1.0, delta=1e-3)
        self.assertAlmostEqual(r["frequency_hz"], self.osc.wd / (2 * math.pi), delta=0.1)
        self.assertAlmostEqual(r["logarithmic_decrement"],
                               2 * math.pi * self.osc.s / self.osc.wd, delta=2e-3)
        self.assertGreater(r["r_squared"], 0.999999)
        # the FFT peak is near the damped frequency (resolution ~ 1/(8 T))
        self.assertAlmostEqual(r["fft_peak_hz"], self.osc.wd / (2 * math.pi),
                               delta=1 / (self.t[-1]) )

    def test_noisy_samples_and_drift(self):
        rng = np.random.default_rng(12345)
        amp = np.max(np.abs(self.osc.depth(self.t) - self.osc.x_eq))
        y = self.osc.depth(self.t) + 0.02 * amp * rng.standard_normal(len(self.t)) \
            + 0.01 * self.t  # 10 mm/s creep
        r = stages.fit_damped_oscillation(self.t, y)
        self.assertTrue(r["resolved"], r["reason"])
        self.assertAlmostEqual(r["angular_frequency_rad_s"] / self.osc.wd, 1.0, delta=0.03)
        self.assertAlmostEqual(r["decay_rate_per_s"] / self.osc.s, 1.0, delta=0.03)
        self.assertAlmostEqual(r["drift_m_per_s"], 0.01, delta=0.002)

    def test_short_window_not_resolved(self):
        period = 2 * math.pi / self.osc.wd
        t = np.arange(0.0, 0.6 * period, 2e-5)
        r = stages.fit_damped_oscillation(t, self.osc.depth(t))
        self.assertFalse(r["resolved"])
        self.assertIn("periods in the window", r["reason"])
        r = stages.fit_damped_oscillation(t[:5], self.osc.depth(t[:5]))
        self.assertFalse(r["resolved"])
        self.assertIn("samples", r["reason"])


class RapidPenetration(unittest.TestCase):
    @staticmethod
    def force(t):
        # first pulse at 2 ms (1000 N), renewed rise to 600 N at 7 ms
        return (1000 * np.exp(-((t - 0.002) / 0.0012) ** 2) +
                600 * np.exp(-((t - 0.007) / 0.0015) ** 2) + 20.0)

    def test_trough_found(self):
        t = np.arange(0.0, 0.010, 1e-5)
        f = self.force(t)
        dense = np.linspace(0.002, 0.007, 200001)
        trough = dense[np.argmin(self.force(dense))]
        t_rp, t_pk, f_pk, why = stages.rapid_penetration_end(t, f, 0.0, 0.0095, smooth_s=0.0)
        self.assertAlmostEqual(t_rp, trough, delta=1e-5)
        self.assertAlmostEqual(t_pk, 0.002, delta=2e-5)
        self.assertEqual(why, "first trough of the smoothed force")
        # with fine-scale noise (period 0.1 ms) the 0.5 ms average still finds it
        fn = f + 40 * np.sin(2 * math.pi * t / 1e-4)
        t_rp2, *_ = stages.rapid_penetration_end(t, fn, 0.0, 0.0095, smooth_s=5e-4)
        self.assertAlmostEqual(t_rp2, trough, delta=1.5e-4)
        # without smoothing the noise makes spurious minima: the first is before the trough
        t_rp3, *_ = stages.rapid_penetration_end(t, fn, 0.0, 0.0095, smooth_s=0.0)
        self.assertLess(t_rp3, trough - 2e-4)

    def test_renewed_peak_larger_than_the_first(self):
        """The second pulse may exceed the first (the tiny runs do): the trough between them
        still ends the rapid penetration, and the first pulse's peak is reported."""
        t = np.arange(0.0, 0.010, 1e-5)

        def f(tt):
            return (1000 * np.exp(-((tt - 0.002) / 0.0008) ** 2) +
                    1600 * np.exp(-((tt - 0.006) / 0.0012) ** 2))
        dense = np.linspace(0.002, 0.006, 200001)
        trough = dense[np.argmin(f(dense))]
        t_rp, t_pk, f_pk, _ = stages.rapid_penetration_end(t, f(t), 0.0, 0.0095, smooth_s=0.0)
        self.assertAlmostEqual(t_rp, trough, delta=1e-5)
        self.assertAlmostEqual(t_pk, 0.002, delta=2e-5)
        self.assertAlmostEqual(f_pk, float(f(np.array([0.002]))[0]), delta=1.0)

    def test_monotone_decay_has_no_trough(self):
        t = np.arange(0.0, 0.010, 1e-5)
        f = 1000 * np.exp(-((t - 0.002) / 0.0012) ** 2)
        t_rp, t_pk, _, why = stages.rapid_penetration_end(t, f, 0.0, 0.0095, smooth_s=0.0)
        self.assertIsNone(t_rp)
        self.assertIn("no distinct rapid-penetration stage", why)
        # the two-pulse trough is 91.7 % below the peak and the renewed rise 0.54 F_peak: a
        # larger `drop` or `rise` refuses it, smaller ones accept it
        f2 = self.force(t)
        for drop, rise, found in ((0.95, 0.05, False), (0.9, 0.05, True), (0.2, 0.6, False),
                                  (0.2, 0.5, True)):
            t_rp, *_ = stages.rapid_penetration_end(t, f2, 0.0, 0.0095, smooth_s=0.0,
                                                    drop=drop, rise=rise)
            self.assertEqual(t_rp is not None, found, msg=f"drop={drop} rise={rise}")

    def test_smooth(self):
        t = np.arange(0.0, 1.0, 0.01)
        y = np.where(np.arange(len(t)) % 2 == 0, 1.0, -1.0)
        ys = stages.smooth(t, y, 0.045)   # 5 samples: mean of +-1 alternating = +-0.2
        self.assertTrue(np.all(np.abs(ys[3:-3]) <= 0.2 + 1e-12))
        np.testing.assert_allclose(stages.smooth(t, 3 * t + 1, 0.05)[5:-5], (3 * t + 1)[5:-5])


class EnergyAndTwoStage(unittest.TestCase):
    def test_energy_partition_linear_columns(self):
        t = np.linspace(0.0, 0.01, 101)
        cols = {"time_s": t, "footpad_velocity_z_m_s": -(2.0 - 100 * t),
                "footpad_com_z_m": 0.2 - 0.1 * t, "plastic_dissipated_j": 300 * t,
                "viscous_dissipated_j": 50 * t, "gravitational_j": -20 * t}
        ts = T.parse(synthetic.timeseries_text(cols).splitlines(True))
        e = stages.energy_partition(ts, "footpad", 1.5, 9.81, 0.002, 0.008, ke_ref=3.0)
        ch = e["change_j"]
        self.assertAlmostEqual(ch["plastic_dissipated_j"], 300 * 0.006, delta=1e-12)
        self.assertAlmostEqual(ch["viscous_dissipated_j"], 50 * 0.006, delta=1e-12)
        body_pe = 1.5 * 9.81 * (-0.1 * 0.006)
        self.assertAlmostEqual(ch["body_gravitational_j"], body_pe, delta=1e-12)
        self.assertAlmostEqual(ch["soil_gravitational_j"], -20 * 0.006 - body_pe, delta=1e-12)
        ke = lambda tt: 0.5 * 1.5 * (2.0 - 100 * tt) ** 2  # noqa: E731
        self.assertAlmostEqual(ch["body_kinetic_translation_j"], ke(0.008) - ke(0.002), delta=1e-12)
        self.assertAlmostEqual(e["fraction_of_initial_ke"]["plastic_dissipated_j"], 1.8 / 3.0,
                               delta=1e-12)

    def test_two_stage_on_the_oscillator(self):
        osc = synthetic.Oscillator(m=1.5, k=2.0e5, c=300.0, v0=3.0)
        # gap 3 mm at 3 m/s: contact at 1 ms, on a row, so v_c is sampled, not interpolated
        ts, t_c, cols = oscillator_ts(osc, gap=0.003, t_end=0.06)
        r = stages.two_stage(ts, "footpad", osc.m, osc.g)
        self.assertEqual(r["status"], "ok")
        self.assertAlmostEqual(r["contact_time_s"], t_c, delta=1e-12)
        self.assertAlmostEqual(r["contact_velocity_m_s"], 3.0, delta=1e-9)
        self.assertAlmostEqual(r["contact_kinetic_energy_j"], 0.5 * 1.5 * 9.0, delta=1e-8)
        self.assertEqual(r["initial_kinetic_energy_j"], 0.5 * 1.5 * 9.0)   # free flight at v0
        # the force jumps from 0 to c v0 at contact: the 1 % onset is within the row before
        self.assertLessEqual(t_c - r["force_onset_time_s"], 1e-5)
        self.assertGreaterEqual(t_c - r["force_onset_time_s"], 0.0)
        # descent since the onset = max depth - H(t_f), H(t_f) within one row (v0 dt) of 0
        self.assertAlmostEqual(r["max_descent_since_force_onset_m"],
                               float(osc.depth(osc.first_stop())) - r["depth_at_force_onset_m"],
                               delta=1e-8)
        self.assertLessEqual(-r["depth_at_force_onset_m"], 3.0 * 1e-5 + 1e-12)
        self.assertAlmostEqual(r["loading_stage_duration_s"], osc.first_stop(), delta=1e-7)
        # linear interpolation of the depth at its maximum: error <= |x''| dt^2 / 8 = 1e-8 m
        self.assertAlmostEqual(r["depth_at_loading_end_m"], float(osc.depth(osc.first_stop())),
                               delta=1.5e-8)
        self.assertEqual(r["ke_lost_fraction_at_loading_end"], 1.0)
        self.assertTrue(r["decay"]["resolved"], r["decay"]["reason"])
        self.assertAlmostEqual(r["decay"]["angular_frequency_rad_s"] / osc.wd, 1.0, delta=1e-3)
        self.assertAlmostEqual(r["decay"]["decay_rate_per_s"] / osc.s, 1.0, delta=1e-3)
        # the body loses all its kinetic energy by the stop
        frac = r["energy_to_loading_end"]["fraction_of_initial_ke"]
        self.assertAlmostEqual(frac["body_kinetic_translation_j"], -1.0, delta=1e-6)
        # the KE column is interpolated linearly at the zero crossing (KE ~ v^2 there):
        # at most m (a dt)^2 / 8 / KE_c = 6e-6 of KE_c is left
        self.assertAlmostEqual(frac["kinetic_bodies_j"], -1.0, delta=1e-5)
        # a force F = k x + c x' has a single pulse here: no trough with a renewed rise
        self.assertIsNone(r["rapid_penetration_end_s"])

    def test_two_stage_ke_at_rapid_penetration_end(self):
        """Prescribed histories: velocity v(t) = v0 (1 - t/T) and a two-pulse force: the KE lost
        by the trough is 1 - (1 - t_rp/T)^2."""
        t = np.arange(0.0, 0.012, 1e-5)
        v0, big_t = 4.0, 0.010
        v = np.maximum(v0 * (1 - t / big_t), -0.5)
        depth = np.cumsum(np.concatenate([[0.0], 0.5 * (v[1:] + v[:-1]) * np.diff(t)]))
        f = RapidPenetration.force(t)
        cols = {"time_s": t, "footpad_velocity_z_m_s": -v, "footpad_penetration_depth_m": depth,
                "footpad_axial_force_n": f}
        ts = T.parse(synthetic.timeseries_text(cols).splitlines(True))
        r = stages.two_stage(ts, "footpad", 1.5, smooth_s=0.0)
        self.assertAlmostEqual(r["loading_stage_end_s"], big_t, delta=1e-9)
        t_rp = r["rapid_penetration_end_s"]
        self.assertIsNotNone(t_rp)
        self.assertAlmostEqual(r["ke_lost_fraction_at_rapid_penetration_end"],
                               1 - (1 - t_rp / big_t) ** 2, delta=1e-9)
        self.assertGreater(r["ke_lost_fraction_at_rapid_penetration_end"], 0.5)


if __name__ == "__main__":
    unittest.main()
