"""results.json / results.md / results.csv of a study, with provenance. Paths in them follow
result_paths (verification/common): relative to the repository root when inside it, else to
the output root; the command line with its arguments inside the repository relative to it."""

import csv
import datetime
import json
import math
import os
import platform
import subprocess
import sys

from verification.common import result_paths


def provenance(ctx, argv):
    def git(*args):
        try:
            p = subprocess.run(["git", "-C", ctx.root] + list(args), capture_output=True,
                               text=True, timeout=30)
            return p.stdout.strip() if p.returncode == 0 else None
        except (OSError, subprocess.TimeoutExpired):
            return None
    status = git("status", "--porcelain", "--untracked-files=no")
    try:
        load = os.getloadavg()
    except OSError:
        load = None
    return {"tool": "verification/stability/stability.py",
            "command": " ".join([os.path.basename(sys.executable)] + list(argv)),
            "repository_commit": git("rev-parse", "HEAD"),
            "repository_dirty": bool(status) if status is not None else None,
            "sph": ctx.sph,
            "host": platform.node(), "platform": platform.platform(),
            "cpu_count": os.cpu_count(), "load_average": list(load) if load else None,
            "python": sys.version.split()[0],
            "written_utc": datetime.datetime.now(datetime.timezone.utc).strftime(
                "%Y-%m-%dT%H:%M:%SZ")}


def _runs_of(result):
    s = result["study"]
    if s == "cfl":
        for case in result["cases"]:
            yield case["reference"]
            for r in case["runs"]:
                yield r
    elif s == "bed":
        yield result["run"]
    else:
        for r in result["cases"]:
            yield r


def run_provenance(result):
    """Commits, engines, precisions, devices and hosts of the runs (from their summary.json)."""
    keys = ("commit", "engine", "precision", "device", "host")
    out = {k: sorted({str(r.get(k)) for r in _runs_of(result) if r.get(k) is not None})
           for k in keys}
    return out


def _json_safe(x):
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_json_safe(v) for v in x]
    return x


def fmt(x, digits=4):
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        if not math.isfinite(x):
            return "-"
        if x == 0:
            return "0"
        if abs(x) >= 1e5 or abs(x) < 1e-3:
            return f"{x:.{digits - 1}e}"
        return f"{x:.{digits}g}"
    return str(x)


CSV_COLUMNS = ("study", "label", "integrator", "cfl_number", "outcome", "stable",
               "energy_balance_error", "step_disorder_far_rms", "step_disorder_far_p99",
               "disorder_far_rms", "disorder_far_p99",
               "disorder_all_rms", "nn_deviation_far", "clumped_fraction", "clumped_count",
               "min_pair_distance_dp", "plastic_strain_far_mean", "plastic_strain_far_p10",
               "yielded_fraction_far", "max_speed_m_s", "dt_over_cfl_limit_median",
               "dt_over_cfl_limit_min", "steps", "min_dt_s", "max_dt_s", "peak_axial_force_n",
               "max_penetration_depth_m", "particles", "wall_seconds",
               "particle_steps_per_second", "engine", "precision", "device", "commit", "host",
               "run_dir")


def _csv_row(study, r):
    row = {k: r.get(k) for k in CSV_COLUMNS}
    row["study"] = study
    if r.get("bodies"):
        row["peak_axial_force_n"] = r["bodies"][0]["peak_axial_force_n"]
        row["max_penetration_depth_m"] = r["bodies"][0]["max_penetration_depth_m"]
    return row


