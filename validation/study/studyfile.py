"""The study file (YAML, data/studies/*.yaml) and its validation.

Format (every key is listed in validation/study/README.md with its default):

    name: footpad-table3                  # required, A-Z a-z 0-9 . _ -
    description: text                     # optional
    root: ../..                           # optional: the directory relative paths start from,
                                          #   itself relative to this file (default ../.., the
                                          #   repository root for files in data/studies/)
    engine: auto                          # auto | cpu | gpu (sph run --engine)
    threads: 0                            # sph run --threads N (0: the program's default)
    output_root: runs/footpad-table3      # required: runs go to OUTPUT_ROOT/CASE
    scene_overrides:                      # optional: applied to every case's scene
      numerics.particle_spacing_m: 0.01   #   (dotted keys into the scene; overrides.py)
    cases:                                # required, one or more
      - name: case1-v2-m1.5               # required, unique, A-Z a-z 0-9 . _ -
        scene: data/scenes/paper/footpad-case1-v2-m1.5.yaml   # required, must exist
        role: impact                      # optional: impact | hemisphere | plate_sinkage
                                          #   (default from the scene: motion prescribed ->
                                          #   plate_sinkage, shape hemisphere_nosed ->
                                          #   hemisphere, else impact)
        scene_overrides:                  # optional: this case's (after the top level's)
          domain.symmetry: quarter
    matrix:                               # optional: each case x one variant of every axis
      cases: [case1-v2-m1.5]              # optional: the cases expanded (default: all)
      axes:
        boundary:                         # axis name
          - name: adami                   # required; case case1-v2-m1.5--adami
            suffix: adami                 # optional (default: name; "": no suffix)
            cases: [case1-v2-m1.5]        # optional: only for these cases (default: all)
            scene_overrides: {numerics.boundary_treatment: adami}
    A case with overrides runs the derived scene OUTPUT_ROOT/scenes/CASE.yaml (run_study.py
    writes it and checks it with sph validate first).
    theory:                               # optional
      bekker_sets:                        # default: the repository's Apollo set,
                                          #   [{name: apollo, file: data/theory/bekker-lunar-apollo.yaml}]
        - {name: apollo, file: data/theory/bekker-lunar-apollo.yaml}
      fit:                                # optional: the plate-sinkage fit
        case: plate-sinkage               # required: a case whose role is plate_sinkage
        min_depth_m: 0.010                # fit depths >= this (and >= min_depth_dp x dp, and
                                          #   >= the transient)
        min_depth_dp: 2                   # the resolution floor, in particle spacings
        max_depth_m: 0.100                # optional: fit depths <= this (default: all reached)
        transient_wave_transits: 4        # one-way P-wave transits of the bed depth skipped
        max_samples: 400                  # at most this many samples go to the fit
      use_scene_gap: false                # theory contact velocity after the scene's air gap
      curves:                             # the continuous theory curves (Fig. 6 style)
        velocity_m_s: [1.0, 9.0]          # v range at the reference mass
        mass_kg: [1.0, 7.0]               # m range at the reference velocity
        samples: 41
        reference_mass_kg: 1.5            # the by-velocity group (Fig. 8) has this mass
        reference_velocity_m_s: 2.0       # the by-mass group (Fig. 9) has this velocity

Every problem is reported, all at once, one per line as `<file>: <key>: <message>`
(StudyError); the command-line tools exit with status 2 on it.
"""

import dataclasses
import math
import os
import re

from verification.common import yaml_io

from . import REPO_ROOT, overrides as ovmod, scenes

NAME_RE = re.compile(r"^[A-Za-z0-9._-]+$")
ENGINES = ("auto", "cpu", "gpu")
ROLES = ("impact", "hemisphere", "plate_sinkage")
DEFAULT_BEKKER = ("apollo", "data/theory/bekker-lunar-apollo.yaml")

TOP_KEYS = ("name", "description", "root", "engine", "threads", "output_root",
            "scene_overrides", "cases", "matrix", "theory")
CASE_KEYS = ("name", "scene", "role", "scene_overrides")
RESERVED = ("study", "report", "scenes", "logs")     # OUTPUT_ROOT's own folders
THEORY_KEYS = ("bekker_sets", "fit", "use_scene_gap", "curves")
SET_KEYS = ("name", "file")
FIT_KEYS = ("case", "min_depth_m", "min_depth_dp", "max_depth_m", "transient_wave_transits",
            "max_samples")
