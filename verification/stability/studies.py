"""The four stability studies of issue 5, part 3. Each returns a result dict (runs, measures,
checks) that report.py writes as results.json / results.md / results.csv and plots.

  cfl      the largest stable CFL factor per integrator (search.py) on a short impact
  bed      a settled bed (no body) for >= 1 s: surface drift and largest soil speed
  impact   impacts up to 16 m/s and 10 kg: completes, no watchdog, energy balance
  tension  cohesive soil pulled in tension with and without artificial stress: clumping
"""

import os

import numpy as np

from . import bounds, evaluate, metrics, runner, scenes, search, snapshots

REPO_SCENES = os.path.join("data", "scenes", "stability")
DEFAULT_SCENES = {
    "cfl": [os.path.join(REPO_SCENES, "cfl-impact.yaml"),
            os.path.join(REPO_SCENES, "impact-v16-m1.5.yaml")],
    "bed": [os.path.join(REPO_SCENES, "settled-bed.yaml")],
    "impact": [os.path.join(REPO_SCENES, "impact-v16-m1.5.yaml"),
               os.path.join(REPO_SCENES, "impact-v2-m10.yaml"),
               os.path.join(REPO_SCENES, "impact-v16-m10.yaml")],
    "tension": [os.path.join(REPO_SCENES, "tension-pullout.yaml")],
}
DEFAULT_CFL_LADDER = (0.2, 0.4, 0.6, 0.8, 1.0)
DEFAULT_CFL_TOLERANCE = 0.05


class Context:
    def __init__(self, sph, root, output_root, threads=None, timeout_s=None, fresh=False,
                 log=print):
        self.sph = sph
        self.root = root
        self.output_root = output_root
        self.threads = threads
        self.timeout_s = timeout_s
        self.fresh = fresh
        self.log = log

    def path(self, p):
        return p if os.path.isabs(p) else os.path.join(self.root, p)

    def rel(self, p):
        try:
            return os.path.relpath(p, self.root)
        except ValueError:
            return p


def _check(name, ok, measured, bound, why):
    return {"name": name, "pass": bool(ok), "measured": measured, "bound": bound, "why": why}


def _run(ctx, study, doc, label, header):
    """Writes and validates the scene, runs it (or reuses it), returns the run record."""
    run = runner.Run(os.path.join(ctx.output_root, study, "runs"), label)
    text = scenes.scene_text(doc, header)
    os.makedirs(os.path.dirname(run.scene_path), exist_ok=True)
    tmp = run.scene_path + ".validate.yaml"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    try:
        ok, msg = scenes.validate(ctx.sph, tmp)
    finally:
        os.unlink(tmp)
    if not ok:
        raise scenes.SceneError(f"{label}: sph validate refused the derived scene:\n{msg}")
    state, why, wall = runner.ensure(ctx.sph, run, text, threads=ctx.threads,
                                     timeout_s=ctx.timeout_s, fresh=ctx.fresh, log=ctx.log)
    return evaluate.run_record(run, doc, state, why, wall)


def _label_value(v):
    return f"{v:.4f}".rstrip("0").rstrip(".")


# ---------------------------------------------------------------------------------------- cfl
def _cfl_doc(base, integ, c, label):
    return scenes.derive(base, {"numerics.integrator": integ, "numerics.cfl_number": float(c)},
                         name=label)


def step_disorder(ref_rec, rec, scene_doc):
    """The time step's disorder: D (metrics.disorder) of the run's final arrangement against
    the reference run's final arrangement (same scene at a small CFL number), over the soil
    away from the bodies (evaluate.far_from_bodies on the initial snapshot)."""
    fr = snapshots.snapshot_files(ref_rec["run_dir"])
    fc = snapshots.snapshot_files(rec["run_dir"])
    if len(fr) < 2 or len(fc) < 2:
        return None
    first = snapshots.Snapshot(fc[0])
    ref_last = snapshots.Snapshot(fr[-1])
    last = snapshots.Snapshot(fc[-1])
    if not np.array_equal(ref_last.particle_id, last.particle_id):
        raise scenes.SceneError(f"{rec['label']}: its particles differ from the reference run's")
    far = evaluate.far_from_bodies(first, scene_doc, rec["h_m"])
    d = metrics.disorder(ref_last.position, last.position, rec["dp_m"], far)
    return {"rms": d["rms"], "p99": d["p99"], "count": d["count"],
            "time_difference_s": last.time_s - ref_last.time_s}


