"""Particle-arrangement metrics of the stability tests (numpy only; no scipy).

Positions are N x 3 arrays in metres, dp the lattice spacing of the run. Every metric is
defined here once; verification/stability/README.md quotes these definitions.

- ``pairs``: all pairs closer than a radius (a cell list in numpy).
- ``nearest_neighbour_distance``: per particle, the distance to the nearest other particle.
- ``non_affine_disorder``: per particle, the non-affine part of the motion of its lattice
  neighbourhood (Falk & Langer 1998, Phys. Rev. E 57, 7192, their D^2_min), normalised:

      D_i = sqrt( min_F  sum_j |x_ij - F X_ij|^2 / n_i ) / dp,

  X_ij = X_j - X_i in the reference snapshot, x_ij = x_j - x_i in the current one, the sum over
  the n_i particles within ``DISORDER_RADIUS_DP`` dp of i in the reference snapshot (on the
  cubic lattice: the 6 face and 12 edge neighbours at dp and sqrt(2) dp), F the best local
  deformation gradient (least squares; F = A B^-1, A = sum x X^T, B = sum X X^T). D_i is zero
  for any locally affine motion: translation, rotation, uniform or sheared compression, however
  large, so a crushed zone under a footpad is not "disorder"; it is what is left when the
  neighbourhood no longer moves like a continuum: particle-scale noise, pairing, scattering.
  For independent Gaussian jitter of standard deviation s per coordinate on a neighbourhood
  that is symmetric (sum_j X_ij = 0), E[D_i^2] = (6 - 9/n_i) s^2/dp^2 (the jitter of the n
  neighbours keeps 3n - 9 of its 3n degrees of freedom after the 9-parameter fit; that of i is
  a common offset orthogonal to the fit): s = 0.1 dp gives D = 0.23 in the bulk (n = 18).
- ``disorder``: the RMS of D_i over a set of particles (the soil away from the bodies).
- ``clumping``: the fraction of particles whose nearest neighbour is closer than a fraction
  (0.5) of dp, and the smallest pair distance over dp.
- ``surface_drift``: vertical displacement of the top soil layer between two snapshots.
- ``kernel_sum``: sum_j V_j W(|x_i - x_j|, h) with the paper's hyperbolic kernel (Eq. 17),
  the zeroth-order consistency of the SPH sums (1.0254 on a perfect lattice at h/dp = 1.5,
  SPEC.md section 1).
"""

import math

import numpy as np

DISORDER_RADIUS_DP = 1.5     # the first two lattice shells (dp, sqrt 2 dp); sqrt 3 dp excluded
CLUMP_FRACTION_DP = 0.5      # a pair closer than half a spacing is a clump
NEIGHBOUR_RADIUS_DP = 1.5    # nearest neighbours are searched within this (a lattice has dp)


def pairs(points, radius, query=None):
    """Index pairs (i, j), i != j, |points[i] - points[j]| < radius; i runs over ``query``
    (indices into points; default all). Returns (i, j, d) arrays, d the distances."""
    p = np.asarray(points, dtype=float)
    n = len(p)
    if query is None:
        query = np.arange(n)
    query = np.asarray(query, dtype=np.int64)
    if n == 0 or len(query) == 0 or not radius > 0:
        e = np.zeros(0, dtype=np.int64)
        return e, e, np.zeros(0)
    lo = p.min(axis=0)
    cell = np.floor((p - lo) / radius).astype(np.int64)
    dims = cell.max(axis=0) + 3                    # room for the -1 / +1 offsets
    cell += 1
    key = (cell[:, 0] * dims[1] + cell[:, 1]) * dims[2] + cell[:, 2]
    order = np.argsort(key, kind="stable")
    skey = key[order]
    ukey, start, count = np.unique(skey, return_index=True, return_counts=True)
    qcell = cell[query]
    out_i, out_j, out_d = [], [], []
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                c = qcell + np.array([dx, dy, dz])
                k = (c[:, 0] * dims[1] + c[:, 1]) * dims[2] + c[:, 2]
                pos = np.searchsorted(ukey, k)
                pos = np.minimum(pos, len(ukey) - 1)
                found = ukey[pos] == k
                if not found.any():
                    continue
                qi = query[found]
                st = start[pos[found]]
                ct = count[pos[found]]
                total = int(ct.sum())
                ii = np.repeat(qi, ct)
                within = np.arange(total) - np.repeat(np.cumsum(ct) - ct, ct)
                jj = order[np.repeat(st, ct) + within]
                d = np.linalg.norm(p[ii] - p[jj], axis=1)
                keep = (d < radius) & (ii != jj)
                out_i.append(ii[keep])
                out_j.append(jj[keep])
                out_d.append(d[keep])
    if not out_i:
        e = np.zeros(0, dtype=np.int64)
        return e, e, np.zeros(0)
    return np.concatenate(out_i), np.concatenate(out_j), np.concatenate(out_d)


