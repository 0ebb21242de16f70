"""Collecting the runs' raw outputs (summary.json, timeseries.csv) and analysing each ladder.

Everything computed here comes from the raw outputs of the runs, so that it can be recomputed
independently: the values per level are written out with their run directories (results.json,
results.csv) next to the derived numbers.
"""

import csv
import math
import os

from verification.common import sph_runs, yaml_io

from . import plan as planmod
from . import richardson, runner, studyfile

# Warn when the time of a maximum is this close to the end of the run (it may lie beyond it).
END_OF_RUN_FRACTION = 0.98
# Warn when the body still pushes on the soil at the end of the run: |F| in the last time-series
# row above this fraction of the peak axial force. A maximum of the penetration reached well
# before the end passes the 2 % rule above, yet while the soil still pushes back the body may
# sink further (a second maximum after a rebound): only a run that ends out of contact has
# its maxima for certain. A body that flew clear has F = 0 to round-off, far below 1e-3 of the
# peak; one resting on the soil carries its weight (m g: about 1 % of the peak in the paper's
# case 2) and counts as in contact.
END_CONTACT_FRACTION = 1e-3
_TIME_OF = {"peak_axial_force_n": "peak_axial_force_time_s",
            "max_penetration_depth_m": "max_penetration_depth_time_s",
            "max_displacement_from_start_m": "max_penetration_depth_time_s"}


def collect_run(run, study, state=None):
    """The raw numbers of one run (a dict), from its summary.json when complete."""
    if state is None:
        state, reason = runner.run_state(run)
    else:
        state, reason = state
    row = {"label": run.label, "state": state, "reason": reason, "run_dir": run.run_dir,
           "scene_file": run.scene_path, "engine_requested": run.engine,
           "precision_requested": run.precision, "dp_m": run.dp,
           "bed_size_m": run.bed_snapped, "bed_snap_change": run.bed_snap_change,
           "settings": run.settings, "quantities": {}, "warnings": []}
    if state != runner.COMPLETE:
        return row
    s = sph_runs.read_summary(run.run_dir)
    bodies = s.get("bodies") or []
    body = None
    if study.body is not None:
        body = next((b for b in bodies if b.get("name") == study.body), None)
    elif bodies:
        body = bodies[0]
    if body is None:
        row["state"] = "no-body"
        row["reason"] = f"summary.json has no body {study.body or ''}".strip()
        return row
    end_time = (s.get("time") or {}).get("end_time_s")
    for q in study.quantities:
        v = body.get(q)
        row["quantities"][q] = float(v) if isinstance(v, (int, float)) else None
        tkey = _TIME_OF.get(q)
        if tkey and end_time and isinstance(body.get(tkey), (int, float)):
            if body[tkey] >= END_OF_RUN_FRACTION * end_time:
                row["warnings"].append(f"{q}: reached at t = {body[tkey]:.6g} s, at the end of "
                                       f"the run ({end_time:.6g} s): the maximum may lie beyond "
                                       "it (extend run.end_time_s)")
    contact = contact_at_end_warning(run.run_dir, body.get("name"), body.get("peak_axial_force_n"))
    if contact:
        row["warnings"].append(contact)
    resolved = {}
    try:
        rdoc = yaml_io.load_file(os.path.join(run.run_dir, "scene.resolved.yaml"))
        for short, key in (("dp_m", "numerics.particle_spacing_m"),
                           ("h_over_dp", "numerics.smoothing_length_ratio"),
                           ("kernel", "numerics.kernel"), ("cfl_number", "numerics.cfl_number"),
                           ("bed_size_m", "domain.bed_size_m"),
                           ("end_time_s", "run.end_time_s")):
            resolved[short] = planmod.get_path(rdoc, key)
    except (yaml_io.YamlError, OSError):
        row["warnings"].append("scene.resolved.yaml unreadable")
    row["resolved"] = resolved
    eng = s.get("engine") or {}
    build = s.get("build") or {}
    perf = s.get("performance") or {}
    parts = s.get("particles") or {}
    steps = s.get("steps") or {}
    row.update({
        "body": body.get("name"),
        "wall_seconds": perf.get("wall_seconds"),
        "particle_steps_per_second": perf.get("particle_steps_per_second"),
        "particles": parts.get("total"),
        "soil_particles": parts.get("soil"),
        "steps": steps.get("total"),
        "particle_steps": (parts.get("total") * steps.get("total")
                           if isinstance(parts.get("total"), int)
                           and isinstance(steps.get("total"), int) else None),
        "engine": eng.get("name"),
        "precision": eng.get("precision"),
        "device": eng.get("device"),
        "engine_selection": eng.get("selection"),
        "commit": build.get("git_commit"),
        "hostname": build.get("hostname"),
        "compiler": build.get("compiler"),
        "build_type": build.get("build_type"),
        "version": build.get("version"),
        "end_time_s": end_time,
        "energy_balance_error": (s.get("energy") or {}).get("balance_error_relative"),
        "smoothing_length_m": (s.get("derived") or {}).get("smoothing_length_m"),
    })
    return row


