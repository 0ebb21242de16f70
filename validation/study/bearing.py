"""The quasi-static bearing test (issue 17 item 3; validation/MODEL-FORM.md section 1): the
pressure-settlement curve of a rigid plate pushed slowly at a prescribed speed
(data/scenes/validation/bearing-quasistatic-*.yaml) against the Terzaghi and Vesic bearing
capacity of a circular footing (bearing_capacity.py).

    python3 -m validation.study.bearing RUN_DIR [RUN_DIR ...] [--settlement-ratio 0.1]
        [--window-m 0.001] [--json OUT.json] [--csv-dir DIR] [--plot OUT.png]

From each run directory (summary.json, scene.resolved.yaml, timeseries.csv):
- settlement s = the plate's penetration depth z_surface - z_lowest (SPEC section 3; the plate
  starts on the surface, gap 0) and pressure p = F_z / (pi b^2), b = the plate radius (the
  whole flat face; F_z also holds the shear on the plate's side once it is below the surface);
- p_s: p averaged over the rows with |s - s_ref| <= window/2 at the reference settlement
  s_ref = settlement_ratio x B (default 0.1 B: the usual "ultimate load at a settlement of
  10 % of the width" where a load-settlement curve shows no clear peak);
- the peak: the largest p of the curve smoothed by the same window (a centred moving average
  in s), its settlement, and whether it is a clear peak: the smoothed curve falls by more than
  5 % after it before the run ends; else the curve is still rising (or flat) at the end;
- collapses: each fall of the smoothed curve by 10 % or more below a maximum (a zigzag with
  that hysteresis), with the settlement and p at the maximum and at the minimum after it;
- after the peak: the smallest smoothed p and its settlement; the mean p over s_ref..s_max;
- the end slope dp/ds of a least-squares line over s_ref..s_max, beside the theory's
  d q_ult / dD from the embedment alone (gamma N_q, gamma N_q s_q);
- theory: Terzaghi's and Vesic's q_ult at the surface (D = 0) and embedded at D = s (q = gamma s),
  Vesic also with Hansen's depth factors, from the run's own material (phi, c, gamma = rho g);
  the ratios measured / theory; Davis's non-associated strength (c*, phi*) for psi as context;
- the elastic start: the slope dp/ds of a least-squares line over 0 <= s <= 0.5 mm beside a
  rigid circular punch on an elastic half-space (Boussinesq; e.g. Johnson, Contact Mechanics,
  1985, 3.8): F = 2 E b s / (1 - nu^2), dp/ds = 2 E / (pi b (1 - nu^2));
- quasi-static check: rho v^2 and rho c_p v against the theory's surface q_ult;
- the bed against Prandtl's plane-strain mechanism: its depth and surface reach beside the
  floor and walls (from the plate's axis); where the run kept its last snapshot
  (snapshots/snapshot_*.h5), how far the plastic zone reached in it: the largest distance from
  the plate's axis and the largest depth below the surface of a soil particle with plastic
  strain >= 1 % and >= 10 %, and of one moving faster than 10 % of the plate's speed;
With several runs (speed sensitivity): each run's p at common settlements (1, 2, 3, 4, 5, 8.3,
12, 15 mm, window means) and relative to the slowest run's where both reach it.
Prints a Markdown table; --json writes everything; --csv-dir writes s, p per run; --plot a PNG.
Exit status 0, 2 for a run that cannot be read (the message names the file).
"""
if __name__ == "__main__" and not __package__:
    # Run by its path: run as the module named below, with the repository root (the import
    # root of the tools, pyproject.toml) on PYTHONPATH: same interpreter, options and process.
    import os
    import sys
    _root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    _path = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = _root + (os.pathsep + _path if _path else "")
    _python = sys.orig_argv[:len(sys.orig_argv) - len(sys.argv)]
    os.execvp(_python[0], _python + ["-m", "validation.study.bearing"] + sys.argv[1:])

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import os  # noqa: E402
import sys  # noqa: E402

import numpy as np  # noqa: E402

