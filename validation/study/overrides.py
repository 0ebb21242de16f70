"""Scene overrides of a study file: one base scene run under several model choices, each case's
scene derived as base + overrides and written to OUTPUT_ROOT/scenes/CASE.yaml.

An override is `dotted.key: value`. The key is a path into the scene's YAML: mapping keys
separated by dots, list entries by `[i]` (`numerics.boundary_treatment`,
`run.stop_when.at_rest`, `bodies[0].mass_kg`). Every step but the last must be a mapping (or
a list, for `[i]`) in the base scene as overridden so far; a missing mapping key is added (a
key the base leaves to its default), a missing list entry is an error. The value replaces the
old one whole (a mapping value replaces the mapping: `run.stop_when: {at_rest: true}` leaves
the other stop_when keys at their defaults); `null` removes the key (its default applies).

Where overrides come from, applied in this order (a later one wins):
  scene_overrides                         top level: every case of the study
  cases[i].scene_overrides                that case (and the cases generated from it)
  matrix.axes.AXIS[j].scene_overrides     the variant of each axis a generated case takes
Two axes may not set the same key (or one a key inside the other's).

The derived scene's `name` is the case's name (unless an override sets `name`). Whether the
derived scene is valid is for the program to say: `sph validate` (validate()) runs on each one
before anything runs, and its message comes back as a study-file problem naming the override
that set the key it names.
"""

import collections
import copy
import itertools
import math
import os
import re
import subprocess
import tempfile
import textwrap

from verification.common import yaml_io

# origin: where in the study file it was given, e.g. cases[2].scene_overrides
Override = collections.namedtuple("Override", "key value origin")
VARIANT_KEYS = ("name", "suffix", "cases", "scene_overrides")
MATRIX_KEYS = ("cases", "axes")

_SEGMENT = re.compile(r"([A-Za-z0-9_]+)((?:\[[0-9]+\])*)$")
_INDEX = re.compile(r"\[([0-9]+)\]")


class OverrideError(ValueError):
    """An override that cannot be applied to its base scene (the message says why); override:
    the Override, when derive() raised it."""
    override = None


def parse_key(key):
    """['numerics', 'boundary_treatment'] for 'numerics.boundary_treatment'; list indices are
    ints: 'bodies[0].mass_kg' -> ['bodies', 0, 'mass_kg']. OverrideError if malformed."""
    if not isinstance(key, str) or not key:
        raise OverrideError(f"{key!r} is not a dotted key (e.g. numerics.boundary_treatment)")
    out = []
    for seg in key.split("."):
        m = _SEGMENT.match(seg)
        if not m:
            raise OverrideError(f"'{key}' is not a dotted key: each part is a scene key "
                                "(A-Z a-z 0-9 _), optionally followed by [index]")
        out.append(m.group(1))
        out += [int(i) for i in _INDEX.findall(m.group(2))]
    return out


def key_text(path):
    """The inverse of parse_key."""
    s = ""
    for p in path:
        s += f"[{p}]" if isinstance(p, int) else ("." if s else "") + p
    return s


def _kind(v):
    return ("a mapping" if isinstance(v, dict) else "a list" if isinstance(v, list)
            else f"the value {v!r}")


def apply(doc, overrides):
    """A new document: doc (a scene's parsed YAML, left unchanged) with each (key, value) of
    overrides applied in order. OverrideError naming the key's part that does not fit."""
    out = copy.deepcopy(doc)
    for key, value in overrides:
        path = parse_key(key)
        node = out
        for depth, part in enumerate(path[:-1]):
            where = key_text(path[:depth]) or "the scene's top level"
            nxt = path[depth + 1]
            if isinstance(part, int):
                if not isinstance(node, list):
                    raise OverrideError(f"{where} is {_kind(node)} in the base scene, not a list")
                if part >= len(node):
                    raise OverrideError(f"{where} has {len(node)} entries in the base scene; "
                                        f"[{part}] is not one of them")
                child = node[part]
            else:
                if not isinstance(node, dict):
                    raise OverrideError(f"{where} is {_kind(node)} in the base scene, not a "
                                        "mapping")
                child = node.get(part)
                if child is None:                 # a block or map left to its defaults
                    if isinstance(nxt, int):
                        raise OverrideError(f"{key_text(path[:depth + 1])} is not in the base "
                                            "scene, so it has no list entries to override")
                    child = node[part] = {}
            node = child
        last = path[-1]
        where = key_text(path[:-1]) or "the scene's top level"
        if isinstance(last, int):
            if not isinstance(node, list):
                raise OverrideError(f"{where} is {_kind(node)} in the base scene, not a list")
            if last >= len(node):
                raise OverrideError(f"{where} has {len(node)} entries in the base scene; "
                                    f"[{last}] is not one of them")
            if value is None:
                raise OverrideError("a list entry cannot be removed (null)")
            node[last] = copy.deepcopy(value)
        else:
            if not isinstance(node, dict):
                raise OverrideError(f"{where} is {_kind(node)} in the base scene, not a mapping")
            if value is None:
                node.pop(last, None)
            else:
                node[last] = copy.deepcopy(value)
    return out


