"""Run time against error: the Pareto front of a study's runs and the cheapest run that meets a
tolerance.

Each complete run of a study (every ladder: spacing, h/dp, kernel, CFL, engine, ...) is a point
(cost, error): cost its wall time from summary.json (or its particle-steps, machine-independent),
error the relative error of a quantity against the reference value, the Richardson extrapolation
of the study's reference spacing ladder (results.reference_values):

    error_q = |f_q - f_ext,q| / |f_ext,q|,   error = max over the chosen quantities.

A point is dominated when another one is no more costly and no less wrong, and better in one of
the two; the front is the non-dominated points ordered by cost (its errors then decrease). The
cheapest run meeting a tolerance is always on the front.
"""

import csv
import datetime
import hashlib
import json
import os
import platform

from verification.common import result_paths

from . import studyfile

COSTS = {"wall_seconds": "wall time (s)", "particle_steps": "particle-steps (particles x steps)"}


def dominates(a, b):
    """True when a dominates b in (cost, error)."""
    return (a["cost"] <= b["cost"] and a["error"] <= b["error"]
            and (a["cost"] < b["cost"] or a["error"] < b["error"]))


def pareto_front(points):
    """The non-dominated points, ordered by cost (then error). Equal points are all kept."""
    pts = sorted(points, key=lambda p: (p["cost"], p["error"]))
    front = []
    best_error = None
    i = 0
    while i < len(pts):
        # points of equal cost: only the least error among them can be on the front
        j = i
        while j < len(pts) and pts[j]["cost"] == pts[i]["cost"]:
            j += 1
        group = pts[i:j]
        emin = group[0]["error"]
        if best_error is None or emin < best_error:
            front.extend(p for p in group if p["error"] == emin)
            best_error = emin
        i = j
    return front


def cheapest(points, tolerance):
    """The least costly point with error <= tolerance (None if none); ties: the smaller error."""
    ok = [p for p in points if p["error"] <= tolerance]
    if not ok:
        return None
    return min(ok, key=lambda p: (p["cost"], p["error"]))


def build_points(study, analysis, quantities=None, cost="wall_seconds"):
    """(points, skipped): one point per complete run with values of every chosen quantity and a
    reference value; skipped lists the others with the reason."""
    if cost not in COSTS:
        raise ValueError(f"cost must be one of {', '.join(COSTS)}")
    qs = list(quantities or study.quantities)
    refs = analysis.get("reference") or {}
    missing_ref = [q for q in qs if (refs.get(q) or {}).get("value") in (None, 0.0)]
    points, skipped = [], []
    if missing_ref:
        return [], [("all runs", "no reference value for " + ", ".join(missing_ref))]
    ladders_of = {}
    for name, la in analysis["ladders"].items():
        for lv in la["levels"]:
            ladders_of.setdefault(lv["label"], []).append(name)
    for label, row in analysis["runs"].items():
        if row["state"] != "complete":
            skipped.append((label, row["state"]))
            continue
        errs = {}
        for q in qs:
            v = row["quantities"].get(q)
            if v is None:
                break
            errs[q] = abs(v - refs[q]["value"]) / abs(refs[q]["value"])
        if len(errs) != len(qs):
            skipped.append((label, "missing quantity"))
            continue
        c = row.get(cost)
        if not isinstance(c, (int, float)) or c <= 0:
            skipped.append((label, f"no {cost}"))
            continue
        res = row.get("resolved") or {}
        points.append({
            "label": label, "cost": float(c), "error": max(errs.values()), "errors": errs,
            "values": {q: row["quantities"][q] for q in qs},
            "wall_seconds": row.get("wall_seconds"),
            "particle_steps": row.get("particle_steps"),
            "particle_steps_per_second": row.get("particle_steps_per_second"),
            "particles": row.get("particles"), "steps": row.get("steps"),
            "dp_m": res.get("dp_m", row.get("dp_m")), "h_over_dp": res.get("h_over_dp"),
            "kernel": res.get("kernel"), "cfl_number": res.get("cfl_number"),
            "bed_size_m": res.get("bed_size_m", row.get("bed_size_m")),
            "engine": row.get("engine"), "precision": row.get("precision"),
            "device": row.get("device"), "hostname": row.get("hostname"),
            "commit": row.get("commit"), "ladders": ladders_of.get(label, []),
            "scene_file": row.get("scene_file"), "run_dir": row.get("run_dir"),
        })
    return points, skipped


_COLUMNS = ["label", "ladders", "dp_m", "h_over_dp", "kernel", "cfl_number", "bed_size_m",
            "engine", "precision", "device", "hostname", "commit", "particles", "steps",
            "particle_steps", "wall_seconds", "particle_steps_per_second", "error"]


def _cell(v):
    if isinstance(v, list):
        return "x".join(f"{x:g}" if isinstance(x, (int, float)) else str(x) for x in v) \
            if not v or not isinstance(v[0], str) else ";".join(v)
    if isinstance(v, float):
        return f"{v:.6g}"
    return "" if v is None else str(v)


def _path(study, path):
    """A path as the Pareto files write it (result_paths)."""
    return result_paths.recorded(path, study.root, study.output_root)


def _write_csv(study, path, points, qs):
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(_COLUMNS + [f"value_{q}" for q in qs] + [f"error_{q}" for q in qs] +
                   ["scene_file"])
        for p in points:
            w.writerow([_cell(p.get(c)) for c in _COLUMNS] +
                       [_cell(p["values"][q]) for q in qs] +
                       [_cell(p["errors"][q]) for q in qs] +
                       [_path(study, p.get("scene_file")) or ""])


