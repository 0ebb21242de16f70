"""failure_surface.py (and midplane.py under it) on synthetic plastic-strain fields.

The particles sit on a cubic lattice (spacing dp) in a slab around the mid-plane; eps_p = 1
inside a known axisymmetric shape below the flat surface z_s and 0 outside. The SPH-smoothed
0/1 field crosses 0.10 about 0.715 h outside a flat boundary (failure_surface.
STEP_LEVEL_OFFSET_OVER_H: the M4 kernel's mass beyond a plane at 0.715 h is 10 %), so the
expected widths are the shape's widths + 2 x 0.715 h and the expected failure depth is the
shape's depth + 0.715 h. The lattice samples a boundary to +- dp/2 (the 0/1 step lies midway
between the last particle inside and the first outside); the shapes' radii are chosen so that
this midpoint is the true boundary along the axis's row (R = 10 dp from an axis at a lattice
cell corner), leaving the tolerance for the rest of the boundary and the offset's
approximation. Tolerance: dp on widths and on the depth; the depth of the maximum width within dp for the kite-shaped
urn, whose widest level is sharp. The opening width is the zone's largest width within dp below
its top row (failure_surface.py, definition 5), so an urn's expected opening is its true width
1.25 dp below the surface (the top grid row is dp/4 down).
"""

import unittest

import numpy as np

from . import synthetic as sy
from validation.analysis import failure_surface as fs
from validation.analysis import midplane

DP = 0.004
H = DP
BED = (0.24, 0.24, 0.12)
AXIS = (0.12, 0.12)
ZS = BED[2]
OFF = fs.STEP_LEVEL_OFFSET_OVER_H[0.10] * H
R = 0.04


def slab(remove=None):
    p = sy.lattice(DP, (0.0, AXIS[1] - 3 * DP, 0.0), (BED[0], AXIS[1] + 3 * DP, ZS))
    if remove is not None:
        p = p[~remove(p)]
    return p


def analyze(points, eps, level=0.10):
    plane = midplane.interpolate_plane(points, np.full(len(points), DP**3),
                                       {"plastic_strain": eps}, AXIS[1],
                                       (DP / 4, BED[0] - DP / 4), (DP / 4, ZS + 2 * DP),
                                       DP / 2, H)
    return fs.analyze_failure_surface(plane, AXIS[0], ZS, DP, level=level)


def radial(p):
    return np.hypot(p[:, 0] - AXIS[0], p[:, 1] - AXIS[1])


class Bowl(unittest.TestCase):
    """Hemisphere of radius R = 10 dp centred on the surface point of the axis."""

    def setUp(self):
        self.p = slab()
        d = np.linalg.norm(self.p - [AXIS[0], AXIS[1], ZS], axis=1)
        self.eps = (d < R).astype(float)

    def test_classification_and_widths(self):
        r = analyze(self.p, self.eps)
        self.assertEqual(r.classification, "bowl", r.reason)
        self.assertLessEqual(abs(r.opening_width_m - (2 * R + 2 * OFF)), DP, r.reason)
        self.assertLessEqual(abs(r.max_width_m - (2 * R + 2 * OFF)), DP, r.reason)
        self.assertLessEqual(abs(r.failure_depth_m - (R + OFF)), DP)
        self.assertLess(r.opening_depth_m, DP)  # the opening is at the surface

    def test_contour_is_consistent_with_the_widths(self):
        r = analyze(self.p, self.eps)
        self.assertGreaterEqual(len(r.contours), 1)
        pts = np.concatenate(r.contours)
        # the contour's lowest vertex is the failure depth, its extreme x the widest crossing
        self.assertLessEqual(abs((ZS - pts[:, 1].min()) - r.failure_depth_m), DP / 2)
        self.assertLessEqual(abs((pts[:, 0].max() - pts[:, 0].min()) - r.max_width_m), DP / 2)

    def test_a_higher_level_gives_a_smaller_zone(self):
        r10 = analyze(self.p, self.eps)
        r50 = analyze(self.p, self.eps, level=0.5)
        self.assertLess(r50.failure_depth_m, r10.failure_depth_m - 0.5 * DP)
        self.assertLessEqual(abs(r50.failure_depth_m - R), DP)  # the 0.5 level is the step

    def test_crater_void_in_the_middle(self):
        # the body's hole (radius 15 mm, 12 mm deep) removed: the zone is a U around it, and
        # the opening is still measured outside both walls
        p = slab(remove=lambda q: (radial(q) < 0.015) & (q[:, 2] > ZS - 0.012))
        d = np.linalg.norm(p - [AXIS[0], AXIS[1], ZS], axis=1)
        r = analyze(p, (d < R).astype(float))
        self.assertEqual(r.classification, "bowl")
        self.assertLessEqual(abs(r.opening_width_m - (2 * R + 2 * OFF)), DP, r.reason)

    def test_isolated_speck_is_dropped(self):
        eps = self.eps.copy()
        far = np.argmin(np.linalg.norm(self.p - [0.03, AXIS[1], 0.03], axis=1))
        eps[far] = 1.0
        r = analyze(self.p, eps)
        self.assertLessEqual(abs(r.failure_depth_m - (R + OFF)), DP)
        self.assertTrue(any("dropped" in n for n in r.notes), r.notes)


