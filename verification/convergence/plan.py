"""The runs a study implies: one derived scene per configuration, shared between ladders.

A configuration is the base scene with the study's overrides, the ladder's overrides and the
level's own setting (spacing, bed size, h/dp, kernel, CFL number, a scene key, the engine, or the
precision: `sph run --precision`, not a scene key).
Two levels that come to the same configuration (e.g. dp = 4 mm at h/dp = 1.7 in both the spacing
and the h/dp ladder) share one run. Its label names the spacing and every setting that differs
from the base scene, e.g. `dp-4mm`, `dp-4mm_hdp-1.3`, `dp-8mm_bed-0.4x0.4x0.35`,
`dp-4mm_engine-cpu`, `dp-8mm_precision-float64`; the run lives in `<output_root>/runs/<label>/`
and its scene file beside it as `<output_root>/runs/<label>.yaml`.

Bed sizes: the scene loader requires each side of the bed to be a whole number of particle
spacings (core/src/scene/scene_validate.cpp), and a ladder such as dp = 8, 5.66, 4, 2.83, 2 mm
on a 0.6 x 0.6 x 0.35 m bed cannot satisfy it at every level. With `bed_snap: nearest` (the
default) each side is rounded to the nearest whole number of spacings of its level; the change
is recorded per run (`bed_snap` in the plan and in results.json) and must stay within
`bed_snap_tolerance` (relative, default 0.02).

Precision: a GPU run computes in the precision its ladder asks (a `precision` ladder), else the
study's `precision`, else float32 (the GPU engine's default); a CPU run in float64, the only one
the CPU engine has; an `auto` run in what its ladder or the study asks, else whatever sph picks
(None: not checked). The label gets `precision-float64` whenever a run asks float64 of the GPU,
also when the study's own precision is float64, so that studies sharing an output_root never
share a run between precisions; an `auto` run that asks a precision gets `precision-<it>` (what
auto computes in otherwise depends on the machine, and sph refuses float32 where auto falls back
to the CPU).
"""

import copy
import dataclasses
import math
import os
import re

from verification.common import yaml_io

from . import studyfile


class PlanError(ValueError):
    """A study whose runs cannot be derived (the message names the file and key)."""


_SEG_RE = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)(?:\[([0-9]+)\])?")


def parse_path(path):
    """'bodies[0].mass_kg' -> ['bodies', 0, 'mass_kg']."""
    out = []
    for seg in path.split("."):
        m = _SEG_RE.fullmatch(seg)
        if not m:
            raise PlanError(f"bad scene key path '{path}'")
        out.append(m.group(1))
        if m.group(2) is not None:
            out.append(int(m.group(2)))
    return out


def get_path(doc, path, default=None):
    cur = doc
    for p in parse_path(path):
        if isinstance(p, int):
            if not isinstance(cur, list) or p >= len(cur):
                return default
            cur = cur[p]
        else:
            if not isinstance(cur, dict) or p not in cur:
                return default
            cur = cur[p]
    return cur


def set_path(doc, path, value):
    """Sets a dotted key in a scene document, creating blocks as needed (not list items)."""
    parts = parse_path(path)
    cur = doc
    for i, p in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(p, int):
            if not isinstance(cur, list) or p >= len(cur):
                raise PlanError(f"scene key '{path}': the base scene has no item [{p}] there")
            if last:
                cur[p] = value
            else:
                cur = cur[p]
        else:
            if not isinstance(cur, dict):
                raise PlanError(f"scene key '{path}': '{p}' is not inside a mapping in the base "
                                "scene")
            if last:
                cur[p] = value
            else:
                if cur.get(p) is None:
                    cur[p] = [] if isinstance(parts[i + 1], int) else {}
                cur = cur[p]


def fmt_number(x):
    """Compact, injective enough text of a number for labels (6 significant digits)."""
    return f"{x:.6g}"


def _fmt_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return fmt_number(v)
    if isinstance(v, list):
        return "x".join(_fmt_value(x) for x in v)
    return str(v)


def _label_part(key, value):
    if key == "numerics.particle_spacing_m":
        return f"dp-{fmt_number(value * 1000.0)}mm"
    short = studyfile.LABELS.get(key)
    if short is None and key.startswith("bodies["):
        short = "body" + key[len("bodies["):].replace("]", "", 1)
    if short is None:
        short = key.split(".", 1)[1] if key.split(".")[0] in ("numerics", "material", "run",
                                                             "domain", "initial_state") else key
    text = f"{short}-{_fmt_value(value)}"
    return re.sub(r"[^A-Za-z0-9._-]", "_", text)


def _same(a, b):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and \
            not isinstance(a, bool) and not isinstance(b, bool):
        return a == b or (math.isfinite(a) and abs(a - b) <= 1e-12 * max(abs(a), abs(b)))
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return a == b