def derive(doc, overrides, name):
    """The derived scene: doc with `name: name`, then every Override applied in order.
    OverrideError (with .override set) at the first that does not apply."""
    out = copy.deepcopy(doc)
    if isinstance(out, dict):
        out["name"] = name
    for o in overrides:
        try:
            out = apply(out, [(o.key, o.value)])
        except OverrideError as err:
            err.override = o
            raise
    return out


def checks(derived_doc, overrides):
    """{key: value in the derived scene} for every overridden key still there: what a run's
    scene.resolved.yaml must hold for the run to be of this case (rundirs' staleness)."""
    out = {}
    for o in overrides:
        try:
            out[o.key] = lookup(derived_doc, o.key)
        except KeyError:                       # removed (null): the default, unknown here
            out.pop(o.key, None)
    return out


# ----------------------------------------------------------------------------- study file
Variant = collections.namedtuple("Variant", "axis name suffix cases overrides")


def parse_block(c, raw, origin):
    """The Overrides of a study file's `scene_overrides` mapping at origin (c: the study
    file's checker, whose fail(key, message) records a problem)."""
    if raw is None:
        return []
    if not isinstance(raw, dict):
        c.fail(origin, "must be a mapping {dotted.key: value} (e.g. "
               "{numerics.boundary_treatment: adami, domain.symmetry: quarter})")
        return []
    out = []
    for k, v in raw.items():
        try:
            parse_key(k)
        except OverrideError as err:
            c.fail(f"{origin}.{k}", str(err))
            continue
        out.append(Override(k, v, origin))
    return out


def _names(c, raw, where, allowed):
    if not isinstance(raw, list) or not raw or not all(isinstance(n, str) for n in raw):
        c.fail(where, "must be a non-empty list of case names")
        return None
    bad = [n for n in raw if n not in allowed]
    for n in bad:
        c.fail(where, f"'{n}' is not one of the cases it may name (" + ", ".join(allowed) + ")")
    return None if bad else list(raw)


