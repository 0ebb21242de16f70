"""Pressure-sinkage samples of a plate-sinkage run (a footpad with motion: prescribed, pushed
down at constant speed) for the fit of Bekker's law p = k_eq z^n (validation/theory).

- sinkage z: the penetration depth z_surface - z_lowest (SPEC section 3) from the time series;
- pressure p = F_axial / (pi b^2), b = the footpad radius (the theory's convention: A = pi b^2
  is the whole flat face; the force also holds the shear on the pad's side once it is below
  the surface, as in the impact cases);
- fit window: z_lo <= z <= z_hi with
    z_lo = max(min_depth_m, min_depth_dp x dp, z_transient),
    z_transient = v x transient_wave_transits x L_z / c_s: the depth the plate reaches while
      the P wave launched at contact (pressure rho c_s v) crosses the bed depth L_z that many
      times (one-way), c_s = sqrt((K + 4G/3)/rho);
    min_depth_dp x dp (default 2 dp): the pad's face is smeared over the kernel support, a
      depth below about h is not resolved;
    z_hi = max_depth_m when given, else the deepest sinkage reached.
  Only rows after contact with z > 0 are used. At most max_samples rows go to the fit, taken
  evenly by index over the window (the rows are evenly spaced in time, so in depth too).
"""

import math

import numpy as np

from . import timeseries as tsmod


class SinkageError(ValueError):
    """A plate-sinkage run that cannot give fit samples."""


def quasi_static_numbers(velocity_m_s, density_kg_m3, sound_speed_m_s):
    """The two rate terms the plate speed v brings (Pa): the steady inertial pressure rho v^2
    and the contact transient rho c_s v."""
    return {"inertial_pressure_pa": density_kg_m3 * velocity_m_s ** 2,
            "impedance_pressure_pa": density_kg_m3 * sound_speed_m_s * velocity_m_s}


def extract(ts, body_name, radius_m, dp_m, bed_depth_m, velocity_m_s, sound_speed_m_s,
            min_depth_m=0.010, max_depth_m=None, transient_wave_transits=4.0, max_samples=400,
            min_depth_dp=2.0):
    """Samples and window; returns a dict with all rows (z_m, p_pa), the window and the fit
    samples (fit_z_m, fit_p_pa)."""
    b = ts.body(body_name)
    depth, force = b["depth"], b["axial_force"]
    area = math.pi * radius_m ** 2
    p = force / area
    keep = depth > 0.0
    if not np.any(keep):
        raise SinkageError(f"{ts.path}: body '{body_name}' never goes below the bed surface")
    z_all, p_all = depth[keep], p[keep]
    z_transient = abs(velocity_m_s) * transient_wave_transits * bed_depth_m / sound_speed_m_s
    z_lo = max(min_depth_m, min_depth_dp * dp_m, z_transient)
    z_hi = float(z_all.max()) if max_depth_m is None else min(max_depth_m, float(z_all.max()))
    sel = np.flatnonzero((z_all >= z_lo) & (z_all <= z_hi))
    if len(sel) < 3:
        raise SinkageError(f"{ts.path}: only {len(sel)} samples in the fit window "
                           f"{z_lo * 1e3:.2f}-{z_hi * 1e3:.2f} mm (deepest sinkage "
                           f"{z_all.max() * 1e3:.2f} mm); push deeper or widen the window")
    if len(sel) > max_samples:
        sel = sel[np.unique(np.round(np.linspace(0, len(sel) - 1, max_samples)).astype(int))]
    lo_reason = max((min_depth_m, "min_depth_m"), (min_depth_dp * dp_m, f"{min_depth_dp:g} dp"),
                    (z_transient, "transient"))[1]
    return {
        "z_m": z_all, "p_pa": p_all, "fit_z_m": z_all[sel], "fit_p_pa": p_all[sel],
        "window_m": [z_lo, z_hi], "window_low_set_by": lo_reason,
        "transient_depth_m": z_transient, "area_m2": area, "radius_m": radius_m,
        "samples_in_fit": int(len(sel)), "rows_below_surface": int(len(z_all)),
    }


def write_csv(path, z, p, comment_lines=()):
    """The CSV that `sph-theory fit` reads: header z_m,p_pa; `#` comment lines first."""
    with open(path, "w", encoding="utf-8") as f:
        for line in comment_lines:
            f.write(f"# {line}\n")
        f.write("z_m,p_pa\n")
        for zi, pi in zip(z, p):
            f.write(f"{float(zi):.12g},{float(pi):.12g}\n")


def read_csv(path):
    """(z, p) arrays from a CSV written by write_csv (or any CSV naming z_m and p_pa)."""
    header, rows = None, []
    with open(path, encoding="utf-8") as f:
        for line in f:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            fields = [x.strip() for x in s.split(",")]
            if header is None:
                header = fields
                continue
            rows.append([float(x) for x in fields])
    if header is None or "z_m" not in header or "p_pa" not in header:
        raise SinkageError(f"{path}: no header naming z_m and p_pa")
    a = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return a[:, header.index("z_m")], a[:, header.index("p_pa")]