@dataclasses.dataclass
class Run:
    label: str
    settings: dict         # scene key -> value (the level's setting, ladder + study overrides)
    engine: str
    scene_doc: dict        # the derived scene
    scene_path: str        # <output_root>/runs/<label>.yaml
    run_dir: str           # <output_root>/runs/<label>/
    log_path: str
    bed_requested: list
    bed_snapped: list
    dp: float
    precision: object = None  # what summary.json engine.precision must say; None: not asked

    @property
    def precision_option(self):
        """The `sph run --precision` value: given for GPU (and auto) runs that ask one, never for
        CPU runs (float64 is the CPU engine's only precision, and float32 is refused there)."""
        return None if self.engine == "cpu" else self.precision

    @property
    def bed_snap_change(self):
        """Largest relative change of a bed side by the snapping (0 when none)."""
        return max(abs(b - a) / a for a, b in zip(self.bed_requested, self.bed_snapped))


@dataclasses.dataclass
class Level:
    """One level of a ladder: its value (and spacing for crossed ladders) and its run."""
    ladder: str
    value: object
    spacing: object        # the dp of a crossed ladder's level, else None
    run: Run


@dataclasses.dataclass
class Plan:
    study: object
    base_doc: dict
    runs: dict             # label -> Run (in creation order)
    levels: dict           # ladder name -> [Level]

    def runs_of(self, ladder):
        return [lv.run for lv in self.levels[ladder]]


def snap_bed(bed, dp, symmetry="none"):
    """Each side rounded to the nearest whole number (>= 4) of spacings dp; an even number across
    a symmetry plane through the bed centre (domain.symmetry half: x; quarter: x and y), which
    must fall between particles (scene_validate.cpp, check_symmetry)."""
    mirrored = {"half": (0,), "quarter": (0, 1)}.get(symmetry, ())
    out = []
    for axis, side in enumerate(bed):
        if axis in mirrored:
            n = max(4, 2 * int(math.floor(side / (2 * dp) + 0.5)))
        else:
            n = max(4, int(math.floor(side / dp + 0.5)))
        out.append(round(n * dp, 12))
    return out


def run_precision(study, ladder, engine, asked):
    """The precision a run of `engine` computes in (see the module docstring); asked: the value of
    a precision ladder, else None. Float32 on the CPU engine is a PlanError (the engine may come
    from converge.py --engine, after the study file was checked)."""
    if engine == "cpu":
        why = studyfile.cpu_precision_problem(asked) if asked is not None else None
        if why:
            raise PlanError(f"{study.path}: ladder '{ladder.name}': value {asked}: {why}")
        return "float64"
    if asked is not None:
        return asked
    if engine == "gpu":
        return study.precision or studyfile.DEFAULT_PRECISION
    return study.precision           # auto: only what the study asks


