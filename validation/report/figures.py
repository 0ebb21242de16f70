"""The report's figures, drawn headless (matplotlib Agg) from results.json (validation/study) and
the files beside it (inputs.StudyFiles: the runs' time series, theory histories, plate-sinkage
samples). Each function returns a Figure record (path, caption, and notes naming the inputs
it was drawn without) or a gap (path None, reason: which input is missing and how to make
it): the report marks gaps, it never fails on them.

Time axes are the runs' time_s (0 at the release of the body, which starts above the bed, as
in the paper's Figs. 8-9); depths are H = z_surface - z_lowest (SPEC section 3) unless a
caption says otherwise.
"""

import dataclasses
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from validation.study import sinkage, stages  # noqa: E402

from .inputs import Missing  # noqa: E402

SET_STYLES = {0: "-", 1: "--", 2: ":", 3: "-."}


@dataclasses.dataclass
class Figure:
    key: str
    path: str          # None for a gap
    caption: str
    reason: str = ""   # why it is a gap
    notes: list = dataclasses.field(default_factory=list)   # inputs a drawn figure lacks

    @property
    def gap(self):
        return self.path is None


def _gap(key, caption, reason):
    return Figure(key=key, path=None, caption=caption, reason=reason)


def _save(fig, path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def _drawn(key, fig, path, caption, notes):
    """The Figure of a drawn figure; the inputs it lacks are named in its caption."""
    if notes:
        caption += " Drawn without (gaps): " + "; ".join(notes) + "."
    return Figure(key, _save(fig, path), caption, notes=list(notes))


def _complete(res, name):
    c = res["cases"].get(name) or {}
    return c.get("status", {}).get("state") == "complete" and c.get("row") is not None


def variant_label(case):
    """A matrix case's variant combination as 'axis=name, ...' (every axis, base variants
    included, in the study file's order); '' for a case outside a matrix."""
    v = (case or {}).get("variant") or {}
    return ", ".join(f"{a}={n}" for a, n in v.items())


def has_variants(res):
    """Whether the study has a matrix: some case carries a non-empty variant."""
    return any((c or {}).get("variant") for c in res["cases"].values())


def _variant_index(res):
    """{variant label: k}, in the order the combinations first appear among the cases: the
    colour C{k} and marker of that combination in every figure."""
    out = {}
    for c in res["cases"].values():
        out.setdefault(variant_label(c), len(out))
    return out


VARIANT_MARKERS = "osD^v<>ph*"
BASE_STYLES = ("-", "--", "-.", (0, (5, 1, 1, 1, 1, 1)), (0, (8, 2)), (0, (3, 1, 1, 1)))
SET_FILLS = ("full", "none", "top", "bottom", "left", "right")


def _series_styles(res, names):
    """{name: (colour, line style)} for a matrix study's curves: the colour is the variant
    combination's, the line style the base case's (in the order of names)."""
    vidx = _variant_index(res)
    bases = {}
    out = {}
    for n in names:
        c = res["cases"][n]
        b = bases.setdefault(c.get("base_case") or n, len(bases))
        out[n] = (f"C{vidx[variant_label(c)] % 10}", BASE_STYLES[b % len(BASE_STYLES)])
    return out


VARIANT_STYLE_NOTE = (" Each run is labelled by its case name (base case--variants): colour = "
                      "the variant combination, line style = the base case.")


def _label(res, name):
    if has_variants(res):
        return name
    i = res["cases"][name]["inputs"]
    return f"{i['velocity_m_s']:g} m/s, {i['mass_kg']:g} kg"


def histories(files, out_dir, group):
    """Axial force and penetration depth against time for a group (paper Figs. 8, 9)."""
    res = files.res
    names = res["groups"].get(group) or []
    what = {"by_velocity": ("landing velocities", "8", "mass"),
            "by_mass": ("footpad masses", "9", "velocity")}[group]
    ref = (f"{res['groups']['reference_mass_kg']:g} kg" if group == "by_velocity"
           else f"{res['groups']['reference_velocity_m_s']:g} m/s")
    caption = (f"Axial force (a) and penetration depth H = z_surface - z_lowest (b) for different "
               f"{what[0]} at {what[2]} {ref} (the paper's Fig. {what[1]}); dotted: the paper's "
               "Z0 - Z (includes the air gap).")
    key = f"histories_{group}"
    have = [n for n in names if _complete(res, n)]
    if not have:
        return _gap(key, caption, "no complete run in this group" if names else
                    "the study has no case in this group")
    series, notes = {}, []
    for n in have:
        try:
            series[n] = files.series(n)
        except Missing as err:
            notes.append(str(err))
    if not series:
        return _gap(key, caption, "; ".join(notes))
    styles = {}
    if has_variants(res):
        styles = _series_styles(res, list(series))
        caption += VARIANT_STYLE_NOTE
    fig, ax = plt.subplots(1, 2, constrained_layout=True, figsize=(12, 4.2))
    for n, (ts, body) in series.items():
        b = ts.body(body)
        t = b["time"] * 1e3
        style = {"color": styles[n][0], "ls": styles[n][1]} if n in styles else {}
        line, = ax[0].plot(t, b["axial_force"], lw=1, label=_label(res, n), **style)
        ax[1].plot(t, b["depth"] * 1e3, lw=1.3, color=line.get_color(), label=_label(res, n),
                   ls=style.get("ls", "-"))
        ax[1].plot(t, b["displacement"] * 1e3, lw=0.8, ls=":", color=line.get_color())
    ax[0].set(xlabel="time (ms)", ylabel="axial force (N)", title="(a) axial force")
    ax[1].set(xlabel="time (ms)", ylabel="depth (mm)", title="(b) penetration depth")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=6 if styles else 8)
    missing = [n for n in names if n not in have]
    if missing:
        caption += " Missing runs (gaps): " + ", ".join(missing) + "."
    return _drawn(key, fig, os.path.join(out_dir, f"{key}.png"), caption, notes)