def contact_at_end_warning(run_dir, body_name, peak_force):
    """The warning for a body still in contact in the last row of timeseries.csv (see
    END_CONTACT_FRACTION), else None; None too when the file or its columns are missing (the
    check is then not made: it is no reason to drop a run)."""
    column = f"{body_name}_axial_force_n"
    try:
        series = read_timeseries(run_dir, ["time_s", column])
    except (OSError, StopIteration, ValueError, csv.Error):
        return None
    forces, times = series.get(column), series.get("time_s")
    if not forces or not times:
        return None
    f_end, t_end = forces[-1], times[-1]
    if isinstance(peak_force, (int, float)) and math.isfinite(peak_force):
        peak = abs(peak_force)
    else:
        peak = max((abs(f) for f in forces if math.isfinite(f)), default=0.0)
    if not (math.isfinite(f_end) and math.isfinite(t_end)) or \
            abs(f_end) <= END_CONTACT_FRACTION * peak:
        return None
    return (f"still in contact at the end of the run (F = {f_end:.4g} N at t = {t_end:.6g} s): "
            "a later maximum of the penetration is possible (extend run.end_time_s)")


def read_timeseries(run_dir, columns):
    """{column: [values]} of timeseries.csv (the '#' comment block skipped)."""
    path = os.path.join(run_dir, "timeseries.csv")
    out = {c: [] for c in columns}
    with open(path, encoding="utf-8") as f:
        reader = csv.reader(line for line in f if not line.startswith("#"))
        header = next(reader)
        idx = {c: header.index(c) for c in columns if c in header}
        for rec in reader:
            for c, i in idx.items():
                try:
                    out[c].append(float(rec[i]))
                except (ValueError, IndexError):
                    out[c].append(math.nan)
    return {c: v for c, v in out.items() if c in idx}


def _reference_index(ladder, values):
    kind = ladder.kind
    if ladder.reference is not None:
        return values.index(ladder.reference)
    if kind == "bed_size":      # the largest bed
        return max(range(len(values)), key=lambda i: values[i][0] * values[i][1] * values[i][2])
    if kind in ("particle_spacing", "cfl_number"):  # the finest
        return min(range(len(values)), key=lambda i: values[i])
    if kind == "precision" and "float64" in values:  # the more exact arithmetic
        return values.index("float64")
    return 0


def analyze_ladder(study, plan, ladder, rows):
    """The analysis of one ladder for each quantity: a refinement analysis (observed order,
    extrapolation, GCI) for spacing and CFL ladders and for crossed ladders (one spacing series
    per value), and a sensitivity table otherwise (and per spacing for crossed ladders)."""
    levels = plan.levels[ladder.name]
    out = {"name": ladder.name, "kind": ladder.kind, "key": ladder.key,
           "description": ladder.description, "levels": [], "quantities": {}}
    for lv in levels:
        r = rows[lv.run.label]
        out["levels"].append({"value": lv.value, "spacing": lv.spacing, "label": lv.run.label,
                              "state": r["state"],
                              "quantities": dict(r["quantities"]) if r["quantities"] else {}})
    for q in study.quantities:
        qres = {}
        if ladder.kind in ("particle_spacing", "cfl_number"):
            qres["refinement"] = _refinement(
                [(lv.value, rows[lv.run.label]) for lv in levels], q, study.safety_factor,
                "particle spacing dp (m)" if ladder.kind == "particle_spacing" else "CFL number")
            vals = [lv.value for lv in levels if _value(rows[lv.run.label], q) is not None]
            fvals = [_value(rows[lv.run.label], q) for lv in levels
                     if _value(rows[lv.run.label], q) is not None]
            if len(vals) >= 2:
                qres["sensitivity"] = richardson.sensitivity(
                    vals, fvals, _reference_index(ladder, vals))
        elif ladder.spacings:
            per_value = {}
            for v in ladder.values:
                series = [(lv.spacing, rows[lv.run.label]) for lv in levels
                          if _same_value(lv.value, v)]
                per_value[_key_text(v)] = _refinement(series, q, study.safety_factor,
                                                      "particle spacing dp (m)")
            qres["refinement_per_value"] = per_value
            per_dp = {}
            for dp in ladder.spacings:
                sel = [lv for lv in levels if lv.spacing == dp
                       and _value(rows[lv.run.label], q) is not None]
                if len(sel) >= 2:
                    vals = [lv.value for lv in sel]
                    per_dp[repr(dp)] = richardson.sensitivity(
                        vals, [_value(rows[lv.run.label], q) for lv in sel],
                        _reference_index(ladder, vals))
            qres["sensitivity_per_spacing"] = per_dp
            ext = {}
            for v, ref in per_value.items():
                ext[v] = ref.get("extrapolated")
            qres["extrapolated_per_value"] = ext
        else:
            sel = [lv for lv in levels if _value(rows[lv.run.label], q) is not None]
            if len(sel) >= 2:
                vals = [lv.value for lv in sel]
                qres["sensitivity"] = richardson.sensitivity(
                    vals, [_value(rows[lv.run.label], q) for lv in sel],
                    _reference_index(ladder, vals))
            missing = [lv.run.label for lv in levels if _value(rows[lv.run.label], q) is None]
            if missing:
                qres["missing"] = missing
        out["quantities"][q] = qres
    return out


