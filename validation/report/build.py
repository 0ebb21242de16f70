"""The whole report: results (validation/study's post-processing of the existing run outputs;
nothing is re-run), figures, and report.html. A missing input (a run's time series, a theory
history, an analyze_run.py figure, a key results.json lacks) is a marked gap on the page and
a warning, never a failure: every builder runs guarded, and the page is always written."""

import json
import os
import shutil

from verification.common import result_paths
from validation.paraview import renders as paraview_renders
from validation.study import pipeline

from . import REPO_ROOT
from . import figures as F
from . import html as H
from .inputs import Missing, StudyFiles

# What a figure or section builder raises on a results.json without the keys or values it
# expects (an older or hand-made file): caught, shown as a gap naming the error.
BUILDER_ERRORS = (KeyError, TypeError, ValueError, IndexError, AttributeError)


def _cases(res, role=None, exclude_role=None):
    return [(n, c) for n, c in res["cases"].items()
            if (role is None or c.get("role") == role) and c.get("role") != exclude_role]


def _complete(c):
    return c.get("status", {}).get("state") == "complete" and c.get("row") is not None


def _status_cell(c):
    st = c.get("status", {})
    if st.get("state") == "complete":
        return '<span class="ok">complete</span>'
    return H.gap_text(f"{st.get('state')}: {st.get('reason')}")


def _gap_row(n, c, ncols, variant=False):
    lead = [H.esc(n)] + ([_variant_cell(c)] if variant else []) + [_status_cell(c)]
    return lead + ["&ndash;"] * (ncols - len(lead))


def _variant_cell(c):
    """A matrix case's variant combination ('axis=name, ...'), for the variant column."""
    return H.esc(F.variant_label(c)) or "&ndash;"


def section_header(res):
    s = res["study"]
    states = [c.get("status", {}).get("state") for c in res["cases"].values()]
    n_ok = sum(1 for x in states if x == "complete")
    dps = sorted({(c.get("inputs") or {}).get("dp_m") for c in res["cases"].values()
                  if (c.get("inputs") or {}).get("dp_m")})
    parts = [f"<h1>Validation report: {H.esc(s['name'])}</h1>"]
    if s.get("description"):
        parts.append(f"<p>{H.esc(s['description'])}</p>")
    rows = [
        ["study file", f"<code>{H.esc(s['file'])}</code>"],
        ["output root", f"<code>{H.esc(s['output_root'])}</code>"],
        ["generated (UTC)", H.esc(s.get("generated_utc"))],
        ["report tool commit", H.esc(s.get("tool_commit"))],
        ["engine requested", H.esc(s.get("engine"))],
        ["runs complete", f"{n_ok} of {len(states)}" + ("" if n_ok == len(states) else
                                                        " " + H.gap_text("some runs missing"))],
        ["particle spacings dp", ", ".join(f"{d * 1e3:g} mm" for d in dps)],
        ["theory contact velocity", "after the scene's air gap" if s.get("use_scene_gap")
         else "the landing velocity v0 (as the paper's theory model)"],
        ["theory", "from a previous results.json (sph-theory not found)"
         if s.get("theory_from_cache") else H.esc(s.get("sph_theory") or "not available")],
    ]
    if F.has_variants(res):     # a matrix study: its axes and variants, as the cases have them
        axes = {}
        for c in res["cases"].values():
            for a, v in (c.get("variant") or {}).items():
                if v not in axes.setdefault(a, []):
                    axes[a].append(v)
        rows.append(["matrix variants", "; ".join(f"{H.esc(a)}: {H.esc(', '.join(v))}"
                                                  for a, v in axes.items())])
    parts.append(H.table(["item", "value"], rows, table_id="study", left_cols=2))
    if any(d > 0.0021 for d in dps):
        parts.append('<p class="warn">Some runs are coarser than the paper\'s dp = 2 mm: their '
                     "numbers are this model at that resolution, not a reproduction of the "
                     "paper's values.</p>")
    return parts


def section_cases(res):
    heads = ["case", "status", "role", "scene", "v0 (m/s)", "m (kg)", "dp (mm)", "bed (m)",
             "end time (ms)"]
    variants = F.has_variants(res)
    if variants:
        heads.insert(1, "variant")
    rows, cls = [], {}
    for k, (n, c) in enumerate(res["cases"].items()):
        i = c["inputs"]
        rows.append([H.esc(n)] + ([_variant_cell(c)] if variants else []) +
                    [_status_cell(c), H.esc(c["role"]), f"<code>{H.esc(c['scene'])}</code>",
                     H.num(i["velocity_m_s"], digits=2), H.num(i["mass_kg"], digits=2),
                     H.num(i["dp_m"], 1e3, 1), H.esc(" x ".join(f"{x:g}" for x in i["bed_size_m"])),
                     H.num(i["end_time_s"], 1e3, 1)])
        if not _complete(c):
            cls[k] = "gap"
    return ["<h2 id=\"sec-cases\">1. Cases and run status</h2>",
            H.table(heads, rows, "cases", left_cols=5 if variants else 4, row_classes=cls)]