def comparison(files, out_dir, vary):
    """Peak force and maximum depth against v or m beside the theory curves, with relative
    differences (the paper's Fig. 6)."""
    res = files.res
    group = "by_velocity" if vary == "velocity" else "by_mass"
    names = [n for n in (res["groups"].get(group) or [])]
    xkey, xlabel = (("velocity_m_s", "landing velocity v0 (m/s)") if vary == "velocity"
                    else ("mass_kg", "footpad mass m (kg)"))
    key = f"comparison_{vary}"
    caption = (f"Peak axial force (a) and maximum penetration depth (b) against {xlabel.split(' (')[0]}: "
               "SPH (points) and the two-stage theory's stage-1 maximum (curves, one per Bekker set; "
               "sph-theory impact); (c, d) relative differences (SPH - theory)/theory at the cases "
               "(the paper's Fig. 6).")
    curves = res.get("curves") or {}
    have = [n for n in names if _complete(res, n)]
    if not have and not any(((e or {}).get(vary) or {}).get("rows") for e in curves.values()):
        return _gap(key, caption, "no complete run and no theory curve in this group")
    fig, ax = plt.subplots(2, 2, constrained_layout=True, figsize=(12, 7.5), sharex="col",
                           gridspec_kw={"height_ratios": [2.2, 1]})
    for i, (sname, entry) in enumerate(curves.items()):
        c = (entry or {}).get(vary) or {}
        rows = c.get("rows")
        if not rows:
            continue
        x = [r["x"] for r in rows]
        ls = SET_STYLES.get(i, "-")
        ax[0, 0].plot(x, [r["max_force_n"] for r in rows], "k" + ls, lw=1,
                      label=f"theory, Bekker '{sname}'")
        ax[0, 1].plot(x, [r["max_depth_m"] * 1e3 for r in rows], "k" + ls, lw=1,
                      label=f"theory, Bekker '{sname}'")
    markers = "osD^v<>"
    if has_variants(res):
        _comparison_points_by_variant(res, have, xkey, ax)
        caption += (" SPH: one colour and marker per variant combination (legend of (a, b)); in "
                    "(c, d) the fill tells the Bekker set (legend of (c, d)).")
    for n in ([] if has_variants(res) else have):
        c = res["cases"][n]
        x = c["inputs"][xkey]
        row = c["row"]
        if row.get("peak_axial_force_n") is not None:
            ax[0, 0].plot(x, row["peak_axial_force_n"], "o", color="C0")
        if row.get("max_penetration_depth_m") is not None:
            ax[0, 1].plot(x, row["max_penetration_depth_m"] * 1e3, "o", color="C0")
        for i, (sname, cmp_) in enumerate((c.get("comparison") or {}).items()):
            m = markers[i % len(markers)]
            for j, k in ((0, "rel_diff_peak_force"), (1, "rel_diff_max_depth")):
                v = cmp_.get(k)
                if v is not None:
                    ax[1, j].plot(x, 100 * v, m, color=f"C{i + 1}",
                                  label=f"vs '{sname}'" if n == have[0] else None)
    if not has_variants(res):
        ax[0, 0].plot([], [], "o", color="C0", label="SPH")
        ax[0, 1].plot([], [], "o", color="C0", label="SPH")
    ax[0, 0].set(ylabel="peak axial force (N)", title="(a) peak axial force")
    ax[0, 1].set(ylabel="max penetration depth (mm)", title="(b) maximum penetration depth")
    ax[1, 0].set(xlabel=xlabel, ylabel="(SPH - theory)/theory (%)", title="(c)")
    ax[1, 1].set(xlabel=xlabel, ylabel="(SPH - theory)/theory (%)", title="(d)")
    for a in ax.flat:
        a.grid(alpha=0.3)
    for a in ax[1]:
        a.axhline(0, color="k", lw=0.6)
        a.axhspan(-15, 15, color="0.9", zorder=0)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=8)
    for a in ax[0]:
        a.legend(fontsize=7 if has_variants(res) else 8)
    missing = [n for n in names if n not in have]
    if missing:
        caption += " Missing runs (gaps): " + ", ".join(missing) + "."
    caption += " Grey band: +-15 % (the paper's stated agreement)."
    return Figure(key, _save(fig, os.path.join(out_dir, f"{key}.png")), caption)


