"""The crater: final free-surface profile z(r), crater depth and rim-to-rim width.

SPEC.md section 3: "Crater: the final free-surface profile z(r) (azimuthal average), crater
depth, rim-to-rim width"; paper section 3.3, Figs. 15 and 17 (bowl-shaped craters with a flat
bottom and a raised surface around them).

Definitions (all lengths in metres; depths positive downward from the undisturbed surface z_s,
which is summary.json derived.bed_surface_z_m = domain.bed_size_m[2]):

1. Columns. The bed is cut into vertical columns of square section dp x dp aligned with the
   initial soil lattice: column (i, j) holds the soil particles with floor(x/dp) = i and
   floor(y/dp) = j, so that every column of the undisturbed bed holds exactly one lattice
   column of particles. Its centre is ((i + 1/2) dp, (j + 1/2) dp).
2. Column surface. z_col = (highest soil particle of the column) + dp/2: the top of that
   particle's lattice cell, so the undisturbed bed gives z_col = z_s exactly (soil particles
   start at z_s - dp/2, ...). Columns without soil are left out.
   - Body still present: in a column that also holds body particles, only soil particles below
     the body's bottom in that column (lowest body particle of the column - dp/2: body
     particles sit dp/2 inside the body's surface) count, so soil thrown onto the footpad is
     not taken for the crater floor; the floor under the pad is the surface there.
   - Detached clusters (blocks.py) can be excluded by the caller (crater.json does: the
     surface is that of the bulk soil, the blocks are reported separately).
3. Profile. z(r) is the mean of z_col over the columns whose centre lies at a horizontal
   distance r from the impact axis in [k dr, (k + 1) dr), dr = dp by default, reported at the
   bin centre (k + 1/2) dr, with the bin's min, max, standard deviation and column count. Bins
   run out to r_max = the largest radius whose whole circle lies inside the bed (distance from
   the axis to the nearest side wall), so that every bin is a full azimuthal average.
4. Crater depth = z_s - min_k z(r_k): the lowest point of the azimuthally averaged profile
   (for a flat-bottomed crater this is the floor). The centre depth z_s - z(r_0) is reported
   too. `has_crater` is false (with `crater_reason`) when that depth is not more than dp/4
   (the same threshold as the rim's): the depth is then still reported, but there is no
   crater to speak of.
5. Rim. The rim is the maximum of z(r) outward of the lowest point. It counts as a rim only if
   it stands more than `rim_min_height` (default dp/4) above z_s and the profile comes down
   again by more than rim_min_height before r_max (a maximum that lasts to r_max is heave
   reaching the walls, not a rim). Its radius is refined by the
   vertex of the parabola through the maximum bin and its two neighbours (clipped to +-dr/2).
   Rim-to-rim width = 2 x rim radius; None (with a reason) when there is no rim.
6. Surface-level radius: the first radius outward of the lowest point at which z(r) climbs back
   to z_s (linear interpolation between bins): the crater's radius at the original surface.
   2 x that is reported as `surface_level_width_m` (None if z(r) never reaches z_s).
"""

import dataclasses

import numpy as np

DEFAULT_RIM_MIN_HEIGHT_OVER_DP = 0.25


@dataclasses.dataclass
class Columns:
    """Per column (see the module docstring): lattice indices, centre, surface z, particle
    count, and whether the column holds body particles."""
    i: np.ndarray
    j: np.ndarray
    xc: np.ndarray
    yc: np.ndarray
    z_surface: np.ndarray
    count: np.ndarray
    under_body: np.ndarray