def write(result, out_dir, prov, repo_root, output_root):
    os.makedirs(out_dir, exist_ok=True)
    result = dict(result)
    result["provenance"] = prov
    result["run_provenance"] = run_provenance(result)
    result = result_paths.recorded_in(result, repo_root, output_root)
    with open(os.path.join(out_dir, "results.json"), "w", encoding="utf-8") as f:
        json.dump(_json_safe(result), f, indent=2, sort_keys=False)
        f.write("\n")
    with open(os.path.join(out_dir, "results.csv"), "w", encoding="utf-8", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in _runs_of(result):
            w.writerow({k: ("" if v is None else v) for k, v in _csv_row(result["study"], r).items()})
    with open(os.path.join(out_dir, "results.md"), "w", encoding="utf-8") as f:
        f.write(markdown(result))
    return out_dir


def _checks_md(result):
    lines = ["| check | measured | bound | pass |", "|---|---|---|---|"]
    for c in result.get("checks", []):
        m = c["measured"]
        if isinstance(m, dict):
            m = ", ".join(f"{k} {fmt(v)}" for k, v in m.items())
        elif isinstance(m, list):
            m = ", ".join(fmt(v) for v in m)
        else:
            m = fmt(m)
        lines.append(f"| {c['name']} | {m} | {c['bound']} | {'PASS' if c['pass'] else 'FAIL'} |")
    return "\n".join(lines) + "\n"


def _prov_md(result):
    p = result["provenance"]
    rp = result["run_provenance"]
    return (f"Provenance: runs by engine {', '.join(rp['engine']) or '-'} "
            f"({', '.join(rp['precision']) or '-'}; {', '.join(rp['device']) or '-'}), "
            f"sph commit {', '.join(rp['commit']) or '-'}, host {', '.join(rp['host']) or '-'}; "
            f"repository at {p['repository_commit']}"
            f"{' (with uncommitted changes)' if p['repository_dirty'] else ''}; "
            f"{p['cpu_count']} CPUs, load average {p['load_average']}; written {p['written_utc']} "
            f"by `{p['command']}`.\n")


def markdown(result):
    s = result["study"]
    out = [f"# Stability study: {s}\n", _prov_md(result), "## Checks\n", _checks_md(result)]
    if s == "cfl":
        out.append("## Largest stable CFL factor\n")
        out.append("| scene | integrator | largest stable C | first unstable C | loader limit | "
                   "notes |\n|---|---|---|---|---|---|\n")
        for c in result["cases"]:
            out.append(f"| {c['scene']} | {c['integrator']} | {fmt(c['largest_stable'])}"
                       f"{' (the limit)' if c['limited_by_range'] else ''} | "
                       f"{fmt(c['first_unstable'])} | {fmt(c['loader_limit'])} | "
                       f"{'; '.join(c['notes'])} |\n")
        out.append("\nStable: complete (no watchdog stop), energy-balance error below the "
                   "bound, time-step disorder (D of the final arrangement against the "
                   "reference run's, soil away from the pad) below the bound. The absolute "
                   "disorder (against the initial lattice) is reported, not asserted.\n")
        out.append("\n## Runs\n\n| scene | integrator | C | outcome | stable | energy error | "
                   "time-step disorder (far, RMS) | (far, p99) | disorder vs lattice (far, RMS) | "
                   "vs lattice (all soil) | far: mean plastic strain | far: yielded (> 0.1 %) | "
                   "clumped | min pair / dp | dt / CFL limit (median) | "
                   "steps | peak force (N) | max depth (mm) | wall (s) |\n|" + "---|" * 19 + "\n")
        for c in result["cases"]:
            rows = [c["reference"]] + sorted(c["runs"], key=lambda r: r["cfl_number"])
            for r in rows:
                b = (r.get("bodies") or [{}])[0]
                ref = " (reference)" if r is c["reference"] else ""
                out.append(
                    f"| {os.path.basename(c['scene'])} | {r['integrator']} | {fmt(r['cfl_number'])}{ref} | "
                    f"{r['outcome']} | {fmt(r.get('stable'))} | {fmt(r.get('energy_balance_error'))} | "
                    f"{fmt(r.get('step_disorder_far_rms'))} | {fmt(r.get('step_disorder_far_p99'))} | "
                    f"{fmt(r.get('disorder_far_rms'))} | "
                    f"{fmt(r.get('disorder_all_rms'))} | {fmt(r.get('plastic_strain_far_mean'))} | "
                    f"{fmt(r.get('yielded_fraction_far'))} | {fmt(r.get('clumped_count'))} | "
                    f"{fmt(r.get('min_pair_distance_dp'))} | "
                    f"{fmt(r.get('dt_over_cfl_limit_median'))} | {fmt(r.get('steps'))} | "
                    f"{fmt(b.get('peak_axial_force_n'))} | "
                    f"{fmt(b['max_penetration_depth_m'] * 1e3) if b.get('max_penetration_depth_m') is not None else '-'} | "
                    f"{fmt(r.get('wall_seconds'))} |\n")
    elif s == "bed":
        r = result["run"]
        out.append("## Settled bed\n\n")
        out.append(f"Scene {result['scene']}: dp {fmt(r['dp_m'])} m, settling "
                   f"{fmt(result['settling_s'])} s, then {fmt(result['end_time_s'])} s; "
                   f"{fmt(r.get('particles'))} particles ({fmt(r.get('particles_soil'))} soil), "
                   f"{fmt(r.get('steps'))} steps, {fmt(r.get('wall_seconds'))} s wall.\n\n")
        if "snapshots" in result:
            out.append(f"- top layer: {result['top_layer_particles']} particles; largest "
                       f"|z - z0| since generation {fmt(result['drift_max_abs_m'])} m "
                       f"({fmt(result['drift_max_abs_m'] / r['dp_m'])} dp), final mean "
                       f"{fmt(result['drift_final_mean_m'])} m; since release (snapshot at "
                       f"t = {fmt(result['release_snapshot_time_s'])} s) "
                       f"{fmt(result['drift_since_release_max_abs_m'])} m, final mean "
                       f"{fmt(result['drift_since_release_final_mean_m'])} m\n")
            out.append(f"- largest speed: settling {fmt(result['max_speed_settling_m_s'])} m/s, "
                       f"after release {fmt(result['max_speed_after_release_m_s'])} m/s, last "
                       f"tenth of the run {fmt(result['max_speed_last_tenth_m_s'])} m/s\n")
            out.append(f"- energy-balance error {fmt(r.get('energy_balance_error'))}\n\n")
            out.append("| t (s) | step | max \\|dz\\| (m) | mean dz (m) | max \\|dz\\| since release (m) "
                       "| max soil speed (m/s) |\n|---|---|---|---|---|---|\n")
            for h in result["snapshots"]:
                out.append(f"| {fmt(h['time_s'])} | {h['step']} | {fmt(h['drift_max_abs_m'])} | "
                           f"{fmt(h['drift_mean_m'])} | {fmt(h.get('drift_since_release_max_abs_m'))} | "
                           f"{fmt(h['max_soil_speed_m_s'])} |\n")
    elif s == "impact":
        out.append("## Impacts\n\n| scene | v0 (m/s) | mass (kg) | outcome | energy error | "
                   "peak force (N) | at (ms) | max depth (mm) | at (ms) | final depth (mm) | "
                   "max speed (m/s) | disorder (far, RMS) | clumped | steps | particles | "
                   "wall (s) |\n|" + "---|" * 16 + "\n")
        for r in result["cases"]:
            b = (r.get("bodies") or [{}])[0]
            ms = (lambda x: fmt(x * 1e3) if x is not None else "-")
            out.append(f"| {r['label']} | {fmt(r.get('speed_m_s'))} | {fmt(r.get('mass_kg'))} | "
                       f"{r['outcome']} | {fmt(r.get('energy_balance_error'))} | "
                       f"{fmt(b.get('peak_axial_force_n'))} | {ms(b.get('peak_axial_force_time_s'))} | "
                       f"{ms(b.get('max_penetration_depth_m'))} | "
                       f"{ms(b.get('max_penetration_depth_time_s'))} | "
                       f"{ms(b.get('final_penetration_depth_m'))} | {fmt(r.get('max_speed_m_s'))} | "
                       f"{fmt(r.get('disorder_far_rms'))} | {fmt(r.get('clumped_count'))} | "
                       f"{fmt(r.get('steps'))} | {fmt(r.get('particles'))} | "
                       f"{fmt(r.get('wall_seconds'))} |\n")
    elif s == "tension":
        out.append("## Tension, with and without artificial stress\n\n| run | epsilon | outcome | "
                   "energy error | clumped (final) | clumped fraction (final) | min pair / dp "
                   "(final) | max clumped fraction | min pair / dp (any snapshot) | tensile "
                   "fraction (max) | max mean stress (kPa) | wall (s) |\n|" + "---|" * 12 + "\n")
        for r in result["cases"]:
            kpa = r.get("max_mean_stress_pa")
            out.append(f"| {r['label']} | {fmt(r['epsilon'])} | {r['outcome']} | "
                       f"{fmt(r.get('energy_balance_error'))} | {fmt(r.get('final_clumped_count'))} | "
                       f"{fmt(r.get('final_clumped_fraction'))} | "
                       f"{fmt(r.get('final_min_pair_distance_dp'))} | "
                       f"{fmt(r.get('max_clumped_fraction'))} | {fmt(r.get('min_min_pair_distance_dp'))} | "
                       f"{fmt(r.get('max_tensile_principal_fraction'))} | "
                       f"{fmt(kpa / 1e3 if kpa is not None else None)} | {fmt(r.get('wall_seconds'))} |\n")
        for r in result["cases"]:
            w = r.get("final_clumped_where")
            if w and w["count"]:
                out.append(f"\nepsilon {fmt(r['epsilon'])}: the {w['count']} clumped particles of "
                           f"the final snapshot started in soil layers (1 = top) "
                           + ", ".join(f"{k}: {v}" for k, v in sorted(w["layers"].items()))
                           + f"; {w['under_a_body']} of them under the pad.\n")
        for r in result["cases"]:
            out.append(f"\n### epsilon = {fmt(r['epsilon'])}: over time\n\n| t (ms) | clumped | "
                       "fraction | min pair / dp | tensile principal | tensile mean | max mean "
                       "stress (kPa) |\n|---|---|---|---|---|---|---|\n")
            for h in r.get("snapshots", []):
                out.append(f"| {fmt(h['time_s'] * 1e3)} | {h['clumped_count']} | "
                           f"{fmt(h['clumped_fraction'])} | {fmt(h['min_pair_distance_dp'])} | "
                           f"{fmt(h['tensile_principal_fraction'])} | {fmt(h['tensile_mean_fraction'])} | "
                           f"{fmt(h['max_mean_stress_pa'] / 1e3)} |\n")
    return "".join(out)