def _comparison_points_by_variant(res, have, xkey, ax):
    """The SPH points of comparison() for a matrix study: one series (colour, marker, legend
    entry: the variant label) per variant combination; in the relative-difference panels the
    same colour and marker, the fill telling the Bekker set."""
    vidx = _variant_index(res)

    def style(k):
        return {"color": f"C{k % 10}", "marker": VARIANT_MARKERS[k % len(VARIANT_MARKERS)],
                "ls": "none"}
    present = sorted({vidx[variant_label(res["cases"][n])] for n in have})
    names = {k: vl for vl, k in vidx.items()}
    for k in present:       # the legend: the combinations drawn, in the study's order
        for a in ax[0]:
            a.plot([], [], label=names[k] or "(no variant)", **style(k))
    sets = {}
    for n in have:
        c = res["cases"][n]
        style_n = style(vidx[variant_label(c)])
        x = c["inputs"][xkey]
        row = c["row"]
        if row.get("peak_axial_force_n") is not None:
            ax[0, 0].plot(x, row["peak_axial_force_n"], **style_n)
        if row.get("max_penetration_depth_m") is not None:
            ax[0, 1].plot(x, row["max_penetration_depth_m"] * 1e3, **style_n)
        for sname, cmp_ in (c.get("comparison") or {}).items():
            fill = SET_FILLS[sets.setdefault(sname, len(sets)) % len(SET_FILLS)]
            for j, key in ((0, "rel_diff_peak_force"), (1, "rel_diff_max_depth")):
                v = cmp_.get(key)
                if v is not None:
                    ax[1, j].plot(x, 100 * v, fillstyle=fill, **style_n)
    for sname, i in sets.items():
        for j in (0, 1):
            ax[1, j].plot([], [], "o", color="k", ls="none",
                          fillstyle=SET_FILLS[i % len(SET_FILLS)], label=f"vs '{sname}'")