def surface_columns(soil_pos, dp, body_pos=None, origin_xy=(0.0, 0.0)):
    """Column surfaces of the soil (definition 2 of the module docstring).

    soil_pos: (n x 3) soil positions (already without excluded particles); body_pos: (m x 3)
    body particle positions or None; origin_xy: lattice origin (the bed corner, (0, 0))."""
    soil_pos = np.asarray(soil_pos, dtype=float)
    ox, oy = origin_xy
    i = np.floor((soil_pos[:, 0] - ox) / dp).astype(np.int64)
    j = np.floor((soil_pos[:, 1] - oy) / dp).astype(np.int64)
    z = soil_pos[:, 2]
    i0, j0 = i.min(), j.min()
    ni, nj = i.max() - i0 + 1, j.max() - j0 + 1
    key = (i - i0) * nj + (j - j0)
    body_bottom = None
    if body_pos is not None and len(body_pos):
        body_pos = np.asarray(body_pos, dtype=float)
        bi = np.floor((body_pos[:, 0] - ox) / dp).astype(np.int64) - i0
        bj = np.floor((body_pos[:, 1] - oy) / dp).astype(np.int64) - j0
        ok = (bi >= 0) & (bi < ni) & (bj >= 0) & (bj < nj)
        body_bottom = np.full(ni * nj, np.inf)
        np.minimum.at(body_bottom, bi[ok] * nj + bj[ok], body_pos[ok, 2] - 0.5 * dp)
        keep = z < body_bottom[key]  # soil above the body's bottom in the same column is left out
    else:
        keep = np.ones(len(soil_pos), dtype=bool)
    top = np.full(ni * nj, -np.inf)
    np.maximum.at(top, key[keep], z[keep])
    count = np.bincount(key[keep], minlength=ni * nj)
    has_body = np.zeros(ni * nj, dtype=bool)
    if body_bottom is not None:
        has_body = np.isfinite(body_bottom)
    occupied = count > 0
    k = np.flatnonzero(occupied)
    ci, cj = k // nj + i0, k % nj + j0
    return Columns(i=ci, j=cj, xc=ox + (ci + 0.5) * dp, yc=oy + (cj + 0.5) * dp,
                   z_surface=top[k] + 0.5 * dp, count=count[k], under_body=has_body[k])


@dataclasses.dataclass
class Profile:
    """Azimuthally averaged surface z(r): per radial bin."""
    r: np.ndarray        # bin centres
    z_mean: np.ndarray
    z_min: np.ndarray
    z_max: np.ndarray
    z_std: np.ndarray
    n_columns: np.ndarray
    dr: float
    r_max: float

    def to_dict(self):
        return {"r_m": self.r.tolist(), "z_m": self.z_mean.tolist(),
                "z_min_m": self.z_min.tolist(), "z_max_m": self.z_max.tolist(),
                "z_std_m": self.z_std.tolist(), "n_columns": self.n_columns.tolist(),
                "bin_width_m": self.dr, "r_max_m": self.r_max}


def full_circle_radius(axis_xy, bed_size):
    """Largest r whose whole circle around the axis lies inside [0, Lx] x [0, Ly]."""
    ax, ay = axis_xy
    return float(min(ax, bed_size[0] - ax, ay, bed_size[1] - ay))


def radial_profile(columns, axis_xy, dr, r_max):
    """Definition 3: mean column surface per radial bin [k dr, (k+1) dr), (k+1) dr <= r_max.
    Bins without a column are dropped."""
    r = np.hypot(columns.xc - axis_xy[0], columns.yc - axis_xy[1])
    nbins = int(np.floor(r_max / dr + 1e-9))
    k = np.floor(r / dr).astype(np.int64)
    ok = k < nbins
    k, z = k[ok], columns.z_surface[ok]
    n = np.bincount(k, minlength=nbins)
    s = np.bincount(k, weights=z, minlength=nbins)
    s2 = np.bincount(k, weights=z * z, minlength=nbins)
    zmin = np.full(nbins, np.inf)
    zmax = np.full(nbins, -np.inf)
    np.minimum.at(zmin, k, z)
    np.maximum.at(zmax, k, z)
    have = n > 0
    mean = s[have] / n[have]
    var = np.maximum(s2[have] / n[have] - mean**2, 0.0)
    return Profile(r=(np.flatnonzero(have) + 0.5) * dr, z_mean=mean, z_min=zmin[have],
                   z_max=zmax[have], z_std=np.sqrt(var), n_columns=n[have], dr=float(dr),
                   r_max=float(r_max))


@dataclasses.dataclass
class CraterMetrics:
    has_crater: bool
    crater_reason: str
    depth_m: float
    lowest_point_r_m: float
    centre_depth_m: float
    rim_radius_m: object        # float or None
    rim_height_m: object        # above z_s; float or None
    rim_to_rim_width_m: object  # float or None
    rim_reason: str
    surface_level_width_m: object
    z_surface_m: float

    def to_dict(self):
        return dataclasses.asdict(self)