from verification.common import yaml_io  # noqa: E402
from validation.study import bearing_capacity as bc  # noqa: E402
from validation.study import scenes as scmod  # noqa: E402
from validation.study import timeseries as tsmod  # noqa: E402


class BearingRunError(ValueError):
    """A run directory that cannot give a bearing curve; the message names the file."""


PEAK_DROP = 0.05  # a clear peak: the smoothed curve falls by more than this after it


def smoothed(s, p, window_m):
    """Centred moving average of p over |s' - s| <= window/2 (s non-decreasing)."""
    s, p = np.asarray(s, float), np.asarray(p, float)
    c = np.concatenate([[0.0], np.cumsum(p)])
    lo = np.searchsorted(s, s - 0.5 * window_m, side="left")
    hi = np.searchsorted(s, s + 0.5 * window_m, side="right")
    return (c[hi] - c[lo]) / (hi - lo)


def mean_near(s, p, at, window_m):
    """Mean of p over the rows with |s - at| <= window/2 (NaN when none or beyond the last
    row; one-sided within half a window of the curve's ends)."""
    if not len(s) or at > s[-1] + 1e-12:
        return float("nan"), 0
    sel = np.abs(np.asarray(s) - at) <= 0.5 * window_m + 1e-15
    if not np.any(sel):
        return float("nan"), 0
    return float(np.mean(np.asarray(p)[sel])), int(np.count_nonzero(sel))


COLLAPSE_DROP = 0.10  # a collapse: the smoothed curve falls by at least this below a maximum


def collapses(s, ps, drop=COLLAPSE_DROP):
    """The falls of the smoothed curve ps(s) by at least `drop` below a maximum (a zigzag with
    that hysteresis): [{settlement_m, pressure_pa} at the maximum, and at the minimum that follows
    (the lowest point before the curve rises `drop` above it again, or the end)]."""
    out = []
    i_max, rising, i_min = 0, True, 0
    for i in range(1, len(ps)):
        if rising:
            if ps[i] > ps[i_max]:
                i_max = i
            elif ps[i] < (1.0 - drop) * ps[i_max]:
                rising, i_min = False, i
        else:
            if ps[i] < ps[i_min]:
                i_min = i
            elif ps[i] > (1.0 + drop) * ps[i_min]:
                out.append((i_max, i_min))
                rising, i_max = True, i
    if not rising:
        out.append((i_max, i_min))
    return [{"max_settlement_m": float(s[a]), "max_pressure_pa": float(ps[a]),
             "min_settlement_m": float(s[b]), "min_pressure_pa": float(ps[b])} for a, b in out]


def curve(ts, body, radius_m):
    """(s, p) for the rows at or below the surface, settlement made non-decreasing."""
    b = ts.body(body)
    s, f = b["depth"], b["axial_force"]
    keep = s >= 0.0
    if not np.any(keep):
        raise BearingRunError(f"{ts.path}: body '{body}' never reaches the bed surface")
    s, f = s[keep], f[keep]
    if np.any(np.diff(s) < -1e-12):
        raise BearingRunError(f"{ts.path}: the settlement of '{body}' goes back: not a "
                              f"plate pushed down at a prescribed speed")
    return s, f / (math.pi * radius_m ** 2)


ELASTIC_WINDOW_M = 0.0005  # the elastic start's fit: 0 <= s <= this


