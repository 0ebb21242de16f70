"""Writing a study's analysis: results.json (everything, machine-readable), results.md (tables)
and results.csv (one row per ladder level with the raw values and run directories). Paths in
them follow result_paths (verification/common): relative to the repository root (the study's
root) when inside it, else to the output root."""

import csv
import datetime
import json
import math
import os

from verification.common import result_paths

from . import results, studyfile


def _path(study, path):
    return result_paths.recorded(path, study.root, study.output_root)


def _num(x, digits=5):
    if x is None:
        return "-"
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, (int, float)):
        if isinstance(x, float) and not math.isfinite(x):
            return str(x)
        return f"{x:.{digits}g}"
    if isinstance(x, list):
        return " x ".join(_num(v, digits) for v in x)
    return str(x)


def _pct(x):
    return "-" if x is None else f"{100 * x:.3g} %"


def _json_default(o):
    if isinstance(o, float) and not math.isfinite(o):
        return None
    raise TypeError(repr(o))


def write_json(study, analysis, path):
    recorded = result_paths.recorded_in(analysis, study.root, study.output_root)
    with open(path, "w", encoding="utf-8") as f:
        json.dump(recorded, f, indent=2, sort_keys=False, default=_json_default)
        f.write("\n")


def write_csv(study, plan, analysis, path):
    qs = study.quantities
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["ladder", "kind", "value", "spacing_m", "label", "state", "dp_m",
                    "bed_size_m", "engine", "precision", "wall_seconds",
                    "particle_steps_per_second", "particle_steps"] + qs + ["run_dir"])
        for ld in study.ladders:
            for lv in plan.levels[ld.name]:
                r = analysis["runs"][lv.run.label]
                w.writerow([ld.name, ld.kind, results._key_text(lv.value),
                            "" if lv.spacing is None else repr(lv.spacing), lv.run.label,
                            r["state"], repr(lv.run.dp), results._key_text(lv.run.bed_snapped),
                            r.get("engine") or lv.run.engine,
                            r.get("precision") or lv.run.precision or "",
                            _num(r.get("wall_seconds"), 6), _num(r.get("particle_steps_per_second"), 6),
                            r.get("particle_steps") or ""] +
                           [repr(r["quantities"].get(q)) if r["quantities"].get(q) is not None
                            else "" for q in qs] + [_path(study, r["run_dir"])])


def _refinement_md(ref, q, axis_factor=1000.0, axis_unit="mm"):
    unit = studyfile.QUANTITIES[q][0]
    lines = []
    lv = ref.get("levels") or []
    lines.append(f"| h ({axis_unit}) | {q} ({unit}) | run |")
    lines.append("|---|---|---|")
    for x in lv:
        lines.append(f"| {_num(x['h'] * axis_factor)} | {_num(x['f'], 7)} | `{x['label']}` |")
    if ref.get("missing"):
        lines.append("")
        lines.append("Missing (not complete): " + ", ".join(f"`{m}`" for m in ref["missing"]))
    if ref.get("note"):
        lines += ["", ref["note"]]
    trips = ref.get("triplets") or []
    if trips:
        lines += ["", "| grids (h1, h2, h3) | r21 | r32 | eps21 | eps32 | R | convergence | p | "
                      "f_ext | e_a21 | e_ext21 | GCI_fine21 | GCI_32 | GCI_32/(r^p GCI_21) | "
                      "same with the least-squares p | GCI_fine21 with it |",
                  "|" + "---|" * 16]
        for t in trips:
            hs = ", ".join(_num(h * axis_factor, 4) for h in t["h"])
            lines.append(
                f"| {hs} | {_num(t['r21'], 4)} | {_num(t['r32'], 4)} | {_num(t['eps21'])} | "
                f"{_num(t['eps32'])} | {_num(t['convergence_ratio'], 4)} | {t['convergence']} | "
                f"{_num(t['order'], 4)} | {_num(t['extrapolated'], 7)} | {_pct(t['e_a21'])} | "
                f"{_pct(t['e_ext21'])} | {_pct(t['gci_fine21'])} | {_pct(t['gci_32'])} | "
                f"{_num(t['asymptotic_ratio'], 4)} | "
                f"{_num(t.get('asymptotic_ratio_fit_order'), 4)} | "
                f"{_pct(t.get('gci_fine21_fit_order'))} |")
        if trips and trips[0].get("constant_ratio"):
            lines.append("\nWith a constant ratio, GCI_32/(r^p GCI_21) with the triplet's own p is "
                         "f1/f2 by construction; the column with the least-squares p (four or "
                         "more levels) is the informative asymptotic-range check.")
        notes = sorted({n for t in trips for n in t["notes"]})
        for n in notes:
            lines.append(f"\n- {n}")
    fit = ref.get("fit")
    if fit and fit.get("order") is not None:
        lines += ["", f"Least squares over {fit['levels']} levels: f = f0 + C h^p with f0 = "
                      f"{_num(fit['f0'], 7)}, C = {_num(fit['C'])} (h in m), p = "
                      f"{_num(fit['order'], 4)}, rms residual {_num(fit['rms_residual'], 3)}"
                      + (f" ({fit['note']})" if fit.get("note") else ".")]
    return lines