def section_case_table(res):
    heads = ["case", "status", "v0 (m/s)", "m (kg)", "peak axial force (N)", "t peak (ms)",
             "max depth H (mm)", "t max H (ms)", "max Z0 - Z (mm)", "final H (mm)",
             "final v_z (m/s)", "end (ms)"]
    variants = F.has_variants(res)
    if variants:
        heads.insert(1, "variant")
    rows, cls = [], {}
    for k, (n, c) in enumerate(_cases(res, exclude_role="plate_sinkage")):
        if not _complete(c):
            rows.append(_gap_row(n, c, len(heads), variants))
            cls[k] = "gap"
            continue
        r, i = c["row"], c["inputs"]
        rows.append([H.esc(n)] + ([_variant_cell(c)] if variants else []) +
                    [_status_cell(c), H.num(i["velocity_m_s"], digits=2),
                     H.num(i["mass_kg"], digits=2), H.num(r["peak_axial_force_n"], digits=1),
                     H.num(r["peak_axial_force_time_s"], 1e3, 2),
                     H.num(r["max_penetration_depth_m"], 1e3, 2),
                     H.num(r["max_penetration_depth_time_s"], 1e3, 2),
                     H.num(r["max_displacement_from_start_m"], 1e3, 2),
                     H.num(r["final_penetration_depth_m"], 1e3, 2),
                     H.num(r["final_velocity_z_m_s"], digits=3), H.num(r["end_time_s"], 1e3, 1)])
    note = ('<p class="note">H = z_surface - z_lowest (SPEC §3, the depth of the body\'s lowest '
            "point below the undisturbed surface); Z0 - Z is the paper's Eq. (32), the descent "
            "since release, which includes the 10 mm air gap. Peaks and their times are tracked "
            "every step by the run (summary.json); times from the release of the body.</p>")
    return ["<h2 id=\"sec-table\">2. Case table</h2>",
            H.table(heads, rows, "case-table", left_cols=3 if variants else 2, row_classes=cls),
            note]