class TwoLobes(unittest.TestCase):
    def test_outer_extent_of_both_lobes(self):
        # a torus cross-section: two discs of radius 10 mm centred 30 mm either side of the
        # axis, touching the surface; not connected to each other
        p = slab()
        rr = radial(p)
        eps = (np.hypot(rr - 0.03, p[:, 2] - (ZS - 0.01)) < 0.01).astype(float)
        r = analyze(p, eps)
        self.assertEqual(r.classification, "bowl")
        self.assertLessEqual(abs(r.max_width_m - (2 * 0.04 + 2 * OFF)), DP, r.reason)
        self.assertLessEqual(abs(r.failure_depth_m - (0.02 + OFF)), DP)


class Urn(unittest.TestCase):
    def test_kite_shaped_urn(self):
        # half-width 20 mm at the surface growing linearly to 40 mm at depth 40 mm, then
        # shrinking to 0 at depth 70 mm: opening 40 mm, belly 80 mm at depth 40 mm
        p = slab()
        depth = ZS - p[:, 2]
        half = np.where(depth < 0.04, 0.02 + 0.5 * depth, 0.04 * (0.07 - depth) / 0.03)
        eps = ((radial(p) < half) & (depth > 0)).astype(float)
        r = analyze(p, eps)
        self.assertEqual(r.classification, "urn", r.reason)
        # the opening is the widest row within dp below the top row (depth dp/4): the true
        # width there is 40 mm + (dp/4 + dp)
        self.assertLessEqual(abs(r.opening_width_m - (0.04 + 1.25 * DP + 2 * OFF)), DP,
                             r.reason)
        self.assertLessEqual(abs(r.max_width_m - (0.08 + 2 * OFF)), DP, r.reason)
        self.assertLessEqual(abs(r.max_width_depth_m - 0.04), DP, r.reason)
        self.assertLessEqual(abs(r.failure_depth_m - 0.07), DP + OFF)

    def test_truncated_sphere(self):
        # sphere of radius R centred 0.6 R below the surface: opening 1.6 R, belly 2 R
        c = 0.6 * R
        p = slab()
        d = np.linalg.norm(p - [AXIS[0], AXIS[1], ZS - c], axis=1)
        r = analyze(p, ((d < R) & (p[:, 2] < ZS)).astype(float))
        self.assertEqual(r.classification, "urn", r.reason)
        # widest row within dp below the top grid row (dp/4 down): 1.25 dp down
        opening = 2 * np.sqrt(R**2 - (c - 1.25 * DP) ** 2)
        self.assertLessEqual(abs(r.opening_width_m - (opening + 2 * OFF)), DP)
        self.assertLessEqual(abs(r.max_width_m - (2 * R + 2 * OFF)), DP)
        self.assertLessEqual(abs(r.failure_depth_m - (c + R + OFF)), DP)

    def test_margin_decides(self):
        # the same urn with a margin larger than its belly-minus-opening is a bowl
        c = 0.6 * R
        p = slab()
        d = np.linalg.norm(p - [AXIS[0], AXIS[1], ZS - c], axis=1)
        eps = ((d < R) & (p[:, 2] < ZS)).astype(float)
        plane = midplane.interpolate_plane(p, np.full(len(p), DP**3), {"plastic_strain": eps},
                                           AXIS[1], (DP / 4, BED[0] - DP / 4),
                                           (DP / 4, ZS + 2 * DP), DP / 2, H)
        r = fs.analyze_failure_surface(plane, AXIS[0], ZS, DP, urn_margin=0.02)
        self.assertEqual(r.classification, "bowl")


class NoZone(unittest.TestCase):
    def test_below_the_level_everywhere(self):
        p = slab()
        r = analyze(p, np.full(len(p), 0.05))
        self.assertIsNone(r.classification)
        self.assertIsNone(r.failure_depth_m)
        self.assertIn("no failure zone", r.reason)


class GridComponents(unittest.TestCase):
    def test_four_connectivity(self):
        m = np.array([[1, 1, 0, 0],
                      [0, 0, 0, 1],
                      [0, 0, 1, 0],   # diagonal to (1, 3): a separate component
                      [1, 0, 0, 0]], dtype=bool)
        labels, sizes = fs.grid_components(m)
        self.assertEqual(sorted(sizes.tolist()), [1, 1, 1, 2])
        self.assertEqual(labels[0, 0], labels[0, 1])
        self.assertTrue((labels[~m] == -1).all())


if __name__ == "__main__":
    unittest.main()