def nearest_neighbour_distance(points, dp, query=None, radius_dp=NEIGHBOUR_RADIUS_DP):
    """Distance from each query particle to its nearest other particle; inf where there is
    none within radius_dp * dp."""
    p = np.asarray(points, dtype=float)
    if query is None:
        query = np.arange(len(p))
    query = np.asarray(query, dtype=np.int64)
    i, _, d = pairs(p, radius_dp * dp, query)
    nn = np.full(len(p), np.inf)
    np.minimum.at(nn, i, d)
    return nn[query]


def nearest_neighbour_deviation(points, dp, query=None):
    """RMS over the query particles of (d_nn - dp)/dp, the lattice-based disorder measure
    (zero on a perfect lattice, eps for a uniform compression by eps); isolated particles
    (no neighbour within 1.5 dp) count as 0.5. Reported, not asserted: it counts compression
    as disorder."""
    nn = nearest_neighbour_distance(points, dp, query)
    dev = np.where(np.isfinite(nn), (nn - dp) / dp, 0.5)
    return float(np.sqrt(np.mean(dev ** 2))) if len(dev) else 0.0


def non_affine_disorder(ref_points, cur_points, dp, query=None, radius_dp=DISORDER_RADIUS_DP):
    """D_i (module docstring) for each query particle; NaN where the reference neighbourhood
    has fewer than 4 particles or is degenerate (all neighbours in a plane)."""
    X = np.asarray(ref_points, dtype=float)
    x = np.asarray(cur_points, dtype=float)
    if X.shape != x.shape:
        raise ValueError(f"reference and current positions differ in shape: {X.shape}, {x.shape}")
    n = len(X)
    if query is None:
        query = np.arange(n)
    query = np.asarray(query, dtype=np.int64)
    i, j, _ = pairs(X, radius_dp * dp, query)
    R = (X[j] - X[i]) / dp                       # reference relative vectors, in dp
    r = (x[j] - x[i]) / dp                       # current ones
    cnt = np.bincount(i, minlength=n).astype(float)
    A = np.zeros((n, 3, 3))
    B = np.zeros((n, 3, 3))
    for a in range(3):
        for b in range(3):
            A[:, a, b] = np.bincount(i, weights=r[:, a] * R[:, b], minlength=n)
            B[:, a, b] = np.bincount(i, weights=R[:, a] * R[:, b], minlength=n)
    ok = cnt >= 4
    det = np.linalg.det(B)
    ok &= np.abs(det) > 1e-9 * np.maximum(cnt, 1.0) ** 3
    F = np.zeros((n, 3, 3))
    idx = np.nonzero(ok)[0]
    if len(idx):
        # F B = A with B symmetric: B F^T = A^T
        F[idx] = np.transpose(np.linalg.solve(B[idx], np.transpose(A[idx], (0, 2, 1))),
                              (0, 2, 1))
    res = r - np.einsum("kab,kb->ka", F[i], R)
    d2 = np.bincount(i, weights=np.sum(res ** 2, axis=1), minlength=n)
    D = np.full(n, np.nan)
    D[ok] = np.sqrt(d2[ok] / cnt[ok])
    return D[query]


def rms(values):
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return float(np.sqrt(np.mean(v ** 2))) if len(v) else float("nan")


