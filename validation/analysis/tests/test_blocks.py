"""blocks.py and components.py: detached clusters with known counts and sizes; the pair search
and both union-find backends against brute force."""

import unittest

import numpy as np

from . import synthetic as sy
from validation.analysis import blocks, components, crater

DP = 0.004
BED = (0.12, 0.12, 0.032)
AXIS = (0.06, 0.06)
ZS = BED[2]


def bed():
    return sy.lattice(DP, (0, 0, 0), BED)


def cube(corner, n):
    """n[0] x n[1] x n[2] particles at spacing dp from the first particle `corner`."""
    return sy.lattice(DP, np.asarray(corner) - DP / 2,
                      np.asarray(corner) - DP / 2 + DP * np.asarray(n))


class PairSearch(unittest.TestCase):
    def setUp(self):
        self.rng = np.random.default_rng(3)

    def test_pairs_within_equals_brute_force(self):
        p = self.rng.random((1500, 3)) * [1.0, 0.5, 0.3]
        i, j = components.pairs_within(p, 0.05)
        d = np.linalg.norm(p[:, None] - p[None], axis=2)
        bi, bj = np.nonzero(np.triu(d <= 0.05, 1))
        self.assertEqual(set(zip(i.tolist(), j.tolist())), set(zip(bi.tolist(), bj.tolist())))
        self.assertTrue((i < j).all())

    def test_pairs_within_in_small_chunks(self):
        p = self.rng.random((800, 3))
        full = set(zip(*[a.tolist() for a in components.pairs_within(p, 0.08)]))
        saved = components.MAX_CANDIDATES
        try:
            components.MAX_CANDIDATES = 50
            chunked = set(zip(*[a.tolist() for a in components.pairs_within(p, 0.08)]))
        finally:
            components.MAX_CANDIDATES = saved
        self.assertEqual(full, chunked)
        self.assertGreater(len(full), 100)

    def test_pairs_between_equals_brute_force(self):
        a = self.rng.random((300, 3))
        b = self.rng.random((700, 3))
        i, j = components.pairs_between(a, b, 0.07)
        d = np.linalg.norm(a[:, None] - b[None], axis=2)
        bi, bj = np.nonzero(d <= 0.07)
        self.assertEqual(set(zip(i.tolist(), j.tolist())), set(zip(bi.tolist(), bj.tolist())))


class UnionFind(unittest.TestCase):
    def test_known_graph(self):
        # components {0, 1, 2, 5}, {3, 4}, {6}
        i = np.array([0, 1, 5, 3])
        j = np.array([1, 2, 2, 4])
        for use_scipy in ([False, True] if components.have_scipy() else [False]):
            labels, sizes = components.connected_components(7, i, j, use_scipy=use_scipy)
            self.assertEqual(labels.tolist(), [0, 0, 0, 1, 1, 0, 2], use_scipy)
            self.assertEqual(sizes.tolist(), [4, 2, 1])

    def test_long_chain_in_reverse_order(self):
        n = 5000
        i = np.arange(n - 1)[::-1]
        labels, sizes = components.connected_components(n, i, i + 1, use_scipy=False)
        self.assertEqual(sizes.tolist(), [n])

    @unittest.skipUnless(components.have_scipy(), "python3-scipy not installed")
    def test_backends_agree_on_random_graphs(self):
        rng = np.random.default_rng(11)
        p = rng.random((3000, 3))
        i, j = components.pairs_within(p, 0.045)
        a, sa = components.connected_components(len(p), i, j, use_scipy=False)
        b, sb = components.connected_components(len(p), i, j, use_scipy=True)
        self.assertTrue(np.array_equal(a, b))
        self.assertGreater(len(sa), 10)


class DetachedClusters(unittest.TestCase):
    def test_two_clusters_above_the_surface(self):
        soil_bed = bed()
        a = cube((0.03, 0.03, ZS + 5 * DP), (3, 3, 3))      # 27 particles, 5 dp up
        b = cube((0.09, 0.05, ZS + 3 * DP), (2, 2, 1))      # 4 particles
        soil = np.concatenate([soil_bed, a, b])
        res = blocks.find_blocks(soil, DP, AXIS)
        self.assertEqual(res.n_detached, 2)
        self.assertEqual(res.sizes, [27, 4])
        self.assertEqual(res.n_blocks, 1)  # only the 27-particle cluster has >= 8
        self.assertEqual(res.n_single, 0)
        self.assertEqual(res.bulk_size, len(soil_bed))
        np.testing.assert_allclose(res.clusters[0].centroid_m, a.mean(axis=0))
        np.testing.assert_allclose(res.clusters[1].centroid_m, b.mean(axis=0))
        mask = res.detached_mask(len(soil))
        self.assertEqual(mask.sum(), 31)
        self.assertFalse(mask[: len(soil_bed)].any())
        # heights above the (flat) local surface: lowest particle - dp/2 - z_s
        _, prof, _ = crater.analyze_crater(soil[~mask], DP, AXIS, BED, ZS)
        blocks.annotate_with_profile(res, prof, DP)
        self.assertAlmostEqual(res.clusters[0].height_above_surface_m, 4.5 * DP, delta=1e-9)
        self.assertAlmostEqual(res.clusters[1].height_above_surface_m, 2.5 * DP, delta=1e-9)
        self.assertEqual(res.to_dict()["n_above_surface"], 2)

    def test_link_distance_decides(self):
        soil_bed = bed()
        top = soil_bed[:, 2].max()
        x, y = soil_bed[0, 0] + 10 * DP, soil_bed[0, 1] + 10 * DP  # above a lattice column
        for gap, detached in ((1.6, 1), (1.4, 0)):
            lump = cube((x, y, top + gap * DP), (2, 2, 2))
            res = blocks.find_blocks(np.concatenate([soil_bed, lump]), DP, AXIS)
            self.assertEqual(res.n_detached, detached, gap)

    def test_single_particles_and_backends(self):
        soil = np.concatenate([bed(), [[0.02, 0.02, ZS + 0.02], [0.1, 0.1, ZS + 0.03]]])
        backends = [False, True] if components.have_scipy() else [False]
        for use_scipy in backends:
            res = blocks.find_blocks(soil, DP, AXIS, use_scipy=use_scipy)
            self.assertEqual((res.n_detached, res.n_single, res.n_blocks), (2, 2, 0))

    def test_cluster_resting_on_the_body(self):
        soil_bed = bed()
        pad = cube((0.05, 0.05, ZS + DP), (4, 4, 2))          # a body slab above the bed gap
        on_pad = cube((0.055, 0.055, ZS + 3 * DP), (2, 2, 1))  # soil lying on it
        res = blocks.find_blocks(np.concatenate([soil_bed, on_pad]), DP, AXIS, body_pos=pad)
        self.assertEqual(res.n_detached, 1)
        self.assertTrue(res.clusters[0].on_body)

    def test_region_limits_what_is_examined(self):
        soil = np.concatenate([bed(), cube((0.005, 0.005, ZS + 0.01), (1, 1, 1))])
        res = blocks.find_blocks(soil, DP, AXIS, region_radius=0.03)
        self.assertEqual(res.n_detached, 0)  # the particle in the corner is outside r = 30 mm
        self.assertLess(res.n_examined, len(soil))


if __name__ == "__main__":
    unittest.main()
