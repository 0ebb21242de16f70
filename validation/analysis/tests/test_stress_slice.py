"""stress_slice.py measures on known tensors, and midplane.py's interpolation of a geostatic
stress field (SPEC.md section 4: sigma_v = rho0 g d) on a lattice."""

import unittest

import numpy as np

from . import synthetic as sy
from validation.analysis import midplane, stress_slice

DP = 0.004
ZS = 0.08
RHO_G = 1202.0 * 9.81


def t9(m):
    return np.asarray(m, dtype=float).reshape(1, 9)


class Measures(unittest.TestCase):
    def test_uniaxial_compression(self):
        s = t9([[0, 0, 0], [0, 0, 0], [0, 0, -3000.0]])
        self.assertAlmostEqual(stress_slice.sigma_zz(s)[0], -3000.0)
        self.assertAlmostEqual(stress_slice.mean_stress(s)[0], -1000.0)
        self.assertAlmostEqual(stress_slice.von_mises(s)[0], 3000.0)

    def test_pure_shear(self):
        s = t9([[0, 500.0, 0], [500.0, 0, 0], [0, 0, 0]])
        self.assertAlmostEqual(stress_slice.mean_stress(s)[0], 0.0)
        self.assertAlmostEqual(stress_slice.von_mises(s)[0], np.sqrt(3) * 500.0)

    def test_hydrostatic_has_no_deviator(self):
        s = t9(-2500.0 * np.eye(3))
        self.assertAlmostEqual(stress_slice.von_mises(s)[0], 0.0)
        self.assertAlmostEqual(stress_slice.mean_stress(s)[0], -2500.0)

    def test_von_mises_from_principal_stresses(self):
        rng = np.random.default_rng(5)
        a = rng.normal(size=(50, 3, 3))
        sym = a + a.transpose(0, 2, 1)
        ev = np.linalg.eigvalsh(sym)
        q = np.sqrt(0.5 * ((ev[:, 0] - ev[:, 1]) ** 2 + (ev[:, 1] - ev[:, 2]) ** 2 +
                           (ev[:, 2] - ev[:, 0]) ** 2))
        np.testing.assert_allclose(stress_slice.von_mises(sym.reshape(50, 9)), q, rtol=1e-12)

    def test_wrong_shape(self):
        with self.assertRaises(ValueError):
            stress_slice.sigma_zz(np.zeros((3, 6)))


class GeostaticPlane(unittest.TestCase):
    """sigma_zz = -rho0 g (z_s - z) on a lattice slab interpolated onto the mid-plane."""

    @classmethod
    def setUpClass(cls):
        p = sy.lattice(DP, (0, 0.08 - 4 * DP, 0), (0.16, 0.08 + 4 * DP, ZS))
        szz = -RHO_G * (ZS - p[:, 2])
        cls.plane = midplane.interpolate_plane(
            p, np.full(len(p), DP**3), {"sigma_zz": szz, "const": np.full(len(p), 3.5)}, 0.08,
            (DP / 4, 0.16 - DP / 4), (DP / 4, ZS + 2 * DP), DP / 2, DP)

    def interior(self):
        pl = self.plane
        return ((pl.z[:, None] > 2 * DP) & (pl.z[:, None] < ZS - 2 * DP) &
                (pl.x[None, :] > 2 * DP) & (pl.x[None, :] < 0.16 - 2 * DP))

    def test_linear_field_inside(self):
        exact = -RHO_G * (ZS - self.plane.z)[:, None] * np.ones_like(self.plane.fill)
        err = np.abs(self.plane.fields["sigma_zz"] - exact)[self.interior()]
        # 0.5 % of the stress increment over one particle spacing (47 Pa), 1e-4 of the
        # bottom stress: the grid nodes sit off the lattice's symmetry points, so the kernel's
        # first moment does not vanish exactly
        self.assertLess(err.max(), 5e-3 * RHO_G * DP)

    def test_constant_field_is_exact_wherever_soil(self):
        f = self.plane.fields["const"]
        inside = self.plane.inside
        self.assertTrue(inside.any())
        np.testing.assert_allclose(f[inside], 3.5, rtol=1e-12)
        self.assertTrue(np.isnan(f[~inside]).all())

    def test_fill_marks_the_soil(self):
        pl = self.plane
        np.testing.assert_allclose(pl.fill[self.interior()], 1.0, atol=3e-3)
        z = pl.z
        self.assertTrue(pl.inside[z < ZS - DP / 2].all(axis=1)[2:].all())  # soil rows
        self.assertFalse(pl.inside[z > ZS + DP / 2].any())                 # air rows

    def test_summary_locates_the_extremes(self):
        s = stress_slice.summarize(self.plane, measures=("sigma_zz",))["sigma_zz"]
        self.assertLess(s["min_pa"], -0.9 * RHO_G * ZS)  # the deepest row is most compressed
        self.assertLess(s["min_at_xz_m"][1], 2 * DP)
        self.assertGreater(s["max_at_xz_m"][1], ZS - DP)


if __name__ == "__main__":
    unittest.main()
