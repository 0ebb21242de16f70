"""The metrics of verification/stability/metrics.py on synthetic particle sets with known answers."""
import math
import unittest

import numpy as np

from verification.stability import metrics as m

DP = 0.01


def interior(points, margin_dp, dp=DP):
    lo, hi = points.min(axis=0), points.max(axis=0)
    return np.nonzero(np.all((points > lo + margin_dp * dp) & (points < hi - margin_dp * dp),
                             axis=1))[0]


class Pairs(unittest.TestCase):
    def test_against_brute_force(self):
        rng = np.random.default_rng(3)
        p = rng.uniform(0, 0.1, (400, 3))
        r = 0.017
        i, j, d = m.pairs(p, r)
        got = set(zip(i.tolist(), j.tolist()))
        dist = np.linalg.norm(p[:, None, :] - p[None, :, :], axis=2)
        want = {(a, b) for a in range(len(p)) for b in range(len(p)) if a != b and dist[a, b] < r}
        self.assertEqual(got, want)
        np.testing.assert_allclose(d, dist[i, j], rtol=0, atol=1e-15)

    def test_query_subset_and_empty(self):
        p = m.lattice((4, 4, 4), DP)
        i, j, _ = m.pairs(p, 1.01 * DP, query=[0])
        self.assertEqual(sorted(j.tolist()), [1, 4, 16])      # the corner's 3 face neighbours
        self.assertTrue(np.all(i == 0))
        self.assertEqual(len(m.pairs(np.zeros((0, 3)), DP)[0]), 0)


class NearestNeighbourAndClumping(unittest.TestCase):
    def test_lattice(self):
        p = m.lattice((6, 6, 6), DP)
        np.testing.assert_allclose(m.nearest_neighbour_distance(p, DP), DP, rtol=1e-12)
        c = m.clumping(p, DP)
        self.assertEqual(c["clumped_count"], 0)
        self.assertAlmostEqual(c["min_distance_dp"], 1.0, places=12)
        self.assertAlmostEqual(m.nearest_neighbour_deviation(p, DP), 0.0, places=12)

    def test_uniform_compression_is_nn_deviation(self):
        p = m.lattice((6, 6, 6), DP) * 0.93
        self.assertAlmostEqual(m.nearest_neighbour_deviation(p, DP), 0.07, places=12)

    def test_pairs_moved_together(self):
        p = m.lattice((8, 8, 8), DP)
        # move 5 particles to 0.3 dp of their +x neighbour: 10 clumped, min 0.3 dp
        movers = [0, 100, 200, 300, 400]
        for k in movers:
            p[k, 0] = p[k + 64, 0] - 0.3 * DP      # index + 64 is the +x neighbour (ij indexing)
        c = m.clumping(p, DP)
        self.assertEqual(c["clumped_count"], 10)
        self.assertAlmostEqual(c["clumped_fraction"], 10 / 512)
        self.assertAlmostEqual(c["min_distance_dp"], 0.3, places=9)
        # only the soil subset counted
        c = m.clumping(p, DP, query=np.arange(64, 512))
        self.assertEqual(c["count"], 448)
        # in the subset: the movers 100 .. 400 and all five partners (64 + k); mover 0 is out,
        # but its partner 64 still counts (its nearest particle is mover 0, any kind counts)
        self.assertEqual(c["clumped_count"], 9)
        self.assertAlmostEqual(m.clumping(p, DP, fraction_dp=0.25)["clumped_fraction"], 0.0)


