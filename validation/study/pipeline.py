"""A whole study: run the cases, analyse them, fit the plate sinkage, run the theory, and
collect everything in OUTPUT_ROOT/study/results.json (what the report reads).

Outputs under OUTPUT_ROOT:
  CASE/                         the run directory of each case (sph run -o)
  CASE/analysis/                analyze_run.py's crater.json and PNGs
  logs/CASE.log                 sph run's output for each case run by run_study.py
  study/results.json            the case table, stages, fit, theory, comparisons (this module)
  study/pressure_sinkage_all.csv  every plate-sinkage row (z_m, p_pa) below the surface
  study/pressure_sinkage_fit.csv  the samples given to sph-theory fit (the window)
  study/fit.json                sph-theory fit's output
  study/bekker-fitted.yaml      the fitted Bekker set (theory.write_fitted_bekker)
  study/theory/CASE--SET.json   sph-theory impact for each case and Bekker set
  study/theory/CASE--SET-histories.csv  its stage-1/2 histories

Paths in results.json, the CSV headers and the fitted set's source follow result_paths
(verification/common): relative to the study's root (the repository's, by default) when
inside it, else to OUTPUT_ROOT.
"""

import datetime
import json
import math
import os
import subprocess
import sys

import numpy as np

from verification.common import REPO_ROOT, modules, result_paths

from . import metrics, overrides, rundirs, scenes, sinkage, stages, theory
from . import timeseries as tsmod

ANALYZE_RUN = "validation.analysis.analyze_run"     # run as python3 -m (modules.command)


def _log(msg, stream=None):
    print(msg, file=stream or sys.stdout, flush=True)