CURVE_KEYS = ("velocity_m_s", "mass_kg", "samples", "reference_mass_kg",
              "reference_velocity_m_s")


class StudyError(ValueError):
    """A study file that cannot be used; one line per problem, `<file>: <key>: <message>`."""

    def __init__(self, problems):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


@dataclasses.dataclass
class Case:
    name: str
    scene_path: str        # absolute: what `sph run` gets (the derived scene with overrides)
    scene_ref: str         # the base scene as written in the study file
    role: str
    scene: object          # scenes.Scene (of the derived scene, with overrides)
    run_dir: str           # OUTPUT_ROOT/NAME
    base_scene_path: str = None   # absolute: the base scene file (scene_path without overrides)
    overrides: list = dataclasses.field(default_factory=list)  # overrides.Override, in order
    scene_doc: object = None      # the derived scene's YAML document (with overrides)
    base_case: str = None         # the cases[] entry (matrix: the one it was generated from)
    variant: dict = dataclasses.field(default_factory=dict)    # matrix: {axis: variant name}
    base_origin: str = ""         # cases[i] or cases[i].scene_overrides: for messages
    study_file: str = ""

    def override_values(self):
        return [(o.key, o.value) for o in self.overrides]


@dataclasses.dataclass
class BekkerSet:
    name: str
    path: str              # absolute
    fitted: bool = False   # the set written by the plate-sinkage fit


@dataclasses.dataclass
class FitSpec:
    case: str
    min_depth_m: float = 0.010
    min_depth_dp: float = 2.0
    max_depth_m: float = None
    transient_wave_transits: float = 4.0
    max_samples: int = 400


@dataclasses.dataclass
class CurveSpec:
    velocity_m_s: tuple = (1.0, 9.0)
    mass_kg: tuple = (1.0, 7.0)
    samples: int = 41
    reference_mass_kg: float = 1.5
    reference_velocity_m_s: float = 2.0


@dataclasses.dataclass
class Study:
    file: str
    name: str
    description: str
    root: str
    engine: str
    threads: int
    output_root: str
    cases: list
    bekker_sets: list
    fit: object            # FitSpec or None
    use_scene_gap: bool
    curves: object         # CurveSpec

    def case(self, name):
        for c in self.cases:
            if c.name == name:
                return c
        raise KeyError(name)

    def cases_with_role(self, role):
        return [c for c in self.cases if c.role == role]

    @property
    def study_dir(self):
        """OUTPUT_ROOT/study: the study's own outputs (results.json, fit, theory)."""
        return os.path.join(self.output_root, "study")


class _Checker:
    def __init__(self, file):
        self.file = file
        self.problems = []

    def fail(self, key, message):
        line = f"{self.file}: {key}: {message}"
        if line not in self.problems:          # a matrix may repeat one problem per case
            self.problems.append(line)

    def unknown(self, mapping, allowed, where):
        for k in mapping:
            if k not in allowed:
                self.fail(f"{where}{k}", "unknown key; allowed keys: " + ", ".join(allowed))

    def string(self, mapping, key, where, required=False, default=None):
        if key not in mapping or mapping[key] is None:
            if required:
                self.fail(where + key, "required key is missing")
            return default
        v = mapping[key]
        if not isinstance(v, str) or not v.strip():
            self.fail(where + key, f"must be a non-empty text string (got {v!r})")
            return default
        return v

    def number(self, mapping, key, where, default=None, lo=None, hi=None, lo_open=False,
               integer=False, allowed=""):
        if key not in mapping or mapping[key] is None:
            return default
        v = mapping[key]
        ok = not isinstance(v, bool)
        x = None
        if ok:
            try:
                x = float(v)
            except (TypeError, ValueError):
                ok = False
        if not ok:
            self.fail(where + key, f"must be a number (got {v!r})")
            return default
        if not math.isfinite(x):
            self.fail(where + key, f"must be a finite number (got {v!r})")
            return default
        if integer and x != int(x):
            self.fail(where + key, f"must be an integer (got {v!r})")
            return default
        if (lo is not None and (x <= lo if lo_open else x < lo)) or (hi is not None and x > hi):
            self.fail(where + key, f"value {v!r} is out of range; allowed: {allowed}")
            return default
        return int(x) if integer else x

    def boolean(self, mapping, key, where, default=False):
        if key not in mapping or mapping[key] is None:
            return default
        v = mapping[key]
        if not isinstance(v, bool):
            self.fail(where + key, f"must be true or false (got {v!r})")
            return default
        return v

    def pair(self, mapping, key, where, default):
        if key not in mapping or mapping[key] is None:
            return default
        v = mapping[key]
        if (not isinstance(v, list) or len(v) != 2 or
                any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in v)):
            self.fail(where + key, f"must be a list of two numbers [low, high] (got {v!r})")
            return default
        lo, hi = float(v[0]), float(v[1])
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
            self.fail(where + key, f"{v!r} is out of range; allowed: 0 < low < high")
            return default
        return (lo, hi)