def section_theory(res, figs, rdir):
    parts = ["<h2 id=\"sec-theory\">3. Theory comparison (paper Fig. 6)</h2>",
             '<p class="note">Theory: the two-stage model of validation/theory (stage 1: Bekker '
             "spring m z'' = m g - A p(z) until the first stop; stage 2: Lysmer's analog), run "
             "by <code>sph-theory impact</code> with each case's scene (mass, velocity, radius, "
             "material) and each Bekker set. Relative difference = (SPH - theory)/theory, of the "
             "peak force and of the maximum H (SPEC §3). The SPH body feels the soil through the "
             "kernel support before it touches the surface (force onset t_f, section 5): max H - "
             "H(t_f) is its descent since that first interaction, shown beside H. SPH times are "
             "measured from the contact time t_c or from t_f.</p>"]
    for s in res.get("bekker_sets") or []:
        sn = s["name"]
        heads = ["case", "v0 (m/s)", "m (kg)", "SPH peak F (N)", "theory F_max (N)", "rel. diff F",
                 "SPH max H (mm)", "theory z_max (mm)", "rel. diff H",
                 "SPH max H - H(t_f) (mm)", "SPH t(max H) - t_c (ms)", "SPH t_stop - t_c (ms)",
                 "SPH t_stop - t_f (ms)", "theory t_max (ms)"]
        rows, cls = [], {}
        for k, (n, c) in enumerate(_cases(res, exclude_role="plate_sinkage")):
            cm = (c.get("comparison") or {}).get(sn)
            th = (c.get("theory") or {}).get(sn) or {}
            i = c["inputs"]
            if not _complete(c) or cm is None:
                s1 = th.get("stage1_loading") or {}
                rows.append([H.esc(n), H.num(i["velocity_m_s"], digits=2),
                             H.num(i["mass_kg"], digits=2), _status_cell(c),
                             H.num(s1.get("max_force_n"), digits=1), "&ndash;", "&ndash;",
                             H.num(s1.get("max_depth_m"), 1e3, 2), "&ndash;", "&ndash;",
                             "&ndash;", "&ndash;", "&ndash;",
                             H.num(s1.get("time_of_max_depth_s"), 1e3, 2)])
                cls[k] = "gap"
                continue
            rows.append([H.esc(n) + (" <small>(hemisphere)</small>" if c["role"] == "hemisphere"
                                     else ""),
                         H.num(i["velocity_m_s"], digits=2), H.num(i["mass_kg"], digits=2),
                         H.num(cm["sph_peak_force_n"], digits=1),
                         H.num(cm["theory_max_force_n"], digits=1),
                         H.num(cm["rel_diff_peak_force"], pct=True),
                         H.num(cm["sph_max_depth_m"], 1e3, 2),
                         H.num(cm["theory_max_depth_m"], 1e3, 2),
                         H.num(cm["rel_diff_max_depth"], pct=True),
                         H.num((c.get("stages") or {}).get("max_descent_since_force_onset_m"), 1e3, 2),
                         H.num(cm["sph_time_of_max_depth_since_contact_s"], 1e3, 2),
                         H.num(cm["sph_loading_stage_duration_s"], 1e3, 2),
                         H.num(((c.get("stages") or {}).get("loading_stage_duration_from_onset_s")), 1e3, 2),
                         H.num(cm["theory_time_of_max_depth_s"], 1e3, 2)])
        label = "fitted to the plate-sinkage run" if s.get("fitted") else H.esc(s["file"])
        parts.append(f"<h3>Bekker set '{H.esc(sn)}' ({label})</h3>")
        parts.append(H.table(heads, rows, f"theory-{sn}", left_cols=1, row_classes=cls))
    if not res.get("bekker_sets"):
        parts.append(H.gap_text("no Bekker set"))
    # brackets
    heads = ["case", "set", "Terzaghi at surface (N)", "Terzaghi at theory z_max (N)",
             "drag at v0 (N)", "upper bracket (N)", "impedance bound (N)", "SPH peak F (N)",
             "F / upper bracket", "F / impedance bound"]
    rows = []
    for n, c in _cases(res, exclude_role="plate_sinkage"):
        for sn, cm in (c.get("comparison") or {}).items():
            br = cm.get("brackets") or {}
            rows.append([H.esc(n), H.esc(sn), H.num(br.get("terzaghi_bearing_force_at_surface_n"), digits=1),
                         H.num(br.get("terzaghi_bearing_force_at_max_depth_n"), digits=1),
                         H.num(br.get("inertial_drag_at_contact_velocity_n"), digits=1),
                         H.num(br.get("upper_bracket_n"), digits=1),
                         H.num(br.get("impedance_bound_initial_force_n"), digits=1),
                         H.num(cm.get("sph_peak_force_n"), digits=1),
                         H.num(cm.get("peak_force_over_upper_bracket"), digits=3),
                         H.num(cm.get("peak_force_over_impedance_bound"), digits=3)])
    parts.append("<h3>Brackets</h3>")
    parts.append('<p class="note">Terzaghi bearing capacity (circular footing, B = diameter, '
                 "q = gamma D), inertial drag 1/2 rho C_d A v0^2 (C_d = 2), upper bracket = "
                 "bearing at z_max + drag, impedance bound rho c_s A v0 on the initial force "
                 "(validation/theory/README.md).</p>")
    parts.append(H.table(heads, rows, "brackets", left_cols=2) if rows else H.gap_text("no case"))
    for k in ("comparison_velocity", "comparison_mass"):
        parts.append(H.figure(figs[k], rdir))
    return parts


def section_fit(res, figs, rdir):
    fit = res.get("fit") or {}
    parts = ["<h2 id=\"sec-fit\">4. Plate sinkage and the fitted Bekker law</h2>"]
    if fit.get("status") != "ok":
        why = fit.get("reason", "") if fit.get("status") == "gap" else \
            f"{fit.get('status')}: {fit.get('reason', '')}"
        parts.append("<p>" + H.gap_text(why) + "</p>")
    if fit.get("window_m"):
        f = fit.get("fit") or {}
        qs = fit.get("quasi_static") or {}
        rows = [
            ["case", H.esc(fit.get("case"))], ["scene", f"<code>{H.esc(fit.get('scene'))}</code>"],
            ["plate speed v (m/s)", H.num(fit.get("velocity_m_s"), digits=3)],
            ["footpad radius b (mm)", H.num(fit.get("radius_m"), 1e3, 2)],
            ["inertial pressure rho v^2 (Pa)", H.num(qs.get("inertial_pressure_pa"), digits=1)],
            ["contact transient rho c_s v (kPa)", H.num(qs.get("impedance_pressure_pa"), 1e-3, 2)],
            ["transient depth v N L_z / c_s (mm)", H.num(fit.get("transient_depth_m"), 1e3, 2)],
            ["fit window (mm)", f"{H.num(fit['window_m'][0], 1e3, 2)} &ndash; "
                                f"{H.num(fit['window_m'][1], 1e3, 2)} (low end set by "
                                f"{H.esc(fit.get('window_low_set_by'))})"],
            ["samples in the fit / rows below the surface",
             f"{fit.get('samples_in_fit')} / {fit.get('rows_below_surface')}"],
        ]
        if f:
            rows += [
                ["k_eq (N/m^(n+2))", f"{H.num(f['k_eq_n_per_m_pow_n_plus_2'], digits=5)} &plusmn; "
                                     f"{H.num(f['k_eq_standard_error'], digits=3)}"],
                ["n", f"{H.num(f['exponent_n'], digits=4)} &plusmn; "
                      f"{H.num(f['exponent_n_standard_error'], digits=3)}"],
                ["correlation(k_eq, n)", H.num(f.get("correlation_k_eq_n"), digits=4)],
                ["R^2", H.num(f.get("r_squared"), digits=4)],
                ["RMS residual (kPa)", H.num(f.get("rms_residual_pa"), 1e-3, 2)],
                ["fitted p at the window ends (kPa)",
                 ", ".join(H.num(p, 1e-3, 1) for p in fit.get("pressure_at_window_pa") or [])],
                ["rho v^2 / fitted p at the window's low end",
                 H.num(fit.get("inertial_over_pressure_at_window_low"), digits=4)],
                ["fitted set", f"<code>{H.esc((fit.get('bekker_set') or {}).get('file'))}</code>"
                               " (k_c = 0, k_phi = k_eq: one plate size gives only k_eq)"],
            ]
        parts.append(H.table(["quantity", "value"], rows, "fit", left_cols=1))
    parts.append(H.figure(figs["plate_sinkage"], rdir))
    return parts


