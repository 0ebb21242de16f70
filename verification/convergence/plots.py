"""Figures (matplotlib, Agg backend): the paper's Fig. 5 style.

  <ladder>_<quantity>.png   value against particle spacing with the Richardson-extrapolated value,
                            the GCI band of the finest level and the least-squares power law;
                            beside it |f - f_ext| against dp on log axes (the observed order as a
                            slope). For sensitivity ladders: value per level with the relative
                            change against the reference level.
  <ladder>_histories.png    time histories of penetration depth and axial force of every level
                            (paper Fig. 5a/5b: "time histories of penetration depth").
"""

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from . import results, studyfile  # noqa: E402

_SCALE = {"m": (1000.0, "mm"), "N": (1.0, "N"), "s": (1000.0, "ms")}


_NAMES = {"peak_axial_force_n": "peak axial force",
          "max_penetration_depth_m": "max. penetration depth",
          "max_displacement_from_start_m": "max. H = Z0 - Z",
          "final_penetration_depth_m": "final penetration depth",
          "peak_axial_force_time_s": "time of the peak axial force",
          "max_penetration_depth_time_s": "time of the max. penetration depth"}


def _qlabel(q):
    unit = studyfile.QUANTITIES[q][0]
    factor, shown = _SCALE.get(unit, (1.0, unit))
    return factor, f"{_NAMES.get(q, q)} ({shown})"


def _log_axes(ax):
    """Plain numbers (not 2 x 10^0) on the logarithmic spacing axis."""
    from matplotlib.ticker import ScalarFormatter
    fmt = ScalarFormatter()
    fmt.set_scientific(False)
    ax.xaxis.set_major_formatter(fmt)
    ax.xaxis.set_minor_formatter(ScalarFormatter())


