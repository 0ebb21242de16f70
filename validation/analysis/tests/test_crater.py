"""crater.py on synthetic lattice beds with known surfaces.

Known answers and tolerances. Soil fills a cubic lattice of spacing dp below a prescribed
surface S(x, y) (every node with z < S). A column's measured surface (top node + dp/2) is then
S at the column rounded to the nearest lattice level: error at most dp/2. Hence:
  - crater depth (lowest bin of z(r), where S is flat to second order): within dp/2;
  - rim radius: bins of width dp with a parabolic refinement: within dp/2, so the rim-to-rim
    width within dp;
  - surface-level width: the column rounding hides a depression shallower than dp/2 (about
    0.5 dp of radius at the cap's edge slope) and the crossing is found between bins dp
    apart: within 1.5 dp per side, 3 dp on the width.
With positions jittered by +-0.15 dp the depth tolerance grows by 0.15 dp.
"""

import unittest

import numpy as np

from . import synthetic as sy
from validation.analysis import crater

DP = 0.004
BED = (0.32, 0.32, 0.06)
AXIS = (0.16, 0.16)
ZS = BED[2]
DEPTH, CAP_RADIUS = 0.0185, 0.05          # 4.625 dp deep: not a multiple of dp
RIM_HEIGHT, RIM_R, RIM_W = 0.0075, 0.072, 0.008


def r_of(x, y):
    return np.hypot(x - AXIS[0], y - AXIS[1])


def surface_with_rim(x, y):
    r = r_of(x, y)
    return (ZS - sy.spherical_cap_depression(r, DEPTH, CAP_RADIUS)
            + sy.gaussian_rim(r, RIM_HEIGHT, RIM_R, RIM_W))


def surface_cap_only(x, y):
    return ZS - sy.spherical_cap_depression(r_of(x, y), DEPTH, CAP_RADIUS)


def analytic_level_radius():
    """r where S(r) = z_s between the cap's bottom and the rim (bisection)."""
    f = lambda r: -sy.spherical_cap_depression(r, DEPTH, CAP_RADIUS) + \
        sy.gaussian_rim(r, RIM_HEIGHT, RIM_R, RIM_W)
    lo, hi = 0.0, CAP_RADIUS
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
    return 0.5 * (lo + hi)


class CraterWithRim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.soil = sy.bed_below(DP, BED, surface_with_rim)

    def test_depth_and_rim_to_rim_width(self):
        _, prof, met = crater.analyze_crater(self.soil, DP, AXIS, BED, ZS)
        self.assertLessEqual(abs(met.depth_m - DEPTH), 0.5 * DP, met)
        self.assertIsNotNone(met.rim_to_rim_width_m, met.rim_reason)
        self.assertLessEqual(abs(met.rim_to_rim_width_m - 2 * RIM_R), DP, met)
        self.assertLessEqual(abs(met.rim_height_m - RIM_HEIGHT), 0.5 * DP, met)
        self.assertLess(met.lowest_point_r_m, 2 * DP)
        self.assertLessEqual(abs(met.surface_level_width_m - 2 * analytic_level_radius()),
                             3 * DP, met)

    def test_profile_follows_the_surface(self):
        _, prof, _ = crater.analyze_crater(self.soil, DP, AXIS, BED, ZS)
        # every bin's mean is within dp/2 (+ the surface's variation across the bin) of S(r)
        for r, z in zip(prof.r, prof.z_mean):
            lo, hi = r - 0.5 * DP, r + 0.5 * DP
            s = surface_with_rim(AXIS[0] + np.linspace(lo, hi, 9), np.full(9, AXIS[1]))
            self.assertGreaterEqual(z, s.min() - 0.5 * DP - 1e-12, r)
            self.assertLessEqual(z, s.max() + 0.5 * DP + 1e-12, r)
        # bins stop at the largest full circle inside the bed
        self.assertAlmostEqual(prof.r_max, 0.16)
        self.assertLessEqual(prof.r[-1] + 0.5 * prof.dr, prof.r_max + 1e-12)

    def test_jittered_positions(self):
        rng = np.random.default_rng(7)
        p = self.soil + rng.uniform(-0.15 * DP, 0.15 * DP, self.soil.shape)
        _, _, met = crater.analyze_crater(p, DP, AXIS, BED, ZS)
        self.assertLessEqual(abs(met.depth_m - DEPTH), 0.65 * DP, met)
        self.assertLessEqual(abs(met.rim_to_rim_width_m - 2 * RIM_R), DP, met)

    def test_a_deeper_crater_measures_deeper(self):
        deeper = sy.bed_below(DP, BED, lambda x, y: surface_with_rim(x, y) - 0.01 * (
            r_of(x, y) < CAP_RADIUS / 2))
        _, _, met = crater.analyze_crater(deeper, DP, AXIS, BED, ZS)
        self.assertLessEqual(abs(met.depth_m - (DEPTH + 0.01)), 0.5 * DP, met)