def section_stages(res, figs, rdir):
    parts = ["<h2 id=\"sec-stages\">5. The two stages: rapid penetration and oscillatory decay</h2>",
             '<p class="note">KE_0: the body\'s kinetic energy at release (the paper\'s "initial '
             'kinetic energy"; every "KE lost" and energy fraction refers to it). t_f: force onset '
             "(1 % of the peak force): the body feels the soil through the kernel support before "
             "its lowest point reaches the surface, so H(t_f) < 0. t_c: contact (H reaches 0). "
             "t_rp: end of the rapid-penetration stage = the first trough of the axial force "
             "(0.5 ms moving average), at least 20 % below the largest force before it and "
             "followed by a renewed rise of 5 % of that before the stop (the paper's §3.1 "
             "description). t_stop: end of the loading stage = the first time the body's velocity "
             "reaches 0 (the theory model's stage-1 end, paper §2.2); the kinetic energy lost by "
             "t_stop is 100 % by that definition, so the table gives it at t_c and t_rp (the "
             "paper's \"more than 60 %\") and the energy partition at t_rp, t_stop and the end. Decay "
             "stage: the depth after t_stop fitted with a damped sinusoid plus drift "
             "(validation/study/README.md); the Lysmer columns are the theory's stage 2 (first "
             "Bekker set).</p>"]
    first_set = (res.get("bekker_sets") or [{}])[0].get("name")
    heads = ["case", "KE_0 (J)", "t_f (ms)", "H(t_f) (mm)", "t_c (ms)", "v_c (m/s)",
             "KE lost by t_c", "t peak F_s (ms)", "t_rp (ms)", "KE lost by t_rp", "H(t_rp) (mm)",
             "t_stop (ms)", "t_stop - t_c (ms)", "H(t_stop) (mm)", "decay f (Hz)",
             "decay sigma (1/s)", "R^2", "periods", "FFT peak (Hz)", "Lysmer f (Hz)",
             "Lysmer sigma (1/s)"]
    rows, cls = [], {}
    for k, (n, c) in enumerate(_cases(res, exclude_role="plate_sinkage")):
        st = c.get("stages")
        if not _complete(c) or not st:
            rows.append(_gap_row(n, c, len(heads)))
            cls[k] = "gap"
            continue
        d = st.get("decay") or {}
        s2 = (((c.get("theory") or {}).get(first_set) or {}).get("stage2_unloading") or {})
        res_ok = d.get("resolved")

        def pct(x):
            return H.num(x, pct=True).replace("+", "")
        rows.append([
            H.esc(n), H.num(st.get("initial_kinetic_energy_j"), digits=2),
            H.num(st.get("force_onset_time_s"), 1e3, 2), H.num(st.get("depth_at_force_onset_m"), 1e3, 2),
            H.num(st.get("contact_time_s"), 1e3, 2), H.num(st.get("contact_velocity_m_s"), digits=3),
            pct(st.get("ke_lost_fraction_at_contact")),
            H.num(st.get("smoothed_force_peak_time_s"), 1e3, 2),
            H.num(st.get("rapid_penetration_end_s"), 1e3, 2) if st.get("rapid_penetration_end_s")
            is not None else f'<span class="warn" title="{H.esc(st.get("rapid_penetration_reason"))}">none</span>',
            pct(st.get("ke_lost_fraction_at_rapid_penetration_end")),
            H.num(st.get("depth_at_rapid_penetration_end_m"), 1e3, 2),
            H.num(st.get("loading_stage_end_s"), 1e3, 2) if st.get("loading_stage_end_s") is not None
            else '<span class="warn">not stopped</span>',
            H.num(st.get("loading_stage_duration_s"), 1e3, 2),
            H.num(st.get("depth_at_loading_end_m"), 1e3, 2),
            H.num(d.get("frequency_hz"), digits=1) if res_ok else
            f'<span class="warn" title="{H.esc(d.get("reason"))}">not resolved</span>',
            H.num(d.get("decay_rate_per_s"), digits=1) if res_ok else "&ndash;",
            H.num(d.get("r_squared"), digits=3), H.num(d.get("periods_in_window"), digits=2),
            H.num(d.get("fft_peak_hz"), digits=1),
            H.num(s2.get("damped_frequency_hz"), digits=1), H.num(s2.get("decay_rate_per_s"), digits=1)])
    parts.append(H.table(heads, rows, "stages", left_cols=1, row_classes=cls))
    reasons = [(n, (c.get("stages") or {}).get("decay", {}).get("reason"))
               for n, c in _cases(res, exclude_role="plate_sinkage") if c.get("stages")]
    if reasons:
        parts.append('<p class="note">Decay fit status: ' + "; ".join(
            f"{H.esc(n)}: {H.esc(r)}" for n, r in reasons) + "</p>")
    # energy partition table at t_stop and t_rp
    terms = [t for t, _ in F.ENERGY_TERMS]
    heads = ["case", "to"] + [lab for _, lab in F.ENERGY_TERMS] + ["body KE", "body PE"]
    rows = []
    for n, c in _cases(res, exclude_role="plate_sinkage"):
        st = c.get("stages") or {}
        for key, lab in (("energy_to_rapid_penetration_end", "t_rp"),
                         ("energy_to_loading_end", "t_stop"), ("energy_to_end", "end")):
            part = (st.get(key) or {}).get("fraction_of_initial_ke")
            if not part:
                continue
            rows.append([H.esc(n), lab] + [H.num(part.get(t), pct=True) for t in terms] +
                        [H.num(part.get("body_kinetic_translation_j"), pct=True),
                         H.num(part.get("body_gravitational_j"), pct=True)])
    parts.append("<h3>Where the energy went (changes since release, % of KE_0)</h3>")
    parts.append(H.table(heads, rows, "energy-partition", left_cols=2) if rows
                 else H.gap_text("no complete impact run"))
    parts.append(H.figure(figs["energy_partition"], rdir))
    for n, c in _cases(res, exclude_role="plate_sinkage"):
        fk = f"stages_{n}"
        if fk in figs:
            parts.append(H.figure(figs[fk], rdir))
    return parts