def _sensitivity_md(sens, q):
    unit = studyfile.QUANTITIES[q][0]
    lines = [f"| level | {q} ({unit}) | change against the reference |", "|---|---|---|"]
    for i, lv in enumerate(sens["levels"]):
        mark = " (reference)" if i == sens["reference_index"] else ""
        lines.append(f"| {results._key_text(lv['value'])}{mark} | {_num(lv['f'], 7)} | "
                     f"{_signed_pct(lv['relative_change'])} |")
    lines.append("")
    lines.append(f"Spread (max - min) / |reference|: {_pct(sens['relative_spread'])}")
    return lines


def _signed_pct(x):
    return "-" if x is None else f"{100 * x:+.3g} %"


def write_markdown(study, plan, analysis, checks, figures, path):
    qs = study.quantities
    md = [f"# Convergence study: {study.name}", ""]
    if study.description:
        md += [study.description, ""]
    md += [f"Study file `{_path(study, study.path)}`, base scene "
           f"`{_path(study, study.base_scene)}`, runs under "
           f"`{_path(study, study.output_root)}/runs/`. Written "
           f"{datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')} by "
           "verification/convergence/converge.py; every number below is recomputed from the "
           "runs' summary.json (results.json holds them all).", "",
           "Definitions (verification/convergence/README.md): grid 1 finest; r = h2/h1; "
           "p = ln((f3 - f2)/(f2 - f1))/ln r (Celik et al. 2008 Eq. 3 when the ratios differ); "
           "f_ext = f1 + (f1 - f2)/(r^p - 1); GCI_fine = Fs |(f1 - f2)/f1|/(r^p - 1), "
           f"Fs = {study.safety_factor:g}; asymptotic range when GCI_32/(r^p GCI_21) ~ 1.", ""]
    md += ["## Runs", "",
           "| run | state | dp (mm) | bed (m) | engine | precision | wall (s) | "
           "particle-steps/s | " + " | ".join(qs) + " |",
           "|" + "---|" * (8 + len(qs))]
    warnings = []
    for label, r in analysis["runs"].items():
        md.append(f"| `{label}` | {r['state']} | {_num(r['dp_m'] * 1000)} | "
                  f"{results._key_text(r['bed_size_m'])} | {r.get('engine') or r['engine_requested']} | "
                  f"{r.get('precision') or r.get('precision_requested') or '-'} | "
                  f"{_num(r.get('wall_seconds'), 4)} | "
                  f"{_num(r.get('particle_steps_per_second'), 3)} | " +
                  " | ".join(_num(r["quantities"].get(q), 6) for q in qs) + " |")
        for wmsg in r["warnings"]:
            warnings.append(f"`{label}`: {wmsg}")
        if r["state"] not in ("complete",):
            warnings.append(f"`{label}`: {r['state']}: {r['reason']}")
        if r["bed_snap_change"] > 0:
            warnings.append(f"`{label}`: bed snapped to whole spacings "
                            f"({results._key_text(r['bed_size_m'])} m, largest change "
                            f"{100 * r['bed_snap_change']:.2g} %)")
    if warnings:
        md += ["", "Notes:", ""] + [f"- {w}" for w in warnings]
    for ld in study.ladders:
        la = analysis["ladders"][ld.name]
        md += ["", f"## Ladder `{ld.name}` ({ld.kind}" +
               (f", {ld.key}" if ld.key else "") + ")", ""]
        if ld.description:
            md += [ld.description, ""]
        for q in qs:
            qa = la["quantities"][q]
            md += [f"### {q}", ""]
            if "refinement" in qa:
                if ld.kind == "cfl_number":
                    md += _refinement_md(qa["refinement"], q, 1.0, "CFL")
                else:
                    md += _refinement_md(qa["refinement"], q)
            if "refinement_per_value" in qa:
                for v, ref in qa["refinement_per_value"].items():
                    md += ["", f"#### {ld.kind} = {v}", ""] + _refinement_md(ref, q)
            if "sensitivity" in qa and ld.kind not in ("particle_spacing", "cfl_number"):
                md += [""] + _sensitivity_md(qa["sensitivity"], q)
            for dp, sens in (qa.get("sensitivity_per_spacing") or {}).items():
                md += ["", f"#### at dp = {float(dp) * 1000:g} mm", ""] + _sensitivity_md(sens, q)
            if qa.get("missing"):
                md += ["", "Missing: " + ", ".join(f"`{m}`" for m in qa["missing"])]
            md.append("")
    ref = analysis.get("reference") or {}
    if ref:
        md += ["## Reference values (errors in the Pareto table are against these)", "",
               "| quantity | value | source |", "|---|---|---|"]
        for q, r in ref.items():
            md.append(f"| {q} | {_num(r.get('value'), 7)} | {r.get('source') or 'none'} |")
        md.append("")
    if checks:
        md += ["## Expectations of the study file", ""]
        for ok, msg in checks:
            md.append(f"- {'PASS' if ok else 'FAIL'}: {msg}")
        for e in study.expectations:
            if e.why:
                md.append(f"\n  Why ({e.ladder}/{e.quantity}): {e.why}")
        md.append("")
    if figures:
        md += ["## Figures", ""] + [f"- `{os.path.basename(p)}`" for p in figures]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(md) + "\n")