def cfl(ctx, scene_paths=None, ladder=DEFAULT_CFL_LADDER, tolerance=DEFAULT_CFL_TOLERANCE,
        integrators=None, min_expected=None, reference_cfl=None):
    """For every scene and every integrator the loader allows: a reference run at
    reference_cfl (default: half the smallest ladder value), then the ladder and the
    bisection (search.py) with stable = complete (no watchdog stop), energy balance below
    bounds.ENERGY_BALANCE, and the time step's disorder (step_disorder) below
    bounds.DISORDER."""
    scene_paths = scene_paths or DEFAULT_SCENES["cfl"]
    out = {"study": "cfl", "ladder": list(ladder), "tolerance": tolerance, "cases": [],
           "checks": []}
    for sp in scene_paths:
        base = scenes.load(ctx.path(sp))
        allowed = scenes.allowed_values(ctx.sph, base, "numerics.integrator")
        limit, inclusive = scenes.upper_limit(ctx.sph, base, "numerics.cfl_number")
        use = integrators or allowed
        unknown = [i for i in use if i not in allowed]
        if unknown:
            raise scenes.SceneError(f"integrator(s) {unknown} not allowed by the loader "
                                    f"(allowed: {allowed})")
        lad = sorted({float(v) for v in ladder if v < limit or (inclusive and v == limit)})
        if inclusive and (not lad or lad[-1] < limit):
            lad.append(limit)
        c_ref = float(reference_cfl) if reference_cfl else 0.5 * lad[0]
        ctx.log(f"cfl: {ctx.rel(ctx.path(sp))}: integrators {use} (the loader allows "
                f"{allowed}); ladder {lad} (the loader allows cfl_number "
                f"{'<=' if inclusive else '<'} {limit:g}); reference C = {c_ref:g}")
        for integ in use:
            ref_label = f"{base['name']}_{integ}_reference_cfl-{_label_value(c_ref)}"
            ref_doc = _cfl_doc(base, integ, c_ref, ref_label)
            ref = _run(ctx, "cfl", ref_doc, ref_label, [
                f"verification/stability CFL sweep, reference run: {ctx.rel(ctx.path(sp))} with",
                f"numerics.integrator = {integ}, numerics.cfl_number = {c_ref:g}"])
            ref_ok, ref_why = evaluate.stability_verdict(ref, disorder_key=None)
            ref["stable"] = ref_ok
            ref["unstable_because"] = ref_why
            records = {}

            def is_stable(c, integ=integ, records=records, ref=ref, ref_ok=ref_ok):
                label = f"{base['name']}_{integ}_cfl-{_label_value(c)}"
                doc = _cfl_doc(base, integ, c, label)
                rec = _run(ctx, "cfl", doc, label, [
                    f"verification/stability CFL sweep: {ctx.rel(ctx.path(sp))} with",
                    f"numerics.integrator = {integ}, numerics.cfl_number = {c:g}"])
                if rec["outcome"] == runner.COMPLETE and ref_ok:
                    sd = step_disorder(ref, rec, doc)
                    if sd:
                        rec["step_disorder_far_rms"] = sd["rms"]
                        rec["step_disorder_far_p99"] = sd["p99"]
                        rec["step_disorder_far_count"] = sd["count"]
                        rec["final_time_minus_reference_s"] = sd["time_difference_s"]
                stable, reasons = evaluate.stability_verdict(rec, disorder_key="step_disorder_far_rms")
                rec["stable"] = stable
                rec["unstable_because"] = reasons
                records[c] = rec
                ctx.log(f"    C = {c:g}: {'stable' if stable else 'UNSTABLE: ' + '; '.join(reasons)}")
                return stable

            if ref_ok:
                res = search.find_largest_stable(lad, is_stable, tolerance)
                runs = [records[v] for v, _ in res["trials"]]
            else:
                res = {"largest_stable": None, "first_unstable": None, "limited_by_range": False,
                       "notes": ["the reference run is not stable (" + "; ".join(ref_why) +
                                 "): nothing to compare with"]}
                runs = []
            case = {"scene": ctx.rel(ctx.path(sp)), "integrator": integ,
                    "loader_limit": limit, "loader_limit_inclusive": inclusive,
                    "ladder": lad, "reference_cfl": c_ref, "reference": ref,
                    "largest_stable": res["largest_stable"],
                    "first_unstable": res["first_unstable"],
                    "limited_by_range": res["limited_by_range"], "notes": res["notes"],
                    "runs": runs}
            out["cases"].append(case)
            if min_expected is not None:
                c_star = res["largest_stable"]
                out["checks"].append(_check(
                    f"largest stable CFL, {integ}, {os.path.basename(sp)}",
                    c_star is not None and c_star >= min_expected, c_star, f">= {min_expected}",
                    "the default (numerics.cfl_number 0.2, SPEC.md section 1) must be inside "
                    "the stable range"))
    return out