def section_histories(figs, rdir):
    return ["<h2 id=\"sec-histories\">Histories by velocity and by mass (paper Figs. 8-9)</h2>",
            H.figure(figs["histories_by_velocity"], rdir), H.figure(figs["histories_by_mass"], rdir)]


def section_hemisphere(res, figs, rdir):
    parts = ["<h2 id=\"sec-hemisphere\">6. Hemisphere drop (paper §2.2)</h2>"]
    hem = _cases(res, role="hemisphere")
    if not hem:
        parts.append(H.gap_text("the study has no hemisphere case"))
        return parts
    for n, c in hem:
        heads = ["quantity", "SPH"] + [f"theory '{H.esc(s)}'" for s in (c.get("theory") or {})]
        th = c.get("theory") or {}
        row = c.get("row") or {}
        st = c.get("stages") or {}

        def trow(label, sph, key, sub, scale=1.0, digits=2):
            return [label, H.num(sph, scale, digits)] + [
                H.num(((th[s] or {}).get(key) or {}).get(sub), scale, digits) for s in th]
        rows = [trow("max depth H (mm)", row.get("max_penetration_depth_m"), "stage1_loading",
                     "max_depth_m", 1e3),
                trow("peak force (N)", row.get("peak_axial_force_n"), "stage1_loading",
                     "max_force_n", 1, 1),
                trow("time of max depth from contact (ms)",
                     (row["max_penetration_depth_time_s"] - st["contact_time_s"])
                     if row.get("max_penetration_depth_time_s") is not None and
                     st.get("contact_time_s") is not None else None,
                     "stage1_loading", "time_of_max_depth_s", 1e3),
                trow("Terzaghi at surface (N)", None, "brackets",
                     "terzaghi_bearing_force_at_surface_n", 1, 1),
                trow("upper bracket (N)", None, "brackets", "upper_bracket_n", 1, 1),
                trow("impedance bound (N)", None, "brackets", "impedance_bound_initial_force_n", 1, 1)]
        parts.append(f"<h3>{H.esc(n)}: {_status_cell(c)}</h3>")
        parts.append('<p class="note">The theory treats a flat face of the hemisphere\'s radius '
                     "(b = 20 mm in the paper's test): a bracket for a round nose, whose contact "
                     "area grows from zero. The fitted Bekker set is the footpad's k_eq applied at "
                     "b = 20 mm (no size effect assumed: an extrapolation).</p>")
        parts.append(H.table(heads, rows, f"hemisphere-{n}", left_cols=1))
        parts.append(H.figure(figs[f"hemisphere_{n}"], rdir))
    return parts