def plate_sinkage(files, out_dir):
    """p(z) of the plate-sinkage run, the fit window and the fitted law."""
    res = files.res
    fit = res.get("fit") or {}
    key = "plate_sinkage"
    caption = ("Plate sinkage: pressure p = F_axial/(pi b^2) against sinkage z = z_surface - "
               "z_lowest of the footpad pushed down at constant speed (grey: every row; blue: the "
               "fit samples); red: the fitted Bekker law p = k_eq z^n over the window (dashed "
               "outside it); black dashed: the Apollo-set law for the same b; coloured: the "
               "study's other plate-sinkage runs, if any (e.g. a plate-speed check).")
    if fit.get("status") in (None, "none"):
        return _gap(key, caption, "the study has no plate-sinkage fit")
    if not fit.get("all_csv"):
        return _gap(key, caption, fit.get("reason") or "no plate-sinkage samples")
    try:
        za, pa = sinkage.read_csv(files.plate_samples(fit["all_csv"],
                                                      "the plate's pressure-sinkage samples"))
        zf, pf = sinkage.read_csv(files.plate_samples(fit.get("fit_csv"),
                                                      "the plate's fit-window samples"))
    except Missing as err:
        return _gap(key, caption, str(err))
    notes = []
    d = {"z_m": za, "p_pa": pa}
    dfit = {"z_m": zf, "p_pa": pf}
    fig, ax = plt.subplots(1, 2, constrained_layout=True, figsize=(12, 4.5))
    for a, loglog in ((ax[0], False), (ax[1], True)):
        a.plot(d["z_m"] * 1e3, d["p_pa"] / 1e3, color="0.6", lw=0.8, label="SPH, all rows")
        a.plot(dfit["z_m"] * 1e3, dfit["p_pa"] / 1e3, ".", ms=2.5, color="C0",
               label="fit samples")
        z = np.linspace(max(1e-4, float(np.min(d["z_m"][d["z_m"] > 0]))), float(d["z_m"].max()),
                        300)
        f = fit.get("fit")
        if f:
            k, n = f["k_eq_n_per_m_pow_n_plus_2"], f["exponent_n"]
            lo, hi = fit["window_m"]
            inside = (z >= lo) & (z <= hi)
            a.plot(z[inside] * 1e3, k * z[inside] ** n / 1e3, "r-", lw=1.5,
                   label=f"fit: k_eq = {k:.4g}, n = {n:.3f}")
            a.plot(z * 1e3, k * z ** n / 1e3, "r--", lw=0.8)
            a.axvspan(lo * 1e3, hi * 1e3, color="C0", alpha=0.06)
        for sname, s in _apollo_like(res):
            b = fit.get("radius_m") or 0.0415
            keq = s["k_c"] / b + s["k_phi"]
            a.plot(z * 1e3, keq * z ** s["n"] / 1e3, "k--", lw=0.8,
                   label=f"Bekker '{sname}' (k_eq = {keq:.4g})")
        for n, c in res["cases"].items():   # other plate-sinkage runs (e.g. a rate check)
            if c.get("role") != "plate_sinkage" or n == fit.get("case") or not _complete(res, n):
                continue
            try:
                ts, body = files.series(n)
            except Missing as err:
                if not loglog:
                    notes.append(str(err))
                continue
            bb = ts.body(body)
            below = bb["depth"] > 0
            r = 0.5 * c["inputs"]["diameter_m"]
            a.plot(bb["depth"][below] * 1e3, bb["axial_force"][below] / (np.pi * r * r) / 1e3,
                   lw=0.8, label=f"SPH {n} ({c['inputs']['velocity_m_s']:g} m/s)")
        a.set(xlabel="sinkage z (mm)", ylabel="pressure p (kPa)")
        if loglog:
            a.set_xscale("log")
            a.set_yscale("log")
            a.set_title("log-log")
        a.grid(alpha=0.3, which="both")
    ax[0].legend(fontsize=8)
    return _drawn(key, fig, os.path.join(out_dir, f"{key}.png"), caption, notes)


def _apollo_like(res):
    """(name, {k_c, k_phi, n}) of the non-fitted Bekker sets, from any case's theory JSON."""
    out = []
    for s in res.get("bekker_sets") or []:
        if s.get("fitted"):
            continue
        for c in res["cases"].values():
            b = ((c.get("theory") or {}).get(s["name"]) or {}).get("bekker")
            if b:
                out.append((s["name"], {"k_c": b["k_c_n_per_m_pow_n_plus_1"],
                                        "k_phi": b["k_phi_n_per_m_pow_n_plus_2"],
                                        "n": b["exponent_n"]}))
                break
    return out


def _theory_curves(files, c, name, notes):
    """[(set name, histories)] of a case's theory; the missing ones noted."""
    out = []
    for sname, th in (c.get("theory") or {}).items():
        try:
            out.append((sname, files.theory_histories(th, name, sname)))
        except Missing as err:
            notes.append(str(err))
    return out