# ---------------------------------------------------------------------------------------- bed
def bed(ctx, scene_path=None):
    sp = scene_path or DEFAULT_SCENES["bed"][0]
    base = scenes.load(ctx.path(sp))
    if base.get("bodies"):
        raise scenes.SceneError(f"{sp}: the settled-bed scene must have no bodies")
    doc = scenes.derive(base, {})
    rec = _run(ctx, "bed", doc, base["name"], [
        f"verification/stability settled bed: {ctx.rel(ctx.path(sp))} as it is"])
    out = {"study": "bed", "scene": ctx.rel(ctx.path(sp)), "run": rec, "checks": []}
    dp = rec["dp_m"]
    T = float(base["run"]["end_time_s"])
    settle = float(scenes.get(base, "initial_state.settling.duration_s", 0.0) or 0.0)
    out["end_time_s"] = T
    out["settling_s"] = settle
    out["checks"].append(_check("run completes without a watchdog stop",
                                rec["outcome"] == runner.COMPLETE, rec["outcome"], "complete",
                                "the watchdog (docs/OUTPUTS.md) stops a run at NaN/Inf or a "
                                "runaway speed"))
    out["checks"].append(_check("physical time after settling", T >= bounds.MIN_SETTLED_DURATION_S,
                                T, f">= {bounds.MIN_SETTLED_DURATION_S} s", "the issue: at least 1 s"))
    if rec["outcome"] != runner.COMPLETE:
        return out
    files = snapshots.snapshot_files(rec["run_dir"])
    first = snapshots.Snapshot(files[0])
    top = metrics.top_layer(first.position, dp, first.soil)
    history = []
    release = None
    for f in files:
        s = snapshots.Snapshot(f)
        if release is None and s.time_s >= -1e-12:
            release = s
        d0 = metrics.surface_drift(first.position, s.position, top)
        row = {"time_s": s.time_s, "step": s.step,
               "drift_max_abs_m": d0["max_abs_m"], "drift_mean_m": d0["mean_m"],
               "max_soil_speed_m_s": float(s.speed()[s.soil].max())}
        if release is not None:
            d1 = metrics.surface_drift(release.position, s.position, top)
            row["drift_since_release_max_abs_m"] = d1["max_abs_m"]
            row["drift_since_release_mean_m"] = d1["mean_m"]
        history.append(row)
    out["snapshots"] = history
    out["top_layer_particles"] = int(len(top))
    out["release_snapshot_time_s"] = release.time_s if release is not None else None
    drift = max(r["drift_max_abs_m"] for r in history)
    drift_rel = max(r.get("drift_since_release_max_abs_m", 0.0) for r in history)
    out["drift_max_abs_m"] = drift
    out["drift_final_mean_m"] = history[-1]["drift_mean_m"]
    out["drift_since_release_max_abs_m"] = drift_rel
    out["drift_since_release_final_mean_m"] = history[-1].get("drift_since_release_mean_m")
    bound = bounds.SURFACE_DRIFT_DP * dp
    out["checks"].append(_check("surface drift since generation (max |z - z0|, top layer)",
                                drift < bound, drift, f"< dp/10 = {bound:g} m", "the issue"))
    out["checks"].append(_check("surface drift since release (max |z - z(0)|, top layer)",
                                drift_rel < bound, drift_rel, f"< dp/10 = {bound:g} m",
                                "the issue, measured from the first snapshot after settling"))
    ts = snapshots.read_timeseries(rec["run_dir"])
    t = ts["time_s"]
    v = ts["max_speed_m_s"]
    after = t >= 0
    out["timeseries"] = {"time_s": t.tolist(), "max_speed_m_s": v.tolist()}
    out["max_speed_after_release_m_s"] = float(v[after].max())
    out["max_speed_last_tenth_m_s"] = float(v[t >= 0.9 * T].max())
    out["max_speed_settling_m_s"] = float(v[~after].max()) if (~after).any() else None
    vb = bounds.SETTLED_SPEED_DP_PER_RUN * dp / T
    out["checks"].append(_check("largest soil speed after release (timeseries max_speed_m_s)",
                                out["max_speed_after_release_m_s"] < vb,
                                out["max_speed_after_release_m_s"], f"< (dp/10)/T = {vb:g} m/s",
                                "sustained over the run it would by itself leave the drift band"))
    out["checks"].append(_check("energy balance", rec["energy_balance_error"] < bounds.ENERGY_BALANCE,
                                rec["energy_balance_error"], f"< {bounds.ENERGY_BALANCE}",
                                "bounds.py ENERGY_BALANCE"))
    return out