def _same_value(a, b):
    return a == b


def _key_text(v):
    if isinstance(v, list):
        return "x".join(f"{x:g}" for x in v)
    return str(v)


def _value(row, q):
    if row["state"] != runner.COMPLETE:
        return None
    v = row["quantities"].get(q)
    return v if isinstance(v, float) and math.isfinite(v) else None


def _refinement(series, q, fs, axis):
    """Refinement analysis of [(h, row)] for quantity q; the primary result is the finest
    triplet's (observed order p, f_ext, GCI); a two-level series gets no order."""
    pts = [(h, _value(r, q), r["label"]) for h, r in series if _value(r, q) is not None]
    missing = [r["label"] for h, r in series if _value(r, q) is None]
    res = {"axis": axis, "levels": [{"h": h, "f": f, "label": lab} for h, f, lab in
                                    sorted(pts, key=lambda t: t[0])],
           "missing": missing}
    if len(pts) < 3:
        res["note"] = (f"{len(pts)} complete level(s): an observed order needs three "
                       "(Richardson/GCI)")
        res["extrapolated"] = None
        return res
    a = richardson.analyze_refinement([p[0] for p in pts], [p[1] for p in pts], fs)
    res.update(a)
    fin = a["triplets"][0]
    res["finest"] = fin
    res["order"] = fin["order"]
    res["extrapolated"] = fin["extrapolated"]
    res["gci_fine"] = fin["gci_fine21"]
    res["asymptotic_ratio"] = fin["asymptotic_ratio"]
    res["convergence"] = fin["convergence"]
    res["reference_source"] = "finest triplet (Richardson)" if fin["extrapolated"] is not None \
        else None
    return res


def reference_values(study, analysis):
    """The reference value of each quantity for errors (Pareto): the Richardson extrapolation
    of the reference ladder's finest triplet; else the least-squares f0 (when the fit has an
    interior order); else the finest level's value (flagged). With `reference: {method:
    least_squares}` the least-squares f0 comes first."""
    out = {}
    if study.reference_ladder is None:
        return out
    la = analysis["ladders"][study.reference_ladder]
    for q in study.quantities:
        qa = la["quantities"][q]
        ref = qa.get("refinement")
        if ref is None and "refinement_per_value" in qa:
            ref = qa["refinement_per_value"].get(_key_text(study.reference_at))
        entry = {"value": None, "source": None, "gci_fine": None, "order": None}
        fit = (ref or {}).get("fit") or {}
        fit_ok = fit.get("f0") is not None and fit.get("order") is not None \
            and not fit.get("at_bound")
        if ref and study.reference_method == "least_squares" and fit_ok:
            entry.update(value=fit["f0"], source="least-squares f0 over the levels of ladder "
                         f"'{study.reference_ladder}' (reference method least_squares)",
                         order=fit["order"],
                         gci_fine=(ref.get("finest") or {}).get("gci_fine21_fit_order"))
        elif ref:
            if ref.get("extrapolated") is not None:
                entry.update(value=ref["extrapolated"], source="Richardson extrapolation of the "
                             f"finest triplet of ladder '{study.reference_ladder}'",
                             gci_fine=ref.get("gci_fine"), order=ref.get("order"))
            elif fit_ok:
                entry.update(value=ref["fit"]["f0"], source="least-squares f0 of ladder "
                             f"'{study.reference_ladder}' (no Richardson extrapolation)",
                             order=ref["fit"]["order"])
            elif ref.get("levels"):
                entry.update(value=ref["levels"][0]["f"], source="finest level of ladder "
                             f"'{study.reference_ladder}' (no extrapolation: NOT converged)")
        out[q] = entry
    return out


