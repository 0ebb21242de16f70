#!/usr/bin/env python3
"""Recomputes committed convergence results from the raw outputs, independently of the tool.

    /usr/bin/python3 verification/convergence/recheck.py OUTPUT_ROOT [--pareto DIR ...]

For every `OUTPUT_ROOT/analysis/<study>/results.json` (what `converge.py analyze` wrote), with
nothing of the package verification.convergence imported (standard library only, its own formulas):
  - raw values: every run's and every ladder level's quantities are the run's own
    (`OUTPUT_ROOT/runs/<label>/summary.json`, bodies[0]);
  - refinements: the levels are raw values of the ladder's runs, sorted finest first; `h`, `f`
    are those levels; triplet i is levels i..i+2; `finest` is triplet 0; the summary (order,
    extrapolated, gci_fine, asymptotic_ratio, convergence) is the finest triplet's;
  - every triplet (f1 finest; eps21 = f2 - f1, eps32 = f3 - f2, R = eps21/eps32), recomputed:
    R, e_a21 = |eps21/f1|, e_a32 = |eps32/f2|, the classification (both differences zero:
    converged; one zero: degenerate; 0 < R < 1 monotone convergence, R >= 1 monotone
    divergence, -1 < R < 0 oscillatory convergence, R <= -1 oscillatory divergence), the
    signed order p, the fixed point of Celik et al. (2008) Eq. 3,
        p = (ln|eps32/eps21| + ln((r21^p - s)/(r32^p - s))) / ln r21,  s = sign(eps32/eps21),
    and, for a convergence with p > 0, f_ext = (r21^p f1 - f2)/(r21^p - 1), e_ext = |(f_ext -
    f1)/f_ext|, GCI_fine = 1.25 e_a21/(r21^p - 1), GCI_32 = 1.25 e_a32/(r32^p - 1) and
    GCI_32/(r21^p GCI_fine), which must be absent otherwise; for an oscillation, the half-range
    (max - min)/2 (Stern et al. 2001);
  - every least-squares fit f = f0 + C h^p: f0 and C are the linear least-squares solution at
    the reported p, the rms residual is theirs, and no p of a 400-point log scan of the tool's
    range [0.05, 8] nor within 1e-3 of p fits better;
  - every sensitivity: each level's f is the raw value of a run of the ladder with that value,
    f_ref is the reference level's, (f - f_ref)/|f_ref| and (max - min)/|f_ref|;
  - the study's reference values: the Richardson value (with its order and GCI) of the finest
    triplet of the ladder their source names, or that ladder's finest level where it says so.
For every `--pareto DIR` (what `converge.py pareto` wrote): the references in `provenance.json`
are the study's, and each run's error in `runs.csv` is |f - f_ext|/|f_ext| with f from its
summary.json.
Prints what it checked; exit 0 when everything agrees, 1 when anything differs (each named),
2 when a file is missing or unreadable (named).
"""
import argparse
import csv
import json
import math
import os
import re
import sys

QUANTITIES = ("peak_axial_force_n", "max_penetration_depth_m")
# Tolerances (relative). The recorded values are the tool's doubles: a recomputation in double
# of the same closed forms agrees to a few ulps (REL_EXACT). p is a root found by iteration
# (here and in the tool, to ~1e-15); what depends on it (f_ext, GCI) moves by about
# ln(r) r^p/(r^p - 1) ~ 2 times its error: largest difference seen 1.1e-14, and using r32 for
# r21 in a GCI (1.7e-8 apart on the sqrt-2 ladder) must still show: REL_ITERATED = 1e-11.
# runs.csv prints 6 significant digits: REL_PRINTED = 1e-5.
REL_EXACT = 1e-12
REL_ITERATED = 1e-11
REL_PRINTED = 1e-5
FS = 1.25                                # Roache's safety factor for three grids
FIT_RANGE = (0.05, 8.0)                  # the tool's range of fitted orders (richardson.py)
CONVERGED = "converged (no change between the grids)"
DEGENERATE = "degenerate (one difference is zero)"


class Unreadable(Exception):
    pass


class Checker:
    def __init__(self):
        self.checked = 0
        self.failures = []

    def fail(self, what):
        self.failures.append(what)

    def close(self, got, want, rel, what):
        self.checked += 1
        if got is None or want is None:
            if got is not want:
                self.fail(f"{what}: recomputed {want!r}, recorded {got!r}")
            return
        scale = max(abs(want), abs(got), 1e-300)
        if not abs(got - want) <= rel * scale:
            self.fail(f"{what}: recomputed {want!r}, recorded {got!r}")

    def equal(self, got, want, what):
        self.checked += 1
        if got != want:
            self.fail(f"{what}: recomputed {want!r}, recorded {got!r}")


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise Unreadable(f"cannot read {path}: {e}")