def failure_zone(run_dir, axis_xy, surface_z, plate_speed):
    """Extent of the plastic and the moving zone in the run's last snapshot (None without one)."""
    snap_dir = os.path.join(run_dir, "snapshots")
    if not os.path.isdir(snap_dir):
        return None
    files = sorted(f for f in os.listdir(snap_dir) if f.startswith("snapshot_") and f.endswith(".h5"))
    if not files:
        return None
    import h5py
    path = os.path.join(snap_dir, files[-1])
    with h5py.File(path, "r") as f:
        kind = f["kind"][...]
        pos = f["position"][...]
        eps = f["plastic_strain"][...]
        vel = f["velocity"][...]
        t = float(f.attrs.get("time_s", float("nan")))
    soil = kind == 0
    r = np.hypot(pos[:, 0] - axis_xy[0], pos[:, 1] - axis_xy[1])
    depth = surface_z - pos[:, 2]
    out = {"snapshot": os.path.relpath(path, run_dir), "time_s": t}

    def extent(sel):
        sel = sel & soil
        if not np.any(sel):
            return {"count": 0, "max_radius_m": 0.0, "max_depth_m": 0.0}
        return {"count": int(np.count_nonzero(sel)), "max_radius_m": float(r[sel].max()),
                "max_depth_m": float(depth[sel].max())}
    out["plastic_strain_1pct"] = extent(eps >= 0.01)
    out["plastic_strain_10pct"] = extent(eps >= 0.10)
    out["moving_10pct_of_plate"] = extent(np.linalg.norm(vel, axis=1) >= 0.1 * plate_speed)
    return out


def theory(material, gravity, diameter, depth):
    c, phi, rho = material["cohesion_pa"], material["friction_angle_deg"], material["density_kg_m3"]
    gamma = rho * gravity
    return {"terzaghi": bc.terzaghi_circular(c, phi, gamma, diameter, depth)["q_ult_pa"],
            "vesic": bc.vesic_circular(c, phi, gamma, diameter, depth)["q_ult_pa"],
            "vesic_hansen_depth": bc.vesic_circular(c, phi, gamma, diameter, depth,
                                                    depth_factors=depth <= diameter)["q_ult_pa"]}