def section_craters(files, figs, rdir, fig_dir, warnings):
    res = files.res
    parts = ["<h2 id=\"sec-craters\">7. Craters and failure surfaces (paper §3.3)</h2>",
             '<p class="note">From validation/analysis/analyze_run.py on the final snapshot: '
             "crater depth (lowest point of the azimuthally averaged profile), rim-to-rim width, "
             "the 10 % plastic-strain failure surface in the mid-plane classified bowl or urn, "
             "detached clusters.</p>"]
    heads = ["case", "crater depth (mm)", "rim-to-rim width (mm)", "surface-level width (mm)",
             "failure surface", "opening width (mm)", "max width (mm)", "failure depth (mm)",
             "detached clusters", "blocks (>= 8 particles)"]
    rows, cls = [], {}
    for k, (n, c) in enumerate(_cases(res)):
        cr = c.get("crater")
        if not cr or cr.get("error"):
            reason = (cr or {}).get("error") or ("run " + c.get("status", {}).get("state", "?")
                                                 if not _complete(c) else "no crater.json "
                                                 "(analyze_run.py not run or failed)")
            rows.append([H.esc(n), H.gap_text(reason)] + ["&ndash;"] * (len(heads) - 2))
            cls[k] = "gap"
            continue
        rows.append([H.esc(n), H.num(cr.get("crater_depth_m"), 1e3, 2),
                     H.num(cr.get("rim_to_rim_width_m"), 1e3, 1),
                     H.num(cr.get("surface_level_width_m"), 1e3, 1),
                     H.esc(cr.get("failure_classification") or "none"),
                     H.num(cr.get("failure_opening_width_m"), 1e3, 1),
                     H.num(cr.get("failure_max_width_m"), 1e3, 1),
                     H.num(cr.get("failure_depth_m"), 1e3, 1),
                     H.esc(cr.get("n_detached")), H.esc(cr.get("n_blocks"))])
    parts.append(H.table(heads, rows, "craters", left_cols=1, row_classes=cls))
    parts.append(H.figure(figs["craters_by_velocity"], rdir))
    parts.append(H.figure(figs["craters_by_mass"], rdir))
    captions = {"crater_profile": "crater profile z(r)",
                "plastic_strain_midplane": "plastic strain in the mid-plane with the 10 % contour",
                "stress_midplane": "stress in the mid-plane (sigma_zz, mean stress, von Mises)",
                "blocks": "detached clusters"}
    for n, c in _cases(res):
        cr = c.get("crater") or {}
        figs_c = cr.get("figures") or {}
        if not figs_c:
            continue
        parts.append(f"<h3>{H.esc(n)}</h3>")
        for key in ("crater_profile", "plastic_strain_midplane", "stress_midplane", "blocks"):
            if not figs_c.get(key):
                continue
            try:
                src = files.analysis_figure(n, figs_c[key])
            except Missing as err:
                parts.append(H.figure(F.Figure(f"{n}-{key}", None, f"{n}: {captions[key]}",
                                               str(err)), rdir))
                warnings.append(f"gap: {n}-{key}: {err}")
                continue
            dst = os.path.join(fig_dir, "cases", n, os.path.basename(src))
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            shutil.copyfile(src, dst)
            parts.append(H.image(dst, rdir, f"{n}: {captions[key]} (final snapshot, t = "
                                 f"{cr.get('snapshot_time_s')} s)", f"{n}-{key}"))
    return parts


PARAVIEW_FIELDS = (("sigma_zz", "vertical stress sigma_zz"),
                   ("plastic_strain", "accumulated plastic strain"))