# ------------------------------------------------------------------------------------- impact
def impact(ctx, scene_paths=None):
    scene_paths = scene_paths or DEFAULT_SCENES["impact"]
    out = {"study": "impact", "cases": [], "checks": []}
    for sp in scene_paths:
        base = scenes.load(ctx.path(sp))
        rec = _run(ctx, "impact", scenes.derive(base, {}), base["name"], [
            f"verification/stability impact: {ctx.rel(ctx.path(sp))} as it is"])
        body = (base.get("bodies") or [{}])[0]
        rec["mass_kg"] = body.get("mass_kg")
        rec["speed_m_s"] = abs((body.get("velocity_m_s") or [0, 0, -4])[2])
        rec["bed_depth_m"] = base["domain"]["bed_size_m"][2]
        ts = snapshots.read_timeseries(rec["run_dir"])
        if ts:
            name = body.get("name", "footpad")
            keep = {k: ts[k].tolist() for k in ("time_s", f"{name}_axial_force_n",
                                                f"{name}_penetration_depth_m", "max_speed_m_s",
                                                "energy_balance_error_j") if k in ts}
            rec["timeseries"] = keep
        stable, reasons = evaluate.stability_verdict(rec, disorder_key=None)
        rec["stable"] = stable
        rec["unstable_because"] = reasons
        out["cases"].append(rec)
        out["checks"].append(_check(
            f"{base['name']}: completes, no watchdog, energy balance < {bounds.ENERGY_BALANCE}",
            stable, {"outcome": rec["outcome"], "energy_balance_error": rec["energy_balance_error"]},
            f"complete and < {bounds.ENERGY_BALANCE}", "; ".join(reasons) or "the issue"))
        if rec["outcome"] == runner.COMPLETE and rec.get("bodies"):
            depth = rec["bodies"][0]["max_penetration_depth_m"]
            room = rec["bed_depth_m"] - 2.0 * rec["h_m"]
            out["checks"].append(_check(
                f"{base['name']}: the pad stays clear of the floor",
                depth < room, depth, f"< bed depth - 2h = {room:g} m",
                "an impact through the bed onto the floor's wall particles would test the "
                "walls, not the soil"))
    return out


