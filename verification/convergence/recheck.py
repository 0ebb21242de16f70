#!/usr/bin/env python3
"""Recomputes committed convergence results from the raw outputs, independently of the tool.

    /usr/bin/python3 verification/convergence/recheck.py OUTPUT_ROOT [--pareto DIR ...]

For every `OUTPUT_ROOT/analysis/<study>/results.json` (what `converge.py analyze` wrote), and
with nothing of `sph_convergence` imported (standard library only, its own formulas):
  - every level value is the run's own: `OUTPUT_ROOT/runs/<label>/summary.json`, bodies[0];
  - every triplet (f1 finest; eps21 = f2 - f1, eps32 = f3 - f2, R = eps21/eps32):
    the classification (0 < R < 1 monotone convergence, R >= 1 monotone divergence,
    -1 < R < 0 oscillatory convergence, R <= -1 oscillatory divergence), and for a monotone
    convergence the order p (the fixed point of Celik et al. 2008 Eq. 3:
    p = |ln|eps32/eps21| + ln((r21^p - s)/(r32^p - s))| / ln r21, s = sign(eps32/eps21)),
    f_ext = (r21^p f1 - f2)/(r21^p - 1), GCI_fine = 1.25 |(f1 - f2)/f1|/(r21^p - 1),
    GCI_32 = 1.25 |(f2 - f3)/f2|/(r32^p - 1) and GCI_32/(r21^p GCI_fine);
  - every least-squares fit f = f0 + C h^p: f0 and C are the linear least-squares solution at
    the reported p, the reported rms residual is theirs, and unless the fit says it is at a
    bound of p, no p within 1e-3 of it has a smaller residual;
  - every sensitivity: (f - f_ref)/|f_ref| per level and (max - min)/|f_ref|.
For every `--pareto DIR` (what `converge.py pareto` wrote): each run's error in `runs.csv` is
|f - f_ext|/|f_ext| with f from its summary.json and f_ext from `provenance.json`.
Prints what it checked; exit 0 when everything agrees, 1 when anything differs (each named),
2 when a file is missing or unreadable.
"""
import argparse
import csv
import json
import math
import os
import sys

QUANTITIES = ("peak_axial_force_n", "max_penetration_depth_m")
# Tolerances (relative): the JSON values are the tool's doubles, so a recomputation in double
# agrees to round-off; the order is the root of an iteration stopped at ~1e-12, and GCI_32/GCI_21
# may use r21 or r32 (1.7e-8 apart here): 1e-7 covers both. runs.csv prints 6 significant digits.
REL_EXACT = 1e-12
REL_ITERATED = 1e-7
REL_PRINTED = 1e-5


class Checker:
    def __init__(self):
        self.checked = 0
        self.failures = []

    def close(self, got, want, rel, what):
        self.checked += 1
        scale = max(abs(want), abs(got), 1e-300)
        if not (abs(got - want) <= rel * scale):
            self.failures.append(f"{what}: recomputed {want!r}, recorded {got!r}")

    def equal(self, got, want, what):
        self.checked += 1
        if got != want:
            self.failures.append(f"{what}: recomputed {want!r}, recorded {got!r}")


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"recheck.py: cannot read {path}: {e}")


def raw_value(root, label, quantity, cache={}):
    path = os.path.join(root, "runs", label, "summary.json")
    if path not in cache:
        cache[path] = read_json(path)
    return cache[path]["bodies"][0][quantity]


def classify(eps21, eps32):
    if eps32 == 0:
        return None
    r = eps21 / eps32
    if 0 < r < 1:
        return "monotone convergence"
    if r >= 1:
        return "monotone divergence"
    if -1 < r < 0:
        return "oscillatory convergence"
    return "oscillatory divergence"


def celik_order(eps21, eps32, r21, r32):
    s = 1.0 if eps32 / eps21 > 0 else -1.0
    p = abs(math.log(abs(eps32 / eps21))) / math.log(r21)
    for _ in range(500):
        q = math.log((r21 ** p - s) / (r32 ** p - s))
        nxt = abs(math.log(abs(eps32 / eps21)) + q) / math.log(r21)
        if abs(nxt - p) < 1e-14 * max(1.0, p):
            return nxt
        p = nxt
    return p


def check_triplet(c, t, where):
    f1, f2, f3 = t["f"]
    h1, h2, h3 = t["h"]
    r21, r32 = h2 / h1, h3 / h2
    eps21, eps32 = f2 - f1, f3 - f2
    c.close(t["eps21"], eps21, REL_EXACT, where + " eps21")
    c.close(t["eps32"], eps32, REL_EXACT, where + " eps32")
    kind = classify(eps21, eps32)
    c.equal(t["convergence"], kind if kind else t["convergence"], where + " classification")
    if kind != "monotone convergence":
        return
    p = celik_order(eps21, eps32, r21, r32)
    c.close(t["order"], p, REL_ITERATED, where + " order p")
    rp = r21 ** p
    c.close(t["extrapolated"], (rp * f1 - f2) / (rp - 1), REL_ITERATED, where + " Richardson value")
    gci21 = 1.25 * abs((f1 - f2) / f1) / (rp - 1)
    gci32 = 1.25 * abs((f2 - f3) / f2) / (r32 ** p - 1)
    c.close(t["gci_fine21"], gci21, REL_ITERATED, where + " GCI_fine")
    c.close(t["gci_32"], gci32, REL_ITERATED, where + " GCI_32")
    c.close(t["asymptotic_ratio"], gci32 / (rp * gci21), REL_ITERATED, where + " asymptotic ratio")