class NonAffineDisorder(unittest.TestCase):
    def test_affine_maps_are_not_disorder(self):
        p = m.lattice((8, 8, 8), DP)
        rng = np.random.default_rng(0)
        for _ in range(5):
            F = np.eye(3) + rng.normal(0, 0.3, (3, 3))     # shear, stretch, rotation mixed
            q = p @ F.T + rng.normal(0, 1, 3)
            D = m.non_affine_disorder(p, q, DP)
            self.assertLess(np.nanmax(D), 1e-10)
        # a rigid rotation by 90 degrees and a 50 % compression
        R = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
        self.assertLess(np.nanmax(m.non_affine_disorder(p, 0.5 * p @ R.T, DP)), 1e-10)

    def test_one_displaced_particle(self):
        # a bulk particle moved by delta: its neighbourhood is symmetric (sum X = 0), the
        # common offset cannot be fitted by F, so D_i = |delta|/dp exactly
        p = m.lattice((7, 7, 7), DP)
        k = 3 * 49 + 3 * 7 + 3                      # the centre
        q = p.copy()
        q[k] += [0.02 * DP, -0.01 * DP, 0.005 * DP]
        D = m.non_affine_disorder(p, q, DP, query=[k])
        self.assertAlmostEqual(D[0], math.sqrt(0.02 ** 2 + 0.01 ** 2 + 0.005 ** 2), places=12)

    def test_neighbourhood_is_the_first_two_shells(self):
        p = m.lattice((5, 5, 5), DP)
        i, _, d = m.pairs(p, m.DISORDER_RADIUS_DP * DP, query=[62])   # the centre
        self.assertEqual(len(i), 18)
        self.assertAlmostEqual(d.max() / DP, math.sqrt(2.0))

    def test_gaussian_jitter_expectation(self):
        # E[D_i^2] = (6 - 9/n) s^2/dp^2 for a symmetric neighbourhood of n = 18
        p = m.lattice((18, 18, 18), DP)
        c = interior(p, 2)
        rng = np.random.default_rng(11)
        for s in (0.01, 0.05):
            q = p + rng.normal(0, s * DP, p.shape)
            D = m.non_affine_disorder(p, q, DP, query=c)
            self.assertAlmostEqual(np.mean(D ** 2) / ((6 - 9 / 18) * s ** 2), 1.0, delta=0.03)
            d = m.disorder(p, q, DP, c)
            self.assertAlmostEqual(d["rms"], math.sqrt(5.5) * s, delta=0.02 * math.sqrt(5.5) * s)
            self.assertEqual(d["count"], len(c))

    def test_degenerate_neighbourhood_is_nan(self):
        p = m.lattice((1, 1, 3), DP)                # a line: fewer than 4 neighbours
        self.assertTrue(np.all(np.isnan(m.non_affine_disorder(p, p, DP))))
        self.assertTrue(math.isnan(m.disorder(p, p, DP)["rms"]))


class KernelSum(unittest.TestCase):
    def test_lattice_values_of_spec(self):
        # SPEC.md section 1: sum V W on a perfect lattice = 1.0601 / 1.0404 / 1.0254 at
        # h/dp = 1.2 / 1.3 / 1.5 (hyperbolic kernel, paper Eq. 17)
        p = m.lattice((14, 14, 14), DP)
        c = interior(p, 4.5)
        for hdp, want in ((1.2, 1.0601), (1.3, 1.0404), (1.5, 1.0254)):
            s = m.kernel_sum(p, DP ** 3, hdp * DP, c)
            self.assertAlmostEqual(s.mean(), want, places=4)
            self.assertLess(s.std(), 1e-12)

    def test_kernel_normalised(self):
        # int W dV = 1: a fine lattice sum approaches 1
        h = 1.0
        p = m.lattice((40, 40, 40), 0.1 * h)
        c = [len(p) // 2 + 20 * 40 + 20]
        self.assertAlmostEqual(float(m.kernel_sum(p, (0.1 * h) ** 3, h, c)[0]), 1.0, places=3)

    def test_disorder_bound_justification(self):
        # bounds.DISORDER = 0.15: jitter giving D = 0.15 makes the kernel sum fluctuate less
        # than a perfect lattice's own zeroth-order error at h/dp = 1.7 (1.0154 - 1); jitter
        # giving D = 0.2 makes it fluctuate more
        from verification.stability import bounds
        p = m.lattice((20, 20, 20), DP)
        c = interior(p, 4.5)
        h = 1.7 * DP
        lattice_error = float(m.kernel_sum(p, DP ** 3, h, c).mean()) - 1.0
        self.assertAlmostEqual(lattice_error, 0.0154, places=4)
        rng = np.random.default_rng(5)
        results = {}
        for target in (bounds.DISORDER, 0.2):
            s = target / math.sqrt(5.5)
            q = p + rng.normal(0, s * DP, p.shape)
            D = m.disorder(p, q, DP, c)["rms"]
            ks = m.kernel_sum(q, DP ** 3, h, c)
            results[target] = (D, float(np.sqrt(np.mean((ks - (1 + lattice_error)) ** 2))))
        self.assertAlmostEqual(results[bounds.DISORDER][0], bounds.DISORDER, delta=0.01)
        self.assertLess(results[bounds.DISORDER][1], lattice_error)
        self.assertGreater(results[0.2][1], lattice_error)


class SurfaceDrift(unittest.TestCase):
    def test_top_layer_and_drift(self):
        p = m.lattice((5, 5, 6), DP)
        top = m.top_layer(p, DP, np.arange(len(p)))
        self.assertEqual(len(top), 25)
        self.assertTrue(np.allclose(p[top, 2], 5.5 * DP))
        q = p.copy()
        q[top, 2] -= np.linspace(0, 0.002, 25)      # settles by up to 2 mm
        q[top[3], 0] += 0.0005
        d = m.surface_drift(p, q, top)
        self.assertAlmostEqual(d["max_abs_m"], 0.002)
        self.assertAlmostEqual(d["mean_m"], -0.001)
        self.assertAlmostEqual(d["max_horizontal_m"], 0.0005)


if __name__ == "__main__":
    unittest.main()