_summaries = {}


def raw_value(root, label, quantity):
    path = os.path.join(root, "runs", label, "summary.json")
    if path not in _summaries:
        _summaries[path] = read_json(path)
    try:
        return _summaries[path]["bodies"][0][quantity]
    except (KeyError, IndexError, TypeError):
        raise Unreadable(f"{path}: no bodies[0].{quantity}")


def classify(eps21, eps32):
    if eps21 == 0 and eps32 == 0:
        return CONVERGED
    if eps21 == 0 or eps32 == 0:
        return DEGENERATE
    r = eps21 / eps32
    if 0 < r < 1:
        return "monotone convergence"
    if r >= 1:
        return "monotone divergence"
    if -1 < r < 0:
        return "oscillatory convergence"
    return "oscillatory divergence"


def celik_order(eps21, eps32, r21, r32):
    """The signed p of Celik Eq. 3 by fixed-point iteration from the constant-ratio value;
    None if it does not settle (or r^p - s changes sign on the way)."""
    s = 1.0 if eps32 / eps21 > 0 else -1.0
    log_ratio = math.log(abs(eps32 / eps21))
    p = log_ratio / math.log(r21)
    for _ in range(1000):
        a, b = r21 ** p - s, r32 ** p - s
        if a == 0 or b == 0 or (a > 0) != (b > 0):
            return None
        nxt = (log_ratio + math.log(a / b)) / math.log(r21)
        if abs(nxt - p) <= 1e-15 * max(1.0, abs(p)):
            return nxt
        p = nxt
    return None


def check_triplet(c, t, where):
    (h1, h2, h3), (f1, f2, f3) = t["h"], t["f"]
    r21, r32 = h2 / h1, h3 / h2
    eps21, eps32 = f2 - f1, f3 - f2
    c.close(t["r21"], r21, REL_EXACT, where + " r21")
    c.close(t["r32"], r32, REL_EXACT, where + " r32")
    c.close(t["eps21"], eps21, REL_EXACT, where + " eps21")
    c.close(t["eps32"], eps32, REL_EXACT, where + " eps32")
    c.close(t["convergence_ratio"], eps21 / eps32 if eps32 != 0 else None, REL_EXACT, where + " R")
    c.close(t["e_a21"], abs(eps21 / f1) if f1 != 0 else None, REL_EXACT, where + " e_a21")
    c.close(t["e_a32"], abs(eps32 / f2) if f2 != 0 else None, REL_EXACT, where + " e_a32")
    kind = classify(eps21, eps32)
    c.equal(t["convergence"], kind, where + " classification")
    p = ext = e_ext = g21 = g32 = ratio = osc = None
    if kind == CONVERGED:
        ext, e_ext, g21, g32 = f1, 0.0, 0.0, 0.0
    elif kind != DEGENERATE:
        p = celik_order(eps21, eps32, r21, r32)
        if p is None:
            c.fail(f"{where}: the order iteration did not settle (recorded p = {t['order']!r})")
            return
        if kind.startswith("oscillatory"):
            osc = 0.5 * (max(f1, f2, f3) - min(f1, f2, f3))
        if kind in ("monotone convergence", "oscillatory convergence") and p > 0:
            rp = r21 ** p
            ext = (rp * f1 - f2) / (rp - 1)
            e_ext = abs((ext - f1) / ext) if ext != 0 else None
            g21 = FS * abs(eps21 / f1) / (rp - 1)
            g32 = FS * abs(eps32 / f2) / (r32 ** p - 1)
            ratio = g32 / (rp * g21) if g21 > 0 else None
    c.close(t["order"], p, REL_ITERATED, where + " order p")
    c.close(t["extrapolated"], ext, REL_ITERATED, where + " Richardson value")
    c.close(t["e_ext21"], e_ext, REL_ITERATED, where + " e_ext21")
    c.close(t["gci_fine21"], g21, REL_ITERATED, where + " GCI_fine")
    c.close(t["gci_32"], g32, REL_ITERATED, where + " GCI_32")
    c.close(t["asymptotic_ratio"], ratio, REL_ITERATED, where + " asymptotic ratio")
    c.close(t["oscillation_half_range"], osc, REL_EXACT, where + " oscillation half-range")


