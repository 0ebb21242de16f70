"""The failure surface: the 10 % accumulated-plastic-strain contour in the vertical mid-plane,
and its bowl / urn classification.

SPEC.md section 3: "Failure surface: the eps_p = 10 % contour in the vertical mid-plane; 'bowl'
or 'urn' (urn: the contour is wider below the surface than at its opening)". Paper section 3.3,
Figs. 10, 13, 14: "a typical value of 10% accumulated plastic strain contour surface is chosen
to characterize the localization"; bowl = "a uniformly open mouth", urn = "a large abdomen and
a small opening". eps_p is the snapshot dataset plastic_strain (docs/OUTPUTS.md: the
accumulated equivalent plastic strain int sqrt(2/3 de^p:de^p) dt).

Definitions (lengths in metres, depths positive downward from the undisturbed surface z_s):

1. Field. eps_p is interpolated from the soil particles onto the (x, z) grid of the vertical
   plane y = y_axis through the impact axis (midplane.py: Shepard-normalised SPH interpolation,
   cubic-spline kernel h = dp, grid spacing dp/2). Nodes outside the soil (fill < 0.5: air, the
   crater's void, the body) get eps_p = 0, so the contour closes along the free surface.
2. Contour. The level-`level` (default 0.10) iso-lines of that grid field, from contourpy's
   marching squares (a dependency of matplotlib >= 3.6; matplotlib's own contour otherwise),
   as polylines of (x, z) vertices.
3. Failure zone. The set R of grid nodes with eps_p >= level, split into 4-connected
   components; components smaller than max(dp^2, 10 % of the largest) in area are dropped
   (isolated specks: a single strained particle, a thrown clump), except the largest, which
   always stays. The rest is the failure zone.
4. Width profile. In each grid row z_k, the zone's outer width w(z_k) = x_right - x_left, where
   x_left / x_right are the outermost level crossings of the row, linearly interpolated
   between the outermost zone node and its outer neighbour (the same points the marching-
   squares contour passes through). Rows are those of the failure zone.
5. Opening. The top of the zone is the highest row in which it has nodes on both sides of the
   axis (x < x_axis and x > x_axis): the level where both walls of the failure surface meet
   the free surface (if the zone lies on one side only, its highest row, flagged in `notes`).
   opening_width = the largest w in the band from that row down to `opening_band` (default
   dp) below it; opening_depth = z_s - z of the row where it is found. The band is there
   because the zone's top is resolved to about one particle spacing only: where the free
   surface slopes through the zone (a crater wall, a rim) the top grid row cuts a sliver of
   sparse particles, and where the zone ends against unstrained soil the smoothed contour
   rounds its corners over about h.
6. Maximum width and its depth: the largest w(z) at or below the top of the zone.
7. Failure depth: z_s - (lowest point of the zone), the lowest level crossing found by linear
   interpolation along the grid columns.
8. Classification: "urn" if max_width - opening_width > urn_margin (default 2 dp: one
   particle spacing on each side, above the resolution of the interpolated contour), i.e. the
   contour is wider below the surface than at its opening; otherwise "bowl". None (with a
   reason) when no node reaches the level.
"""

import dataclasses

import numpy as np

from .components import connected_components

DEFAULT_LEVEL = 0.10
# Where the level-0.10 line of a smoothed 0/1 step lies: the fraction of the M4 kernel's mass
# beyond a plane at distance s from its centre is 0.10 at s = 0.715 h. A failure zone sampled by
# particles with eps_p = 1 inside a shape and 0 outside therefore has its 0.10 contour about
# 0.715 h outside the shape (+- dp/2 from the lattice sampling); tests use this.
STEP_LEVEL_OFFSET_OVER_H = {0.10: 0.715}
DEFAULT_URN_MARGIN_OVER_DP = 2.0
DEFAULT_OPENING_BAND_OVER_DP = 1.0
MIN_AREA_OVER_DP2 = 1.0
MIN_AREA_FRACTION = 0.10