def _resolve(root, path):
    return os.path.normpath(path if os.path.isabs(path) else os.path.join(root, path))


def parse_study(doc, file, output_root_override=None):
    """Study from a parsed YAML document; raises StudyError with every problem."""
    c = _Checker(file)
    if not isinstance(doc, dict):
        raise StudyError([f"{file}: (top level): must be a YAML mapping with the keys "
                          + ", ".join(TOP_KEYS)])
    c.unknown(doc, TOP_KEYS, "")
    name = c.string(doc, "name", "", required=True, default="")
    if name and not NAME_RE.match(name):
        c.fail("name", f"'{name}' must be one or more of A-Z a-z 0-9 . _ -")
    description = c.string(doc, "description", "", default="")
    root_ref = c.string(doc, "root", "", default="../..")
    root = _resolve(os.path.dirname(os.path.abspath(file)), root_ref)
    if not os.path.isdir(root):
        c.fail("root", f"'{root_ref}' resolves to {root}, which is not a directory")
    engine = c.string(doc, "engine", "", default="auto")
    if engine not in ENGINES:
        c.fail("engine", f"'{engine}' is not an engine; allowed: " + ", ".join(ENGINES))
        engine = "auto"
    threads = c.number(doc, "threads", "", default=0, lo=0, hi=4096, integer=True,
                       allowed="integer 0 <= threads <= 4096 (0: the program's default)")
    out_ref = c.string(doc, "output_root", "", required=True, default="")
    output_root = _resolve(root, output_root_override or out_ref or ".")

    top_overrides = ovmod.parse_block(c, doc.get("scene_overrides"), "scene_overrides")
    raw_cases = doc.get("cases")
    if raw_cases is None:
        c.fail("cases", "required key is missing (a list of {name, scene})")
        raw_cases = []
    elif not isinstance(raw_cases, list) or not raw_cases:
        c.fail("cases", "must be a non-empty list of {name, scene}")
        raw_cases = []
    bases = []                 # (i, name, scene ref, scene path, scene, role, overrides)
    for i, rc in enumerate(raw_cases):
        where = f"cases[{i}]."
        if not isinstance(rc, dict):
            c.fail(f"cases[{i}]", "must be a mapping with the keys " + ", ".join(CASE_KEYS))
            continue
        c.unknown(rc, CASE_KEYS, where)
        cname = c.string(rc, "name", where, required=True)
        if cname is not None and not NAME_RE.match(cname):
            c.fail(where + "name", f"'{cname}' must be one or more of A-Z a-z 0-9 . _ -")
        sref = c.string(rc, "scene", where, required=True)
        scene = None
        spath = None
        if sref is not None:
            spath = _resolve(root, sref)
            if not os.path.isfile(spath):
                c.fail(where + "scene", f"'{sref}' not found (looked for {spath})")
            else:
                try:
                    scene = scenes.load_scene(spath)
                except scenes.SceneError as err:
                    c.fail(where + "scene", str(err))
        role = c.string(rc, "role", where)
        if role is not None and role not in ROLES:
            c.fail(where + "role", f"'{role}' is not a role; allowed: " + ", ".join(ROLES))
            role = None
        case_overrides = ovmod.parse_block(c, rc.get("scene_overrides"),
                                           where + "scene_overrides")
        if cname and spath:
            bases.append((i, cname, sref, spath, scene, role, case_overrides))
    matrix = ovmod.parse_matrix(c, doc.get("matrix"), [b[1] for b in bases], NAME_RE)

    cases = []
    seen = set()
    for i, bname, sref, spath, base_scene, role, case_overrides in bases:
        where = f"cases[{i}]."
        for cname, variant, variant_overrides in ovmod.expand(c, bname, matrix):
            if cname in seen:
                c.fail(where + "name", f"'{cname}' appears more than once; case names are "
                       "unique" + (" (a matrix generated it)" if variant else ""))
            elif cname in RESERVED:
                c.fail(where + "name", f"'{cname}' is reserved for the study's own outputs")
            seen.add(cname)
            ovs = top_overrides + case_overrides + variant_overrides
            origin = where + "scene_overrides" if case_overrides else f"cases[{i}]"
            case = Case(name=cname, scene_path=spath, scene_ref=sref, role=role or "impact",
                        scene=base_scene, run_dir=os.path.join(output_root, cname),
                        base_scene_path=spath, overrides=ovs, base_case=bname,
                        variant=variant, base_origin=origin,
                        study_file=os.path.relpath(os.path.abspath(file), root))
            scene = base_scene
            if base_scene is not None and ovs:
                case.scene_path = os.path.join(output_root, "scenes", cname + ".yaml")
                try:
                    case.scene_doc = ovmod.derive(base_scene.doc, ovs, cname)
                    scene = scenes.parse_scene(case.scene_doc, case.scene_path)
                    scene.checks = ovmod.checks(case.scene_doc, ovs)
                except ovmod.OverrideError as err:
                    c.fail(f"{err.override.origin}.{err.override.key}",
                           f"case '{cname}': {err} ('{sref}')")
                    scene = None
                except scenes.SceneError as err:
                    c.fail(origin, f"case '{cname}': the derived scene: {err}")
                    scene = None
                case.scene = scene
            if scene is not None:
                if scene.body is None:
                    c.fail(where + "scene", f"'{sref}' has no body; a study case needs one")
                elif role is None:
                    case.role = scene.role()
                elif role == "plate_sinkage" and scene.body.motion != "prescribed":
                    c.fail(where + "role", "plate_sinkage needs a scene whose body has motion: "
                           f"prescribed ('{sref}' has motion: {scene.body.motion})")
            cases.append(case)

    theory = doc.get("theory")
    if theory is None:
        theory = {}
    if not isinstance(theory, dict):
        c.fail("theory", "must be a mapping with the keys " + ", ".join(THEORY_KEYS))
        theory = {}
    c.unknown(theory, THEORY_KEYS, "theory.")
    sets = []
    raw_sets = theory.get("bekker_sets")
    if raw_sets is None:  # the repository's Apollo set, wherever the study's root is
        raw_sets = [{"name": DEFAULT_BEKKER[0],
                     "file": os.path.join(REPO_ROOT, DEFAULT_BEKKER[1])}]
    if not isinstance(raw_sets, list):
        c.fail("theory.bekker_sets", "must be a list of {name, file}")
        raw_sets = []
    set_names = set()
    for i, rs in enumerate(raw_sets):
        where = f"theory.bekker_sets[{i}]."
        if not isinstance(rs, dict):
            c.fail(f"theory.bekker_sets[{i}]", "must be a mapping {name, file}")
            continue
        c.unknown(rs, SET_KEYS, where)
        sname = c.string(rs, "name", where, required=True)
        sfile = c.string(rs, "file", where, required=True)
        if sname is not None:
            if not NAME_RE.match(sname):
                c.fail(where + "name", f"'{sname}' must be one or more of A-Z a-z 0-9 . _ -")
            elif sname in set_names or sname == "fitted":
                c.fail(where + "name", f"'{sname}' is used twice or reserved ('fitted' is the "
                       "plate-sinkage fit's set)")
            set_names.add(sname)
        if sfile is not None:
            spath = _resolve(root, sfile)
            if not os.path.isfile(spath):
                c.fail(where + "file", f"'{sfile}' not found (looked for {spath})")
            elif sname:
                sets.append(BekkerSet(name=sname, path=spath))

    fit = None
    raw_fit = theory.get("fit")
    if raw_fit is not None:
        if not isinstance(raw_fit, dict):
            c.fail("theory.fit", "must be a mapping with the keys " + ", ".join(FIT_KEYS))
        else:
            w = "theory.fit."
            c.unknown(raw_fit, FIT_KEYS, w)
            fcase = c.string(raw_fit, "case", w, required=True)
            if fcase is not None:
                match = [x for x in cases if x.name == fcase]
                if not match:
                    if fcase not in seen:
                        c.fail(w + "case", f"'{fcase}' is not one of the cases ("
                               + ", ".join(x.name for x in cases) + ")")
                elif match[0].role != "plate_sinkage":
                    c.fail(w + "case", f"'{fcase}' is a {match[0].role} case; the fit needs a "
                           "plate_sinkage case (a body with motion: prescribed)")
            fit = FitSpec(
                case=fcase or "",
                min_depth_m=c.number(raw_fit, "min_depth_m", w, 0.010, lo=0, hi=10,
                                     lo_open=True, allowed="0 < min_depth_m <= 10"),
                min_depth_dp=c.number(raw_fit, "min_depth_dp", w, 2.0, lo=0, hi=1000,
                                      allowed="0 <= min_depth_dp <= 1000"),
                max_depth_m=c.number(raw_fit, "max_depth_m", w, None, lo=0, hi=10,
                                     lo_open=True, allowed="0 < max_depth_m <= 10"),
                transient_wave_transits=c.number(raw_fit, "transient_wave_transits", w, 4.0,
                                                 lo=0, hi=1000,
                                                 allowed="0 <= transient_wave_transits <= 1000"),
                max_samples=c.number(raw_fit, "max_samples", w, 400, lo=10, hi=100000,
                                     integer=True, allowed="integer 10 <= max_samples <= 100000"))
            if fit.max_depth_m is not None and fit.max_depth_m <= fit.min_depth_m:
                c.fail(w + "max_depth_m", f"{fit.max_depth_m} must exceed min_depth_m "
                       f"({fit.min_depth_m})")

    use_gap = c.boolean(theory, "use_scene_gap", "theory.")
    curves = CurveSpec()
    raw_curves = theory.get("curves")
    if raw_curves is not None:
        if not isinstance(raw_curves, dict):
            c.fail("theory.curves", "must be a mapping with the keys " + ", ".join(CURVE_KEYS))
        else:
            w = "theory.curves."
            c.unknown(raw_curves, CURVE_KEYS, w)
            curves = CurveSpec(
                velocity_m_s=c.pair(raw_curves, "velocity_m_s", w, curves.velocity_m_s),
                mass_kg=c.pair(raw_curves, "mass_kg", w, curves.mass_kg),
                samples=c.number(raw_curves, "samples", w, curves.samples, lo=2, hi=1000,
                                 integer=True, allowed="integer 2 <= samples <= 1000"),
                reference_mass_kg=c.number(raw_curves, "reference_mass_kg", w,
                                           curves.reference_mass_kg, lo=0, hi=1e6, lo_open=True,
                                           allowed="0 < reference_mass_kg <= 1e6"),
                reference_velocity_m_s=c.number(raw_curves, "reference_velocity_m_s", w,
                                                curves.reference_velocity_m_s, lo=0, hi=1000,
                                                lo_open=True,
                                                allowed="0 < reference_velocity_m_s <= 1000"))

    if c.problems:
        raise StudyError(c.problems)
    return Study(file=os.path.abspath(file), name=name, description=description, root=root,
                 engine=engine, threads=threads, output_root=output_root, cases=cases,
                 bekker_sets=sets, fit=fit, use_scene_gap=use_gap, curves=curves)


def load_study(path, output_root_override=None):
    """Reads and validates a study file; raises StudyError (every line names the file)."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as err:
        raise StudyError([f"{path}: (file): cannot be read ({err.strerror})"]) from err
    try:
        doc = yaml_io.loads(text, path)
    except yaml_io.YamlError as err:
        raise StudyError([f"{path}: (file): not valid YAML ({err.where()})"]) from err
    return parse_study(doc, path, output_root_override)