def analyse_run(run_dir, settlement_ratio=0.1, window_m=0.001):
    scene_path = os.path.join(run_dir, "scene.resolved.yaml")
    try:
        sc = scmod.load_scene(scene_path)
        with open(scene_path, encoding="utf-8") as f:
            doc = yaml_io.loads(f.read(), scene_path)
    except (scmod.SceneError, yaml_io.YamlError, OSError) as err:
        raise BearingRunError(str(err)) from err
    body = sc.body
    if body is None or body.motion != "prescribed" or body.shape != "cylinder":
        raise BearingRunError(f"{scene_path}: bodies[0]: a flat plate (shape cylinder, motion "
                              f"prescribed) is needed")
    try:
        ts = tsmod.read(os.path.join(run_dir, "timeseries.csv"))
        s, p = curve(ts, body.name, body.radius_m)
    except tsmod.TimeSeriesError as err:
        raise BearingRunError(str(err)) from err
    summary_path = os.path.join(run_dir, "summary.json")
    summary = None
    if os.path.isfile(summary_path):
        with open(summary_path, encoding="utf-8") as f:
            summary = json.load(f)
    mat = dict(sc.material)
    mat["dilatancy_angle_deg"] = float((doc.get("material") or {}).get("dilatancy_angle_deg", 0.0))
    mat["dp_matching"] = str((doc.get("material") or {}).get("dp_matching", "triaxial_compression"))
    B, v = body.diameter_m, abs(body.speed_down_m_s)
    g, rho = sc.gravity_m_s2, mat["density_kg_m3"]
    s_ref = settlement_ratio * B
    p_ref, n_ref = mean_near(s, p, s_ref, window_m)
    ps = smoothed(s, p, window_m)
    k = int(np.argmax(ps))
    after = ps[k:]
    clear_peak = bool(after.min() < (1.0 - PEAK_DROP) * ps[k])
    tail = s >= s_ref
    slope = float(np.polyfit(s[tail], p[tail], 1)[0]) if np.count_nonzero(tail) >= 3 else float("nan")
    el = s <= ELASTIC_WINDOW_M
    el_slope = float(np.polyfit(s[el], p[el], 1)[0]) if np.count_nonzero(el) >= 3 else float("nan")
    e_mod, nu = mat["youngs_modulus_pa"], mat["poisson_ratio"]
    punch = 2.0 * e_mod / (math.pi * body.radius_m * (1.0 - nu * nu))
    t_surface = theory(mat, g, B, 0.0)
    t_ref = theory(mat, g, B, s_ref)
    t_peak = theory(mat, g, B, float(s[k]))
    phi = math.radians(mat["friction_angle_deg"])
    gamma = rho * g
    davis = bc.davis_reduced_strength(mat["cohesion_pa"], mat["friction_angle_deg"],
                                      mat["dilatancy_angle_deg"])
    t_davis = theory(dict(mat, cohesion_pa=davis["cohesion_pa"],
                          friction_angle_deg=davis["friction_angle_deg"]), g, B, s_ref)
    mech = bc.prandtl_mechanism_extent(mat["friction_angle_deg"], B)
    bed = sc.bed_size_m
    xy = (doc.get("bodies") or [{}])[0].get("position_xy_m", [0.5 * bed[0], 0.5 * bed[1]])
    wall_from_axis = min(xy[0], bed[0] - xy[0], xy[1], bed[1] - xy[1])
    surface_z = bed[2]
    zone = failure_zone(run_dir, xy, surface_z, v)
    rate = {"inertial_pressure_pa": rho * v * v,
            "impedance_pressure_pa": rho * sc.sound_speed_m_s * v}
    out = {
        "run_dir": run_dir, "scene": sc.name, "speed_m_s": v, "dp_m": sc.dp_m,
        "diameter_m": B, "radius_m": body.radius_m, "bed_size_m": list(bed),
        "symmetry": str((doc.get("domain") or {}).get("symmetry", "none")),
        "settling_s": float(((doc.get("initial_state") or {}).get("settling") or {}).get("duration_s", 0.0)),
        "material": mat, "unit_weight_n_m3": gamma,
        "rows": int(len(s)), "max_settlement_m": float(s[-1]),
        "settlement_ratio": settlement_ratio, "window_m": window_m,
        "reference": {"settlement_m": s_ref, "pressure_pa": p_ref, "rows_averaged": n_ref,
                      "reached": bool(math.isfinite(p_ref))},
        "peak": {"pressure_pa": float(ps[k]), "settlement_m": float(s[k]),
                 "settlement_over_b": float(s[k] / B), "clear_peak": clear_peak,
                 "at_end": bool(k == len(ps) - 1),
                 "unsmoothed_max_pa": float(p.max()),
                 "smoothed_min_after_pa": float(after.min()),
                 "settlement_of_min_after_m": float(s[k + int(np.argmin(after))])},
        "collapses": collapses(s, ps),
        "mean_from_reference_to_end_pa": float(np.mean(p[tail])) if np.any(tail) else float("nan"),
        "end_slope_pa_per_m": slope,
        "elastic_start": {"window_m": ELASTIC_WINDOW_M, "slope_pa_per_m": el_slope,
                          "rigid_punch_slope_pa_per_m": punch, "ratio": el_slope / punch},
        "embedment_slope_pa_per_m": {"terzaghi": gamma * bc.factors(mat["friction_angle_deg"])["n_q"],
                                     "vesic": gamma * bc.factors(mat["friction_angle_deg"])["n_q"] * (1 + math.tan(phi))},
        "theory_pa": {"surface": t_surface, "embedded_at_reference": t_ref,
                      "embedded_at_peak": t_peak},
        "ratio_measured_over_theory": {
            "reference_vs_surface": {k2: p_ref / v2 for k2, v2 in t_surface.items()},
            "reference_vs_embedded": {k2: p_ref / v2 for k2, v2 in t_ref.items()},
            "peak_vs_embedded_at_peak": {k2: float(ps[k]) / v2 for k2, v2 in t_peak.items()}},
        "davis_non_associated": dict(davis, theory_embedded_at_reference_pa=t_davis),
        "quasi_static": dict(rate, **{f"{k2}_over_vesic_surface": v2 / t_surface["vesic"]
                                      for k2, v2 in rate.items()}),
        "mechanism": dict(mech, floor_below_surface_m=bed[2], wall_from_axis_m=wall_from_axis,
                          floor_over_depth=bed[2] / mech["depth_m"],
                          wall_over_reach=wall_from_axis / mech["surface_reach_from_axis_m"],
                          last_snapshot=zone),
        "curve": {"settlement_m": s.tolist(), "pressure_pa": p.tolist()},
    }
    if summary:
        out["summary"] = {k2: summary.get(k2) for k2 in ("stop_reason",)}
        out["summary"]["git_commit"] = (summary.get("build") or {}).get("git_commit")
        out["summary"]["wall_seconds"] = (summary.get("performance") or {}).get("wall_seconds")
        out["summary"]["steps"] = (summary.get("steps") or {}).get("total")
        out["summary"]["particles"] = (summary.get("particles") or {}).get("total")
    return out