def analyze(study, plan, states=None):
    """Collects every run and analyses every ladder; returns the analysis dict."""
    rows = {}
    for label, run in plan.runs.items():
        rows[label] = collect_run(run, study, states.get(label) if states else None)
    ladders = {ld.name: analyze_ladder(study, plan, ld, rows) for ld in study.ladders}
    analysis = {"study": {"name": study.name, "path": study.path, "description": study.description,
                          "base_scene": study.base_scene, "quantities": study.quantities,
                          "safety_factor": study.safety_factor,
                          "reference_ladder": study.reference_ladder},
                "runs": rows, "ladders": ladders}
    analysis["reference"] = reference_values(study, analysis)
    return analysis


def check_expectations(study, analysis):
    """[(ok, message)] for each expectation of the study file."""
    out = []
    for e in study.expectations:
        qa = analysis["ladders"][e.ladder]["quantities"][e.quantity]
        tag = f"{e.ladder}/{e.quantity}"
        ref = qa.get("refinement")
        if ref is None and "refinement_per_value" in qa:
            ref = qa["refinement_per_value"].get(_key_text(e.at))
        if e.observed_order or e.fit_order or e.asymptotic_ratio or e.max_gci:
            if not ref or "finest" not in ref:
                out.append((False, f"{tag}: no refinement analysis "
                                   f"({(ref or {}).get('note', 'missing levels')})"))
                continue
            fin = ref["finest"]
            conv = fin["convergence"]
            if e.convergence == "monotone" and conv != richardson.MONOTONE:
                out.append((False, f"{tag}: convergence is '{conv}', expected monotone"))
            elif e.convergence == "convergent" and conv not in (richardson.MONOTONE,
                                                                 richardson.OSCILLATORY):
                out.append((False, f"{tag}: convergence is '{conv}', expected convergence"))
            else:
                out.append((True, f"{tag}: {conv}"))
            p = fin["order"]
            if e.observed_order:
                lo, hi = e.observed_order
                ok = p is not None and lo <= p <= hi
                out.append((ok, f"{tag}: observed order p = {_f(p)} (finest triplet), "
                                f"expected in [{lo:g}, {hi:g}]"))
            if e.fit_order:
                lo, hi = e.fit_order
                fp = (ref.get("fit") or {}).get("order")
                ok = fp is not None and lo <= fp <= hi and not ref["fit"].get("at_bound")
                out.append((ok, f"{tag}: least-squares order = {_f(fp)}, expected in "
                                f"[{lo:g}, {hi:g}]"))
            if e.asymptotic_ratio:
                lo, hi = e.asymptotic_ratio
                ar = fin["asymptotic_ratio"]
                ok = ar is not None and lo <= ar <= hi
                out.append((ok, f"{tag}: asymptotic ratio GCI_32/(r^p GCI_21) = {_f(ar)}, "
                                f"expected in [{lo:g}, {hi:g}]"))
            if e.max_gci:
                g = fin["gci_fine21"]
                ok = g is not None and g <= e.max_gci
                out.append((ok, f"{tag}: GCI_fine = {_f(g)}, expected <= {e.max_gci:g}"))
        if e.max_relative_change:
            sens = qa.get("sensitivity")
            if sens is None:
                out.append((False, f"{tag}: no sensitivity (missing levels)"))
            else:
                worst = max(abs(lv["relative_change"]) for lv in sens["levels"]
                            if lv["relative_change"] is not None)
                out.append((worst <= e.max_relative_change,
                            f"{tag}: largest relative change {worst:.4g}, expected <= "
                            f"{e.max_relative_change:g}"))
    return out


def _f(x):
    return "none" if x is None else f"{x:.4g}"


def quantity_unit(q):
    return studyfile.QUANTITIES[q][0]