def parse_matrix(c, raw, case_names, name_re):
    """The study file's `matrix` block: (the names of the cases it expands, [(axis,
    [Variant])]), or None when there is none (or it is unusable: problems recorded)."""
    if raw is None:
        return None
    if not isinstance(raw, dict):
        c.fail("matrix", "must be a mapping with the keys " + ", ".join(MATRIX_KEYS))
        return None
    c.unknown(raw, MATRIX_KEYS, "matrix.")
    selected = list(case_names)
    if raw.get("cases") is not None:
        selected = _names(c, raw["cases"], "matrix.cases", case_names) or []
    axes_raw = raw.get("axes")
    if not isinstance(axes_raw, dict) or not axes_raw:
        c.fail("matrix.axes", "required: a mapping {AXIS: [variant, ...]}, each variant a "
               "mapping with the keys " + ", ".join(VARIANT_KEYS))
        return None
    axes = []
    for axis, vs in axes_raw.items():
        w = f"matrix.axes.{axis}"
        if not isinstance(axis, str) or not name_re.match(axis):
            c.fail(w, "an axis name is one or more of A-Z a-z 0-9 . _ -")
            continue
        if not isinstance(vs, list) or not vs:
            c.fail(w, "must be a non-empty list of variants {" + ", ".join(VARIANT_KEYS) + "}")
            continue
        variants, names, suffixes = [], set(), set()
        for j, v in enumerate(vs):
            wj = f"{w}[{j}]"
            if not isinstance(v, dict):
                c.fail(wj, "must be a mapping with the keys " + ", ".join(VARIANT_KEYS))
                continue
            c.unknown(v, VARIANT_KEYS, wj + ".")
            name = c.string(v, "name", wj + ".", required=True)
            if name is None:
                continue
            if not name_re.match(name):
                c.fail(wj + ".name", f"'{name}' must be one or more of A-Z a-z 0-9 . _ -")
                continue
            if name in names:
                c.fail(wj + ".name", f"'{name}' appears twice in axis '{axis}'")
            names.add(name)
            suffix = v.get("suffix", name)
            if suffix is None:
                suffix = ""
            if not isinstance(suffix, str) or (suffix and not name_re.match(suffix)):
                c.fail(wj + ".suffix", f"{suffix!r} must be text of A-Z a-z 0-9 . _ - (or \"\": "
                       "the variant adds nothing to the case name)")
                continue
            if suffix in suffixes:
                c.fail(wj + ".suffix", f"'{suffix}' is the case-name suffix of another variant "
                       f"of axis '{axis}' (the generated names would clash)")
            suffixes.add(suffix)
            vcases = None
            if v.get("cases") is not None:
                vcases = _names(c, v["cases"], wj + ".cases", selected)
                if vcases is None:
                    continue
            variants.append(Variant(axis, name, suffix, vcases,
                                    parse_block(c, v.get("scene_overrides"),
                                                wj + ".scene_overrides")))
        axes.append((axis, variants))
    return selected, axes


def expand(c, base_name, matrix):
    """[(case name, {axis: variant name}, [Override])] of one cases[] entry: one per
    combination of the variants (one per axis) that apply to it, named
    BASE--SUFFIX1--SUFFIX2 (empty suffixes left out); [(base_name, {}, [])] when the matrix does
    not expand it."""
    if matrix is None or base_name not in matrix[0]:
        return [(base_name, {}, [])]
    per_axis = []
    for axis, variants in matrix[1]:
        ok = [v for v in variants if v.cases is None or base_name in v.cases]
        if not ok:
            c.fail(f"matrix.axes.{axis}", f"no variant applies to case '{base_name}' (each "
                   "lists other cases); give it one, e.g. {name: base, suffix: ''}")
            return []
        per_axis.append(ok)
    out = []
    for combo in itertools.product(*per_axis):
        name = base_name + "".join("--" + v.suffix for v in combo if v.suffix)
        for i, a in enumerate(combo):
            for b in combo[i + 1:]:
                for oa in a.overrides:
                    for ob in b.overrides:
                        if overlap(oa.key, ob.key):
                            c.fail(f"{ob.origin}.{ob.key}", f"also set by {oa.origin}.{oa.key} "
                                   f"(case '{name}'): two axes may not set the same key")
        out.append((name, {v.axis: v.name for v in combo},
                    [o for v in combo for o in v.overrides]))
    return out


def lookup(doc, key):
    """The value at a dotted key of a document; KeyError when it is not there."""
    node = doc
    for part in parse_key(key):
        if isinstance(part, int):
            if not isinstance(node, list) or part >= len(node):
                raise KeyError(key)
        elif not isinstance(node, dict) or part not in node:
            raise KeyError(key)
        node = node[part]
    return node


def same(want, got, rel_tol=1e-9):
    """True when a resolved scene's value got matches an override's value want: numbers to
    rel_tol, lists entry by entry, a mapping by its own keys (a resolved mapping has every key
    written out, the override may give only some)."""
    if isinstance(want, bool) or isinstance(got, bool):
        return want is got
    if isinstance(want, (int, float)) and isinstance(got, (int, float)):
        return (math.isfinite(want) and math.isfinite(got) and
                abs(want - got) <= rel_tol * max(1.0, abs(want), abs(got)))
    if isinstance(want, dict):
        return isinstance(got, dict) and all(k in got and same(v, got[k]) for k, v in want.items())
    if isinstance(want, list):
        return (isinstance(got, list) and len(want) == len(got) and
                all(same(a, b) for a, b in zip(want, got)))
    return want == got


