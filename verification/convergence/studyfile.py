"""Convergence study files: format, validation and the runs they imply.

A study file (YAML, see verification/convergence/README.md) names a base scene and one or more
ladders. Every problem is collected and reported together as `<file>: <key>: <message>` lines
(StudyError), in the style of the scene loader (data/scenes/README.md): unknown keys (with the
keys allowed there and the nearest one), wrong types, values out of range, missing required keys.
"""

import dataclasses
import math
import os
import re

from verification.common import yaml_io

NAME_RE = re.compile(r"^[A-Za-z0-9._-]+$")
KEY_PATH_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\[[0-9]+\])?(\.[A-Za-z_][A-Za-z0-9_]*(\[[0-9]+\])?)*$")

ENGINES = ("cpu", "gpu", "auto")
# `sph run --precision`: the GPU engine's real type, float32 unless asked (app/main.cpp); the CPU
# engine is float64 only and sph refuses float32 with it (exit status 2).
PRECISIONS = ("float32", "float64")
DEFAULT_PRECISION = "float32"
KERNELS = ("hyperbolic", "cubic_spline", "wendland_c2")
QUANTITIES = {
    # summary.json bodies[] key: (unit, description)
    "peak_axial_force_n": ("N", "peak axial force (vertical force of the soil on the body)"),
    "max_penetration_depth_m": ("m", "maximum penetration depth z_surface - z_lowest (SPEC 3)"),
    "max_displacement_from_start_m": ("m", "maximum H = Z0 - Z (paper Eq. 32, includes the gap)"),
    "final_penetration_depth_m": ("m", "final penetration depth"),
    "peak_axial_force_time_s": ("s", "time of the peak axial force"),
    "max_penetration_depth_time_s": ("s", "time of the maximum penetration depth"),
}
DEFAULT_QUANTITIES = ["peak_axial_force_n", "max_penetration_depth_m"]
SCENE_BLOCKS = ("material", "numerics", "initial_state", "domain", "bodies", "run")

# Ladder kinds: the scene key each one sets, whether its values refine (an order of convergence
# is computed when there are three or more levels), and the scene default when the base scene
# leaves the key out (data/scenes/README.md).
KINDS = {
    "particle_spacing": {"key": "numerics.particle_spacing_m", "refines": True, "default": None},
    "cfl_number": {"key": "numerics.cfl_number", "refines": True, "default": 0.2},
    "bed_size": {"key": "domain.bed_size_m", "refines": False, "default": None},
    "smoothing_length_ratio": {"key": "numerics.smoothing_length_ratio", "refines": False,
                               "default": 1.7},
    "kernel": {"key": "numerics.kernel", "refines": False, "default": "hyperbolic"},
    "engine": {"key": None, "refines": False, "default": None},
    "precision": {"key": None, "refines": False, "default": None},
    "scene_key": {"key": None, "refines": False, "default": None},
}
# Short names used in run labels.
LABELS = {"numerics.particle_spacing_m": "dp", "numerics.smoothing_length_ratio": "hdp",
          "numerics.kernel": "kernel", "numerics.cfl_number": "cfl", "domain.bed_size_m": "bed"}

TOP_KEYS = ("name", "description", "base_scene", "root", "engine", "precision", "threads",
            "output_root", "results_dir", "quantities", "body", "overrides", "ladders",
            "reference", "expect", "safety_factor", "timeout_s", "bed_snap", "bed_snap_tolerance")
LADDER_KEYS = ("name", "kind", "key", "values", "spacings", "reference", "overrides", "engine",
               "description")
EXPECT_KEYS = ("ladder", "quantity", "observed_order", "fit_order", "convergence",
               "asymptotic_ratio", "max_gci", "at", "max_relative_change", "why")
CONVERGENCE_EXPECT = ("monotone", "convergent", "any")
REFERENCE_KEYS = ("ladder", "at", "method")
REFERENCE_METHODS = ("finest_triplet", "least_squares")


def cpu_precision_problem(value):
    """Why a precision cannot run on the CPU engine (None when it can): it is float64 only."""
    if value == "float64":
        return None
    return (f"precision {value} on the cpu engine: the CPU engine computes in float64 only "
            "(sph run --precision refuses anything else); run this ladder on engine gpu, or "
            "leave it out")


