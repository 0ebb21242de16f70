"""The case table and the provenance of one finished run.

From summary.json (tracked every step by the run, so more precise than the time-series rows):
peak axial force and its time, maximum penetration depth H = z_surface - z_lowest (SPEC
section 3) and its time, the paper's Z0 - Z (Eq. 32, includes the air gap), final depth and
velocity, energy-balance error. From the time series: the end time, the depth and velocity
histories (by the caller). Provenance from summary.json: commit, engine, precision, device,
dp, h/dp (scene.resolved.yaml), particles, steps, wall time, particle-steps per second.
"""

import json
import os

from . import scenes


def read_summary(run_dir):
    with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
        return json.load(f)


def scene_file(summary, run_dir):
    """The scene file the run was made from: summary.json scene.file, relative to the run
    directory (an absolute one, as older runs wrote, is taken as it is); None if absent."""
    f = (summary.get("scene") or {}).get("file")
    if not isinstance(f, str) or not f:
        return None
    return os.path.normpath(os.path.join(run_dir, f))


def _body_summary(summary, name=None):
    bodies = summary.get("bodies") or []
    if not bodies:
        return None
    if name is None:
        return bodies[0]
    for b in bodies:
        if b.get("name") == name:
            return b
    return None


def case_row(summary, body_name=None):
    """The case-table numbers (SI units) of one run."""
    b = _body_summary(summary, body_name) or {}
    t = summary.get("time") or {}
    return {
        "body": b.get("name"),
        "peak_axial_force_n": b.get("peak_axial_force_n"),
        "peak_axial_force_time_s": b.get("peak_axial_force_time_s"),
        "max_penetration_depth_m": b.get("max_penetration_depth_m"),
        "max_penetration_depth_time_s": b.get("max_penetration_depth_time_s"),
        "max_displacement_from_start_m": b.get("max_displacement_from_start_m"),
        "final_penetration_depth_m": b.get("final_penetration_depth_m"),
        "final_velocity_z_m_s": b.get("final_velocity_z_m_s"),
        "end_time_s": t.get("end_time_s"),
        "energy_balance_error_relative": (summary.get("energy") or {}).get("balance_error_relative"),
    }


def provenance(summary, run_dir):
    """Where and how the run was made."""
    eng = summary.get("engine") or {}
    build = summary.get("build") or {}
    perf = summary.get("performance") or {}
    parts = summary.get("particles") or {}
    steps = summary.get("steps") or {}
    derived = summary.get("derived") or {}
    dp = h_ratio = None
    resolved = os.path.join(run_dir, "scene.resolved.yaml")
    if os.path.isfile(resolved):
        try:
            sc = scenes.load_scene(resolved)
            dp, h_ratio = sc.dp_m, sc.h_ratio
        except scenes.SceneError:
            pass
    h = derived.get("smoothing_length_m")
    if h_ratio is None and h is not None and dp:
        h_ratio = h / dp
    return {
        "commit": build.get("git_commit"), "version": build.get("version"),
        "build_type": build.get("build_type"), "compiler": build.get("compiler"),
        "hostname": build.get("hostname"),
        "engine": eng.get("name"), "precision": eng.get("precision"),
        "device": eng.get("device"), "engine_selection": eng.get("selection"),
        "dp_m": dp, "h_over_dp": h_ratio, "smoothing_length_m": h,
        "particles_total": parts.get("total"), "particles_soil": parts.get("soil"),
        "particles_wall": parts.get("wall"), "particles_body": parts.get("body"),
        "steps": steps.get("total"), "min_dt_s": steps.get("min_dt_s"),
        "max_dt_s": steps.get("max_dt_s"),
        "wall_seconds": perf.get("wall_seconds"),
        "particle_steps_per_second": perf.get("particle_steps_per_second"),
        "scene_file": scene_file(summary, run_dir),
        "scene_name": (summary.get("scene") or {}).get("name"),
        "energy_balance_error_relative": (summary.get("energy") or {}).get("balance_error_relative"),
        "energy_balance_definition": (summary.get("energy") or {}).get("balance_error_definition"),
    }
