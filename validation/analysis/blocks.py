"""Detached blocks: soil clusters separated from the bulk (spalling from the crater wall).

Paper section 3.3, Fig. 16: "At higher velocities ... there is regolith detaching from the
crater walls and falling into the crater. ... At 4 m/s, only a small number of particles
detach, while at 6 m/s, larger regolith blocks fall. At 8 m/s, a significant number of
particles and regolith blocks detach." Conclusion 3: "significant blocky spallation".

Definitions:

1. Link. Two soil particles are linked when their distance is <= link = 1.5 dp (default): more
   than the lattice's face and edge neighbours (dp, 1.41 dp), less than the body diagonal
   (1.73 dp). Soil in contact stays linked; a crack or gap opened by more than about dp/2
   separates.
2. Clusters are the connected components of the link graph (components.py: cell-grid pair
   search and union-find). The largest cluster is the bulk; every other cluster is detached:
   it touches the bulk nowhere within the link distance, whether it is flying above the
   surface, lying in the crater or resting on the body. (A block still touching the bulk
   within 1.5 dp is not counted: this counts separations, not incipient cracks.)
3. Counts: n_detached (all detached clusters), n_single (clusters of one particle),
   n_blocks (clusters of at least `block_min_size` = 8 particles, a 2 x 2 x 2 lump), and the
   list of sizes (particle counts), largest first.
4. Per cluster: size, centroid, lowest and highest z, horizontal distance r of the centroid
   from the impact axis, `on_body` (a particle within the link distance of a body particle),
   and, once the crater profile is known (annotate_with_profile), `height_above_surface_m` =
   (lowest particle z - dp/2) - z(r) of the profile at the cluster's r, positive when the
   cluster is above the local free surface; n_above_surface counts those clusters (the
   others lie in the crater or on the body, below the averaged surface at their radius).
5. Region. For large runs only soil within the cylinder r <= region_radius around the axis and
   above z >= region_z_min is examined (crater.json: radius = min(r_max of the profile, 1.5
   body diameters), z from z_s - (penetration + body diameter + 2 dp)); the bulk inside the
   region is one solid chunk, so the cut does not create clusters. The region is reported
   with the result.
"""

import dataclasses

import numpy as np

from .components import connected_components, have_scipy, pairs_between, pairs_within

DEFAULT_LINK_OVER_DP = 1.5
DEFAULT_BLOCK_MIN_SIZE = 8
MAX_LISTED = 200


@dataclasses.dataclass
class Cluster:
    size: int
    centroid_m: list
    z_min_m: float
    z_max_m: float
    r_m: float
    on_body: bool
    height_above_surface_m: object = None


@dataclasses.dataclass
class BlockResult:
    link_m: float
    block_min_size: int
    n_examined: int
    bulk_size: int
    n_detached: int
    n_single: int
    n_blocks: int
    n_detached_particles: int
    sizes: list
    clusters: list           # Cluster, largest first (crater.json lists MAX_LISTED)
    region: dict
    labels: np.ndarray       # per examined particle: -1 bulk, else index into the sorted list
    examined_index: np.ndarray  # indices (into the caller's soil array) of examined particles
    backend: str

    def detached_mask(self, n_soil):
        """Boolean mask over the caller's soil array: particles of detached clusters."""
        m = np.zeros(n_soil, dtype=bool)
        m[self.examined_index[self.labels >= 0]] = True
        return m

    def to_dict(self):
        return {
            "definition": ("clusters of soil particles linked at distance <= link; the largest "
                           "is the bulk, every other cluster is detached"),
            "link_m": self.link_m, "block_min_size": self.block_min_size,
            "n_examined": self.n_examined, "bulk_size": self.bulk_size,
            "n_detached": self.n_detached, "n_single": self.n_single,
            "n_blocks": self.n_blocks, "n_detached_particles": self.n_detached_particles,
            "sizes": self.sizes, "region": self.region, "components_backend": self.backend,
            "n_above_surface": self.n_above_surface(),
            "clusters": [dataclasses.asdict(c) for c in self.clusters[:MAX_LISTED]],
            "clusters_listed": min(len(self.clusters), MAX_LISTED),
        }

    def n_above_surface(self):
        """Detached clusters entirely above the local free surface (height_above_surface_m >
        0), or None before annotate_with_profile."""
        if self.clusters and all(c.height_above_surface_m is None for c in self.clusters):
            return None
        return sum(1 for c in self.clusters
                   if c.height_above_surface_m is not None and c.height_above_surface_m > 0)