def case_stages(files, out_dir, name):
    """One case: force (raw and smoothed) with the stage marks, depth with the decay fit and
    the theory histories, velocity."""
    key = f"stages_{name}"
    caption = (f"Case {name}: axial force (raw, and smoothed as for the stage split), penetration "
               "depth and velocity; vertical lines: force onset t_f, contact t_c, end of rapid "
               "penetration t_rp, "
               "end of the loading stage t_stop (first zero velocity); dashed: the two-stage "
               "theory's histories shifted to the SPH contact time; red: the decay-stage fit.")
    res = files.res
    if not _complete(res, name):
        st = res["cases"].get(name, {}).get("status", {})
        return _gap(key, caption, f"{st.get('state')}: {st.get('reason')}")
    try:
        ts, body = files.series(name)
    except Missing as err:
        return _gap(key, caption, str(err))
    c = res["cases"][name]
    notes = []
    st = c.get("stages") or {}
    b = ts.body(body)
    t = b["time"]
    fig, ax = plt.subplots(1, 3, constrained_layout=True, figsize=(15, 4.2))
    ax[0].plot(t * 1e3, b["axial_force"], color="0.7", lw=0.7, label="SPH")
    ax[0].plot(t * 1e3, stages.smooth(t, b["axial_force"], 5e-4), color="C0", lw=1.2,
               label="SPH, smoothed 0.5 ms")
    ax[1].plot(t * 1e3, b["depth"] * 1e3, color="C0", lw=1.2, label="SPH")
    ax[2].plot(t * 1e3, b["velocity_z"], color="C0", lw=1.2, label="SPH")
    t_c = st.get("contact_time_s")
    for i, (sname, h) in enumerate(_theory_curves(files, c, name, notes)):
        if t_c is None:
            continue
        keep = h["time_s"] + t_c <= t[-1]       # the theory within the SPH record
        tt = (h["time_s"][keep] + t_c) * 1e3
        ls = ("--", ":", "-.")[i % 3]
        ax[0].plot(tt, h["force_n"][keep], "k", ls=ls, lw=0.9, label=f"theory '{sname}'")
        ax[1].plot(tt, h["depth_m"][keep] * 1e3, "k", ls=ls, lw=0.9, label=f"theory '{sname}'")
        ax[2].plot(tt, -h["velocity_m_s"][keep], "k", ls=ls, lw=0.9, label=f"theory '{sname}'")
    dec = st.get("decay") or {}
    if dec.get("frequency_hz") and st.get("loading_stage_end_s") is not None:
        sel = t >= st["loading_stage_end_s"]
        tau = t[sel] - st["loading_stage_end_s"]
        _, coef = stages._vp_residual(tau, b["depth"][sel], dec["angular_frequency_rad_s"],
                                      dec["decay_rate_per_s"])
        e = np.exp(-dec["decay_rate_per_s"] * tau)
        w = dec["angular_frequency_rad_s"]
        yfit = coef[0] + coef[1] * tau + e * (coef[2] * np.cos(w * tau) + coef[3] * np.sin(w * tau))
        ax[1].plot(t[sel] * 1e3, yfit * 1e3, "r-", lw=0.9,
                   label=f"decay fit {dec['frequency_hz']:.1f} Hz, sigma "
                         f"{dec['decay_rate_per_s']:.0f}/s" + ("" if dec.get("resolved")
                                                               else " (not resolved)"))
    for a in ax:
        for tm, ls, lab in ((st.get("force_onset_time_s"), (0, (1, 3)), "t_f"), (t_c, ":", "t_c"),
                            (st.get("rapid_penetration_end_s"), "-.", "t_rp"),
                            (st.get("loading_stage_end_s"), "--", "t_stop")):
            if tm is not None:
                a.axvline(tm * 1e3, color="C3", ls=ls, lw=0.8)
        a.grid(alpha=0.3)
        a.set_xlabel("time (ms)")
        a.set_xlim(t[0] * 1e3, t[-1] * 1e3)
        a.legend(fontsize=7)
    ax[0].set(ylabel="axial force (N)", title="axial force")
    ax[1].set(ylabel="penetration depth H (mm)", title="depth")
    ax[2].set(ylabel="vertical velocity (m/s)", title="velocity")
    return _drawn(key, fig, os.path.join(out_dir, "cases", f"{key}.png"), caption, notes)


ENERGY_TERMS = (("plastic_dissipated_j", "plastic work"), ("viscous_dissipated_j", "viscous"),
                ("elastic_j", "elastic"), ("kinetic_soil_j", "soil kinetic"),
                ("soil_gravitational_j", "soil gravitational"),
                ("artificial_stress_work_j", "artificial stress"),
                ("energy_balance_error_j", "balance error"))