class StudyError(ValueError):
    """An invalid study file; str() is one `<file>: <key>: <message>` line per problem."""

    def __init__(self, problems):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


def _edit_distance(a, b):
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i]
        for j, cb in enumerate(b, 1):
            cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb)))
        prev = cur
    return prev[-1]


def _unknown_key_message(key, allowed):
    msg = f"unknown key; allowed here: {', '.join(allowed)}"
    near = min(allowed, key=lambda k: _edit_distance(key, k))
    if _edit_distance(key, near) <= 2:
        msg += f" (did you mean '{near}'?)"
    return msg


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


@dataclasses.dataclass
class Ladder:
    name: str
    kind: str
    key: object          # scene key path (None for engine and precision)
    values: list
    spacings: list       # [] or dp values crossed with the values
    reference: object    # reference value (sensitivity) or None
    overrides: dict
    engine: object
    description: str

    @property
    def refines(self):
        return KINDS[self.kind]["refines"]


@dataclasses.dataclass
class Expectation:
    ladder: str
    quantity: str
    observed_order: object     # [lo, hi] on the finest triplet's p
    fit_order: object          # [lo, hi] on the least-squares p
    convergence: str           # monotone | convergent | any
    asymptotic_ratio: object   # [lo, hi]
    max_gci: object
    at: object                 # for crossed ladders: the ladder value whose spacing series
    max_relative_change: object
    why: str


@dataclasses.dataclass
class Study:
    path: str
    name: str
    description: str
    root: str
    base_scene: str           # absolute path
    engine: str
    threads: object
    output_root: str          # absolute path
    results_dir: str          # absolute path
    quantities: list
    body: object
    overrides: dict
    ladders: list
    reference_ladder: object  # name of the ladder whose extrapolation is the reference
    reference_at: object
    expectations: list
    safety_factor: float
    timeout_s: object
    bed_snap: str = "nearest"
    bed_snap_tolerance: float = 0.02
    reference_method: str = "finest_triplet"
    precision: object = None  # the GPU runs' precision; None: float32, the GPU engine's default

    def ladder(self, name):
        for ld in self.ladders:
            if ld.name == name:
                return ld
        raise KeyError(name)


def _check_keys(doc, allowed, where, problems, fname):
    for k in doc:
        if k not in allowed:
            problems.append(f"{fname}: {where}{k}: {_unknown_key_message(str(k), list(allowed))}")


def _check_value(kind, v, where, problems, fname):
    """Range check of one ladder value of the given kind."""
    if kind == "particle_spacing":
        if not is_number(v) or not math.isfinite(v):
            problems.append(f"{fname}: {where}: expected a number (dp in m), got {v!r}")
        elif not 0.0 < v <= 1.0:
            problems.append(f"{fname}: {where}: value {v} is out of range; allowed: 0 < dp <= 1")
    elif kind == "cfl_number":
        if not is_number(v) or not math.isfinite(v):
            problems.append(f"{fname}: {where}: expected a number, got {v!r}")
        elif not 0.0 < v <= 1.0:
            problems.append(f"{fname}: {where}: value {v} is out of range; allowed: 0 < C <= 1")
    elif kind == "smoothing_length_ratio":
        if not is_number(v) or not math.isfinite(v):
            problems.append(f"{fname}: {where}: expected a number (h/dp), got {v!r}")
        elif not 1.0 <= v <= 3.0:
            problems.append(f"{fname}: {where}: value {v} is out of range; allowed: "
                            "1 <= h/dp <= 3")
    elif kind == "bed_size":
        if not (isinstance(v, list) and len(v) == 3 and all(is_number(x) for x in v)):
            problems.append(f"{fname}: {where}: expected [x, y, z] in m, got {v!r}")
        elif not all(0.0 < x <= 100.0 for x in v):
            problems.append(f"{fname}: {where}: value {v} is out of range; allowed: "
                            "0 < each <= 100")
    elif kind == "kernel":
        if v not in KERNELS:
            problems.append(f"{fname}: {where}: value {v!r} is not allowed; allowed: "
                            f"{', '.join(KERNELS)}")
    elif kind == "engine":
        if v not in ENGINES:
            problems.append(f"{fname}: {where}: value {v!r} is not allowed; allowed: "
                            f"{', '.join(ENGINES)}")
    elif kind == "precision":
        if v not in PRECISIONS:
            problems.append(f"{fname}: {where}: value {v!r} is not allowed; allowed: "
                            f"{', '.join(PRECISIONS)}")
    elif kind == "scene_key":
        if isinstance(v, dict) or v is None:
            problems.append(f"{fname}: {where}: expected a scalar or a list, got {v!r}")


