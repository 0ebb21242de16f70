"""bearing_capacity.py against tabulated and hand-computed values.

- Factors: Vesic's table (e.g. Das, Principles of Foundation Engineering) at phi = 30 and 40
  deg, N_c = 30.14 / 75.31, N_q = 18.40 / 64.20, N_gamma = 22.40 / 109.41 (2 decimals), and
  Prandtl's N_c = pi + 2 at phi = 0; Terzaghi's own closed-form N_c, N_q (Das's table of
  Terzaghi's factors: 37.16 / 22.46 at 30 deg, 95.66 / 81.27 at 40 deg; 5.71 / 1 at 0).
- TJ-1 (c = 700 Pa, phi = 40 deg, gamma = 1202 x 9.81 N/m^3) under the 83 mm footpad, by hand
  from the tabulated factors: Terzaghi 1.3 x 700 x 75.313 + 0.3 x 11791.6 x 0.083 x 109.411 =
  100.66 kPa at the surface (x pi 0.0415^2 = 544.6 N: validation/theory/README.md's 545 N);
  Vesic 700 x 75.313 x 1.8524 + 0.5 x 11791.6 x 0.083 x 109.411 x 0.6 = 129.78 kPa; embedded
  at D = 8.3 mm the surcharge terms gamma D N_q (x 1.3 / x s_q = 1 + tan 40).
- Hansen's depth factors by hand at D/B = 0.1; Davis's psi = 0 strength tan phi* = sin phi,
  c* = c cos phi; Prandtl's mechanism at phi = 0 (depth B/sqrt 2, reach 1.5 B from the axis)
  and at 40 deg (hand-computed from its definition).
- With sph-theory (ctest passes SPH_THEORY_EXECUTABLE): its Terzaghi bracket at the surface for
  the paper's footpad equals terzaghi_circular x pi b^2.
"""
import json
import math
import subprocess
import unittest

from . import _paths
from validation.study import bearing_capacity as bc

GAMMA = 1202.0 * 9.81
B = 0.083


class Factors(unittest.TestCase):
    def test_tabulated_vesic(self):
        for phi, (n_c, n_q, n_g) in {30: (30.14, 18.40, 22.40), 40: (75.31, 64.20, 109.41)}.items():
            f = bc.factors(phi)
            self.assertAlmostEqual(f["n_c"], n_c, places=2)
            self.assertAlmostEqual(f["n_q"], n_q, places=2)
            self.assertAlmostEqual(f["n_gamma"], n_g, places=2)

    def test_prandtl_limit(self):
        f = bc.factors(0.0)
        self.assertAlmostEqual(f["n_c"], math.pi + 2.0, places=12)
        self.assertAlmostEqual(f["n_q"], 1.0, places=12)
        self.assertEqual(f["n_gamma"], 0.0)
        self.assertAlmostEqual(bc.factors(1e-4)["n_c"], math.pi + 2.0, places=3)

    def test_terzaghi_own(self):
        for phi, (n_c, n_q) in {0: (5.71, 1.0), 30: (37.16, 22.46), 40: (95.66, 81.27)}.items():
            f = bc.terzaghi_own_factors(phi)
            self.assertAlmostEqual(f["n_c"], n_c, places=2)
            self.assertAlmostEqual(f["n_q"], n_q, places=2)

    def test_out_of_range(self):
        for bad in (-1.0, 90.0, float("nan")):
            with self.assertRaises(bc.BearingError):
                bc.factors(bad)
        with self.assertRaises(bc.BearingError):
            bc.terzaghi_circular(700.0, 40.0, GAMMA, 0.0)
        with self.assertRaises(bc.BearingError):
            bc.vesic_circular(700.0, 40.0, GAMMA, B, -0.01)
        with self.assertRaises(bc.BearingError):
            bc.vesic_circular(700.0, 40.0, GAMMA, B, 0.1, depth_factors=True)  # D/B > 1


