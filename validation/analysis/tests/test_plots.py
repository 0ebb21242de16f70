"""plots.py: every figure function returns a Figure, draws the data it is given, and writes a
PNG."""

import os
import shutil
import tempfile
import unittest

import numpy as np

from . import synthetic as sy
from validation.analysis import blocks, crater, failure_surface, midplane, plots, stress_slice  # noqa

import matplotlib.figure
import matplotlib.pyplot as plt

DP = 0.004
BED = (0.16, 0.16, 0.06)
AXIS = (0.08, 0.08)
ZS = BED[2]
PNG = b"\x89PNG\r\n\x1a\n"


def surface(x, y):
    r = np.hypot(x - AXIS[0], y - AXIS[1])
    return ZS - sy.spherical_cap_depression(r, 0.01, 0.03) + sy.gaussian_rim(r, 0.004, 0.042,
                                                                             0.005)


class Figures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="sph-analysis-plots-")
        soil = sy.bed_below(DP, BED, surface)
        cls.lump = sy.lattice(DP, (0.05, 0.05, ZS + 0.02), (0.05 + 2 * DP, 0.05 + 2 * DP,
                                                            ZS + 0.02 + 2 * DP))
        cls.soil = np.concatenate([soil, cls.lump])
        cls.blocks = blocks.find_blocks(cls.soil, DP, AXIS)
        _, cls.profile, cls.metrics = crater.analyze_crater(
            cls.soil[~cls.blocks.detached_mask(len(cls.soil))], DP, AXIS, BED, ZS)
        d = np.linalg.norm(cls.soil - [AXIS[0], AXIS[1], ZS], axis=1)
        eps = (d < 0.04).astype(float)
        stress = np.zeros((len(cls.soil), 9))
        stress[:, 8] = -1202 * 9.81 * (ZS - cls.soil[:, 2])
        vals = {"plastic_strain": eps}
        for m in stress_slice.MEASURES:
            vals[m] = stress_slice.FUNCTIONS[m](stress)
        cls.plane = midplane.interpolate_plane(cls.soil, np.full(len(cls.soil), DP**3), vals,
                                               AXIS[1], (DP / 4, BED[0] - DP / 4),
                                               (DP / 4, ZS + 0.03), DP / 2, DP)
        cls.failure = failure_surface.analyze_failure_surface(cls.plane, AXIS[0], ZS, DP)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)
        plt.close("all")

    def png(self, name):
        path = os.path.join(self.tmp, name)
        self.assertTrue(os.path.isfile(path))
        with open(path, "rb") as f:
            self.assertEqual(f.read(8), PNG)
        self.assertGreater(os.path.getsize(path), 2000)

    def test_crater_profile(self):
        fig = plots.crater_profile_figure(self.profile, self.metrics, ZS,
                                          path=os.path.join(self.tmp, "p.png"))
        self.assertIsInstance(fig, matplotlib.figure.Figure)
        line = fig.axes[0].lines[0]
        np.testing.assert_allclose(line.get_ydata(), 1e3 * (self.profile.z_mean - ZS))
        np.testing.assert_allclose(line.get_xdata(), 1e3 * self.profile.r)
        self.png("p.png")

    def test_plastic_strain_with_contour(self):
        fig = plots.plastic_strain_figure(self.plane, self.failure,
                                          path=os.path.join(self.tmp, "e.png"))
        ax = fig.axes[0]
        black = [ln for ln in ax.lines if ln.get_color() == "k"]
        self.assertEqual(len(black), len(self.failure.contours))
        self.assertGreater(len(black), 0)
        np.testing.assert_allclose(black[0].get_xdata(), 1e3 * self.failure.contours[0][:, 0])
        self.assertIn(self.failure.classification, ax.get_title())
        self.png("e.png")

    def test_stress_panels(self):
        fig = plots.stress_figure(self.plane, path=os.path.join(self.tmp, "s.png"))
        images = [ax for ax in fig.axes if ax.images]
        self.assertEqual(len(images), 3)
        data = images[0].images[0].get_array()
        self.assertTrue(np.ma.is_masked(data))  # air above the surface is masked
        self.png("s.png")

    def test_blocks_overlay(self):
        fig = plots.blocks_figure(self.soil, self.blocks, AXIS, ZS, r_max=0.08,
                                  path=os.path.join(self.tmp, "b.png"))
        self.assertEqual(self.blocks.n_detached, 1)
        scat = fig.axes[0].collections
        self.assertEqual(len(scat), 1)
        self.assertEqual(len(scat[0].get_offsets()), len(self.lump))
        self.png("b.png")


if __name__ == "__main__":
    unittest.main()