def linear_fit(h, f, p):
    """f0, C, rms of the least-squares fit f = f0 + C h^p at a fixed p."""
    x = [v ** p for v in h]
    n = len(x)
    mx, mf = sum(x) / n, sum(f) / n
    sxx = sum((a - mx) ** 2 for a in x)
    c_ = sum((a - mx) * (b - mf) for a, b in zip(x, f)) / sxx if sxx > 0 else 0.0
    f0 = mf - c_ * mx
    rms = math.sqrt(sum((f0 + c_ * a - b) ** 2 for a, b in zip(x, f)) / n)
    return f0, c_, rms


def check_fit(c, fit, h, f, where):
    if fit is None or fit.get("order") is None:
        c.equal(fit is None or len(h) < 3 or max(f) == min(f), True, where + " fit missing")
        return
    p = fit["order"]
    f0, c_, rms = linear_fit(h, f, p)
    scale = max(abs(v) for v in f)
    c.close(fit["f0"], f0, 1e-9, where + " fit f0")
    c.close(fit["C"], c_, 1e-9, where + " fit C")
    c.checked += 1
    if abs(fit["rms_residual"] - rms) > 1e-9 * scale:
        c.fail(f"{where} fit rms residual: recomputed {rms!r}, recorded {fit['rms_residual']!r}")
    lo, hi = FIT_RANGE
    scan = [lo * (hi / lo) ** (i / 400) for i in range(401)] + [p - 1e-3, p + 1e-3]
    c.checked += 1
    for q in scan:
        if lo <= q <= hi and linear_fit(h, f, q)[2] < rms * (1 - 1e-9) - 1e-15 * scale:
            c.fail(f"{where} fit order {p!r}: p = {q!r} fits better")
            break


def check_refinement(c, root, ref, quantity, ladder_labels, where):
    levels = ref["levels"]
    for lv in levels:
        c.equal(lv["label"] in ladder_labels, True, f"{where} level {lv['label']} is a run of the ladder")
        c.close(lv["f"], raw_value(root, lv["label"], quantity), REL_EXACT, f"{where} {lv['label']} (raw)")
    c.equal([lv["h"] for lv in levels], sorted(lv["h"] for lv in levels), where + " levels finest first")
    c.equal(ref["h"], [lv["h"] for lv in levels], where + " h")
    c.equal(ref["f"], [lv["f"] for lv in levels], where + " f")
    triplets = ref.get("triplets") or []
    c.equal(len(triplets), max(len(levels) - 2, 0), where + " number of triplets")
    for i, t in enumerate(triplets):
        c.equal((list(t["h"]), list(t["f"])), (ref["h"][i:i + 3], ref["f"][i:i + 3]), f"{where} triplet {i} levels")
        check_triplet(c, t, f"{where} triplet {i}")
    if triplets:
        c.equal(ref.get("finest"), triplets[0], where + " finest = triplet 0")
        fin = triplets[0]
        for key, tkey in (("order", "order"), ("extrapolated", "extrapolated"), ("gci_fine", "gci_fine21"),
                          ("asymptotic_ratio", "asymptotic_ratio"), ("convergence", "convergence")):
            c.equal(ref.get(key), fin[tkey], f"{where} summary {key}")
    check_fit(c, ref.get("fit"), ref["h"], ref["f"], where)


def check_sensitivity(c, root, s, quantity, ladder, where, spacing=None):
    ref = s["reference_f"]
    for lv in s["levels"]:
        runs = [x for x in ladder["levels"] if x["value"] == lv["value"] and x["state"] == "complete"
                and (spacing is None or x.get("spacing") == spacing)]
        raws = [raw_value(root, x["label"], quantity) for x in runs]
        c.equal(lv["f"] in raws, True, f"{where} level {lv['value']}: f {lv['f']!r} is a run's ({raws})")
        c.close(lv["relative_change"], (lv["f"] - ref) / abs(ref), REL_EXACT, f"{where} level {lv['value']}")
    c.equal(ref, s["levels"][s["reference_index"]]["f"], where + " reference level")
    values = [lv["f"] for lv in s["levels"]]
    c.close(s["relative_spread"], (max(values) - min(values)) / abs(ref), REL_EXACT, where + " spread")


