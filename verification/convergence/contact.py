"""When a body starts to feel the soil, and where its energy has gone at its deepest point:
what a run's raw outputs (summary.json, timeseries.csv) say about why a penetration depth
converges slowly in the smoothing length h.

- Contact onset: the penetration depth H = z_surface - z_lowest (SPEC.md §3; negative above the
  undisturbed surface) at the first time-series row whose axial force reaches a fraction of the
  run's peak axial force. A negative H is a force felt before the body's lowest point reaches
  the surface; with SPH coupling it is expected to be a fraction of the kernel support 2h.
- Energy at the maximum depth: the energy-budget columns (docs/OUTPUTS.md) at the last row not
  after max_penetration_depth_time_s, so one can see whether plastic work, artificial viscosity
  or the artificial stress took the body's kinetic energy.
"""
import math
import os

from verification.common import sph_runs, yaml_io

from . import plan as planmod
from . import results

ONSET_FRACTIONS = (0.01, 0.1, 0.5)
ENERGY_COLUMNS = ("kinetic_bodies_j", "kinetic_soil_j", "elastic_j", "plastic_dissipated_j",
                  "viscous_dissipated_j", "artificial_stress_work_j", "gravitational_j")


def _first_at_or_above(forces, depths, threshold):
    for f, d in zip(forces, depths):
        if f >= threshold:
            return d
    return None


def analyse_run(run_dir, body=None, fractions=ONSET_FRACTIONS):
    """A dict of one complete run: label, h_m, dp_m (from summary.json's derived values and
    the resolved scene), the onset depth per fraction (m; None if never reached), the maximum
    depth and its time, and the energy terms (J) at that time. Raises ValueError naming the
    file when summary.json or the time-series columns are missing."""
    summary = sph_runs.read_summary(run_dir)
    if summary is None:
        raise ValueError(f"{os.path.join(run_dir, 'summary.json')}: missing (not a complete run)")
    bodies = summary.get("bodies") or []
    b = next((x for x in bodies if body is None or x.get("name") == body), None)
    if b is None:
        raise ValueError(f"{os.path.join(run_dir, 'summary.json')}: no body {body or ''}".strip())
    name = b["name"]
    force_col, depth_col = f"{name}_axial_force_n", f"{name}_penetration_depth_m"
    series = results.read_timeseries(run_dir, ("time_s", force_col, depth_col) + ENERGY_COLUMNS)
    for col in ("time_s", force_col, depth_col):
        if col not in series:
            raise ValueError(f"{os.path.join(run_dir, 'timeseries.csv')}: no column {col}")
    peak = b["peak_axial_force_n"]
    t_max = b["max_penetration_depth_time_s"]
    onset = {frac: _first_at_or_above(series[force_col], series[depth_col], frac * peak)
             for frac in fractions}
    at = None
    for i, t in enumerate(series["time_s"]):
        if t <= t_max * (1 + 1e-12):
            at = i
    energy = {c: (series[c][at] if c in series and at is not None else math.nan)
              for c in ENERGY_COLUMNS}
    derived = summary.get("derived") or {}
    dp = None
    resolved = os.path.join(run_dir, "scene.resolved.yaml")
    if os.path.isfile(resolved):
        dp = planmod.get_path(yaml_io.load_file(resolved), "numerics.particle_spacing_m")
    return {"label": os.path.basename(os.path.normpath(run_dir)), "body": name,
            "h_m": derived.get("smoothing_length_m"),
            "dp_m": dp,
            "peak_axial_force_n": peak, "max_penetration_depth_m": b["max_penetration_depth_m"],
            "max_penetration_depth_time_s": t_max, "initial_depth_m": series[depth_col][0],
            "onset_depth_m": onset, "energy_j": energy}


def markdown(rows, fractions=ONSET_FRACTIONS):
    """A table sorted by h: the depth at t = 0 (minus the air gap: an onset there is bounded by
    it), onset depths in mm and in units of h, maximum depth, energies."""
    def mm(v):
        return "-" if v is None else f"{1e3 * v:.2f}"

    def in_h(v, h):
        return "-" if v is None or not h else f"{v / h:.2f}"

    head = (["run", "h (mm)", "H at t = 0 (mm)"] + [f"H at {100 * f:g} % of peak F (mm; in h)" for f in fractions]
            + ["max depth (mm)"] + [c.replace("_j", " (J)") for c in ENERGY_COLUMNS])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in sorted(rows, key=lambda r: (r["h_m"] or 0, r["label"])):
        cells = [f"`{r['label']}`", mm(r["h_m"]), mm(r["initial_depth_m"])]
        cells += [f"{mm(r['onset_depth_m'][f])}; {in_h(r['onset_depth_m'][f], r['h_m'])}"
                  for f in fractions]
        cells.append(mm(r["max_penetration_depth_m"]))
        cells += [f"{r['energy_j'][c]:.3g}" for c in ENERGY_COLUMNS]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