def _check_overrides(doc, where, problems, fname):
    if doc is None:
        return {}
    if not isinstance(doc, dict):
        problems.append(f"{fname}: {where}: expected a mapping of scene keys (e.g. "
                        "'run.snapshot_every_steps: 0'), got {doc!r}")
        return {}
    out = {}
    for k, v in doc.items():
        k = str(k)
        if not KEY_PATH_RE.match(k):
            problems.append(f"{fname}: {where}.{k}: not a scene key path (blocks and keys "
                            "separated by '.', list items as [N], e.g. bodies[0].mass_kg)")
            continue
        top = re.split(r"[.\[]", k)[0]
        if top not in SCENE_BLOCKS:
            problems.append(f"{fname}: {where}.{k}: unknown scene block '{top}'; allowed: "
                            f"{', '.join(SCENE_BLOCKS)}")
            continue
        out[k] = v
    return out


def _range_pair(v, where, problems, fname, lo_min=None):
    if not (isinstance(v, list) and len(v) == 2 and all(is_number(x) and math.isfinite(x)
                                                         for x in v)):
        problems.append(f"{fname}: {where}: expected [low, high], got {v!r}")
        return None
    if v[0] > v[1]:
        problems.append(f"{fname}: {where}: low {v[0]} is above high {v[1]}")
        return None
    return [float(v[0]), float(v[1])]