def contour_lines(x, z, field, level):
    """Iso-lines of field (nz x nx on nodes x, z) at `level`: a list of (m x 2) (x, z) arrays.
    NaN nodes must have been replaced by the caller."""
    try:
        import contourpy
        gen = contourpy.contour_generator(x, z, field, name="serial")
        return [np.asarray(line, dtype=float) for line in gen.lines(level)]
    except ImportError:  # pragma: no cover - matplotlib < 3.6
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots()
        cs = ax.contour(x, z, field, levels=[level])
        lines = [np.asarray(seg, dtype=float) for seg in cs.allsegs[0]]
        plt.close(fig)
        return lines


def grid_components(mask):
    """4-connected components of a boolean grid: (labels with -1 outside, sizes)."""
    nz, nx = mask.shape
    idx = -np.ones(mask.shape, dtype=np.int64)
    nodes = np.flatnonzero(mask.ravel())
    idx.ravel()[nodes] = np.arange(len(nodes))
    right = mask[:, :-1] & mask[:, 1:]
    up = mask[:-1, :] & mask[1:, :]
    ei = np.concatenate([idx[:, :-1][right], idx[:-1, :][up]])
    ej = np.concatenate([idx[:, 1:][right], idx[1:, :][up]])
    labels, sizes = connected_components(len(nodes), ei, ej)
    out = -np.ones(mask.shape, dtype=np.int64)
    out.ravel()[nodes] = labels
    return out, sizes


def _crossing(x_in, f_in, x_out, f_out, level):
    """x where the linear interpolation between an inside node (f_in >= level) and an outside
    neighbour (f_out < level) crosses the level."""
    if f_in == f_out:
        return x_in
    return x_in + (level - f_in) * (x_out - x_in) / (f_out - f_in)


@dataclasses.dataclass
class FailureSurface:
    level: float
    y_plane_m: float
    x_axis_m: float
    z_surface_m: float
    classification: object    # "bowl", "urn" or None
    reason: str
    opening_width_m: object
    opening_depth_m: object
    max_width_m: object
    max_width_depth_m: object
    failure_depth_m: object
    urn_margin_m: float
    width_depth_m: list        # per row of the zone, from the top
    width_m: list
    x_left_m: list
    x_right_m: list
    zone_area_m2: float
    contours: list             # polylines [[x, z], ...]
    notes: list

    def to_dict(self, with_contours=True):
        d = dataclasses.asdict(self)
        d["contours"] = [np.asarray(c).tolist() for c in self.contours] if with_contours else []
        d["width_profile"] = {"depth_m": d.pop("width_depth_m"), "width_m": d.pop("width_m"),
                              "x_left_m": d.pop("x_left_m"), "x_right_m": d.pop("x_right_m")}
        return d