def _json_safe(obj):
    if isinstance(obj, dict):
        return {str(k): _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _json_safe(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def write_json(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(_json_safe(obj), f, indent=1, allow_nan=False)
    os.replace(tmp, path)


def selected(study, only):
    if not only:
        return list(study.cases)
    names = [c.name for c in study.cases]
    unknown = [o for o in only if o not in names]
    if unknown:
        raise KeyError(f"--only: no case named {', '.join(unknown)}; the study's cases: "
                       + ", ".join(names))
    return [c for c in study.cases if c.name in only]


def status_of(case):
    return rundirs.run_status(case.run_dir, case.scene.name if case.scene else None, case.scene)


# ----------------------------------------------------------------------------- runs
def sph_command(tools, case, engine, threads=0):
    cmd = [tools.sph or "sph", "run", case.scene_path, "-o", case.run_dir, "--engine", engine,
           "-q"]
    if threads:
        cmd += ["--threads", str(threads)]
    return cmd


def run_cases(study, tools, engine=None, only=None, rerun=False, dry_run=False, threads=None,
              log=_log):
    """Runs every selected case that is not complete. A failed, running/crashed, incomplete or
    stale run is reported and left alone unless rerun (then its directory is removed first).
    Returns a list of (case name, action, detail); action in: complete (skipped), run, ok,
    failed, skipped, would-run."""
    engine = engine or study.engine
    threads = study.threads if threads is None else threads
    report = []
    for case in selected(study, only):
        st = status_of(case)
        cmd = sph_command(tools, case, engine, threads)
        if st.complete:
            log(f"[{case.name}] complete ({case.run_dir}); not re-run")
            report.append((case.name, "complete", st.reason))
            continue
        if not st.needs_run and not rerun:
            log(f"[{case.name}] {st.state}: {st.reason} ({case.run_dir}); not re-run "
                "(pass --rerun to remove it and run again)")
            report.append((case.name, "skipped", f"{st.state}: {st.reason}"))
            continue
        derived = (f"[{case.name}] scene {case.scene_path}: {case.scene_ref} + "
                   f"{overrides.describe(case.override_values())}") if case.overrides else None
        if dry_run:
            pre = "" if st.needs_run else f"(would remove the {st.state} run first) "
            if derived:
                log(derived.replace(" scene ", " would write scene ", 1))
            log(f"[{case.name}] would run: {pre}{' '.join(cmd)}")
            report.append((case.name, "would-run", " ".join(cmd)))
            continue
        tools.require_sph()
        if not st.needs_run:
            log(f"[{case.name}] {st.state}: removing {case.run_dir} for --rerun")
            rundirs.remove_run_directory(case.run_dir)
        os.makedirs(study.output_root, exist_ok=True)
        os.makedirs(os.path.join(study.output_root, "logs"), exist_ok=True)
        if derived:
            overrides.write_scenes([case])
            log(derived)
        log_path = os.path.join(study.output_root, "logs", f"{case.name}.log")
        log(f"[{case.name}] running: {' '.join(cmd)} (log: {log_path})")
        with open(log_path, "w", encoding="utf-8") as lf:
            lf.write("# " + " ".join(cmd) + "\n")
            lf.flush()
            rc = subprocess.call(cmd, stdout=lf, stderr=subprocess.STDOUT, cwd=study.root)
        st = status_of(case)
        if rc == 0 and st.complete:
            log(f"[{case.name}] finished")
            report.append((case.name, "ok", case.run_dir))
        else:
            log(f"[{case.name}] FAILED (exit {rc}; {st.state}: {st.reason}); see {log_path}")
            report.append((case.name, "failed", f"exit {rc}; {st.state}: {st.reason}"))
    return report


# ----------------------------------------------------------------------------- analysis
def analysis_dir(case):
    return os.path.join(case.run_dir, "analysis")


def analyze_cases(study, only=None, reanalyze=False, dry_run=False, log=_log):
    """analyze_run.py on every complete selected case (skipped when RUN/analysis/crater.json
    is newer than summary.json, unless reanalyze)."""
    report = []
    for case in selected(study, only):
        st = status_of(case)
        if not st.complete:
            report.append((case.name, "gap", f"{st.state}: {st.reason}"))
            continue
        crater = os.path.join(analysis_dir(case), "crater.json")
        summary = os.path.join(case.run_dir, "summary.json")
        if (not reanalyze and os.path.isfile(crater) and
                os.path.getmtime(crater) >= os.path.getmtime(summary)):
            report.append((case.name, "up-to-date", crater))
            continue
        cmd = modules.command(ANALYZE_RUN, [case.run_dir], options=["-B"])
        if dry_run:
            log(f"[{case.name}] would analyse: {' '.join(cmd)}")
            report.append((case.name, "would-analyse", " ".join(cmd)))
            continue
        log(f"[{case.name}] analysing: {' '.join(cmd)}")
        p = subprocess.run(cmd, capture_output=True, text=True,
                           env=dict(modules.environ_with_root(), MPLBACKEND="Agg"))
        if p.returncode == 0:
            report.append((case.name, "ok", crater))
        else:
            log(f"[{case.name}] analyze_run.py failed (exit {p.returncode}): "
                f"{p.stderr.strip()[-2000:]}")
            report.append((case.name, "failed", p.stderr.strip()[-500:]))
    return report


def crater_summary(case):
    """The headline numbers of RUN/analysis/crater.json and its figure files (None if absent)."""
    path = os.path.join(analysis_dir(case), "crater.json")
    if not os.path.isfile(path):
        return None
    try:
        with open(path, encoding="utf-8") as f:
            cj = json.load(f)
    except (OSError, json.JSONDecodeError) as err:
        return {"error": f"{path}: {err}"}
    cr, fs, bl = cj.get("crater") or {}, cj.get("failure_surface") or {}, cj.get("blocks") or {}
    prof = cj.get("profile") or {}
    figs = {}
    for name in ("crater_profile.png", "plastic_strain_midplane.png", "stress_midplane.png",
                 "blocks.png"):
        p = os.path.join(analysis_dir(case), name)
        if os.path.isfile(p):
            figs[name[:-4]] = p
    return {
        "file": path,
        "snapshot_time_s": (cj.get("snapshot") or {}).get("time_s"),
        "crater_depth_m": cr.get("depth_m"), "has_crater": cr.get("has_crater"),
        "rim_to_rim_width_m": cr.get("rim_to_rim_width_m"), "rim_height_m": cr.get("rim_height_m"),
        "surface_level_width_m": cr.get("surface_level_width_m"),
        "failure_classification": fs.get("classification"),
        "failure_reason": fs.get("reason"),
        "failure_opening_width_m": fs.get("opening_width_m"),
        "failure_max_width_m": fs.get("max_width_m"),
        "failure_depth_m": fs.get("failure_depth_m"),
        "n_detached": bl.get("n_detached"), "n_blocks": bl.get("n_blocks"),
        "profile_r_m": prof.get("r_m"), "profile_z_m": prof.get("z_m"),
        "bed_surface_z_m": cj.get("bed_surface_z_m"),
        "figures": figs,
    }


# ----------------------------------------------------------------------------- theory
def _theory_subset(res):
    """The parts of an sph-theory impact result the study keeps."""
    return {k: res.get(k) for k in ("inputs", "bekker", "soil", "stage1_loading",
                                    "stage2_unloading", "brackets")}


def _cached_results(study):
    path = os.path.join(study.study_dir, "results.json")
    if not os.path.isfile(path):
        return None
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError):
        return None


def _plate_fit(study, tools, cases_out, log):
    """The plate-sinkage fit: samples, sph-theory fit, fitted set. Returns (fit dict, set)."""
    spec = study.fit
    case = study.case(spec.case)
    out = {"case": case.name, "scene": case.scene_ref, "spec": {
        "min_depth_m": spec.min_depth_m, "min_depth_dp": spec.min_depth_dp,
        "max_depth_m": spec.max_depth_m,
        "transient_wave_transits": spec.transient_wave_transits,
        "max_samples": spec.max_samples}}
    st = status_of(case)
    if not st.complete:
        out.update(status="gap", reason=f"plate-sinkage run {st.state}: {st.reason}")
        return out, None
    ts = tsmod.read_run(case.run_dir)
    run_dir = result_paths.recorded(case.run_dir, study.root, study.output_root)
    if ts is None:
        out.update(status="gap", reason=f"{run_dir}: no timeseries.csv")
        return out, None
    sc = scenes.load_scene(os.path.join(case.run_dir, "scene.resolved.yaml"))
    body = sc.body
    v = abs(body.velocity_m_s[2])
    try:
        sm = sinkage.extract(ts, body.name, body.radius_m, sc.dp_m, sc.bed_size_m[2], v,
                             sc.sound_speed_m_s, spec.min_depth_m, spec.max_depth_m,
                             spec.transient_wave_transits, spec.max_samples, spec.min_depth_dp)
    except (sinkage.SinkageError, tsmod.TimeSeriesError) as err:
        out.update(status="failed", reason=str(err))
        return out, None
    os.makedirs(study.study_dir, exist_ok=True)
    all_csv = os.path.join(study.study_dir, "pressure_sinkage_all.csv")
    fit_csv = os.path.join(study.study_dir, "pressure_sinkage_fit.csv")
    sinkage.write_csv(all_csv, sm["z_m"], sm["p_pa"],
                      [f"plate-sinkage run {run_dir}: every row below the surface",
                       "z_m = z_surface - z_lowest, p_pa = F_axial / (pi b^2)"])
    sinkage.write_csv(fit_csv, sm["fit_z_m"], sm["fit_p_pa"],
                      [f"plate-sinkage run {run_dir}: the fit window "
                       f"{sm['window_m'][0]:.6g}-{sm['window_m'][1]:.6g} m"])
    qs = sinkage.quasi_static_numbers(v, sc.material["density_kg_m3"], sc.sound_speed_m_s)
    out.update({"status": "samples", "velocity_m_s": v, "radius_m": body.radius_m,
                "dp_m": sc.dp_m, "bed_depth_m": sc.bed_size_m[2],
                "sound_speed_m_s": sc.sound_speed_m_s, "quasi_static": qs,
                "window_m": sm["window_m"], "window_low_set_by": sm["window_low_set_by"],
                "transient_depth_m": sm["transient_depth_m"], "samples_in_fit": sm["samples_in_fit"],
                "rows_below_surface": sm["rows_below_surface"], "area_m2": sm["area_m2"],
                "all_csv": all_csv, "fit_csv": fit_csv})
    if not tools.sph_theory:
        out.update(status="no-tool", reason="sph-theory not found: no fit")
        return out, None
    try:
        fr = theory.fit(tools.sph_theory, fit_csv)
        write_json(os.path.join(study.study_dir, "fit.json"), fr)
        out["fit"] = fr
        p_at = [fr["k_eq_n_per_m_pow_n_plus_2"] * z ** fr["exponent_n"] for z in sm["window_m"]]
        out["pressure_at_window_pa"] = p_at
        out["inertial_over_pressure_at_window_low"] = qs["inertial_pressure_pa"] / p_at[0] if p_at[0] else None
        path = os.path.join(study.study_dir, "bekker-fitted.yaml")
        out["bekker_set"] = theory.write_fitted_bekker(path, fr, body.radius_m, run_dir,
                                                       case.scene_ref, sm["window_m"])
        out["status"] = "ok"
        from .studyfile import BekkerSet
        return out, BekkerSet(name="fitted", path=path, fitted=True)
    except theory.TheoryRunError as err:
        out.update(status="failed", reason=str(err))
        log(f"[fit] {err}")
        return out, None


def _case_theory(study, tools, case, sets, log):
    out = {}
    tdir = os.path.join(study.study_dir, "theory")
    os.makedirs(tdir, exist_ok=True)
    for s in sets:
        hist = os.path.join(tdir, f"{case.name}--{s.name}-histories.csv")
        try:
            res = theory.impact(tools.sph_theory, case, s.path, study.use_scene_gap, hist)
            write_json(os.path.join(tdir, f"{case.name}--{s.name}.json"), res)
            entry = _theory_subset(res)
            entry["histories_csv"] = hist
            entry["status"] = "ok"
        except theory.TheoryRunError as err:
            log(f"[{case.name}] theory ({s.name}) failed: {err}")
            entry = {"status": "failed", "reason": str(err)}
        if s.fitted and case.role == "hemisphere":
            entry["extrapolated"] = ("the fitted k_eq is for the footpad's radius; for the "
                                     "hemisphere's b it assumes no size effect")
        out[s.name] = entry
    return out


def _reference_case(study, vary):
    """The impact case whose scene gives the fixed input of a theory curve: for the velocity
    curve one with the reference mass, for the mass curve one with the reference velocity
    (any impact case when none matches: the curve's fixed value is overridden anyway)."""
    cv = study.curves
    imp = study.cases_with_role("impact")
    if not imp:
        return None
    for c in imp:
        b = c.scene.body
        if vary == "velocity" and abs(b.mass_kg - cv.reference_mass_kg) < 1e-9:
            return c
        if vary == "mass" and abs(b.speed_down_m_s - cv.reference_velocity_m_s) < 1e-9:
            return c
    return imp[0]


def groups(study):
    """Impact cases by velocity (mass = reference mass) and by mass (v = reference velocity),
    sorted, as lists of names."""
    cv = study.curves
    imp = study.cases_with_role("impact")
    by_v = sorted([c for c in imp if abs(c.scene.body.mass_kg - cv.reference_mass_kg) < 1e-9],
                  key=lambda c: c.scene.body.speed_down_m_s)
    by_m = sorted([c for c in imp if abs(c.scene.body.speed_down_m_s -
                                         cv.reference_velocity_m_s) < 1e-9],
                  key=lambda c: c.scene.body.mass_kg)
    return {"by_velocity": [c.name for c in by_v], "by_mass": [c.name for c in by_m],
            "reference_mass_kg": cv.reference_mass_kg,
            "reference_velocity_m_s": cv.reference_velocity_m_s}


def _curves(study, tools, sets, log):
    cv = study.curves
    out = {}
    for s in sets:
        entry = {}
        for vary, rng, fixed_key, fixed in (
                ("velocity", cv.velocity_m_s, "mass_kg", cv.reference_mass_kg),
                ("mass", cv.mass_kg, "velocity_m_s", cv.reference_velocity_m_s)):
            ref = _reference_case(study, vary)
            if ref is None:
                continue
            xs = np.linspace(rng[0], rng[1], cv.samples)
            try:
                rows = theory.curve(tools.sph_theory, ref, s.path, vary, xs, fixed,
                                    study.use_scene_gap)
                entry[vary] = {"fixed": {fixed_key: fixed}, "reference_scene": ref.scene_ref,
                               "rows": rows}
            except theory.TheoryRunError as err:
                log(f"[curves] {s.name} over {vary} failed: {err}")
                entry[vary] = {"status": "failed", "reason": str(err)}
        out[s.name] = entry
    return out


def _comparisons(case_out, set_names):
    """SPH against each theory set: relative differences (SPH - theory)/theory."""
    row = case_out.get("row") or {}
    st = case_out.get("stages") or {}
    t_c = st.get("contact_time_s")
    out = {}
    for name in set_names:
        th = (case_out.get("theory") or {}).get(name) or {}
        s1 = th.get("stage1_loading") or {}
        s2 = th.get("stage2_unloading") or {}
        br = th.get("brackets") or {}
        t_md = row.get("max_penetration_depth_time_s")
        t_sph = (t_md - t_c) if (t_md is not None and t_c is not None) else None
        t_stop = st.get("loading_stage_duration_s")
        decay = st.get("decay") or {}
        out[name] = {
            "theory_max_force_n": s1.get("max_force_n"),
            "theory_max_depth_m": s1.get("max_depth_m"),
            "theory_time_of_max_depth_s": s1.get("time_of_max_depth_s"),
            "sph_peak_force_n": row.get("peak_axial_force_n"),
            "sph_max_depth_m": row.get("max_penetration_depth_m"),
            "sph_time_of_max_depth_since_contact_s": t_sph,
            "sph_loading_stage_duration_s": t_stop,
            "rel_diff_peak_force": theory.relative_difference(row.get("peak_axial_force_n"),
                                                              s1.get("max_force_n")),
            "rel_diff_max_depth": theory.relative_difference(row.get("max_penetration_depth_m"),
                                                             s1.get("max_depth_m")),
            "rel_diff_loading_duration": theory.relative_difference(t_stop,
                                                                    s1.get("time_of_max_depth_s")),
            "lysmer_frequency_hz": s2.get("damped_frequency_hz"),
            "lysmer_decay_rate_per_s": s2.get("decay_rate_per_s"),
            "sph_decay_frequency_hz": decay.get("frequency_hz") if decay.get("resolved") else None,
            "sph_decay_rate_per_s": decay.get("decay_rate_per_s") if decay.get("resolved") else None,
            "rel_diff_frequency": (theory.relative_difference(decay.get("frequency_hz"),
                                                              s2.get("damped_frequency_hz"))
                                   if decay.get("resolved") else None),
            "rel_diff_decay_rate": (theory.relative_difference(decay.get("decay_rate_per_s"),
                                                               s2.get("decay_rate_per_s"))
                                    if decay.get("resolved") else None),
            "brackets": br,
            "peak_force_over_upper_bracket": (row["peak_axial_force_n"] / br["upper_bracket_n"]
                                              if row.get("peak_axial_force_n") is not None and
                                              br.get("upper_bracket_n") else None),
            "peak_force_over_impedance_bound": (
                row["peak_axial_force_n"] / br["impedance_bound_initial_force_n"]
                if row.get("peak_axial_force_n") is not None and
                br.get("impedance_bound_initial_force_n") else None),
        }
    return out


# ----------------------------------------------------------------------------- post-process
def _git_commit(path):
    try:
        p = subprocess.run(["git", "-C", path, "rev-parse", "--short=12", "HEAD"],
                           capture_output=True, text=True, timeout=10)
        return p.stdout.strip() or None
    except (OSError, subprocess.TimeoutExpired):
        return None


def postprocess(study, tools, log=_log):
    """Everything the report needs, from the run directories (never re-running a case);
    written to OUTPUT_ROOT/study/results.json and returned as written (its paths recorded by
    result_paths: read them back with result_paths.resolved)."""
    os.makedirs(study.study_dir, exist_ok=True)
    cached = _cached_results(study) if not tools.sph_theory else None
    if not tools.sph_theory:
        log("sph-theory not found: theory results "
            + ("taken from the previous results.json" if cached else "unavailable (gaps)"))
    res = {
        "study": {"file": study.file, "name": study.name, "description": study.description,
                  "root": study.root, "output_root": study.output_root, "engine": study.engine,
                  "use_scene_gap": study.use_scene_gap,
                  "generated_utc": datetime.datetime.now(datetime.timezone.utc).strftime(
                      "%Y-%m-%dT%H:%M:%SZ"),
                  "tool_commit": _git_commit(REPO_ROOT),
                  "sph_theory": tools.sph_theory, "sph": tools.sph,
                  "curves": vars(study.curves)},
        "cases": {}, "groups": groups(study),
    }
    sets = list(study.bekker_sets)
    cases_out = res["cases"]
    for case in study.cases:
        b = case.scene.body
        c = {"role": case.role, "scene": case.scene_ref, "run_dir": case.run_dir,
             "base_case": case.base_case or case.name, "variant": dict(case.variant),
             "scene_overrides": {o.key: o.value for o in case.overrides},
             "derived_scene": case.scene_path if case.overrides else None,
             "inputs": {"mass_kg": b.mass_kg, "velocity_m_s": b.speed_down_m_s,
                        "diameter_m": b.diameter_m, "shape": b.shape, "motion": b.motion,
                        "initial_gap_m": b.initial_gap_m, "dp_m": case.scene.dp_m,
                        "bed_size_m": case.scene.bed_size_m,
                        "end_time_s": case.scene.end_time_s}}
        st = status_of(case)
        c["status"] = {"state": st.state, "reason": st.reason}
        if st.complete:
            try:
                summary = metrics.read_summary(case.run_dir)
                c["row"] = metrics.case_row(summary, b.name)
                c["provenance"] = metrics.provenance(summary, case.run_dir)
                ts = tsmod.read_run(case.run_dir)
                if ts is not None and case.role != "plate_sinkage":
                    c["stages"] = stages.two_stage(ts, b.name, b.mass_kg, case.scene.gravity_m_s2)
                c["crater"] = crater_summary(case)
            except (OSError, ValueError, KeyError, tsmod.TimeSeriesError) as err:
                c["status"] = {"state": "unreadable", "reason": f"{type(err).__name__}: {err}"}
                log(f"[{case.name}] cannot be read: {err}")
        cases_out[case.name] = c

    if study.fit is not None:
        res["fit"], fitted = _plate_fit(study, tools, cases_out, log)
        if fitted is not None:
            sets.append(fitted)
    else:
        res["fit"] = {"status": "none", "reason": "the study file has no theory.fit"}
    res["bekker_sets"] = [{"name": s.name, "file": s.path, "fitted": s.fitted} for s in sets]

    if tools.sph_theory:
        for case in study.cases:
            if case.role == "plate_sinkage":
                continue
            cases_out[case.name]["theory"] = _case_theory(study, tools, case, sets, log)
        res["curves"] = _curves(study, tools, sets, log)
    elif cached:
        for name, c in cases_out.items():
            old = (cached.get("cases") or {}).get(name) or {}
            if "theory" in old:
                c["theory"] = old["theory"]
        res["curves"] = cached.get("curves") or {}
        if res["fit"].get("status") == "no-tool" and (cached.get("fit") or {}).get("status") == "ok":
            res["fit"] = cached["fit"]
            res["bekker_sets"] = cached.get("bekker_sets", res["bekker_sets"])
        res["study"]["theory_from_cache"] = True
    else:
        res["curves"] = {}
    set_names = [s["name"] for s in res["bekker_sets"]]
    for name, c in cases_out.items():
        if c.get("role") != "plate_sinkage" and c.get("row"):
            c["comparison"] = _comparisons(c, set_names)
    res = result_paths.recorded_in(res, study.root, study.output_root)
    write_json(os.path.join(study.study_dir, "results.json"), res)
    return res