def load_study(path):
    """Reads and validates a study file; returns a Study or raises StudyError (all problems)."""
    fname = str(path)
    try:
        doc = yaml_io.load_file(path)
    except yaml_io.YamlError as err:
        raise StudyError([str(err)]) from err
    problems = []
    if not isinstance(doc, dict):
        raise StudyError([f"{fname}: the study file must be a mapping of keys"])
    _check_keys(doc, TOP_KEYS, "", problems, fname)

    name = doc.get("name")
    if name is None:
        problems.append(f"{fname}: name: required key missing")
    elif not isinstance(name, str) or not NAME_RE.match(name):
        problems.append(f"{fname}: name: {name!r} is not allowed; allowed: one or more of "
                        "A-Z a-z 0-9 . _ -")
        name = None
    description = doc.get("description") or ""
    if not isinstance(description, str):
        problems.append(f"{fname}: description: expected text")
        description = ""

    root_rel = doc.get("root", "../..")
    if not isinstance(root_rel, str):
        problems.append(f"{fname}: root: expected a path")
        root_rel = "../.."
    root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(fname)), root_rel))

    def rel(p):
        return p if os.path.isabs(p) else os.path.normpath(os.path.join(root, p))

    base = doc.get("base_scene")
    base_abs = None
    if base is None:
        problems.append(f"{fname}: base_scene: required key missing")
    elif not isinstance(base, str):
        problems.append(f"{fname}: base_scene: expected a path (relative to the repository "
                        "root)")
    else:
        base_abs = rel(base)
        if not os.path.isfile(base_abs):
            problems.append(f"{fname}: base_scene: no such file: {base} (looked for {base_abs})")

    engine = doc.get("engine", "auto")
    if engine not in ENGINES:
        problems.append(f"{fname}: engine: value {engine!r} is not allowed; allowed: "
                        f"{', '.join(ENGINES)}")
    precision = doc.get("precision")
    if precision is not None and precision not in PRECISIONS:
        problems.append(f"{fname}: precision: value {precision!r} is not allowed; allowed: "
                        f"{', '.join(PRECISIONS)} (the GPU runs' sph run --precision)")
        precision = None
    threads = doc.get("threads")
    if threads is not None and not (isinstance(threads, int) and not isinstance(threads, bool)
                                    and 0 <= threads <= 4096):
        problems.append(f"{fname}: threads: value {threads!r} is out of range; allowed: an "
                        "integer 0..4096 (0: all)")
    timeout = doc.get("timeout_s")
    if timeout is not None and not (is_number(timeout) and timeout > 0):
        problems.append(f"{fname}: timeout_s: value {timeout!r} is out of range; allowed: > 0")

    out_root = doc.get("output_root", f"runs/{name or 'study'}")
    if not isinstance(out_root, str):
        problems.append(f"{fname}: output_root: expected a path")
        out_root = f"runs/{name or 'study'}"
    results_dir = doc.get("results_dir", f"benchmarks/results/{name or 'study'}")
    if not isinstance(results_dir, str):
        problems.append(f"{fname}: results_dir: expected a path")
        results_dir = f"benchmarks/results/{name or 'study'}"

    quantities = doc.get("quantities", list(DEFAULT_QUANTITIES))
    if not isinstance(quantities, list) or not quantities:
        problems.append(f"{fname}: quantities: expected a non-empty list; allowed items: "
                        f"{', '.join(QUANTITIES)}")
        quantities = list(DEFAULT_QUANTITIES)
    for i, q in enumerate(quantities):
        if q not in QUANTITIES:
            problems.append(f"{fname}: quantities[{i}]: {q!r} is not allowed; allowed: "
                            f"{', '.join(QUANTITIES)}")
    if len(set(map(str, quantities))) != len(quantities):
        problems.append(f"{fname}: quantities: a quantity is listed twice")
    body = doc.get("body")
    if body is not None and not (isinstance(body, str) and NAME_RE.match(body)):
        problems.append(f"{fname}: body: expected a body name of the base scene")

    fs = doc.get("safety_factor", 1.25)
    if not is_number(fs) or not 1.0 <= fs <= 3.0:
        problems.append(f"{fname}: safety_factor: value {fs!r} is out of range; allowed: "
                        "1 <= Fs <= 3 (Roache: 1.25 with three or more grids)")
        fs = 1.25

    overrides = _check_overrides(doc.get("overrides"), "overrides", problems, fname)
    bed_snap = doc.get("bed_snap", "nearest")
    if bed_snap not in ("nearest", "none"):
        problems.append(f"{fname}: bed_snap: {bed_snap!r} is not allowed; allowed: nearest "
                        "(round each bed side to whole spacings), none")
        bed_snap = "nearest"
    snap_tol = doc.get("bed_snap_tolerance", 0.02)
    if not is_number(snap_tol) or not 0.0 <= snap_tol <= 0.2:
        problems.append(f"{fname}: bed_snap_tolerance: value {snap_tol!r} is out of range; "
                        "allowed: 0 <= tolerance <= 0.2 (relative change of a bed side)")
        snap_tol = 0.02

    ladders = []
    raw_ladders = doc.get("ladders")
    if raw_ladders is None:
        problems.append(f"{fname}: ladders: required key missing")
        raw_ladders = []
    elif not isinstance(raw_ladders, list) or not raw_ladders:
        problems.append(f"{fname}: ladders: expected a non-empty list of ladders")
        raw_ladders = []
    names = set()
    for i, ld in enumerate(raw_ladders):
        w = f"ladders[{i}]"
        if not isinstance(ld, dict):
            problems.append(f"{fname}: {w}: expected a mapping (name, kind, values, ...)")
            continue
        _check_keys(ld, LADDER_KEYS, w + ".", problems, fname)
        lname = ld.get("name")
        if lname is None:
            problems.append(f"{fname}: {w}.name: required key missing")
        elif not isinstance(lname, str) or not NAME_RE.match(lname):
            problems.append(f"{fname}: {w}.name: {lname!r} is not allowed; allowed: one or more "
                            "of A-Z a-z 0-9 . _ -")
        elif lname in names:
            problems.append(f"{fname}: {w}.name: ladder '{lname}' is defined twice")
        else:
            names.add(lname)
        kind = ld.get("kind")
        if kind is None:
            problems.append(f"{fname}: {w}.kind: required key missing; allowed: "
                            f"{', '.join(KINDS)}")
            continue
        if kind not in KINDS:
            problems.append(f"{fname}: {w}.kind: {kind!r} is not allowed; allowed: "
                            f"{', '.join(KINDS)}")
            continue
        key = KINDS[kind]["key"]
        if kind == "scene_key":
            key = ld.get("key")
            if key is None:
                problems.append(f"{fname}: {w}.key: required for kind scene_key (a scene key "
                                "path such as numerics.artificial_viscosity.alpha)")
            elif not isinstance(key, str) or not KEY_PATH_RE.match(key) or \
                    re.split(r"[.\[]", key)[0] not in SCENE_BLOCKS:
                problems.append(f"{fname}: {w}.key: {key!r} is not a scene key path in one of "
                                f"the blocks {', '.join(SCENE_BLOCKS)}")
                key = None
        elif "key" in ld:
            problems.append(f"{fname}: {w}.key: only for kind scene_key (kind {kind} sets "
                            f"{key or 'the ' + kind})")
        values = ld.get("values")
        if values is None:
            problems.append(f"{fname}: {w}.values: required key missing")
            values = []
        elif not isinstance(values, list):
            problems.append(f"{fname}: {w}.values: expected a list")
            values = []
        for j, v in enumerate(values):
            _check_value(kind, v, f"{w}.values[{j}]", problems, fname)
        minimum = 3 if kind == "particle_spacing" else 2
        if isinstance(values, list) and len(values) < minimum:
            problems.append(f"{fname}: {w}.values: {len(values)} level(s); a {kind} ladder needs "
                            f"at least {minimum}")
        if len({repr(v) for v in values}) != len(values):
            problems.append(f"{fname}: {w}.values: a value is listed twice")
        spacings = ld.get("spacings", [])
        if kind == "particle_spacing" and "spacings" in ld:
            problems.append(f"{fname}: {w}.spacings: not for a particle_spacing ladder (its "
                            "values are the spacings)")
            spacings = []
        if not isinstance(spacings, list):
            problems.append(f"{fname}: {w}.spacings: expected a list of dp in m")
            spacings = []
        for j, v in enumerate(spacings):
            _check_value("particle_spacing", v, f"{w}.spacings[{j}]", problems, fname)
        if len({repr(v) for v in spacings}) != len(spacings):
            problems.append(f"{fname}: {w}.spacings: a value is listed twice")
        reference = ld.get("reference")
        if reference is not None:
            _check_value(kind, reference, f"{w}.reference", problems, fname)
            if isinstance(values, list) and reference not in values:
                problems.append(f"{fname}: {w}.reference: {reference!r} is not one of the "
                                "values")
        lengine = ld.get("engine")
        if lengine is not None and lengine not in ENGINES:
            problems.append(f"{fname}: {w}.engine: value {lengine!r} is not allowed; allowed: "
                            f"{', '.join(ENGINES)}")
        if kind == "engine" and lengine is not None:
            problems.append(f"{fname}: {w}.engine: not for an engine ladder (its values are the "
                            "engines)")
        if kind == "precision" and (lengine or engine) == "cpu":
            for j, v in enumerate(values):
                why = cpu_precision_problem(v) if v in PRECISIONS else None
                if why:
                    problems.append(f"{fname}: {w}.values[{j}]: ladder '{lname}': {why}")
        lover = _check_overrides(ld.get("overrides"), f"{w}.overrides", problems, fname)
        if key is not None and key in lover:
            problems.append(f"{fname}: {w}.overrides.{key}: the ladder itself sets this key")
        ldesc = ld.get("description") or ""
        ladders.append(Ladder(name=lname or f"ladder{i}", kind=kind, key=key,
                              values=list(values) if isinstance(values, list) else [],
                              spacings=list(spacings), reference=reference, overrides=lover,
                              engine=lengine, description=str(ldesc)))

    ref_doc = doc.get("reference")
    ref_ladder, ref_at, ref_method = None, None, "finest_triplet"
    if ref_doc is not None:
        if not isinstance(ref_doc, dict):
            problems.append(f"{fname}: reference: expected a mapping (ladder: NAME)")
        else:
            _check_keys(ref_doc, REFERENCE_KEYS, "reference.", problems, fname)
            ref_ladder = ref_doc.get("ladder")
            ref_at = ref_doc.get("at")
            ref_method = ref_doc.get("method", "finest_triplet")
            if ref_method not in REFERENCE_METHODS:
                problems.append(f"{fname}: reference.method: {ref_method!r} is not allowed; "
                                f"allowed: {', '.join(REFERENCE_METHODS)}")
                ref_method = "finest_triplet"
            match = [ld for ld in ladders if ld.name == ref_ladder]
            if not match:
                problems.append(f"{fname}: reference.ladder: {ref_ladder!r} is not a ladder of "
                                "this study")
            elif not (match[0].kind == "particle_spacing" or match[0].spacings):
                problems.append(f"{fname}: reference.ladder: '{ref_ladder}' has no spacing "
                                "series to extrapolate (a particle_spacing ladder, or a ladder "
                                "with spacings)")
            elif match[0].spacings and ref_at not in match[0].values:
                problems.append(f"{fname}: reference.at: required for a crossed ladder: one of "
                                f"its values {match[0].values}")
    else:
        for ld in ladders:
            if ld.kind == "particle_spacing":
                ref_ladder = ld.name
                break

    expectations = []
    raw_exp = doc.get("expect", [])
    if not isinstance(raw_exp, list):
        problems.append(f"{fname}: expect: expected a list")
        raw_exp = []
    for i, e in enumerate(raw_exp):
        w = f"expect[{i}]"
        if not isinstance(e, dict):
            problems.append(f"{fname}: {w}: expected a mapping")
            continue
        _check_keys(e, EXPECT_KEYS, w + ".", problems, fname)
        el = e.get("ladder")
        match = [ld for ld in ladders if ld.name == el]
        if el is None:
            problems.append(f"{fname}: {w}.ladder: required key missing")
        elif not match:
            problems.append(f"{fname}: {w}.ladder: {el!r} is not a ladder of this study")
        q = e.get("quantity")
        if q is None:
            problems.append(f"{fname}: {w}.quantity: required key missing")
        elif q not in quantities:
            problems.append(f"{fname}: {w}.quantity: {q!r} is not one of the study's quantities "
                            f"({', '.join(map(str, quantities))})")
        oo = e.get("observed_order")
        oo = _range_pair(oo, f"{w}.observed_order", problems, fname) if oo is not None else None
        fo = e.get("fit_order")
        fo = _range_pair(fo, f"{w}.fit_order", problems, fname) if fo is not None else None
        ar = e.get("asymptotic_ratio")
        ar = _range_pair(ar, f"{w}.asymptotic_ratio", problems, fname) if ar is not None else None
        conv = e.get("convergence", "convergent")
        if conv not in CONVERGENCE_EXPECT:
            problems.append(f"{fname}: {w}.convergence: {conv!r} is not allowed; allowed: "
                            f"{', '.join(CONVERGENCE_EXPECT)}")
        mg = e.get("max_gci")
        if mg is not None and not (is_number(mg) and mg > 0):
            problems.append(f"{fname}: {w}.max_gci: expected a positive number (relative, "
                            "0.05 = 5 %)")
        mrc = e.get("max_relative_change")
        if mrc is not None and not (is_number(mrc) and mrc > 0):
            problems.append(f"{fname}: {w}.max_relative_change: expected a positive number")
        at = e.get("at")
        if match:
            ld = match[0]
            refines = ld.kind == "particle_spacing" or ld.refines or ld.spacings
            if (oo or fo or ar or mg) and not refines:
                problems.append(f"{fname}: {w}: ladder '{el}' ({ld.kind}) has no refinement "
                                "series: only max_relative_change can be expected of it")
            if ld.spacings and (oo or fo or ar or mg) and at not in ld.values:
                problems.append(f"{fname}: {w}.at: required for the crossed ladder '{el}': "
                                f"one of its values {ld.values}")
        if not any(x is not None for x in (oo, fo, ar, mg, mrc)):
            problems.append(f"{fname}: {w}: nothing to check (give observed_order, fit_order, "
                            "asymptotic_ratio, max_gci or max_relative_change)")
        why = e.get("why") or ""
        expectations.append(Expectation(ladder=el, quantity=q, observed_order=oo, fit_order=fo,
                                        convergence=conv, asymptotic_ratio=ar, max_gci=mg, at=at,
                                        max_relative_change=mrc, why=str(why)))

    if problems:
        raise StudyError(problems)
    return Study(path=os.path.abspath(fname), name=name, description=description.strip(),
                 root=root, base_scene=base_abs, engine=engine, threads=threads,
                 output_root=rel(out_root), results_dir=rel(results_dir),
                 quantities=list(quantities), body=body, overrides=overrides, ladders=ladders,
                 reference_ladder=ref_ladder, reference_at=ref_at, expectations=expectations,
                 safety_factor=float(fs), timeout_s=timeout, bed_snap=bed_snap,
                 bed_snap_tolerance=float(snap_tol), reference_method=ref_method,
                 precision=precision)