def analyze_failure_surface(plane, x_axis, z_surface, dp, level=DEFAULT_LEVEL, urn_margin=None,
                            opening_band=None, field_name="plastic_strain"):
    """Definitions 2-8 of the module docstring on a midplane.PlaneField holding eps_p."""
    if urn_margin is None:
        urn_margin = DEFAULT_URN_MARGIN_OVER_DP * dp
    if opening_band is None:
        opening_band = DEFAULT_OPENING_BAND_OVER_DP * dp
    x, z = plane.x, plane.z
    f = np.where(plane.inside, plane.fields[field_name], 0.0)
    f = np.nan_to_num(f, nan=0.0)
    lines = contour_lines(x, z, f, level)
    notes = []
    empty = dict(opening_width_m=None, opening_depth_m=None, max_width_m=None,
                 max_width_depth_m=None, failure_depth_m=None, width_depth_m=[], width_m=[],
                 x_left_m=[], x_right_m=[], zone_area_m2=0.0)
    common = dict(level=float(level), y_plane_m=float(plane.y_plane), x_axis_m=float(x_axis),
                  z_surface_m=float(z_surface), urn_margin_m=float(urn_margin), contours=lines,
                  notes=notes)
    mask = f >= level
    if not mask.any():
        peak = float(np.max(f)) if f.size else 0.0
        return FailureSurface(classification=None, reason=(
            f"no failure zone: eps_p stays below {level:g} in the mid-plane (max {peak:.4g})"),
            **empty, **common)
    labels, sizes = grid_components(mask)
    cell = plane.spacing ** 2
    min_nodes = max(MIN_AREA_OVER_DP2 * dp * dp / cell, MIN_AREA_FRACTION * sizes.max())
    keep = sizes >= min_nodes
    keep[np.argmax(sizes)] = True  # the largest component always stays
    keep_labels = np.flatnonzero(keep)
    dropped = len(sizes) - len(keep_labels)
    if dropped:
        notes.append(f"{dropped} small component(s) of the eps_p >= {level:g} set dropped "
                     f"(area < max(dp^2, 10 % of the largest))")
    zone = np.isin(labels, keep_labels)
    rows = np.flatnonzero(zone.any(axis=1))[::-1]  # from the top down
    depth, width, xl, xr, both_sides = [], [], [], [], []
    nx = len(x)
    for k in rows:
        cols = np.flatnonzero(zone[k])
        a, b = cols[0], cols[-1]
        left = x[a] if a == 0 else _crossing(x[a], f[k, a], x[a - 1], f[k, a - 1], level)
        right = x[b] if b == nx - 1 else _crossing(x[b], f[k, b], x[b + 1], f[k, b + 1], level)
        depth.append(float(z_surface - z[k]))
        width.append(float(right - left))
        xl.append(float(left))
        xr.append(float(right))
        both_sides.append(bool((x[cols] < x_axis).any() and (x[cols] > x_axis).any()))
    if any(both_sides):
        i_top = both_sides.index(True)
    else:
        i_top = 0
        notes.append("the failure zone lies on one side of the axis only: opening taken at "
                     "its highest row")
    band = [i for i in range(i_top, len(rows)) if depth[i] <= depth[i_top] + opening_band + 1e-12]
    i_open = band[int(np.argmax([width[i] for i in band]))]
    i_max = i_top + int(np.argmax(width[i_top:]))
    # lowest point: lowest level crossing along the grid columns
    z_low = np.inf
    for c in np.flatnonzero(zone.any(axis=0)):
        kk = np.flatnonzero(zone[:, c])[0]
        zc = z[kk] if kk == 0 else _crossing(z[kk], f[kk, c], z[kk - 1], f[kk - 1, c], level)
        z_low = min(z_low, zc)
    opening_w, max_w = width[i_open], width[i_max]
    if max_w - opening_w > urn_margin:
        cls = "urn"
        reason = (f"urn: the contour is {max_w - opening_w:.4g} m wider at depth "
                  f"{depth[i_max]:.4g} m than at its opening ({opening_w:.4g} m at depth "
                  f"{depth[i_open]:.4g} m); margin {urn_margin:.4g} m (2 dp)")
    else:
        cls = "bowl"
        reason = (f"bowl: the contour is nowhere wider below its opening ({opening_w:.4g} m at "
                  f"depth {depth[i_open]:.4g} m) by more than the margin {urn_margin:.4g} m "
                  f"(2 dp); max width {max_w:.4g} m at depth {depth[i_max]:.4g} m")
    return FailureSurface(
        classification=cls, reason=reason, opening_width_m=opening_w,
        opening_depth_m=depth[i_open], max_width_m=max_w, max_width_depth_m=depth[i_max],
        failure_depth_m=float(z_surface - z_low), width_depth_m=depth, width_m=width,
        x_left_m=xl, x_right_m=xr, zone_area_m2=float(zone.sum() * cell), **common)