def make_plan(study):
    """Derives every run of the study (no files are written)."""
    bed_snap, bed_snap_tolerance = study.bed_snap, study.bed_snap_tolerance
    try:
        base = yaml_io.load_file(study.base_scene)
    except yaml_io.YamlError as err:
        raise PlanError(f"{study.path}: base_scene: {err}") from err
    if not isinstance(base, dict):
        raise PlanError(f"{study.path}: base_scene: {study.base_scene} is not a scene mapping")
    base_name = base.get("name") if isinstance(base.get("name"), str) else "scene"
    base_eff = copy.deepcopy(base)
    base_eff.pop("name", None)
    for k, v in study.overrides.items():
        try:
            set_path(base_eff, k, copy.deepcopy(v))
        except PlanError as err:
            raise PlanError(f"{study.path}: overrides.{k}: {err}") from err
    if get_path(base_eff, "domain.bed_size_m") is None:
        raise PlanError(f"{study.path}: base_scene: {study.base_scene} has no domain.bed_size_m")
    if study.body is not None:
        names = [b.get("name") for b in (base_eff.get("bodies") or []) if isinstance(b, dict)]
        if study.body not in names:
            raise PlanError(f"{study.path}: body: '{study.body}' is not a body of the base scene "
                            f"(bodies: {', '.join(map(str, names)) or 'none'})")
    elif not base_eff.get("bodies"):
        raise PlanError(f"{study.path}: base_scene: {study.base_scene} has no bodies; the "
                        "study's quantities are body quantities")

    def effective(doc, key):
        v = get_path(doc, key)
        if v is None:
            for kind in studyfile.KINDS.values():
                if kind["key"] == key:
                    return kind["default"]
        return v

    def put(doc, key, value):
        """Sets key unless the base leaves it out and value is its default (so that equal
        configurations get equal scene files)."""
        if get_path(doc, key) is None and _same(value, effective(doc, key)):
            return
        set_path(doc, key, copy.deepcopy(value))

    runs, levels = {}, {}
    runs_dir = os.path.join(study.output_root, "runs")
    for ld in study.ladders:
        levels[ld.name] = []
        combos = []
        if ld.kind == "particle_spacing":
            combos = [(v, None) for v in ld.values]
        elif ld.spacings:
            combos = [(v, dp) for v in ld.values for dp in ld.spacings]
        else:
            combos = [(v, None) for v in ld.values]
        for value, spacing in combos:
            doc = copy.deepcopy(base_eff)
            settings = {}
            for k, v in ld.overrides.items():
                try:
                    put(doc, k, v)
                except PlanError as err:
                    raise PlanError(f"{study.path}: ladder '{ld.name}': overrides.{k}: {err}") \
                        from err
                settings[k] = v
            engine = ld.engine or study.engine
            if ld.kind == "engine":
                engine = value
            elif ld.kind == "precision":
                pass                 # sph run --precision, not a scene key
            else:
                try:
                    put(doc, ld.key, value)
                except PlanError as err:
                    raise PlanError(f"{study.path}: ladder '{ld.name}': {err}") from err
                settings[ld.key] = value
            if spacing is not None:
                set_path(doc, "numerics.particle_spacing_m", spacing)
                settings["numerics.particle_spacing_m"] = spacing
            dp = get_path(doc, "numerics.particle_spacing_m")
            if not studyfile.is_number(dp) or dp <= 0:
                raise PlanError(f"{study.path}: ladder '{ld.name}': no valid "
                                "numerics.particle_spacing_m in the base scene or the ladder")
            bed = get_path(doc, "domain.bed_size_m")
            if not (isinstance(bed, list) and len(bed) == 3 and all(studyfile.is_number(x)
                                                                   for x in bed)):
                raise PlanError(f"{study.path}: ladder '{ld.name}': domain.bed_size_m is not "
                                "[x, y, z]")
            bed_req = [float(x) for x in bed]
            symmetry = get_path(doc, "domain.symmetry")
            bed_new = snap_bed(bed_req, dp, symmetry if isinstance(symmetry, str) else "none") \
                if bed_snap == "nearest" else list(bed_req)
            change = max(abs(b - a) / a for a, b in zip(bed_req, bed_new))
            if change > bed_snap_tolerance:
                raise PlanError(
                    f"{study.path}: ladder '{ld.name}': bed {bed_req} at dp = {dp} m becomes "
                    f"{bed_new} (whole numbers of spacings), a change of {100 * change:.2g} % > "
                    f"bed_snap_tolerance {100 * bed_snap_tolerance:g} %; choose spacings that "
                    "divide the bed")
            set_path(doc, "domain.bed_size_m", bed_new)

            # Label: the spacing, then every setting that differs from the base.
            parts = [_label_part("numerics.particle_spacing_m", dp)]
            for key in sorted(settings, key=lambda k: (k != "numerics.smoothing_length_ratio",
                                                       k != "numerics.kernel",
                                                       k != "numerics.cfl_number",
                                                       k != "domain.bed_size_m", k)):
                if key == "numerics.particle_spacing_m":
                    continue
                if _same(settings[key], effective(base_eff, key)):
                    continue
                parts.append(_label_part(key, settings[key]))
            if engine != study.engine:
                parts.append(f"engine-{engine}")
            precision = run_precision(study, ld, engine,
                                      value if ld.kind == "precision" else None)
            if engine != "cpu" and precision is not None and \
                    (engine == "auto" or precision != studyfile.DEFAULT_PRECISION):
                parts.append(f"precision-{precision}")
            label = "_".join(parts)
            doc_named = {"name": f"{base_name}_{label}"}
            doc_named.update(doc)
            if label in runs:
                prev = runs[label]
                if prev.scene_doc != doc_named or prev.engine != engine or \
                        prev.precision != precision:
                    raise PlanError(f"{study.path}: ladder '{ld.name}': two different "
                                    f"configurations share the run label '{label}'")
                run = prev
            else:
                run = Run(label=label, settings=settings, engine=engine, scene_doc=doc_named,
                          scene_path=os.path.join(runs_dir, label + ".yaml"),
                          run_dir=os.path.join(runs_dir, label),
                          log_path=os.path.join(runs_dir, label + ".log"),
                          bed_requested=bed_req, bed_snapped=bed_new, dp=float(dp),
                          precision=precision)
                runs[label] = run
            levels[ld.name].append(Level(ladder=ld.name, value=value, spacing=spacing, run=run))
    return Plan(study=study, base_doc=base, runs=runs, levels=levels)


def scene_text(plan, run):
    """The derived scene file's text, with a header naming its origin."""
    study = plan.study
    rel_base = os.path.relpath(study.base_scene, study.root)
    lines = [f"Generated by verification/convergence/converge.py for the study '{study.name}'",
             f"({os.path.relpath(study.path, study.root)}); do not edit: it is rewritten from",
             f"the study file. Base scene: {rel_base}, with:"]
    for k, v in list(study.overrides.items()):
        lines.append(f"  {k}: {_fmt_value(v)} (study overrides)")
    for k, v in run.settings.items():
        lines.append(f"  {k}: {_fmt_value(v)}")
    if run.bed_snapped != run.bed_requested:
        lines.append(f"  domain.bed_size_m: {_fmt_value(run.bed_requested)} snapped to "
                     f"{_fmt_value(run.bed_snapped)} (whole numbers of spacings)")
    lines.append(f"Engine: {run.engine}" +
                 (f", precision {run.precision}" if run.precision else ""))
    return yaml_io.dumps(run.scene_doc, header="\n".join(lines))
