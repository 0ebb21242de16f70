"""Neighbour pairs on a cell grid, and connected components (union-find), in numpy.

`pairs_within(points, radius)` finds every pair (i < j) with |x_i - x_j| <= radius by binning
the points into cubic cells of edge `radius` and comparing each cell with itself and its 13
"forward" neighbour cells (so each pair is seen once); `pairs_between(a, b, radius)` does the
same between two point sets (all 27 neighbour cells). Both are exact (checked against brute
force in tests/test_blocks.py) and need no scipy.

`connected_components(n, i, j)` labels the components of the undirected graph with n nodes and
edges (i[k], j[k]). It uses scipy.sparse.csgraph when python3-scipy is installed, otherwise a
vectorised union-find: every round, each edge whose two ends have different roots hooks the
larger root onto the smaller (np.minimum.at), then pointer jumping compresses every path to its
root; rounds repeat until no edge joins two roots. Both give the same partition (tested).
Labels are renumbered 0..k-1 in order of each component's smallest node index.
"""

import numpy as np

try:  # optional: Debian python3-scipy
    from scipy.sparse import coo_matrix as _coo_matrix
    from scipy.sparse.csgraph import connected_components as _scipy_cc
except ImportError:  # pragma: no cover - depends on the machine
    _scipy_cc = None

MAX_CANDIDATES = 4_000_000  # candidate pairs examined at once (memory bound)

_FORWARD = [(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)
            if (dx, dy, dz) > (0, 0, 0)]  # 13 half-space neighbour offsets
_ALL = [(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)]


def have_scipy():
    """True when scipy.sparse.csgraph is available."""
    return _scipy_cc is not None


class _CellGrid:
    """Points sorted into cubic cells of edge `cell`; keys are linear cell indices."""

    def __init__(self, points, cell, origin, dims):
        self.cell = cell
        self.dims = dims
        idx = np.floor((points - origin) / cell).astype(np.int64)
        idx = np.clip(idx, 0, dims - 1)
        keys = (idx[:, 0] * dims[1] + idx[:, 1]) * dims[2] + idx[:, 2]
        self.order = np.argsort(keys, kind="stable")
        sorted_keys = keys[self.order]
        self.keys, self.starts, self.counts = np.unique(sorted_keys, return_index=True,
                                                        return_counts=True)
        self.cell_idx = np.stack(np.unravel_index(self.keys, tuple(dims)), axis=1)

    def lookup(self, cell_idx):
        """Positions in self.keys of the given cells (-1 where not occupied or outside)."""
        inside = np.all((cell_idx >= 0) & (cell_idx < self.dims), axis=1)
        keys = (cell_idx[:, 0] * self.dims[1] + cell_idx[:, 1]) * self.dims[2] + cell_idx[:, 2]
        pos = np.searchsorted(self.keys, keys)
        pos = np.clip(pos, 0, len(self.keys) - 1)
        found = inside & (self.keys[pos] == keys)
        return np.where(found, pos, -1)


def _expand(starts_a, counts_a, starts_b, counts_b):
    """All (index in a-order, index in b-order) pairs of the given cell pairs."""
    reps = counts_a * counts_b
    total = int(reps.sum())
    if total == 0:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    which = np.repeat(np.arange(len(reps)), reps)
    first = np.cumsum(reps) - reps
    local = np.arange(total) - first[which]
    nb = counts_b[which]
    return starts_a[which] + local // nb, starts_b[which] + local % nb


def _cell_pairs(grid_a, grid_b, offsets, pts_a, pts_b, radius, same):
    out_i, out_j = [], []
    r2 = radius * radius
    for off in offsets:
        nbr = grid_b.lookup(grid_a.cell_idx + np.asarray(off, np.int64))
        ok = np.nonzero(nbr >= 0)[0]
        if ok.size == 0:
            continue
        ca, cb = ok, nbr[ok]
        load = grid_a.counts[ca] * grid_b.counts[cb]
        # chunks of consecutive cell pairs with about MAX_CANDIDATES candidate pairs each
        chunk = (np.cumsum(load) - 1) // MAX_CANDIDATES
        edges = np.flatnonzero(np.diff(chunk)) + 1
        for sl in np.split(np.arange(len(ca)), edges):
            ia, ib = _expand(grid_a.starts[ca[sl]], grid_a.counts[ca[sl]],
                             grid_b.starts[cb[sl]], grid_b.counts[cb[sl]])
            pa, pb = grid_a.order[ia], grid_b.order[ib]
            if same and off == (0, 0, 0):
                keep = pa < pb
                pa, pb = pa[keep], pb[keep]
            d = pts_a[pa] - pts_b[pb]
            keep = np.einsum("ij,ij->i", d, d) <= r2
            out_i.append(pa[keep])
            out_j.append(pb[keep])
    if not out_i:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    return np.concatenate(out_i), np.concatenate(out_j)


def _grids(points_list, radius):
    allp = np.concatenate(points_list)
    origin = allp.min(axis=0) - 0.5 * radius
    dims = (np.floor((allp.max(axis=0) - origin) / radius).astype(np.int64) + 2)
    return [_CellGrid(p, radius, origin, dims) for p in points_list]


def pairs_within(points, radius):
    """All index pairs (i, j), i < j, of points (n x 3) with distance <= radius."""
    points = np.asarray(points, dtype=float)
    if len(points) < 2:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    (grid,) = _grids([points], radius)
    i, j = _cell_pairs(grid, grid, [(0, 0, 0)] + _FORWARD, points, points, radius, same=True)
    lo, hi = np.minimum(i, j), np.maximum(i, j)
    return lo, hi


def pairs_between(a, b, radius):
    """All pairs (i into a, j into b) with |a_i - b_j| <= radius."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if len(a) == 0 or len(b) == 0:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    ga, gb = _grids([a, b], radius)
    return _cell_pairs(ga, gb, _ALL, a, b, radius, same=False)


def _roots_numpy(n, i, j):
    parent = np.arange(n, dtype=np.int64)
    while True:
        pi, pj = parent[i], parent[j]
        lo, hi = np.minimum(pi, pj), np.maximum(pi, pj)
        join = lo != hi
        if not join.any():
            return parent
        np.minimum.at(parent, hi[join], lo[join])
        while True:  # pointer jumping: every node ends pointing at its root
            pp = parent[parent]
            if np.array_equal(pp, parent):
                break
            parent = pp


def connected_components(n, i, j, use_scipy=None):
    """(labels, sizes): component label per node (0..k-1, in order of the smallest node of
    each component) and the node count per label. use_scipy: None = when available."""
    i = np.asarray(i, dtype=np.int64)
    j = np.asarray(j, dtype=np.int64)
    if n == 0:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    if use_scipy is None:
        use_scipy = have_scipy()
    if use_scipy:
        if _scipy_cc is None:
            raise RuntimeError("scipy is not installed")
        graph = _coo_matrix((np.ones(len(i), dtype=np.int8), (i, j)), shape=(n, n))
        _, raw = _scipy_cc(graph, directed=False)
    else:
        raw = _roots_numpy(n, i, j)
    # renumber by the smallest node of each component
    _, first, inverse = np.unique(raw, return_index=True, return_inverse=True)
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    labels = rank[inverse]
    return labels, np.bincount(labels)