def section_paraview(files, rdir, fig_dir, warnings, enabled=True):
    """The final snapshot of every complete run rendered by ParaView (validation/paraview):
    drawn where pvpython is installed, a note saying why not elsewhere (ParaView is optional:
    no gap, no warning). A run whose render fails is a gap and a warning."""
    parts = ['<h2 id="sec-paraview">ParaView mid-plane sections</h2>',
             '<p class="note">The run\'s <code>snapshots.xdmf</code> opened by ParaView '
             "(validation/paraview/render_sections.py under pvpython, headless): the particles "
             "behind the vertical plane through the body axis, seen across it, the soil coloured "
             "by the vertical stress sigma_zz (kPa, tension positive) and by the accumulated "
             "plastic strain, walls light grey, the body grey and outlined; the final snapshot "
             "of every complete run, one colour range per run and field.</p>"]
    if not enabled:
        parts.append('<p class="note">Not drawn: make_report.py --no-paraview.</p>')
        return parts
    available, why = paraview_renders.paraview_status()
    if not available:
        parts.append(f'<p class="note" id="paraview-absent">Not drawn here: {H.esc(why)}.</p>')
        return parts
    without = []
    for n, c in _cases(files.res):
        if not _complete(c):
            continue
        run_dir = files.run_dir(n)
        if not os.path.isfile(os.path.join(run_dir, "snapshots.xdmf")):
            without.append(n)
            continue
        out = os.path.join(fig_dir, "cases", n, "paraview")
        r = paraview_renders.render(run_dir, out, snapshots=(-1,),
                                    fields=[f for f, _ in PARAVIEW_FIELDS])
        if not r.ok:
            parts.append(H.figure(F.Figure(f"{n}-paraview", None,
                                           f"{n}: ParaView mid-plane sections", r.reason), rdir))
            warnings.append(f"gap: {n}-paraview: {r.reason}")
            continue
        parts.append(f"<h3>{H.esc(n)}</h3>")
        titles = dict(PARAVIEW_FIELDS)
        for item, path in zip(r.index["renders"], r.files):
            parts.append(H.image(path, rdir, f"{n}: {titles.get(item['field'], item['field'])}"
                                 f" in the mid-plane y = {r.index['plane_y_m'] * 1e3:.1f} mm, "
                                 f"{item['snapshot']} (t = {item['time_s'] * 1e3:.3f} ms, step "
                                 f"{item['step']})", f"{n}-paraview-{item['field']}"))
    if without:
        parts.append('<p class="note">No <code>snapshots.xdmf</code> beside results.json for '
                     + ", ".join(H.esc(n) for n in without) + " (the run directories are not "
                     "in this folder): not drawn.</p>")
    return parts


def section_health(res, figs, rdir):
    heads = ["case", "status", "energy-balance error (relative)", "definition"]
    rows, cls = [], {}
    for k, (n, c) in enumerate(res["cases"].items()):
        p = c.get("provenance") or {}
        if not _complete(c):
            rows.append(_gap_row(n, c, len(heads)))
            cls[k] = "gap"
            continue
        e = p.get("energy_balance_error_relative")
        flag = "" if e is None or e < 0.05 else ' <span class="warn">(above 5 %)</span>'
        rows.append([H.esc(n), _status_cell(c), H.num(e, digits=4) + flag,
                     f'<small>{H.esc(p.get("energy_balance_definition"))}</small>'])
    return ["<h2 id=\"sec-health\">8. Health: energy balance</h2>",
            H.table(heads, rows, "health", left_cols=2, row_classes=cls),
            H.figure(figs["energy_balance"], rdir)]


def section_provenance(res):
    heads = ["case", "status", "commit", "engine", "precision", "device", "dp (mm)", "h/dp",
             "particles", "steps", "wall time (s)", "particle-steps/s", "host", "build"]
    rows, cls = [], {}
    for k, (n, c) in enumerate(res["cases"].items()):
        p = c.get("provenance")
        if not _complete(c) or not p:
            rows.append(_gap_row(n, c, len(heads)))
            cls[k] = "gap"
            continue
        rows.append([H.esc(n), _status_cell(c), f"<code>{H.esc(p.get('commit'))}</code>",
                     H.esc(p.get("engine")), H.esc(p.get("precision")), H.esc(p.get("device")),
                     H.num(p.get("dp_m"), 1e3, 2), H.num(p.get("h_over_dp"), digits=2),
                     H.esc(p.get("particles_total")), H.esc(p.get("steps")),
                     H.num(p.get("wall_seconds"), digits=1),
                     H.num(p.get("particle_steps_per_second"), digits=3),
                     H.esc(p.get("hostname")),
                     H.esc(f"{p.get('version')} {p.get('build_type')} {p.get('compiler')}")])
    return ["<h2 id=\"sec-provenance\">9. Provenance of every run</h2>",
            H.table(heads, rows, "provenance", left_cols=6, row_classes=cls)]


def _figure(key, draw, *args):
    """draw(*args), or a gap naming what results.json lacks."""
    try:
        return draw(*args)
    except BUILDER_ERRORS as err:
        return F.Figure(key, None, f"Figure {key}.",
                        f"cannot be drawn from results.json: {type(err).__name__}: {err}")