def plot_refinement(ref, q, title, path, h_factor=1000.0, h_label="particle spacing dp (mm)"):
    """Fig. 5-style: f(h) with f_ext, the GCI band and the fitted power law; |f - f_ext|(h)."""
    factor, ylabel = _qlabel(q)
    lv = ref.get("levels") or []
    if not lv:
        return None
    h = [x["h"] * h_factor for x in lv]
    f = [x["f"] * factor for x in lv]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    ax = axes[0]
    ax.plot(h, f, "o-", color="C0", label="runs")
    ext = ref.get("extrapolated")
    fin = ref.get("finest") or {}
    fit = ref.get("fit") or {}
    if fit.get("f0") is not None and fit.get("order") is not None:
        hh = [max(h) * i / 100.0 for i in range(101)]
        ff = [(fit["f0"] + fit["C"] * (x / h_factor) ** fit["order"]) * factor for x in hh]
        ax.plot(hh, ff, ":", color="C2",
                label=f"least squares f0 + C h^p, p = {fit['order']:.2f}")
    if ext is not None:
        ax.axhline(ext * factor, color="C3", ls="--", lw=1)
        ax.plot([0.0], [ext * factor], "*", color="C3", ms=12,
                label=f"Richardson f_ext = {ext * factor:.4g}")
    gci = fin.get("gci_fine21")
    if gci is not None and f:
        band = abs(f[0]) * gci
        ax.errorbar([h[0]], [f[0]], yerr=[[band], [band]], fmt="none", ecolor="C1", capsize=6,
                    lw=2, label=f"GCI_fine = {100 * gci:.3g} %")
    ax.set_xlim(left=0.0)
    ax.set_xlabel(h_label)
    ax.set_ylabel(ylabel)
    p = fin.get("order")
    conv = fin.get("convergence", ref.get("note", ""))
    ax.set_title(f"{title}\n{conv}" + (f", p = {p:.2f}" if p is not None else ""), fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)

    ax = axes[1]
    if ext is not None:
        err = [abs(fi / factor - ext) / abs(ext) for fi in f]
        pts = [(hi, e) for hi, e in zip(h, err) if e > 0]
        if pts:
            ax.loglog([x for x, _ in pts], [e for _, e in pts], "o-", color="C0",
                      label="|f - f_ext| / |f_ext|")
            if p is not None and p > 0:
                h0, e0 = pts[0]
                hs = [min(h), max(h)]
                ax.loglog(hs, [e0 * (x / h0) ** p for x in hs], "--", color="C3",
                          label=f"slope p = {p:.2f}")
                for slope, style in ((1.0, ":"), (2.0, "-.")):
                    ax.loglog(hs, [e0 * (x / h0) ** slope for x in hs], style, color="0.5",
                              lw=0.8, label=f"slope {slope:g}")
            _log_axes(ax)
        ax.set_xlabel(h_label)
        ax.set_ylabel("relative error against f_ext")
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    else:
        diffs = [abs(f[i + 1] - f[i]) for i in range(len(f) - 1)]
        mids = [math.sqrt(h[i] * h[i + 1]) for i in range(len(f) - 1)]
        pts = [(m, d) for m, d in zip(mids, diffs) if d > 0]
        if pts:
            ax.loglog([m for m, _ in pts], [d for _, d in pts], "o-",
                      label="|f(h_i+1) - f(h_i)|")
        ax.set_xlabel(h_label)
        ax.set_ylabel("difference between successive levels")
        ax.set_title("no extrapolation (not converging)", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_crossed(per_value, q, title, path):
    """Crossed ladder: f(dp) for every value, with each value's extrapolation."""
    factor, ylabel = _qlabel(q)
    fig, ax = plt.subplots(figsize=(6.5, 4.4))
    for i, (v, ref) in enumerate(per_value.items()):
        lv = ref.get("levels") or []
        if not lv:
            continue
        color = f"C{i % 10}"
        ax.plot([x["h"] * 1000 for x in lv], [x["f"] * factor for x in lv], "o-", color=color,
                label=f"{v}" + (f": p = {ref['order']:.2f}" if ref.get("order") is not None
                                else ""))
        if ref.get("extrapolated") is not None:
            ax.plot([0.0], [ref["extrapolated"] * factor], "*", color=color, ms=10)
    ax.set_xlim(left=0.0)
    ax.set_xlabel("particle spacing dp (mm)")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_sensitivity(sens, q, ladder, title, path):
    factor, ylabel = _qlabel(q)
    levels = sens["levels"]
    fig, ax = plt.subplots(figsize=(6.5, 4.4))
    labels = [results._key_text(lv["value"]) for lv in levels]
    numeric = ladder.kind in ("smoothing_length_ratio", "cfl_number", "particle_spacing")
    if ladder.kind == "bed_size":
        xs = [lv["value"][0] for lv in levels]
        depths = {lv["value"][2] for lv in levels}
        widths = {lv["value"][0] for lv in levels}
        if len(widths) == 1 and len(depths) > 1:
            xs = [lv["value"][2] for lv in levels]
            xlabel = "bed depth (m)"
        elif len(depths) > 1:
            xlabel = "bed width (m); labels: x by y by z"
        else:
            xlabel = "bed width (m)"
        numeric = True
    elif numeric:
        xs = [lv["value"] for lv in levels]
        xlabel = ladder.key or ladder.kind
    else:
        xs = list(range(len(levels)))
        xlabel = ladder.kind
    order = sorted(range(len(xs)), key=lambda i: xs[i])
    ax.plot([xs[i] for i in order], [levels[i]["f"] * factor for i in order], "o-")
    for i in range(len(levels)):
        rel = levels[i]["relative_change"]
        ax.annotate(f"{labels[i]}\n{100 * rel:+.2f} %" if rel is not None else labels[i],
                    (xs[i], levels[i]["f"] * factor), textcoords="offset points",
                    xytext=(0, 8), ha="center", fontsize=7)
    if not numeric:
        ax.set_xticks(xs)
        ax.set_xticklabels(labels, rotation=15)
    ref = sens["reference_index"]
    ax.plot([xs[ref]], [levels[ref]["f"] * factor], "s", color="C3", ms=9, mfc="none",
            label="reference level")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_histories(levels_rows, body, title, path):
    """Penetration depth and axial force against time for each level (paper Fig. 5)."""
    cols = ["time_s", f"{body}_penetration_depth_m", f"{body}_axial_force_n"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    drawn = 0
    for i, (label, row) in enumerate(levels_rows):
        if row["state"] != "complete":
            continue
        try:
            ts = results.read_timeseries(row["run_dir"], cols)
        except (OSError, StopIteration, ValueError):
            continue
        if "time_s" not in ts:
            continue
        t = [x * 1000 for x in ts["time_s"]]
        if cols[1] in ts:
            axes[0].plot(t, [x * 1000 for x in ts[cols[1]]], label=label, color=f"C{i % 10}")
        if cols[2] in ts:
            axes[1].plot(t, ts[cols[2]], label=label, color=f"C{i % 10}", lw=0.8)
        drawn += 1
    if not drawn:
        plt.close(fig)
        return None
    axes[0].set_xlabel("time since release (ms)")
    axes[0].set_ylabel("penetration depth z_surface - z_lowest (mm)")
    axes[1].set_xlabel("time since release (ms)")
    axes[1].set_ylabel("axial force (N)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_pareto(points, front, cost_label, error_label, tolerance, title, path):
    """All runs in (cost, error), the non-dominated front as a staircase, the tolerance."""
    fig, ax = plt.subplots(figsize=(7.5, 5))
    xs = [p["cost"] for p in points]
    ys = [max(p["error"], 1e-6) for p in points]
    ax.scatter(xs, ys, color="0.6", s=18, label="runs")
    fx = [p["cost"] for p in front]
    fy = [max(p["error"], 1e-6) for p in front]
    if front:
        ax.step(fx, fy, where="post", color="C3", lw=1.2)
        ax.scatter(fx, fy, color="C3", s=30, zorder=3, label="Pareto front")
        for p in front:
            ax.annotate(p["label"], (p["cost"], max(p["error"], 1e-6)),
                        textcoords="offset points", xytext=(4, 4), fontsize=6)
    if tolerance is not None:
        ax.axhline(tolerance, color="C2", ls="--", label=f"tolerance {tolerance:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(cost_label)
    ax.set_ylabel(error_label)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def draw_all(study, plan, analysis, out_dir):
    """Every figure of a study's analysis into out_dir; returns the paths written."""
    os.makedirs(out_dir, exist_ok=True)
    written = []
    body = study.body
    for ld in study.ladders:
        la = analysis["ladders"][ld.name]
        for q in study.quantities:
            qa = la["quantities"][q]
            base = os.path.join(out_dir, f"{ld.name}_{q}.png")
            title = f"{study.name}: ladder '{ld.name}' ({ld.kind})"
            if "refinement" in qa and qa["refinement"].get("levels"):
                if ld.kind == "cfl_number":
                    p = plot_refinement(qa["refinement"], q, title, base, h_factor=1.0,
                                        h_label="CFL number")
                else:
                    p = plot_refinement(qa["refinement"], q, title, base)
            elif "refinement_per_value" in qa:
                p = plot_crossed(qa["refinement_per_value"], q, title, base)
                for dp, sens in (qa.get("sensitivity_per_spacing") or {}).items():
                    sp = os.path.join(out_dir, f"{ld.name}_{q}_dp-{float(dp) * 1000:g}mm.png")
                    r = plot_sensitivity(sens, q, ld, title + f" at dp = {float(dp) * 1000:g} mm",
                                         sp)
                    if r:
                        written.append(r)
            elif "sensitivity" in qa:
                p = plot_sensitivity(qa["sensitivity"], q, ld, title, base)
            else:
                p = None
            if p:
                written.append(p)
        # Time histories (paper Fig. 5) of the spacing and bed-size ladders, and of any
        # non-crossed ladder.
        if not ld.spacings:
            rows = analysis["runs"]
            lr = [(lv.run.label, rows[lv.run.label]) for lv in plan.levels[ld.name]]
            bname = body
            if bname is None:
                bname = next((r.get("body") for _, r in lr if r.get("body")), None)
            if bname:
                p = plot_histories(lr, bname, f"{study.name}: ladder '{ld.name}' ({ld.kind})",
                                   os.path.join(out_dir, f"{ld.name}_histories.png"))
                if p:
                    written.append(p)
    return written