COMPARE_SETTLEMENTS_M = (0.001, 0.002, 0.003, 0.004, 0.005, 0.0083, 0.012, 0.015)


def compare_speeds(results, settlements_m=COMPARE_SETTLEMENTS_M):
    """The runs' pressures (window means) at common settlements, and each run's relative to the
    slowest run's where both reach it; the reference pressures and peaks likewise."""
    if len(results) < 2:
        return None
    base = min(results, key=lambda r: r["speed_m_s"])

    def at(r, z):
        return mean_near(np.asarray(r["curve"]["settlement_m"]), np.asarray(r["curve"]["pressure_pa"]),
                         z, r["window_m"])[0]

    def rel(x, y):
        return x / y - 1.0 if math.isfinite(x) and math.isfinite(y) and y != 0 else float("nan")
    base_p = [at(base, z) for z in settlements_m]
    rows = []
    for r in sorted(results, key=lambda r: r["speed_m_s"]):
        pz = [at(r, z) for z in settlements_m]
        rows.append({"scene": r["scene"], "speed_m_s": r["speed_m_s"],
                     "max_settlement_m": r["max_settlement_m"], "pressure_pa": pz,
                     "relative_to_slowest": [rel(x, y) for x, y in zip(pz, base_p)],
                     "reference_relative": rel(r["reference"]["pressure_pa"], base["reference"]["pressure_pa"]),
                     "peak_relative": rel(r["peak"]["pressure_pa"], base["peak"]["pressure_pa"])})
    return {"slowest": base["scene"], "settlements_m": list(settlements_m), "runs": rows}