class Tj1Footpad(unittest.TestCase):
    def test_terzaghi_surface_and_embedded(self):
        n_c, n_q, n_g = 75.31311, 64.19521, 109.41055
        r = bc.terzaghi_circular(700.0, 40.0, GAMMA, B)
        self.assertAlmostEqual(r["q_ult_pa"], 1.3 * 700 * n_c + 0.3 * GAMMA * B * n_g, delta=1.0)
        self.assertAlmostEqual(r["q_ult_pa"] / 1e3, 100.66, places=2)
        self.assertAlmostEqual(r["q_ult_pa"] * math.pi * 0.0415 ** 2, 544.6, delta=0.1)
        e = bc.terzaghi_circular(700.0, 40.0, GAMMA, B, 0.0083)
        self.assertAlmostEqual(e["q_ult_pa"] - r["q_ult_pa"], GAMMA * 0.0083 * n_q, delta=0.1)
        self.assertAlmostEqual(e["surcharge_pa"], GAMMA * 0.0083, places=9)

    def test_vesic_surface_and_embedded(self):
        n_c, n_q, n_g = 75.31311, 64.19521, 109.41055
        s_c, s_q = 1 + n_q / n_c, 1 + math.tan(math.radians(40))
        r = bc.vesic_circular(700.0, 40.0, GAMMA, B)
        self.assertAlmostEqual(r["shape"]["s_c"], s_c, places=5)
        self.assertAlmostEqual(r["shape"]["s_gamma"], 0.6, places=12)
        self.assertAlmostEqual(r["q_ult_pa"], 700 * n_c * s_c + 0.5 * GAMMA * B * n_g * 0.6, delta=1.0)
        self.assertAlmostEqual(r["q_ult_pa"] / 1e3, 129.78, places=2)
        e = bc.vesic_circular(700.0, 40.0, GAMMA, B, 0.0083)
        self.assertAlmostEqual(e["q_ult_pa"] - r["q_ult_pa"], GAMMA * 0.0083 * n_q * s_q, delta=0.1)

    def test_hansen_depth_factors(self):
        phi = math.radians(40)
        d_q = 1 + 2 * math.tan(phi) * (1 - math.sin(phi)) ** 2 * 0.1
        n_c = bc.factors(40)["n_c"]
        d_c = d_q - (1 - d_q) / (n_c * math.tan(phi))
        r = bc.vesic_circular(700.0, 40.0, GAMMA, B, 0.1 * B, depth_factors=True)
        self.assertAlmostEqual(r["depth"]["d_q"], d_q, places=12)
        self.assertAlmostEqual(r["depth"]["d_c"], d_c, places=12)
        self.assertEqual(r["depth"]["d_gamma"], 1.0)
        plain = bc.vesic_circular(700.0, 40.0, GAMMA, B, 0.1 * B)
        self.assertGreater(r["q_ult_pa"], plain["q_ult_pa"])


class Context(unittest.TestCase):
    def test_davis(self):
        d = bc.davis_reduced_strength(700.0, 40.0, 0.0)
        self.assertAlmostEqual(math.tan(math.radians(d["friction_angle_deg"])), math.sin(math.radians(40)), places=12)
        self.assertAlmostEqual(d["cohesion_pa"], 700 * math.cos(math.radians(40)), places=9)
        a = bc.davis_reduced_strength(700.0, 40.0, 40.0)  # associated: unchanged
        self.assertAlmostEqual(a["friction_angle_deg"], 40.0, places=9)
        self.assertAlmostEqual(a["cohesion_pa"], 700.0, places=9)
        with self.assertRaises(bc.BearingError):
            bc.davis_reduced_strength(700.0, 40.0, 41.0)

    def test_prandtl_mechanism(self):
        m0 = bc.prandtl_mechanism_extent(0.0, 1.0)
        self.assertAlmostEqual(m0["depth_m"], 1 / math.sqrt(2), places=12)
        self.assertAlmostEqual(m0["surface_reach_from_axis_m"], 1.5, places=12)
        m = bc.prandtl_mechanism_extent(40.0, B)
        r0 = 0.5 * B / math.cos(math.radians(65))
        t = math.tan(math.radians(40))
        self.assertAlmostEqual(m["depth_m"], r0 * math.exp(math.radians(65) * t) * math.cos(math.radians(40)), places=12)
        self.assertAlmostEqual(m["surface_reach_from_axis_m"],
                               0.5 * B + 2 * r0 * math.exp(math.pi / 2 * t) * math.cos(math.radians(25)), places=12)
        self.assertAlmostEqual(m["depth_m"] / B, 2.348, places=3)
        self.assertAlmostEqual(m["surface_reach_from_axis_m"] / B, 8.512, places=3)


@unittest.skipUnless(_paths.have(_paths.SPH_THEORY), "needs sph-theory (SPH_THEORY_EXECUTABLE)")
class AgainstSphTheory(unittest.TestCase):
    def test_terzaghi_bracket(self):
        out = subprocess.run([_paths.SPH_THEORY, "impact", "--radius-m", "0.0415", "--mass-kg", "1.5",
                              "--velocity-m-s", "4"], capture_output=True, text=True, check=True)
        doc = json.loads(out.stdout)
        expect = bc.terzaghi_circular(700.0, 40.0, doc["soil"]["unit_weight_n_per_m3"], B)["q_ult_pa"]
        got = doc["brackets"]["terzaghi_bearing_force_at_surface_n"]
        self.assertAlmostEqual(got, expect * math.pi * 0.0415 ** 2, delta=1e-9 * got)

if __name__ == "__main__":
    unittest.main()
