"""SPH interpolation of soil-particle fields onto a regular (x, z) grid in a vertical plane.

The grid lies in the plane y = y_plane (the vertical mid-plane through the impact axis). Its
nodes are x_i = x0 + i g, z_k = z0 + k g. At each node X the Shepard-normalised SPH
interpolation (Monaghan 1992, Eq. 2.4 with the Shepard correction)

    fill(X) = sum_j V_j W(|X - x_j|, h)
    f(X)    = sum_j V_j f_j W(|X - x_j|, h) / fill(X)

runs over the soil particles j (walls and bodies are left out), with the particle volume
V_j = m / rho_j, m = rho0 dp^3 (SPEC.md section 1), and W the 3-D cubic-spline (M4) kernel

    W(q) = 1/(pi h^3) * { 1 - 1.5 q^2 + 0.75 q^3  (0 <= q < 1);  0.25 (2 - q)^3  (1 <= q < 2) },
    q = r/h, support 2h.

The default h is one particle spacing (h = dp) and g = dp/2: a narrower kernel than the run's
own (h = 1.7 dp) so that the interpolated field smears a sharp boundary over about one
particle spacing only. fill is the kernel sum of the particle volumes: 1 inside the soil
(to within the lattice's kernel-sum error, 0.3 % for the M4 kernel at h = dp on a cubic
lattice), 1/2 on a flat free surface and 0 in air. A node counts as soil where fill >= 0.5 (`inside`); elsewhere the
fields are NaN. The interpolation is exact for a constant field wherever fill > 0.
"""

import dataclasses

import numpy as np

DEFAULT_H_OVER_DP = 1.0
DEFAULT_SPACING_OVER_DP = 0.5
INSIDE_FILL = 0.5
MAX_CONTRIBUTIONS = 8_000_000  # particle-node contributions evaluated at once


def cubic_spline_3d(r, h):
    """The 3-D M4 cubic-spline kernel W(r, h), normalised to unit integral, support 2h."""
    q = np.asarray(r, dtype=float) / h
    w = np.where(q < 1.0, 1.0 - 1.5 * q**2 + 0.75 * q**3,
                 np.where(q < 2.0, 0.25 * (2.0 - q) ** 3, 0.0))
    return w / (np.pi * h**3)


@dataclasses.dataclass
class PlaneField:
    """Fields interpolated onto the (x, z) grid of the plane y = y_plane.

    x (nx), z (nz): node coordinates; fill (nz x nx): kernel sum of volumes; inside: fill >=
    0.5; fields: name -> (nz x nx) array, NaN outside the soil."""
    x: np.ndarray
    z: np.ndarray
    y_plane: float
    spacing: float
    h: float
    fill: np.ndarray
    fields: dict

    @property
    def inside(self):
        return self.fill >= INSIDE_FILL

    def extent(self):
        """(xmin, xmax, zmin, zmax) of the node centres, for imshow-like plots."""
        return (float(self.x[0]), float(self.x[-1]), float(self.z[0]), float(self.z[-1]))