def linear_fit(h, f, p):
    """f0, C, rms of the least-squares fit f = f0 + C h^p at a fixed p."""
    x = [v ** p for v in h]
    n = len(x)
    mx, mf = sum(x) / n, sum(f) / n
    sxx = sum((a - mx) ** 2 for a in x)
    c_ = sum((a - mx) * (b - mf) for a, b in zip(x, f)) / sxx
    f0 = mf - c_ * mx
    rms = math.sqrt(sum((f0 + c_ * a - b) ** 2 for a, b in zip(x, f)) / n)
    return f0, c_, rms


def check_fit(c, fit, refinement, where):
    if fit is None or fit.get("order") is None:
        return
    h, f, p = refinement["h"], refinement["f"], fit["order"]
    f0, c_, rms = linear_fit(h, f, p)
    scale = max(abs(v) for v in f)
    c.close(fit["f0"], f0, 1e-9, where + " fit f0")
    c.close(fit["C"], c_, 1e-9, where + " fit C")
    c.checked += 1
    if abs(fit["rms_residual"] - rms) > 1e-9 * scale:
        c.failures.append(f"{where} fit rms residual: recomputed {rms!r}, recorded {fit['rms_residual']!r}")
    if not fit.get("at_bound") and rms > 1e-12 * scale:
        c.checked += 1
        for q in (p - 1e-3, p + 1e-3):
            if linear_fit(h, f, q)[2] < rms * (1 - 1e-9):
                c.failures.append(f"{where} fit order {p}: p = {q} fits better")


def check_sensitivity(c, s, where):
    ref = s["reference_f"]
    values = [lv["f"] for lv in s["levels"]]
    for lv in s["levels"]:
        c.close(lv["relative_change"], (lv["f"] - ref) / abs(ref), REL_EXACT, f"{where} level {lv['value']}")
    c.close(s["relative_spread"], (max(values) - min(values)) / abs(ref), REL_EXACT, where + " spread")


def walk(c, root, node, where, quantity=None):
    """Every refinement, triplet, fit and sensitivity below `node` (quantity: the nearest
    quantity name above it)."""
    if isinstance(node, list):
        for i, v in enumerate(node):
            walk(c, root, v, f"{where}[{i}]", quantity)
        return
    if not isinstance(node, dict):
        return
    if {"label", "state", "quantities"} <= node.keys() and node["state"] == "complete":
        for q, v in node["quantities"].items():
            if v is not None:
                c.close(v, raw_value(root, node["label"], q), REL_EXACT, f"{where} {node['label']} {q} (raw)")
    if {"h", "f", "label"} <= node.keys() and quantity:
        c.close(node["f"], raw_value(root, node["label"], quantity), REL_EXACT, f"{where} {node['label']} (raw)")
    if {"r21", "r32", "convergence", "f", "h"} <= node.keys():
        check_triplet(c, node, where)
    if "fit" in node and "triplets" in node:
        check_fit(c, node["fit"], node, where)
    if "reference_f" in node:
        check_sensitivity(c, node, where)
    for k, v in node.items():
        walk(c, root, v, f"{where}.{k}", k if k in QUANTITIES else quantity)


def check_pareto(c, root, directory):
    prov = read_json(os.path.join(directory, "provenance.json"))
    refs = {q: v["value"] for q, v in prov.get("reference", {}).items() if v.get("value") is not None}
    path = os.path.join(directory, "runs.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"recheck.py: cannot read {path}: {e}")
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
    studies = sorted(d for d in os.listdir(analysis) if os.path.isfile(os.path.join(analysis, d, "results.json"))) \
        if os.path.isdir(analysis) else []
    if not studies:
        print(f"recheck.py: no {analysis}/<study>/results.json", file=sys.stderr)
        return 2
    c = Checker()
    for study in studies:
        before = c.checked
        results = read_json(os.path.join(analysis, study, "results.json"))
        walk(c, args.output_root, results.get("ladders", {}), study)
        print(f"{study}: {c.checked - before} values recomputed")
    for directory in args.pareto:
        before = c.checked
        check_pareto(c, args.output_root, directory)
        print(f"{directory}: {c.checked - before} errors recomputed")
    for failure in c.failures:
        print("DIFFERS:", failure)
    print(f"{c.checked} checked, {len(c.failures)} differ")
    return 1 if c.failures else 0


if __name__ == "__main__":
    sys.exit(main())