# ------------------------------------------------------------------------------------ tension
def tension(ctx, scene_path=None, epsilons=(0.3, 0.0)):
    sp = scene_path or DEFAULT_SCENES["tension"][0]
    base = scenes.load(ctx.path(sp))
    out = {"study": "tension", "scene": ctx.rel(ctx.path(sp)), "cases": [], "checks": []}
    exponent = scenes.get(base, "numerics.artificial_stress.exponent", 2.25)
    for eps in epsilons:
        label = f"{base['name']}_as-{_label_value(eps)}"
        doc = scenes.derive(base, {"numerics.artificial_stress": {"epsilon": float(eps),
                                                                  "exponent": exponent}},
                            name=label)
        rec = _run(ctx, "tension", doc, label, [
            f"verification/stability tension: {ctx.rel(ctx.path(sp))} with",
            f"numerics.artificial_stress.epsilon = {eps:g}"])
        rec["epsilon"] = float(eps)
        history = []
        if rec["outcome"] == runner.COMPLETE:
            dp = rec["dp_m"]
            for f in snapshots.snapshot_files(rec["run_dir"]):
                s = snapshots.Snapshot(f)
                c = metrics.clumping(s.position, dp, s.soil)
                row = {"time_s": s.time_s, "step": s.step,
                       "clumped_fraction": c["clumped_fraction"],
                       "clumped_count": c["clumped_count"],
                       "min_pair_distance_dp": c["min_distance_dp"]}
                row.update(evaluate.tension_stats(s))
                history.append(row)
        rec["snapshots"] = history
        if history:
            rec["final_clumped_where"] = _clumped_where(rec, base)
            rec["max_tensile_principal_fraction"] = max(r["tensile_principal_fraction"]
                                                        for r in history)
            rec["max_mean_stress_pa"] = max(r["max_mean_stress_pa"] for r in history)
            rec["final_clumped_count"] = history[-1]["clumped_count"]
            rec["final_clumped_fraction"] = history[-1]["clumped_fraction"]
            rec["final_min_pair_distance_dp"] = history[-1]["min_pair_distance_dp"]
            rec["max_clumped_fraction"] = max(r["clumped_fraction"] for r in history)
            rec["min_min_pair_distance_dp"] = min(r["min_pair_distance_dp"] for r in history)
        ts = snapshots.read_timeseries(rec["run_dir"])
        if ts:
            name = (base.get("bodies") or [{}])[0].get("name", "pad")
            rec["timeseries"] = {k: ts[k].tolist() for k in ("time_s", f"{name}_axial_force_n")
                                 if k in ts}
        stable, reasons = evaluate.stability_verdict(rec, disorder_key=None)
        rec["stable"] = stable
        rec["unstable_because"] = reasons
        out["cases"].append(rec)
        out["checks"].append(_check(
            f"epsilon {eps:g}: completes, no watchdog, energy balance < {bounds.ENERGY_BALANCE}",
            stable, {"outcome": rec["outcome"], "energy_balance_error": rec["energy_balance_error"]},
            f"complete and < {bounds.ENERGY_BALANCE}", "; ".join(reasons) or "bounds.py"))
    by_eps = {c["epsilon"]: c for c in out["cases"]}
    on, off = by_eps.get(max(epsilons)), by_eps.get(min(epsilons))
    if on and off and on.get("snapshots") and off.get("snapshots"):
        frac = min(on["max_tensile_principal_fraction"], off["max_tensile_principal_fraction"])
        out["checks"].append(_check(
            "the scene puts the soil in tension (fraction of soil with a tensile largest "
            "principal stress, best snapshot, lower of the two runs)",
            frac >= bounds.TENSION_FRACTION, frac, f">= {bounds.TENSION_FRACTION}",
            "else the comparison tests nothing"))
        out["checks"].append(_check(
            f"fewer clumped particles with artificial stress (final snapshot, epsilon "
            f"{on['epsilon']:g} against {off['epsilon']:g})",
            on["final_clumped_count"] < off["final_clumped_count"],
            [on["final_clumped_count"], off["final_clumped_count"]], "first < second",
            "artificial stress (paper Eqs. 19-20) exists to stop the tensile instability's "
            "clumping"))
        out["checks"].append(_check(
            "smallest pair distance with artificial stress at least as large (final snapshot)",
            on["final_min_pair_distance_dp"] >= off["final_min_pair_distance_dp"],
            [on["final_min_pair_distance_dp"], off["final_min_pair_distance_dp"]],
            "first >= second", "as above"))
    return out


def _clumped_where(rec, scene_doc):
    """Where the clumped particles of the final snapshot came from: counts per initial soil
    layer (1 = the top layer) and how many started under a body's footprint."""
    files = snapshots.snapshot_files(rec["run_dir"])
    first, last = snapshots.Snapshot(files[0]), snapshots.Snapshot(files[-1])
    dp = rec["dp_m"]
    soil = last.soil
    nn = metrics.nearest_neighbour_distance(last.position, dp, soil)
    clumped = soil[nn < metrics.CLUMP_FRACTION_DP * dp]
    if len(clumped) == 0:
        return {"layers": {}, "under_a_body": 0, "count": 0}
    ztop = first.position[first.soil, 2].max()
    layer = np.rint((ztop - first.position[clumped, 2]) / dp).astype(int) + 1
    under = np.zeros(len(clumped), dtype=bool)
    for b, body in enumerate(scene_doc.get("bodies") or []):
        sel = (first.kind == snapshots.BODY) & (first.body_id == b)
        if sel.any():
            cx, cy = first.position[sel, 0].mean(), first.position[sel, 1].mean()
            r = np.hypot(first.position[clumped, 0] - cx, first.position[clumped, 1] - cy)
            under |= r < 0.5 * float(body.get("diameter_m", 0.083))
    values, counts = np.unique(layer, return_counts=True)
    return {"layers": {int(v): int(c) for v, c in zip(values, counts)},
            "under_a_body": int(under.sum()), "count": int(len(clumped))}


def all_pass(result):
    return all(c["pass"] for c in result.get("checks", []))
