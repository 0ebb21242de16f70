"""Stress in the vertical mid-plane (paper Fig. 7: stress distribution at different times).

The snapshot's `stress` dataset is the Cauchy stress, N x 9 row-major (xx xy xz yx yy yz zx zy
zz), in Pa, tension positive (docs/OUTPUTS.md). Measures computed per particle, then
interpolated onto the mid-plane grid y = y_axis with midplane.py (Shepard SPH interpolation,
cubic spline h = dp, grid dp/2, soil particles only):

  sigma_zz     the vertical normal stress (negative in compression; geostatic -rho0 g depth)
  mean_stress  sigma_m = tr(sigma)/3 (tension positive); the pressure is p = -sigma_m
  von_mises    q = sqrt(3 J2), J2 = s:s/2, s = sigma - sigma_m I (the deviator): the
               equivalent shear stress, >= 0

The paper does not say which component its Fig. 7 shows; sigma_zz, sigma_m and q are the
three that describe "the stress concentrates primarily at the bottom of the footpad".
"""

import numpy as np

from . import midplane

MEASURES = ("sigma_zz", "mean_stress", "von_mises")
LABELS = {
    "sigma_zz": r"$\sigma_{zz}$ (Pa, tension +)",
    "mean_stress": r"mean stress $\sigma_m = \mathrm{tr}\,\sigma/3$ (Pa, tension +)",
    "von_mises": r"von Mises $q = \sqrt{3 J_2}$ (Pa)",
}


def _tensor(stress9):
    s = np.asarray(stress9, dtype=float)
    if s.ndim != 2 or s.shape[1] != 9:
        raise ValueError(f"stress must be N x 9, got {s.shape}")
    return s.reshape(-1, 3, 3)


def sigma_zz(stress9):
    """sigma_zz per particle (Pa)."""
    return _tensor(stress9)[:, 2, 2]


def mean_stress(stress9):
    """sigma_m = tr(sigma)/3 per particle (Pa, tension positive)."""
    return np.trace(_tensor(stress9), axis1=1, axis2=2) / 3.0


def von_mises(stress9):
    """q = sqrt(3 J2) per particle (Pa); the tensor is symmetrised first."""
    t = _tensor(stress9)
    t = 0.5 * (t + np.transpose(t, (0, 2, 1)))
    sm = np.trace(t, axis1=1, axis2=2) / 3.0
    dev = t - sm[:, None, None] * np.eye(3)
    j2 = 0.5 * np.einsum("nij,nij->n", dev, dev)
    return np.sqrt(3.0 * j2)


FUNCTIONS = {"sigma_zz": sigma_zz, "mean_stress": mean_stress, "von_mises": von_mises}


def stress_plane(snapshot, scene, y_plane, measures=MEASURES, spacing=None, h=None,
                 x_range=None, z_range=None):
    """A midplane.PlaneField holding the chosen stress measures (and plastic_strain)."""
    return midplane.soil_plane(snapshot, scene, y_plane, fields=["plastic_strain"],
                               spacing=spacing, h=h, x_range=x_range, z_range=z_range,
                               extra={m: FUNCTIONS[m] for m in measures})


def summarize(plane, measures=MEASURES):
    """Per measure: min and max over the soil nodes of the plane and where they are."""
    out = {}
    for m in measures:
        f = plane.fields.get(m)
        if f is None or not np.isfinite(f).any():
            continue
        kmin = np.nanargmin(f)
        kmax = np.nanargmax(f)
        zi, xi = np.unravel_index(kmin, f.shape)
        za, xa = np.unravel_index(kmax, f.shape)
        out[m] = {"min_pa": float(f.flat[kmin]), "min_at_xz_m": [float(plane.x[xi]),
                                                                 float(plane.z[zi])],
                  "max_pa": float(f.flat[kmax]), "max_at_xz_m": [float(plane.x[xa]),
                                                                 float(plane.z[za])]}
    return out