def energy_partition(files, out_dir):
    """Where the body's energy went between contact and the loading-stage end (and the
    rapid-penetration end), as fractions of the contact kinetic energy."""
    key = "energy_partition"
    caption = ("Energy partition from the release to the end of the rapid-penetration stage (left "
               "bar of each case, t_rp) and to the loading-stage end (right bar, t_stop): changes "
               "of the run's energy terms divided by the body's initial kinetic energy KE_0; the "
               "black mark is the body's loss (kinetic + potential) on the same scale.")
    res = files.res
    names = [n for n, c in res["cases"].items()
             if c.get("role") != "plate_sinkage" and _complete(res, n) and c.get("stages")]
    if not names:
        return _gap(key, caption, "no complete impact run")
    fig, ax = plt.subplots(constrained_layout=True, figsize=(max(6, 1.3 * len(names) + 3), 4.5))
    width = 0.38
    for i, n in enumerate(names):
        st = res["cases"][n]["stages"]
        for j, k in enumerate(("energy_to_rapid_penetration_end", "energy_to_loading_end")):
            part = (st.get(k) or {}).get("fraction_of_initial_ke")
            if not part:
                continue
            x = i + (j - 0.5) * width
            pos = neg = 0.0
            for m, (term, lab) in enumerate(ENERGY_TERMS):
                v = part.get(term)
                if v is None:
                    continue
                base = pos if v >= 0 else neg
                ax.bar(x, v, width * 0.95, bottom=base, color=f"C{m}",
                       label=lab if (i == 0 and j == 1) or (i == 0 and j == 0 and
                                                            "energy_to_loading_end" not in st)
                       else None)
                if v >= 0:
                    pos += v
                else:
                    neg += v
            loss = -(part.get("body_kinetic_translation_j", 0) + part.get("body_gravitational_j", 0))
            ax.plot([x - width / 2, x + width / 2], [loss, loss], "k-", lw=2)
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names, rotation=20, fontsize=8)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_ylabel("fraction of the body's initial kinetic energy")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=7, ncol=4)
    return Figure(key, _save(fig, os.path.join(out_dir, f"{key}.png")), caption)