def check_ladder(c, root, name, ladder, where):
    labels = {lv["label"] for lv in ladder["levels"] if lv["state"] == "complete"}
    for lv in ladder["levels"]:
        if lv["state"] == "complete":
            for q, v in lv["quantities"].items():
                c.close(v, raw_value(root, lv["label"], q), REL_EXACT, f"{where} {lv['label']} {q} (raw)")
    for q, qa in ladder["quantities"].items():
        w = f"{where}.{q}"
        if "refinement" in qa:
            check_refinement(c, root, qa["refinement"], q, labels, w + " refinement")
        for value, ref in (qa.get("refinement_per_value") or {}).items():
            if ref is not None:
                check_refinement(c, root, ref, q, labels, f"{w} refinement at {value}")
        if "sensitivity" in qa:
            check_sensitivity(c, root, qa["sensitivity"], q, ladder, w + " sensitivity")
        for spacing, s in (qa.get("sensitivity_per_spacing") or {}).items():
            check_sensitivity(c, root, s, q, ladder, f"{w} sensitivity at dp {spacing}", spacing=float(spacing))


def refinements_of(ladder, quantity):
    qa = ladder["quantities"].get(quantity, {})
    out = [qa["refinement"]] if qa.get("refinement") else []
    return out + [r for r in (qa.get("refinement_per_value") or {}).values() if r]


def check_references(c, results, where):
    for q, r in (results.get("reference") or {}).items():
        m = re.search(r"ladder '([^']+)'", r.get("source", ""))
        ladder = results["ladders"].get(m.group(1)) if m else None
        c.checked += 1
        if ladder is None:
            c.fail(f"{where} reference {q}: its source names no ladder of the study: {r.get('source')!r}")
            continue
        refs = refinements_of(ladder, q)
        if r["source"].startswith("Richardson"):
            ok = any(x.get("finest") and (x["finest"]["extrapolated"], x["finest"]["order"], x["finest"]["gci_fine21"])
                     == (r["value"], r["order"], r["gci_fine"]) for x in refs)
        elif r["source"].startswith("finest level"):
            ok = any(x["levels"] and x["levels"][0]["f"] == r["value"] for x in refs)
        else:
            ok = False
        if not ok:
            c.fail(f"{where} reference {q} = {r['value']!r} ({r['source']}): not that ladder's value")


def check_study(c, root, results, study):
    for label, run in (results.get("runs") or {}).items():
        if run.get("state") == "complete":
            for q, v in (run.get("quantities") or {}).items():
                c.close(v, raw_value(root, label, q), REL_EXACT, f"{study} run {label} {q} (raw)")
    for name, ladder in results.get("ladders", {}).items():
        check_ladder(c, root, name, ladder, f"{study} {name}")
    check_references(c, results, study)


def check_pareto(c, root, directory, studies):
    prov = read_json(os.path.join(directory, "provenance.json"))
    refs = {q: v["value"] for q, v in (prov.get("reference") or {}).items() if v.get("value") is not None}
    study = prov.get("study_name")
    if study in studies:
        want = {q: v["value"] for q, v in (studies[study].get("reference") or {}).items() if v.get("value") is not None}
        c.equal(refs, want, f"{directory} provenance references = {study}'s")
    path = os.path.join(directory, "runs.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise Unreadable(f"cannot read {path}: {e}")
    for row in rows:
        for q, ref in refs.items():
            recorded = row.get("error_" + q, "")
            if recorded == "":
                continue
            want = abs(raw_value(root, row["label"], q) - ref) / abs(ref)
            c.close(float(recorded), want, REL_PRINTED, f"{path} {row['label']} error_{q}")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="recheck.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("output_root", help="a study's output root: runs/ and analysis/ under it")
    ap.add_argument("--pareto", action="append", default=[], help="a Pareto directory of a study on that root")
    args = ap.parse_args(argv)
    analysis = os.path.join(args.output_root, "analysis")
    names = sorted(d for d in os.listdir(analysis) if os.path.isfile(os.path.join(analysis, d, "results.json"))) \
        if os.path.isdir(analysis) else []
    if not names:
        print(f"recheck.py: no {analysis}/<study>/results.json", file=sys.stderr)
        return 2
    c = Checker()
    studies = {}
    _summaries.clear()
    try:
        for study in names:
            before = c.checked
            studies[study] = read_json(os.path.join(analysis, study, "results.json"))
            check_study(c, args.output_root, studies[study], study)
            print(f"{study}: {c.checked - before} values recomputed")
        for directory in args.pareto:
            before = c.checked
            check_pareto(c, args.output_root, directory, studies)
            print(f"{directory}: {c.checked - before} values recomputed")
    except Unreadable as e:
        print(f"recheck.py: {e}", file=sys.stderr)
        return 2
    for failure in c.failures:
        print("DIFFERS:", failure)
    print(f"{c.checked} checked, {len(c.failures)} differ")
    return 1 if c.failures else 0


if __name__ == "__main__":
    sys.exit(main())