class NoRim(unittest.TestCase):
    def test_cap_without_rim_reports_none_with_reason(self):
        soil = sy.bed_below(DP, BED, surface_cap_only)
        _, _, met = crater.analyze_crater(soil, DP, AXIS, BED, ZS)
        self.assertLessEqual(abs(met.depth_m - DEPTH), 0.5 * DP)
        self.assertIsNone(met.rim_to_rim_width_m)
        self.assertIsNone(met.rim_radius_m)
        self.assertIn("no rim", met.rim_reason)

    def test_flat_bed(self):
        soil = sy.bed_below(DP, BED, lambda x, y: np.full_like(x, ZS))
        _, prof, met = crater.analyze_crater(soil, DP, AXIS, BED, ZS)
        self.assertAlmostEqual(met.depth_m, 0.0, places=12)
        np.testing.assert_allclose(prof.z_mean, ZS, atol=1e-12)
        self.assertIsNone(met.rim_to_rim_width_m)

    def test_heave_up_to_the_walls_is_not_a_rim(self):
        soil = sy.bed_below(DP, BED, lambda x, y: surface_cap_only(x, y) + 0.05 * np.maximum(
            r_of(x, y) - 0.06, 0.0))
        _, _, met = crater.analyze_crater(soil, DP, AXIS, BED, ZS)
        self.assertIsNone(met.rim_to_rim_width_m)
        self.assertIn("heave reaching the walls", met.rim_reason)


class BodyInTheCrater(unittest.TestCase):
    """A flat-bottomed crater (radius 35 mm, 16 mm deep) holding a pad (radius 30 mm) whose
    bottom rests on the floor, with soil thrown on top of the pad."""

    HOLE_R, HOLE_D, PAD_R = 0.035, 0.016, 0.03

    def setUp(self):
        soil = sy.bed_below(DP, BED, lambda x, y: ZS - self.HOLE_D * (r_of(x, y) < self.HOLE_R))
        pad_bottom = ZS - self.HOLE_D
        pad = sy.lattice(DP, (0, 0, pad_bottom), (BED[0], BED[1], pad_bottom + 3 * DP))
        pad = pad[r_of(pad[:, 0], pad[:, 1]) < self.PAD_R]
        top = sy.lattice(DP, (0, 0, pad_bottom + 3 * DP), (BED[0], BED[1], pad_bottom + 5 * DP))
        top = top[r_of(top[:, 0], top[:, 1]) < 0.02]
        self.soil = np.concatenate([soil, top])
        self.pad = pad

    def test_floor_under_the_body_is_the_surface(self):
        _, prof, met = crater.analyze_crater(self.soil, DP, AXIS, BED, ZS, body_pos=self.pad)
        self.assertLessEqual(abs(met.centre_depth_m - self.HOLE_D), 0.5 * DP, met)
        self.assertLessEqual(abs(met.depth_m - self.HOLE_D), 0.5 * DP, met)

    def test_without_the_body_the_soil_on_top_would_be_taken(self):
        # the same particles analysed as if there were no body: the centre is then the top of
        # the soil lying on the pad, which shows that the body handling above matters
        _, _, met = crater.analyze_crater(self.soil, DP, AXIS, BED, ZS, body_pos=None)
        self.assertLess(met.centre_depth_m, self.HOLE_D - 4 * DP)


class Columns(unittest.TestCase):
    def test_column_surface_is_top_particle_plus_half_dp(self):
        p = np.array([[0.001, 0.001, 0.01], [0.002, 0.003, 0.03], [0.005, 0.001, 0.02]])
        cols = crater.surface_columns(p, DP)
        got = {(int(i), int(j)): z for i, j, z in zip(cols.i, cols.j, cols.z_surface)}
        self.assertEqual(set(got), {(0, 0), (1, 0)})
        self.assertAlmostEqual(got[(0, 0)], 0.03 + DP / 2)
        self.assertAlmostEqual(got[(1, 0)], 0.02 + DP / 2)


if __name__ == "__main__":
    unittest.main()
