"""The study's use of the `sph-theory` CLI (validation/theory/README.md): the plate-sinkage fit,
the fitted Bekker set as a YAML file, the two-stage model for every case and continuous curves.

The fitted set: one plate size gives k_eq = k_c/b + k_phi at that plate's b only, not k_c and
k_phi apart (that needs two plate sizes). The fitted file therefore holds k_c = 0 and
k_phi = k_eq, which reproduces k_eq exactly for the plate's own radius (the footpad's: every
footpad case uses it). For another radius (the hemisphere, b = 20 mm) it assumes no
size effect: an extrapolation, flagged as such in the results.
"""

import json
import math
import os
import subprocess


class TheoryRunError(RuntimeError):
    """sph-theory failed; the message holds its command line and error output."""


def run_cli(exe, args, timeout=120):
    """Runs `exe args...` and parses its JSON output."""
    cmd = [exe] + [str(a) for a in args]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except (OSError, subprocess.TimeoutExpired) as err:
        raise TheoryRunError(f"{' '.join(cmd)}: {err}") from err
    if p.returncode != 0:
        raise TheoryRunError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
    try:
        return json.loads(p.stdout)
    except json.JSONDecodeError as err:
        raise TheoryRunError(f"{' '.join(cmd)}: output is not JSON ({err})") from err


def fit(exe, csv_path):
    """`sph-theory fit CSV` -> its 'fit' object."""
    return run_cli(exe, ["fit", csv_path])["fit"]


def write_fitted_bekker(path, fit_result, radius_m, run_dir, scene_ref, window_m):
    """Writes the fitted set in the format of data/theory/bekker-lunar-apollo.yaml (keys name,
    source, notes, exponent_n, k_c_n_per_m_pow_n_plus_1, k_phi_n_per_m_pow_n_plus_2)."""
    n = float(fit_result["exponent_n"])
    k_eq = float(fit_result["k_eq_n_per_m_pow_n_plus_2"])
    if not (0 < n <= 2):
        raise TheoryRunError(f"fitted exponent n = {n:g} is outside the Bekker loader's range "
                             "0 < n <= 2: no fitted set written")
    source = (f"Fit of p = k_eq z^n (sph-theory fit) to the SPH plate-sinkage run {run_dir} "
              f"(scene {scene_ref}; footpad radius b = {radius_m:g} m; sinkage window "
              f"{window_m[0] * 1e3:.3f}-{window_m[1] * 1e3:.3f} mm; "
              f"{fit_result['points']} samples): k_eq = {k_eq:.6g} "
              f"+- {fit_result['k_eq_standard_error']:.3g} N/m^(n+2), n = {n:.6g} "
              f"+- {fit_result['exponent_n_standard_error']:.3g}, R^2 = "
              f"{fit_result['r_squared']:.6f}.")
    notes = ("One plate size gives only k_eq = k_c/b + k_phi at its b; written as k_c = 0, "
             "k_phi = k_eq (exact for b = the footpad radius; for other radii it assumes no "
             "size effect). Not measured data: the SPH model's own pressure-sinkage law.")

    def q(s):
        return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'

    text = ("# Bekker set fitted to an SPH plate-sinkage run by validation/study (run_study.py).\n"
            "# Law: p = (k_c/b + k_phi) z^n; SI units, k_c in N/m^(n+1), k_phi in N/m^(n+2).\n"
            "name: tj1-sph-plate-sinkage-fit\n"
            f"source: {q(source)}\n"
            f"notes: {q(notes)}\n"
            f"exponent_n: {n:.12g}\n"
            "k_c_n_per_m_pow_n_plus_1: 0.0\n"
            f"k_phi_n_per_m_pow_n_plus_2: {k_eq:.12g}\n")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return {"name": "tj1-sph-plate-sinkage-fit", "exponent_n": n, "k_c_n_per_m_pow_n_plus_1": 0.0,
            "k_phi_n_per_m_pow_n_plus_2": k_eq, "file": path}


def impact_args(case, bekker_path, use_scene_gap=False, histories=None):
    """sph-theory impact arguments for a study case (studyfile.Case)."""
    scene = case.scene
    body = scene.body
    if case.role == "hemisphere" or body.shape != "cylinder":
        # the CLI models a flat circular face; the hemisphere gets it with b = its radius
        m = scene.material
        args = ["impact", "--radius-m", repr(body.radius_m), "--mass-kg", repr(body.mass_kg),
                "--velocity-m-s", repr(body.speed_down_m_s),
                "--gravity-m-s2", repr(scene.gravity_m_s2),
                "--density-kg-m3", repr(m["density_kg_m3"]),
                "--youngs-modulus-pa", repr(m["youngs_modulus_pa"]),
                "--poisson-ratio", repr(m["poisson_ratio"]),
                "--friction-angle-deg", repr(m["friction_angle_deg"]),
                "--cohesion-pa", repr(m["cohesion_pa"])]
        if use_scene_gap:
            args += ["--air-gap-m", repr(body.initial_gap_m)]
    else:
        args = ["impact", "--scene", case.scene_path]
        if use_scene_gap:
            args.append("--use-scene-gap")
    args += ["--bekker", bekker_path]
    if histories:
        args += ["--histories", histories]
    return args


def impact(exe, case, bekker_path, use_scene_gap=False, histories=None):
    return run_cli(exe, impact_args(case, bekker_path, use_scene_gap, histories))


def curve(exe, ref_case, bekker_path, vary, values, fixed_value, use_scene_gap=False):
    """Theory over a range of one input: vary = 'velocity' (the mass held at fixed_value) or
    'mass' (the velocity held at fixed_value); the radius, material and gravity from ref_case's
    scene. Returns a list of {x, max_force_n, max_depth_m, time_of_max_depth_s}."""
    opt, fixed_opt = {"velocity": ("--velocity-m-s", "--mass-kg"),
                      "mass": ("--mass-kg", "--velocity-m-s")}[vary]
    base = impact_args(ref_case, bekker_path, use_scene_gap) + [fixed_opt, repr(float(fixed_value))]
    rows = []
    for x in values:
        r = run_cli(exe, base + [opt, repr(float(x))])
        s1 = r["stage1_loading"]
        rows.append({"x": float(x), "max_force_n": s1["max_force_n"],
                     "max_depth_m": s1["max_depth_m"],
                     "time_of_max_depth_s": s1["time_of_max_depth_s"]})
    return rows


def relative_difference(sph, theory):
    """(SPH - theory) / theory, None when either is missing or theory is 0."""
    if sph is None or theory is None:
        return None
    try:
        s, t = float(sph), float(theory)
    except (TypeError, ValueError):
        return None
    if not (math.isfinite(s) and math.isfinite(t)) or t == 0:
        return None
    return (s - t) / t


def read_histories(path):
    """The --histories CSV: dict of arrays stage, time_s, stage_time_s, depth_m, velocity_m_s,
    force_n (None when the file is missing)."""
    if not path or not os.path.isfile(path):
        return None
    import numpy as np
    rows, header = [], None
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            fields = line.strip().split(",")
            if header is None:
                header = fields
                continue
            rows.append([float(x) for x in fields])
    a = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return {h: a[:, i] for i, h in enumerate(header)}