def disorder(ref_points, cur_points, dp, query=None):
    """Particle disorder: the RMS over the query particles of D_i (non_affine_disorder), and
    the 99th percentile; a dict with rms, p99, max, count (particles with a defined D_i)."""
    D = non_affine_disorder(ref_points, cur_points, dp, query)
    D = D[np.isfinite(D)]
    if len(D) == 0:
        return {"rms": float("nan"), "p99": float("nan"), "max": float("nan"), "count": 0}
    return {"rms": rms(D), "p99": float(np.percentile(D, 99)), "max": float(D.max()),
            "count": int(len(D))}


def clumping(points, dp, query=None, fraction_dp=CLUMP_FRACTION_DP):
    """Clumping of the query particles: a dict with ``clumped_fraction`` (the fraction of
    query particles whose nearest other particle is closer than fraction_dp * dp),
    ``clumped_count``, ``min_distance_dp`` (the smallest distance from a query particle to
    any other, over dp; inf when none is within 1.5 dp) and ``count``."""
    nn = nearest_neighbour_distance(points, dp, query)
    if len(nn) == 0:
        return {"clumped_fraction": 0.0, "clumped_count": 0, "min_distance_dp": float("inf"),
                "count": 0}
    clumped = int(np.count_nonzero(nn < fraction_dp * dp))
    return {"clumped_fraction": clumped / len(nn), "clumped_count": clumped,
            "min_distance_dp": float(nn.min() / dp), "count": int(len(nn))}


def top_layer(points, dp, query):
    """Indices (from query) of the top layer: the particles within dp/2 of the highest."""
    query = np.asarray(query, dtype=np.int64)
    z = np.asarray(points, dtype=float)[query, 2]
    return query[z > z.max() - 0.5 * dp]


def surface_drift(ref_points, cur_points, top):
    """Vertical displacement of the top-layer particles ``top`` (indices into both arrays):
    a dict with max_abs_m (max |z - z0|), mean_m (mean z - z0, negative = down), and
    max_horizontal_m."""
    X = np.asarray(ref_points, dtype=float)[top]
    x = np.asarray(cur_points, dtype=float)[top]
    dz = x[:, 2] - X[:, 2]
    dh = np.linalg.norm(x[:, :2] - X[:, :2], axis=1)
    return {"max_abs_m": float(np.abs(dz).max()), "mean_m": float(dz.mean()),
            "max_horizontal_m": float(dh.max()), "count": int(len(top))}


def hyperbolic_kernel(r, h):
    """The paper's Eq. (17): alpha_D {q^3 - 6q + 6 (q < 1); (2 - q)^3 (1 <= q < 2)},
    alpha_D = 15/(62 pi h^3) (3-D), q = r/h."""
    q = np.asarray(r, dtype=float) / h
    w = np.where(q < 1.0, q ** 3 - 6.0 * q + 6.0, np.where(q < 2.0, (2.0 - q) ** 3, 0.0))
    return 15.0 / (62.0 * math.pi * h ** 3) * w


def kernel_sum(points, volumes, h, query=None):
    """sum_j V_j W(|x_i - x_j|, h), j over all particles including i itself."""
    p = np.asarray(points, dtype=float)
    V = np.broadcast_to(np.asarray(volumes, dtype=float), (len(p),))
    if query is None:
        query = np.arange(len(p))
    query = np.asarray(query, dtype=np.int64)
    i, j, d = pairs(p, 2.0 * h, query)
    s = np.bincount(i, weights=V[j] * hyperbolic_kernel(d, h), minlength=len(p))
    s += V * hyperbolic_kernel(0.0, h)
    return s[query]


def lattice(n, dp, origin=(0.0, 0.0, 0.0)):
    """A cubic lattice of n = (nx, ny, nz) points of spacing dp, cell-centred from origin
    (as the scene generator places soil: origin + (k + 1/2) dp)."""
    nx, ny, nz = n
    g = np.stack(np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij"),
                 axis=-1).reshape(-1, 3)
    return np.asarray(origin, dtype=float) + (g + 0.5) * dp