def region_mask(soil_pos, axis_xy, radius=None, z_min=None):
    """Soil particles within the cylinder r <= radius around the axis and z >= z_min
    (None: unbounded)."""
    m = np.ones(len(soil_pos), dtype=bool)
    if radius is not None:
        m &= np.hypot(soil_pos[:, 0] - axis_xy[0], soil_pos[:, 1] - axis_xy[1]) <= radius
    if z_min is not None:
        m &= soil_pos[:, 2] >= z_min
    return m


def find_blocks(soil_pos, dp, axis_xy, body_pos=None, link=None,
                block_min_size=DEFAULT_BLOCK_MIN_SIZE, region_radius=None, region_z_min=None,
                use_scipy=None):
    """Definitions 1-5 of the module docstring."""
    soil_pos = np.asarray(soil_pos, dtype=float)
    link = link or DEFAULT_LINK_OVER_DP * dp
    examined = np.flatnonzero(region_mask(soil_pos, axis_xy, region_radius, region_z_min))
    p = soil_pos[examined]
    i, j = pairs_within(p, link)
    if use_scipy is None:
        use_scipy = have_scipy()
    labels_raw, sizes = connected_components(len(p), i, j, use_scipy=use_scipy)
    backend = "scipy.sparse.csgraph" if use_scipy else "numpy union-find"
    region = {"radius_m": region_radius, "z_min_m": region_z_min,
              "axis_xy_m": [float(axis_xy[0]), float(axis_xy[1])]}
    if len(p) == 0:
        return BlockResult(link, block_min_size, 0, 0, 0, 0, 0, 0, [], [], region,
                           np.empty(0, np.int64), examined, backend)
    bulk = int(np.argmax(sizes))
    detached = [c for c in np.argsort(-sizes, kind="stable") if c != bulk]
    rank = -np.ones(len(sizes), dtype=np.int64)
    rank[detached] = np.arange(len(detached))
    labels = rank[labels_raw]
    on_body = np.zeros(len(p), dtype=bool)
    if body_pos is not None and len(body_pos) and len(detached):
        cand = np.flatnonzero(labels >= 0)
        a, _ = pairs_between(p[cand], np.asarray(body_pos, dtype=float), link)
        on_body[cand[np.unique(a)]] = True
    clusters = []
    if len(detached):
        lab = labels[labels >= 0]
        pts = p[labels >= 0]
        nd = len(detached)
        cnt = np.bincount(lab, minlength=nd)
        cen = np.stack([np.bincount(lab, weights=pts[:, d], minlength=nd) for d in range(3)],
                       axis=1) / cnt[:, None]
        zmin = np.full(nd, np.inf)
        zmax = np.full(nd, -np.inf)
        np.minimum.at(zmin, lab, pts[:, 2])
        np.maximum.at(zmax, lab, pts[:, 2])
        ob = np.zeros(nd, dtype=bool)
        np.logical_or.at(ob, lab, on_body[labels >= 0])
        for c in range(nd):
            clusters.append(Cluster(
                size=int(cnt[c]), centroid_m=[float(v) for v in cen[c]],
                z_min_m=float(zmin[c]), z_max_m=float(zmax[c]),
                r_m=float(np.hypot(cen[c, 0] - axis_xy[0], cen[c, 1] - axis_xy[1])),
                on_body=bool(ob[c])))
    det_sizes = [int(sizes[c]) for c in detached]
    return BlockResult(
        link_m=float(link), block_min_size=int(block_min_size), n_examined=int(len(p)),
        bulk_size=int(sizes[bulk]), n_detached=len(detached),
        n_single=int(sum(1 for s in det_sizes if s == 1)),
        n_blocks=int(sum(1 for s in det_sizes if s >= block_min_size)),
        n_detached_particles=int(sum(det_sizes)), sizes=det_sizes, clusters=clusters,
        region=region, labels=labels, examined_index=examined, backend=backend)


def annotate_with_profile(result, profile, dp):
    """Sets each cluster's height_above_surface_m from a crater.Profile (definition 4);
    clusters beyond the profile's last bin keep None."""
    if len(profile.r) == 0:
        return result
    for c in result.clusters:
        if c.r_m <= profile.r[-1] + 0.5 * profile.dr:
            z_local = float(np.interp(c.r_m, profile.r, profile.z_mean))
            c.height_above_surface_m = float(c.z_min_m - 0.5 * dp - z_local)
    return result