def make_figures(files, fig_dir):
    figs = {}
    for g in ("by_velocity", "by_mass"):
        figs[f"histories_{g}"] = _figure(f"histories_{g}", F.histories, files, fig_dir, g)
        figs[f"craters_{g}"] = _figure(f"craters_{g}", F.craters, files, fig_dir, g)
    for v in ("velocity", "mass"):
        figs[f"comparison_{v}"] = _figure(f"comparison_{v}", F.comparison, files, fig_dir, v)
    figs["plate_sinkage"] = _figure("plate_sinkage", F.plate_sinkage, files, fig_dir)
    figs["energy_partition"] = _figure("energy_partition", F.energy_partition, files, fig_dir)
    figs["energy_balance"] = _figure("energy_balance", F.energy_balance, files, fig_dir)
    for n, c in files.res["cases"].items():
        if c.get("role") == "plate_sinkage":
            continue
        figs[f"stages_{n}"] = _figure(f"stages_{n}", F.case_stages, files, fig_dir, n)
        if c.get("role") == "hemisphere":
            figs[f"hemisphere_{n}"] = _figure(f"hemisphere_{n}", F.hemisphere, files,
                                              fig_dir, n)
    return figs


def figure_warnings(figs):
    """One line per gap figure and per input a drawn figure lacks."""
    out = []
    for k, v in figs.items():
        if v.gap:
            out.append(f"gap: {k}: {v.reason}")
        out += [f"drawn without: {k}: {note}" for note in v.notes]
    return out


def write_report(res, out_dir, output_root, paraview=True):
    """Figures and report.html from a results dict (as results.json holds it) whose output
    root is now at output_root; returns (path, figures, warnings). paraview: render the
    ParaView sections where pvpython is installed."""
    os.makedirs(out_dir, exist_ok=True)
    fig_dir = os.path.join(out_dir, "figures")
    files = StudyFiles(res, output_root)
    figs = make_figures(files, fig_dir)
    warnings = figure_warnings(figs)

    def section(name, build_parts, *args):
        """build_parts(*args), or a marked gap naming what results.json lacks."""
        try:
            return build_parts(*args)
        except BUILDER_ERRORS as err:
            reason = (f"section {name} cannot be written from results.json: "
                      f"{type(err).__name__}: {err}")
            warnings.append(f"gap: {reason}")
            return [f'<div class="gapfig" id="sec-gap-{H.esc(name)}"><b>Section missing '
                    f"(gap):</b> {H.esc(reason)}</div>"]
    parts = []
    parts += section("study", section_header, res)
    parts.append('<p><a href="#sec-cases">cases</a> | <a href="#sec-table">case table</a> | '
                 '<a href="#sec-histories">histories</a> | <a href="#sec-theory">theory</a> | '
                 '<a href="#sec-fit">plate sinkage</a> | <a href="#sec-stages">stages</a> | '
                 '<a href="#sec-hemisphere">hemisphere</a> | <a href="#sec-craters">craters</a> | '
                 '<a href="#sec-paraview">ParaView sections</a> | <a href="#sec-health">health</a> | <a href="#sec-provenance">provenance</a></p>')
    parts += section("cases", section_cases, res)
    parts += section("case-table", section_case_table, res)
    parts += section("histories", section_histories, figs, out_dir)
    parts += section("theory", section_theory, res, figs, out_dir)
    parts += section("fit", section_fit, res, figs, out_dir)
    parts += section("stages", section_stages, res, figs, out_dir)
    parts += section("hemisphere", section_hemisphere, res, figs, out_dir)
    parts += section("craters", section_craters, files, figs, out_dir, fig_dir, warnings)
    parts += section("paraview", section_paraview, files, out_dir, fig_dir, warnings, paraview)
    parts += section("health", section_health, res, figs, out_dir)
    parts += section("provenance", section_provenance, res)
    study = res.get("study") or {}
    parts.append(f'<p class="note">Data: <code>{H.esc(os.path.join(study.get("output_root") or "?", "study", "results.json"))}</code>. '
                 "Regenerate: <code>/usr/bin/python3 validation/report/make_report.py "
                 f"{H.esc(study.get('file'))}</code>.</p>")
    path = os.path.join(out_dir, "report.html")
    with open(path, "w", encoding="utf-8") as f:
        f.write(H.page(f"Validation report: {study.get('name')}", parts))
    with open(os.path.join(out_dir, "figures.json"), "w", encoding="utf-8") as f:
        json.dump({k: {"path": result_paths.recorded(v.path, REPO_ROOT, out_dir), "gap": v.gap,
                       "reason": v.reason, "notes": v.notes} for k, v in figs.items()},
                  f, indent=1)
    return path, figs, warnings


def build(study, tools, out_dir=None, analyze=True, log=print, paraview=True):
    """Analysis where missing (analyze_run.py on complete runs without crater.json), results,
    figures, HTML."""
    if analyze:
        pipeline.analyze_cases(study, log=log)
    res = pipeline.postprocess(study, tools, log=log)
    out_dir = out_dir or os.path.join(study.output_root, "report")
    return write_report(res, out_dir, study.output_root, paraview=paraview)