def interpolate_plane(positions, volumes, values, y_plane, x_range, z_range, spacing, h):
    """Interpolates the particle values onto the plane grid (see the module docstring).

    positions: (n x 3) soil particle positions; volumes: (n,) V_j; values: dict name -> (n,)
    arrays; x_range, z_range: (min, max) of the grid (both ends included, rounded outward to a
    whole number of spacings); spacing g and kernel h in metres."""
    positions = np.asarray(positions, dtype=float)
    volumes = np.asarray(volumes, dtype=float)
    x0 = float(x_range[0])
    z0 = float(z_range[0])
    nx = int(np.ceil((x_range[1] - x0) / spacing - 1e-9)) + 1
    nz = int(np.ceil((z_range[1] - z0) / spacing - 1e-9)) + 1
    x = x0 + spacing * np.arange(nx)
    z = z0 + spacing * np.arange(nz)
    support = 2.0 * h
    near = ((np.abs(positions[:, 1] - y_plane) < support) &
            (positions[:, 0] > x[0] - support) & (positions[:, 0] < x[-1] + support) &
            (positions[:, 2] > z[0] - support) & (positions[:, 2] < z[-1] + support))
    p = positions[near]
    v = volumes[near]
    vals = {k: np.asarray(a, dtype=float)[near] for k, a in values.items()}
    fill = np.zeros(nx * nz)
    sums = {k: np.zeros(nx * nz) for k in vals}
    m = int(np.ceil(support / spacing))
    offs = np.arange(-m, m + 1)
    ox, oz = [a.ravel() for a in np.meshgrid(offs, offs, indexing="ij")]
    per_particle = len(ox)
    chunk = max(1, MAX_CONTRIBUTIONS // per_particle)
    dy2 = (p[:, 1] - y_plane) ** 2
    ix0 = np.rint((p[:, 0] - x0) / spacing).astype(np.int64)
    iz0 = np.rint((p[:, 2] - z0) / spacing).astype(np.int64)
    for s in range(0, len(p), chunk):
        sl = slice(s, s + chunk)
        ix = ix0[sl, None] + ox[None, :]
        iz = iz0[sl, None] + oz[None, :]
        ok = (ix >= 0) & (ix < nx) & (iz >= 0) & (iz < nz)
        dx = x0 + spacing * ix - p[sl, 0, None]
        dz = z0 + spacing * iz - p[sl, 2, None]
        r = np.sqrt(dx * dx + dz * dz + dy2[sl, None])
        w = cubic_spline_3d(r, h) * v[sl, None]
        ok &= w > 0
        node = (iz * nx + ix)[ok]
        wk = w[ok]
        fill += np.bincount(node, weights=wk, minlength=nx * nz)
        for k, a in vals.items():
            sums[k] += np.bincount(node, weights=(wk * np.broadcast_to(a[sl, None], w.shape)[ok]),
                                   minlength=nx * nz)
    fill = fill.reshape(nz, nx)
    inside = fill >= INSIDE_FILL
    fields = {}
    with np.errstate(invalid="ignore", divide="ignore"):
        for k, sm in sums.items():
            f = sm.reshape(nz, nx) / fill
            f[~inside] = np.nan
            fields[k] = f
    return PlaneField(x=x, z=z, y_plane=float(y_plane), spacing=float(spacing), h=float(h),
                      fill=fill, fields=fields)


def soil_plane(snapshot, scene, y_plane, fields, spacing=None, h=None, x_range=None,
               z_range=None, soil_mask=None, extra=None):
    """Interpolates snapshot datasets onto the mid-plane grid.

    fields: dataset names (1-D datasets, e.g. "plastic_strain"); extra: dict name -> function
    of the selected rows' `stress` (n x 9) returning (n,) values (used by stress_slice). The
    default grid spans the bed in x (g/2 ... Lx - g/2) and z from g/2 to the highest soil
    particle plus 2 dp; spacing g = dp/2, h = dp."""
    from .snapshots import SOIL  # local import: snapshots imports h5py
    dp = scene.dp_m
    spacing = spacing or DEFAULT_SPACING_OVER_DP * dp
    h = h or DEFAULT_H_OVER_DP * dp
    pos_all = snapshot["position"]
    soil = snapshot["kind"] == SOIL if soil_mask is None else soil_mask
    sel = soil & (np.abs(pos_all[:, 1] - y_plane) < 2.0 * h)
    pos = pos_all[sel]
    rho = snapshot.rows("density", sel)
    volumes = scene.particle_mass_kg / rho
    values = {name: snapshot.rows(name, sel) for name in fields}
    if extra:
        stress = snapshot.rows("stress", sel)
        for name, fn in extra.items():
            values[name] = fn(stress)
    # nodes at half-spacings (g/2, 3g/2, ...): none lies exactly on the undisturbed surface
    # z_s = Lz (a multiple of dp), where fill = 1/2 would make the inside test a coin toss
    if x_range is None:
        x_range = (0.5 * spacing, scene.bed_size_m[0] - 0.5 * spacing)
    if z_range is None:
        top = float(pos_all[soil, 2].max()) if soil.any() else scene.bed_surface_z_m
        z_range = (0.5 * spacing, top + 2.0 * dp)
    return interpolate_plane(pos, volumes, values, y_plane, x_range, z_range, spacing, h)
