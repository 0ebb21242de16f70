"""What one finished run says about stability: its outcome, energy balance, particle
disorder away from the bodies, clumping, the time step against the CFL limit, the bodies'
peak force and depth. Everything is read from the run's own files."""

import math

import numpy as np

from verification.common import sph_runs

from . import bounds, metrics, runner, snapshots


def _finite_or_none(x):
    return float(x) if x is not None and math.isfinite(x) else None


def far_from_bodies(snap, scene_doc, h):
    """Soil indices whose horizontal distance (in `snap`, normally the initial snapshot) from
    every body's axis is more than the body's radius + 2h; the axis is the mean x, y of the
    body's particles in that snapshot. All soil when there is no body."""
    soil = snap.soil
    keep = np.ones(len(soil), dtype=bool)
    bodies = (scene_doc or {}).get("bodies") or []
    for b, body in enumerate(bodies):
        sel = (snap.kind == snapshots.BODY) & (snap.body_id == b)
        if not sel.any():
            continue
        cx, cy = snap.position[sel, 0].mean(), snap.position[sel, 1].mean()
        radius = 0.5 * float(body.get("diameter_m", 0.083))
        r = np.hypot(snap.position[soil, 0] - cx, snap.position[soil, 1] - cy)
        keep &= r > radius + 2.0 * h
    return soil[keep]


def tension_stats(snap):
    """Fraction of soil particles with a tensile largest principal stress, with a tensile
    mean stress, and the largest mean stress (Pa, tension positive)."""
    soil = snap.soil
    if snap.stress is None or len(soil) == 0:
        return {"tensile_principal_fraction": None, "tensile_mean_fraction": None,
                "max_mean_stress_pa": None}
    s = snap.stress[soil]
    s = 0.5 * (s + np.transpose(s, (0, 2, 1)))
    ev = np.linalg.eigvalsh(s)
    p = np.trace(s, axis1=1, axis2=2) / 3.0
    return {"tensile_principal_fraction": float(np.mean(ev[:, 2] > 0)),
            "tensile_mean_fraction": float(np.mean(p > 0)),
            "max_mean_stress_pa": float(p.max())}


def run_record(run, scene_doc, state, reason, wall):
    """The record of one run: outcome and, where the files are there, every measure."""
    rec = {"label": run.label, "run_dir": run.run_dir, "scene": run.scene_path,
           "outcome": state, "reason": reason, "wall_seconds_this_call": wall}
    summary = sph_runs.read_summary(run.run_dir) if state == runner.COMPLETE else None
    dp = float(scene_doc["numerics"]["particle_spacing_m"])
    hdp = float(scene_doc["numerics"].get("smoothing_length_ratio", 1.7))
    h = hdp * dp
    rec["dp_m"] = dp
    rec["h_m"] = h
    rec["cfl_number"] = float(scene_doc["numerics"].get("cfl_number", 0.2))
    rec["integrator"] = scene_doc["numerics"].get("integrator", "kick_drift_kick")
    if summary:
        rec["energy_balance_error"] = summary["energy"]["balance_error_relative"]
        rec["steps"] = summary["steps"]["total"]
        rec["min_dt_s"] = summary["steps"]["min_dt_s"]
        rec["max_dt_s"] = summary["steps"]["max_dt_s"]
        rec["wall_seconds"] = summary["performance"]["wall_seconds"]
        rec["particles"] = summary["particles"]["total"]
        rec["particles_soil"] = summary["particles"]["soil"]
        rec["particle_steps_per_second"] = summary["performance"]["particle_steps_per_second"]
        rec["engine"] = summary["engine"]["name"]
        rec["precision"] = summary["engine"]["precision"]
        rec["device"] = summary["engine"]["device"]
        rec["commit"] = summary["build"].get("git_commit")
        rec["host"] = summary["build"].get("hostname")
        rec["sound_speed_m_s"] = summary["derived"]["sound_speed_m_s"]
        rec["end_time_s"] = summary["time"]["end_time_s"]
        rec["bodies"] = [{"name": b["name"], "peak_axial_force_n": b["peak_axial_force_n"],
                          "peak_axial_force_time_s": b["peak_axial_force_time_s"],
                          "max_penetration_depth_m": b["max_penetration_depth_m"],
                          "max_penetration_depth_time_s": b["max_penetration_depth_time_s"],
                          "final_penetration_depth_m": b["final_penetration_depth_m"]}
                         for b in summary["bodies"]]
    else:
        rec["energy_balance_error"] = None
    ts = snapshots.read_timeseries(run.run_dir)
    if ts and "max_speed_m_s" in ts and len(ts["max_speed_m_s"]):
        v = ts["max_speed_m_s"]
        rec["max_speed_m_s"] = _finite_or_none(np.max(v)) if np.all(np.isfinite(v)) else None
        if "dt_s" in ts and summary:
            cs = summary["derived"]["sound_speed_m_s"]
            dt = ts["dt_s"][1:]
            lim = rec["cfl_number"] * h / (cs + v[:-1])  # dt of a row: from the previous state
            ratio = dt / lim
            if len(ratio):
                rec["dt_over_cfl_limit_min"] = float(np.min(ratio))
                rec["dt_over_cfl_limit_median"] = float(np.median(ratio))
    files = snapshots.snapshot_files(run.run_dir)
    if state == runner.COMPLETE and len(files) >= 2:
        first = snapshots.Snapshot(files[0])
        last = snapshots.Snapshot(files[-1])
        far = far_from_bodies(first, scene_doc, h)
        dis = metrics.disorder(first.position, last.position, dp, far)
        rec["disorder_far_rms"] = _finite_or_none(dis["rms"])
        rec["disorder_far_p99"] = _finite_or_none(dis["p99"])
        rec["disorder_far_count"] = dis["count"]
        rec["disorder_all_rms"] = _finite_or_none(
            metrics.disorder(first.position, last.position, dp, first.soil)["rms"])
        rec["nn_deviation_far"] = metrics.nearest_neighbour_deviation(last.position, dp, far)
        cl = metrics.clumping(last.position, dp, last.soil)
        rec["clumped_fraction"] = cl["clumped_fraction"]
        rec["clumped_count"] = cl["clumped_count"]
        rec["min_pair_distance_dp"] = _finite_or_none(cl["min_distance_dp"])
        rec["final_snapshot_time_s"] = last.time_s
        if last.plastic_strain is not None and len(far):
            ep = last.plastic_strain[far]
            rec["plastic_strain_far_mean"] = float(ep.mean())
            rec["plastic_strain_far_p10"] = float(np.percentile(ep, 10))
            rec["yielded_fraction_far"] = float(np.mean(ep > 1e-3))
    return rec


def stability_verdict(rec, disorder_key=None):
    """(stable, reasons): complete (no watchdog stop), energy balance below
    bounds.ENERGY_BALANCE and, when disorder_key names one of rec's measures, that below
    bounds.DISORDER."""
    reasons = []
    if rec["outcome"] != runner.COMPLETE:
        reasons.append(f"{rec['outcome']}: {rec['reason']}")
        return False, reasons
    e = rec.get("energy_balance_error")
    if e is None or not e < bounds.ENERGY_BALANCE:
        reasons.append(f"energy-balance error {e} >= {bounds.ENERGY_BALANCE}")
    if disorder_key:
        d = rec.get(disorder_key)
        if d is None or not d < bounds.DISORDER:
            reasons.append(f"{disorder_key} {d} >= {bounds.DISORDER}")
    return not reasons, reasons