def markdown(results, speeds):
    k = lambda x: f"{x / 1e3:.1f}"  # noqa: E731
    lines = []
    for r in results:
        ref, pk, th = r["reference"], r["peak"], r["theory_pa"]
        q = r["quasi_static"]
        lines.append(f"### {r['scene']} (v = {r['speed_m_s']:g} m/s, dp = {r['dp_m'] * 1e3:g} mm, "
                     f"to s = {r['max_settlement_m'] * 1e3:.2f} mm = {r['max_settlement_m'] / r['diameter_m']:.3f} B)")
        lines.append("")
        lines.append(f"rho v^2 = {q['inertial_pressure_pa']:.1f} Pa, rho c_p v = {k(q['impedance_pressure_pa'])} kPa "
                     f"({100 * q['impedance_pressure_pa_over_vesic_surface']:.1f} % of Vesic at the surface)")
        lines.append("")
        lines.append("| quantity | kPa | measured / it |")
        lines.append("|---|---|---|")
        sr = r["settlement_ratio"]
        lines.append(f"| measured p at s = {sr:g} B = {ref['settlement_m'] * 1e3:.2f} mm (mean of {ref['rows_averaged']} rows over {r['window_m'] * 1e3:g} mm) | {k(ref['pressure_pa'])} | |")
        lines.append(f"| measured peak (smoothed) at s = {pk['settlement_m'] * 1e3:.2f} mm = {pk['settlement_over_b']:.3f} B, "
                     f"{'a clear peak' if pk['clear_peak'] else ('still rising at the end' if pk['at_end'] else 'no clear drop after it')} | {k(pk['pressure_pa'])} | |")
        lines.append(f"| after the peak: smallest smoothed p, at s = {pk['settlement_of_min_after_m'] * 1e3:.2f} mm | {k(pk['smoothed_min_after_pa'])} | |")
        for c in r["collapses"]:
            lines.append(f"| collapse: from {k(c['max_pressure_pa'])} kPa at s = {c['max_settlement_m'] * 1e3:.2f} mm "
                         f"to {k(c['min_pressure_pa'])} kPa at s = {c['min_settlement_m'] * 1e3:.2f} mm | {k(c['max_pressure_pa'])} | |")
        lines.append(f"| mean p over s = {ref['settlement_m'] * 1e3:.2f} mm..end | {k(r['mean_from_reference_to_end_pa'])} | |")
        lines.append("| (ratios below: the measured p at s_ref; in brackets the peak against the theory embedded at the peak's settlement) | | |")
        for name, key in (("Terzaghi", "terzaghi"), ("Vesic", "vesic"), ("Vesic, Hansen depth factors", "vesic_hansen_depth")):
            if key != "vesic_hansen_depth":
                lines.append(f"| {name}, surface (D = 0) | {k(th['surface'][key])} | {ref['pressure_pa'] / th['surface'][key]:.3f} |")
            lines.append(f"| {name}, embedded D = {ref['settlement_m'] * 1e3:.2f} mm | {k(th['embedded_at_reference'][key])} | "
                         f"{ref['pressure_pa'] / th['embedded_at_reference'][key]:.3f} ({pk['pressure_pa'] / th['embedded_at_peak'][key]:.3f}) |")
        d = r["davis_non_associated"]
        lines.append(f"| context: Davis psi = {r['material']['dilatancy_angle_deg']:g}: c* = {d['cohesion_pa']:.0f} Pa, phi* = {d['friction_angle_deg']:.2f} deg; Terzaghi / Vesic embedded | "
                     f"{k(d['theory_embedded_at_reference_pa']['terzaghi'])} / {k(d['theory_embedded_at_reference_pa']['vesic'])} | "
                     f"{ref['pressure_pa'] / d['theory_embedded_at_reference_pa']['terzaghi']:.3f} / {ref['pressure_pa'] / d['theory_embedded_at_reference_pa']['vesic']:.3f} |")
        lines.append("")
        m = r["mechanism"]
        lines.append(f"end slope dp/ds over {sr:g} B..end: {r['end_slope_pa_per_m'] / 1e6:.2f} kPa/mm (embedment alone: "
                     f"Terzaghi {r['embedment_slope_pa_per_m']['terzaghi'] / 1e6:.2f}, Vesic {r['embedment_slope_pa_per_m']['vesic'] / 1e6:.2f} kPa/mm); "
                     f"Prandtl mechanism {m['depth_m'] * 1e3:.0f} mm deep (floor {m['floor_below_surface_m'] * 1e3:.0f} mm), "
                     f"reaches {m['surface_reach_from_axis_m'] * 1e3:.0f} mm from the axis (wall at {m['wall_from_axis_m'] * 1e3:.0f} mm)")
        lines.append("")
        e = r["elastic_start"]
        lines.append(f"elastic start dp/ds over 0..{e['window_m'] * 1e3:g} mm: {e['slope_pa_per_m'] / 1e6:.1f} kPa/mm, "
                     f"{e['ratio']:.3f} x the rigid punch's {e['rigid_punch_slope_pa_per_m'] / 1e6:.1f} kPa/mm")
        lines.append("")
        z = m.get("last_snapshot")
        if z:
            parts = [f"{label}: r <= {z[key]['max_radius_m'] * 1e3:.0f} mm, depth <= {z[key]['max_depth_m'] * 1e3:.0f} mm ({z[key]['count']} particles)"
                     for label, key in (("plastic strain >= 1 %", "plastic_strain_1pct"),
                                        ("plastic strain >= 10 %", "plastic_strain_10pct"),
                                        ("|v| >= 0.1 v_plate", "moving_10pct_of_plate"))]
            lines.append(f"last snapshot ({z['snapshot']}, t = {z['time_s'] * 1e3:.1f} ms): " + "; ".join(parts))
            lines.append("")
    if speeds:
        zs = speeds["settlements_m"]
        lines.append(f"Speed sensitivity: p (kPa, mean over the window) at each settlement; in brackets relative to {speeds['slowest']}:")
        lines.append("")
        lines.append("| run | v (m/s) | " + " | ".join(f"s = {z * 1e3:g} mm" for z in zs) + " |")
        lines.append("|---|---|" + "---|" * len(zs))
        for row in speeds["runs"]:
            cells = []
            for pz, rz in zip(row["pressure_pa"], row["relative_to_slowest"]):
                if not math.isfinite(pz):
                    cells.append("-")
                elif math.isfinite(rz) and row["scene"] != speeds["slowest"]:
                    cells.append(f"{pz / 1e3:.1f} ({100 * rz:+.0f} %)")
                else:
                    cells.append(f"{pz / 1e3:.1f}")
            lines.append(f"| {row['scene']} | {row['speed_m_s']:g} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for r in results:
        s = np.asarray(r["curve"]["settlement_m"])
        p = np.asarray(r["curve"]["pressure_pa"])
        line, = ax.plot(s * 1e3, smoothed(s, p, r["window_m"]) / 1e3, lw=1.5,
                        label=f"SPH, v = {r['speed_m_s']:g} m/s")
        ax.plot(s * 1e3, p / 1e3, lw=0.6, alpha=0.35, color=line.get_color())
    r = results[0]
    s = np.linspace(0.0, max(x["max_settlement_m"] for x in results), 50)
    for key, name, style in (("terzaghi", "Terzaghi", "--"), ("vesic", "Vesic", ":")):
        q = [theory(r["material"], r["unit_weight_n_m3"] / r["material"]["density_kg_m3"], r["diameter_m"], d)[key] for d in s]
        ax.plot(s * 1e3, np.asarray(q) / 1e3, "k" + style, label=f"{name}, D = s")
    ax.axvline(r["reference"]["settlement_m"] * 1e3, color="grey", lw=0.8)
    ax.set_xlabel("settlement s (mm)")
    ax.set_ylabel("p = F_z / (pi b^2) (kPa)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="bearing", description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    ap.add_argument("--settlement-ratio", type=float, default=0.1,
                    help="reference settlement as a fraction of the plate diameter B (0.1)")
    ap.add_argument("--window-m", type=float, default=0.001,
                    help="settlement window of the averages and the smoothing (m, 0.001)")
    ap.add_argument("--json", help="write all numbers (and the curves) here")
    ap.add_argument("--csv-dir", help="write <scene>.csv (settlement_m, pressure_pa) here")
    ap.add_argument("--plot", help="write a PNG of p(s) with the theory here")
    a = ap.parse_args(argv)
    if not (0.0 < a.settlement_ratio <= 1.0) or not (0.0 < a.window_m <= 0.1):
        print("bearing: --settlement-ratio must be in (0, 1] and --window-m in (0, 0.1]", file=sys.stderr)
        return 2
    try:
        results = [analyse_run(d, a.settlement_ratio, a.window_m) for d in a.run_dirs]
    except (BearingRunError, bc.BearingError, OSError, json.JSONDecodeError) as err:
        print(f"bearing: {err}", file=sys.stderr)
        return 2
    speeds = compare_speeds(results)
    print(markdown(results, speeds))
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump({"runs": results, "speed_sensitivity": speeds}, f, indent=1)
    if a.csv_dir:
        os.makedirs(a.csv_dir, exist_ok=True)
        for r in results:
            with open(os.path.join(a.csv_dir, f"{r['scene']}.csv"), "w", encoding="utf-8") as f:
                f.write("settlement_m,pressure_pa\n")
                for s, p in zip(r["curve"]["settlement_m"], r["curve"]["pressure_pa"]):
                    f.write(f"{s!r},{p!r}\n")
    if a.plot:
        plot(results, a.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
