"""The model-form table of issue 17 (validation/MODEL-FORM.md): one row per run directory of a
folder (its summary.json and timeseries.csv), for comparing model choices on the same case.

Per run: the peak axial force (every step, and of its 0.5 ms and 1 ms moving averages) and its
time; the maximum penetration depth H = z_surface - z_lowest (SPEC 3) and its time; the
vertical velocity at the end (positive: rebounding) and why the run stopped; the energy terms at
the end (plastic, viscous, elastic) and the balance residual, each as its change since the
release (the first row at impact time >= 0: a settled run's rows before it are the settling), as
fractions of the body's kinetic energy KE_0 at the release. For a boundary treatment that stores no energy
in its particles (every one but constitutive_points) the residual is the boundary's net work
(data/scenes/README.md, `boundary_treatment`), not only integration error.

    /usr/bin/python3 -m validation.analysis.treatment_table DIR [--markdown]
"""

import argparse
import csv
import json
import os
import sys

_ENERGY = ("plastic_dissipated_j", "viscous_dissipated_j", "elastic_j", "energy_balance_error_j")


def _timeseries(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    if len(rows) < 2:
        raise ValueError(f"{path}: no data rows")
    header = rows[0]
    t = header.index("time_s")
    release = next((r for r in rows[1:] if float(r[t]) >= 0.0), None)
    if release is None:
        raise ValueError(f"{path}: no row at impact time >= 0 (the run never released its body)")
    return header, release, rows[-1]


def row_of(run_dir):
    """The table row of one run directory (a dict), or raises ValueError naming the file."""
    summary_path = os.path.join(run_dir, "summary.json")
    with open(summary_path) as f:
        s = json.load(f)
    try:
        b = s["bodies"][0]
    except (KeyError, IndexError) as e:
        raise ValueError(f"{summary_path}: no bodies[0]") from e
    header, first, last = _timeseries(os.path.join(run_dir, "timeseries.csv"))

    def col(row, name):
        return float(row[header.index(name)])

    ke0 = col(first, "kinetic_bodies_j")
    out = {
        "run": os.path.basename(os.path.normpath(run_dir)),
        "peak_force_n": b["peak_axial_force_n"],
        "peak_force_time_ms": 1e3 * b["peak_axial_force_time_s"],
        "peak_force_avg_0.5ms_n": b.get("peak_axial_force_average_0.5ms_n"),
        "peak_force_avg_1ms_n": b.get("peak_axial_force_average_1ms_n"),
        "max_depth_mm": 1e3 * b["max_penetration_depth_m"],
        "max_depth_time_ms": 1e3 * b["max_penetration_depth_time_s"],
        "final_velocity_z_m_s": b["final_velocity_z_m_s"],
        "end_time_ms": 1e3 * col(last, "time_s"),
        "stop_reason": s.get("stop_reason", "?"),
        "ke0_j": ke0,
    }
    # The peak's split by term (summary.json peak_axial_force_parts_n; runs before it: None).
    parts = b.get("peak_axial_force_parts_n")
    for term in ("viscosity", "artificial_stress"):
        share = parts[term] / b["peak_axial_force_n"] if parts and b["peak_axial_force_n"] else None
        out[f"peak_{term}_share"] = share
    for name in _ENERGY:
        change = col(last, name) - col(first, name)
        out[name.replace("_j", "_fraction")] = change / ke0 if ke0 > 0 else float("nan")
    return out


def table(folder):
    dirs = sorted(d for d in os.listdir(folder) if os.path.isfile(os.path.join(folder, d, "summary.json")))
    if not dirs:
        raise ValueError(f"{folder}: no run directory (a folder with summary.json)")
    return [row_of(os.path.join(folder, d)) for d in dirs]


def markdown(rows):
    lines = ["| run | peak F_z (N) | at (ms) | 0.5 / 1 ms averages (N) | max H (mm) | at (ms) | v_z at the end (m/s) "
             "| stop, at (ms) | plastic | viscous | elastic | residual | viscosity / AS share of the peak |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]

    def share(x):
        return "–" if x is None else f"{x:+.1%}"

    for r in rows:
        lines.append(
            f"| `{r['run']}` | {r['peak_force_n']:.0f} | {r['peak_force_time_ms']:.2f} | "
            f"{r['peak_force_avg_0.5ms_n']:.0f} / {r['peak_force_avg_1ms_n']:.0f} | {r['max_depth_mm']:.2f} | "
            f"{r['max_depth_time_ms']:.1f} | {r['final_velocity_z_m_s']:+.3f} | {r['stop_reason']}, "
            f"{r['end_time_ms']:.1f} | {r['plastic_dissipated_fraction']:.1%} | {r['viscous_dissipated_fraction']:.1%} | "
            f"{r['elastic_fraction']:.1%} | {r['energy_balance_error_fraction']:+.1%} | "
            f"{share(r['peak_viscosity_share'])} / {share(r['peak_artificial_stress_share'])} |")
    return "\n".join(lines)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("folder")
    p.add_argument("--json", action="store_true", help="rows as JSON instead of a markdown table")
    a = p.parse_args(argv)
    try:
        rows = table(a.folder)
    except (OSError, ValueError, KeyError) as e:
        print(f"treatment_table: {e}", file=sys.stderr)
        return 2
    print(json.dumps(rows, indent=1) if a.json else markdown(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