def _md_table(points, qs, cost):
    head = ["run", "dp (mm)", "h/dp", "kernel", "CFL", "engine", "precision", COSTS[cost],
            "particle-steps/s"] + [f"error {q}" for q in qs] + ["error (max)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for p in points:
        dp = p.get("dp_m")
        cells = [p["label"], f"{dp * 1000:.4g}" if dp else "", _cell(p.get("h_over_dp")),
                 _cell(p.get("kernel")), _cell(p.get("cfl_number")), _cell(p.get("engine")),
                 _cell(p.get("precision")), f"{p['cost']:.4g}",
                 f"{p['particle_steps_per_second']:.3g}"
                 if p.get("particle_steps_per_second") else ""]
        cells += [f"{100 * p['errors'][q]:.3g} %" for q in qs]
        cells.append(f"{100 * p['error']:.3g} %")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def provenance(study, analysis, points):
    def uniq(key):
        return sorted({str(p.get(key)) for p in points if p.get(key) is not None})
    with open(study.path, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()
    return {
        "study_file": _path(study, study.path), "study_sha256": sha,
        "study_name": study.name, "base_scene": _path(study, study.base_scene),
        "commits": uniq("commit"), "engines": uniq("engine"), "precisions": uniq("precision"),
        "devices": uniq("device"), "hostnames": uniq("hostname"),
        "reference": analysis.get("reference"),
        "written_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "written_by": "verification/convergence/pareto.py (python " + platform.python_version() +
                      ")",
        "runs_root": _path(study, study.output_root),
    }


def write_pareto(study, analysis, out_dir, quantities=None, cost="wall_seconds",
                 tolerance=None):
    """Writes pareto.csv (the front), runs.csv (every point), pareto.md, pareto.png and
    provenance.json to out_dir; returns (front, points, skipped, paths)."""
    from . import plots
    qs = list(quantities or study.quantities)
    points, skipped = build_points(study, analysis, qs, cost)
    os.makedirs(out_dir, exist_ok=True)
    front = pareto_front(points)
    paths = []
    _write_csv(study, os.path.join(out_dir, "pareto.csv"), front, qs)
    _write_csv(study, os.path.join(out_dir, "runs.csv"), sorted(points, key=lambda p: p["cost"]),
               qs)
    paths += [os.path.join(out_dir, "pareto.csv"), os.path.join(out_dir, "runs.csv")]
    prov = provenance(study, analysis, points)
    with open(os.path.join(out_dir, "provenance.json"), "w", encoding="utf-8") as f:
        json.dump(prov, f, indent=2, sort_keys=True)
        f.write("\n")
    paths.append(os.path.join(out_dir, "provenance.json"))
    err_label = ("|f - f_ext| / |f_ext|" +
                 (f" of {qs[0]}" if len(qs) == 1 else f", max over {len(qs)} quantities"))
    if points:
        png = plots.plot_pareto(points, front, COSTS[cost], err_label, tolerance,
                                f"{study.name}: run cost against error",
                                os.path.join(out_dir, "pareto.png"))
        paths.append(png)
    md = [f"# Pareto front: {study.name}", "",
          f"Study file `{prov['study_file']}` (sha256 {prov['study_sha256'][:12]}), base scene "
          f"`{prov['base_scene']}`, runs under `{prov['runs_root']}/runs/`.", "",
          "Error of a run: |f - f_ext| / |f_ext| against the reference value f_ext of each "
          "quantity; cost: " + COSTS[cost] + ". Written by "
          f"{prov['written_by']} at {prov['written_utc']}.", "",
          "## Reference values", "",
          "| quantity | f_ext | source | observed order | GCI_fine |", "|---|---|---|---|---|"]
    for q in qs:
        r = (analysis.get("reference") or {}).get(q) or {}
        g = r.get("gci_fine")
        gtext = "" if g is None else f"{100 * g:.3g} %"
        md.append(f"| {q} ({studyfile.QUANTITIES[q][0]}) | {_cell(r.get('value'))} | "
                  f"{r.get('source') or 'none'} | {_cell(r.get('order'))} | {gtext} |")
    md += ["", "Errors below the reference's own GCI are not resolved by this study.", "",
           "## Provenance", "",
           f"- commits: {', '.join(prov['commits']) or 'none'}",
           f"- engines: {', '.join(prov['engines']) or 'none'}; precisions: "
           f"{', '.join(prov['precisions']) or 'none'}",
           f"- devices: {'; '.join(prov['devices']) or 'none'}",
           f"- hosts: {', '.join(prov['hostnames']) or 'none'}"]
    if len(prov["devices"]) > 1 or len(prov["hostnames"]) > 1:
        md.append("- **warning**: the runs come from more than one device or host: their wall "
                  "times are not comparable (use `--cost particle_steps`)")
    md += ["", f"## Front ({len(front)} of {len(points)} runs)", "", _md_table(front, qs, cost)]
    if tolerance is not None:
        best = cheapest(points, tolerance)
        md += ["", f"## Cheapest run with error <= {tolerance:g}", "",
               (f"`{best['label']}`: {COSTS[cost]} {best['cost']:.4g}, error "
                f"{100 * best['error']:.3g} %, scene `{_path(study, best['scene_file'])}`"
                if best else "none of the runs meets it")]
    md += ["", f"## All runs ({len(points)})", "",
           _md_table(sorted(points, key=lambda p: p["cost"]), qs, cost)]
    if skipped:
        md += ["", "Not included: " + ", ".join(f"{a} ({b})" for a, b in skipped)]
    with open(os.path.join(out_dir, "pareto.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(md) + "\n")
    paths.append(os.path.join(out_dir, "pareto.md"))
    return front, points, skipped, paths