def energy_balance(files, out_dir):
    """Health: the energy-balance error of every run against time, relative to its E_ref."""
    key = "energy_balance"
    caption = ("Health figure: energy-balance error (sum of every energy term minus its value at "
               "release) of each run against time, divided by the run's E_ref (summary.json "
               "energy.reference_j: the body's kinetic energy at release, or the drive's work).")
    res = files.res
    names = [n for n in res["cases"] if _complete(res, n)]
    if not names:
        return _gap(key, caption, "no complete run")
    curves, notes = [], []
    for n in names:
        try:
            ts, _ = files.series(n)
            eref = (files.summary(n).get("energy") or {}).get("reference_j") or 1.0
        except Missing as err:
            notes.append(str(err))
            continue
        if not ts.has("energy_balance_error_j"):
            notes.append(f"{n}: its time series has no energy_balance_error_j column")
            continue
        curves.append((n, ts.time * 1e3, ts.columns["energy_balance_error_j"] / eref * 100))
    if not curves:
        return _gap(key, caption, "; ".join(notes))
    fig, ax = plt.subplots(constrained_layout=True, figsize=(8, 4))
    for n, t_ms, err_pct in curves:
        ax.plot(t_ms, err_pct, lw=1, label=n)
    ax.set(xlabel="time (ms)", ylabel="balance error / E_ref (%)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return _drawn(key, fig, os.path.join(out_dir, f"{key}.png"), caption, notes)


def hemisphere(files, out_dir, name):
    """The hemisphere drop: depth, velocity and force histories with the theory brackets."""
    key = f"hemisphere_{name}"
    caption = (f"Hemisphere drop {name} (paper §2.2, Fig. 2): penetration depth (a), velocity (b) "
               "and axial force (c); dashed: the two-stage theory with b = the hemisphere's radius "
               "(a flat face of that radius: a bracket, not a model of the round nose); "
               "horizontal lines in (c): Terzaghi bearing force at the surface and at the "
               "theory's z_max, the upper bracket and the impedance bound rho c_s A v0 "
               "(first Bekker set).")
    res = files.res
    if not _complete(res, name):
        st = res["cases"].get(name, {}).get("status", {})
        return _gap(key, caption, f"{st.get('state')}: {st.get('reason')}")
    try:
        ts, body = files.series(name)
    except Missing as err:
        return _gap(key, caption, str(err))
    c = res["cases"][name]
    st = c.get("stages") or {}
    notes = []
    histories = dict(_theory_curves(files, c, name, notes))
    b = ts.body(body)
    t = b["time"] * 1e3
    fig, ax = plt.subplots(1, 3, constrained_layout=True, figsize=(15, 4.2))
    ax[0].plot(t, b["depth"] * 1e3, "C0", label="SPH")
    ax[1].plot(t, -b["velocity_z"], "C0", label="SPH")
    ax[2].plot(t, b["axial_force"], "C0", lw=0.8, label="SPH")
    t_c = st.get("contact_time_s")
    first = True
    for i, (sname, th) in enumerate((c.get("theory") or {}).items()):
        h = histories.get(sname)
        if h is not None and t_c is not None:
            keep = (h["time_s"] + t_c) * 1e3 <= t[-1]   # within the SPH record
            tt = (h["time_s"][keep] + t_c) * 1e3
            ls = ("--", ":", "-.")[i % 3]
            ax[0].plot(tt, h["depth_m"][keep] * 1e3, "k", ls=ls, lw=0.9,
                       label=f"theory '{sname}'")
            ax[1].plot(tt, h["velocity_m_s"][keep], "k", ls=ls, lw=0.9, label=f"theory '{sname}'")
            ax[2].plot(tt, h["force_n"][keep], "k", ls=ls, lw=0.9, label=f"theory '{sname}'")
        br = (th or {}).get("brackets") or {}
        if first and br:
            for k, lab, col in (("terzaghi_bearing_force_at_surface_n", "Terzaghi, surface", "C2"),
                                ("terzaghi_bearing_force_at_max_depth_n", "Terzaghi, z_max", "C4"),
                                ("upper_bracket_n", "upper bracket", "C1"),
                                ("impedance_bound_initial_force_n", "impedance bound", "C3")):
                if br.get(k) is not None:
                    ax[2].axhline(br[k], color=col, lw=0.8, ls="-.", label=lab)
            first = False
    ax[0].set(xlabel="time (ms)", ylabel="penetration depth (mm)", title="(a) depth")
    ax[1].set(xlabel="time (ms)", ylabel="downward velocity (m/s)", title="(b) velocity")
    ax[2].set(xlabel="time (ms)", ylabel="axial force (N)", title="(c) force")
    for a in ax:
        a.set_xlim(t[0], t[-1])   # the SPH record (ms); the theory's own times are in the table
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    return _drawn(key, fig, os.path.join(out_dir, f"{key}.png"), caption, notes)


def craters(files, out_dir, group):
    """Final crater profiles z(r) of a group (paper Figs. 15, 17) from crater.json."""
    key = f"craters_{group}"
    what = {"by_velocity": ("landing velocities", "15"), "by_mass": ("footpad masses", "17")}[group]
    caption = (f"Final crater profiles (azimuthal average z(r) - z_s of the final snapshot, "
               f"validation/analysis) for different {what[0]} (the paper's Fig. {what[1]}).")
    res = files.res
    names = res["groups"].get(group) or []
    have = [n for n in names if ((res["cases"][n].get("crater") or {}).get("profile_r_m"))
            and ((res["cases"][n].get("crater") or {}).get("profile_z_m"))]
    if not have:
        return _gap(key, caption, "no crater.json with a profile in this group")
    styles = {}
    if has_variants(res):
        styles = _series_styles(res, have)
        caption += VARIANT_STYLE_NOTE
    fig, ax = plt.subplots(constrained_layout=True, figsize=(8, 4))
    for n in have:
        cr = res["cases"][n]["crater"]
        r = np.array(cr["profile_r_m"], dtype=float)
        z = np.array([np.nan if v is None else v for v in cr["profile_z_m"]], dtype=float)
        zs = cr.get("bed_surface_z_m") or 0.0
        style = {"color": styles[n][0], "ls": styles[n][1]} if n in styles else {}
        ax.plot(np.concatenate([-r[::-1], r]) * 1e3,
                np.concatenate([z[::-1], z]) * 1e3 - zs * 1e3, lw=1.2, label=_label(res, n),
                **style)
    ax.set(xlabel="r (mm)", ylabel="z - z_s (mm)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6 if styles else 8)
    missing = [n for n in names if n not in have]
    if missing:
        caption += " Missing (gaps): " + ", ".join(missing) + "."
    return Figure(key, _save(fig, os.path.join(out_dir, f"{key}.png")), caption)