def _parabola_vertex(r, z, k, dr):
    if 0 < k < len(z) - 1 and np.isclose(r[k + 1] - r[k], dr) and np.isclose(r[k] - r[k - 1], dr):
        denom = z[k - 1] - 2.0 * z[k] + z[k + 1]
        if denom < 0:
            shift = 0.5 * dr * (z[k - 1] - z[k + 1]) / denom
            return float(r[k] + np.clip(shift, -0.5 * dr, 0.5 * dr))
    return float(r[k])


def crater_metrics(profile, z_surface, dp, rim_min_height=None):
    """Definitions 4-6 of the module docstring, from a radial Profile."""
    if rim_min_height is None:
        rim_min_height = DEFAULT_RIM_MIN_HEIGHT_OVER_DP * dp
    r, z = profile.r, profile.z_mean
    if len(r) == 0:
        raise ValueError("empty surface profile (no soil column inside the analysed radius)")
    k_low = int(np.argmin(z))
    depth = float(z_surface - z[k_low])
    if depth > rim_min_height:
        has_crater = True
        crater_reason = (f"the profile's lowest point is {depth:.4g} m below z_s at r = "
                         f"{r[k_low]:.4g} m")
    else:
        has_crater = False
        crater_reason = (f"no crater: the profile is nowhere more than {rim_min_height:.4g} m "
                         f"(dp/4) below z_s (lowest point {depth:.4g} m below it at r = "
                         f"{r[k_low]:.4g} m)")
    centre_depth = float(z_surface - z[0]) if r[0] < profile.dr else None
    outer = np.arange(k_low + 1, len(z))
    rim_r = rim_h = width = None
    if len(outer) == 0:
        reason = "no bins outward of the lowest point"
    else:
        k_rim = int(outer[np.argmax(z[outer])])
        height = float(z[k_rim] - z_surface)
        if height <= rim_min_height:
            reason = (f"no rim: the highest point outward of the lowest point is {height:.4g} m "
                      f"above the undisturbed surface, not more than the threshold "
                      f"{rim_min_height:.4g} m (dp/4)")
        elif k_rim == len(z) - 1 or z[-1] > z[k_rim] - rim_min_height:
            reason = (f"no rim: the profile does not come down by more than "
                      f"{rim_min_height:.4g} m (dp/4) from its maximum before the edge of the "
                      f"analysed radius {profile.r_max:.4g} m (heave reaching the walls)")
        else:
            rim_r = _parabola_vertex(r, z, k_rim, profile.dr)
            rim_h = height
            width = 2.0 * rim_r
            reason = "rim = maximum of z(r) outward of the lowest point, > dp/4 above z_s"
    level_width = None
    above = np.flatnonzero(z[k_low:] >= z_surface)
    if len(above):
        k = k_low + int(above[0])
        if k > 0 and z[k] != z[k - 1]:
            rc = r[k - 1] + (z_surface - z[k - 1]) * (r[k] - r[k - 1]) / (z[k] - z[k - 1])
        else:
            rc = r[k]
        level_width = float(2.0 * rc)
    return CraterMetrics(has_crater=has_crater, crater_reason=crater_reason, depth_m=depth, lowest_point_r_m=float(r[k_low]),
                         centre_depth_m=centre_depth, rim_radius_m=rim_r, rim_height_m=rim_h,
                         rim_to_rim_width_m=width, rim_reason=reason,
                         surface_level_width_m=level_width, z_surface_m=float(z_surface))


def analyze_crater(soil_pos, dp, axis_xy, bed_size, z_surface, body_pos=None, dr=None,
                   r_max=None, rim_min_height=None):
    """Columns -> profile -> metrics. Returns (columns, profile, metrics)."""
    dr = dr or dp
    r_max = r_max if r_max is not None else full_circle_radius(axis_xy, bed_size)
    cols = surface_columns(soil_pos, dp, body_pos)
    prof = radial_profile(cols, axis_xy, dr, r_max)
    return cols, prof, crater_metrics(prof, z_surface, dp, rim_min_height)