def overlap(a, b):
    """True when one dotted key is the other or lies inside it."""
    pa, pb = parse_key(a), parse_key(b)
    n = min(len(pa), len(pb))
    return pa[:n] == pb[:n]


def describe(overrides):
    """'k1=v1, k2=v2' (values in YAML flow style), for logs and the derived scene's header."""
    def flow(v):
        if v is None:
            return "null"
        text = yaml_io.dumps(v, flow="leaves").strip()
        return text if isinstance(v, (dict, list)) else text.splitlines()[0]  # no '...' line
    return ", ".join(f"{k}={flow(v)}" for k, v in overrides)


def derived_text(case):
    """The derived scene's YAML text: a header naming the study, the base and the overrides,
    then the scene (yaml_io.dumps: it reads back as written)."""
    header = "\n".join(textwrap.wrap(
        f"Derived scene of case '{case.name}' of the study {case.study_file}: the base scene "
        f"{case.scene_ref} with the overrides {describe(case.override_values())}. Written by "
        "validation/study/run_study.py (validation/study/overrides.py); do not edit: it is "
        "rewritten from the study file.", 98, break_long_words=False, break_on_hyphens=False))
    return yaml_io.dumps(case.scene_doc, header=header)


def write_atomic(path, text):
    """Writes text to path through a temporary file in the same directory (os.replace), and
    only when the content differs (a derived scene's time stamp says when it last changed).
    Returns True when it wrote."""
    try:
        with open(path, encoding="utf-8") as f:
            if f.read() == text:
                return False
    except OSError:
        pass
    d = os.path.dirname(path)
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=d)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return True


def write_scenes(cases, log=None):
    """Writes every derived scene (cases with overrides) to its scene_path."""
    for c in cases:
        if c.overrides and write_atomic(c.scene_path, derived_text(c)) and log:
            log(f"[{c.name}] scene {c.scene_path} (base {c.scene_ref}; "
                f"{describe(c.override_values())})")


_MESSAGE = re.compile(r"^(?P<file>.+?): (?P<key>[A-Za-z0-9_.\[\]]+): (?P<msg>.*)$")


def blame(case, message_key):
    """The override (origin, key) that set message_key of the case's derived scene or a key
    around or inside it (the last one applied), else None."""
    try:
        parse_key(message_key)
    except OverrideError:
        return None
    for o in reversed(case.overrides):
        if overlap(o.key, message_key):
            return o
    return None


def problems_of(study_file, case, scene_path, output):
    """Study-file problem lines for sph validate's output on a case's derived scene."""
    out = []
    for line in output.splitlines():
        line = line.strip()
        if not line:
            continue
        m = _MESSAGE.match(line)
        if m and os.path.basename(m.group("file")) == os.path.basename(scene_path):
            o = blame(case, m.group("key"))
            if o is not None:
                out.append(f"{study_file}: {o.origin}.{o.key}: case '{case.name}': sph validate: "
                           f"{m.group('key')}: {m.group('msg')}")
                continue
        out.append(f"{study_file}: {case.base_origin}: case '{case.name}': the derived scene "
                   f"(base {case.scene_ref}; {describe(case.override_values())}) is refused by "
                   f"sph validate: {line}")
    return out or [f"{study_file}: {case.base_origin}: case '{case.name}': sph validate "
                   "refused the derived scene without a message"]


def validate(study, cases, sph, scene_dir=None):
    """Runs `sph validate --engine none` on the derived scene of every case with overrides
    (the memory check is left to `sph run`, for the engine it gets). scene_dir: where to write
    them (the cases' own scene_path when None; a dry run passes a temporary directory).
    Returns the problem lines, empty when all are valid."""
    problems = []
    for c in cases:
        if not c.overrides:
            continue
        path = c.scene_path if scene_dir is None else os.path.join(scene_dir, c.name + ".yaml")
        write_atomic(path, derived_text(c))
        r = subprocess.run([sph, "validate", path, "--engine", "none"], capture_output=True,
                           text=True, cwd=study.root)
        if r.returncode != 0:
            problems += problems_of(study.file, c, path, r.stderr + r.stdout)
    return problems
