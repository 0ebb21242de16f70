"""Derived scenes: a base scene (data/scenes/stability/*.yaml) plus dotted-key overrides,
written with a header comment that names the base scene and every change; and what the
scene loader allows (asked of `sph validate` itself, so that a value added to the format,
e.g. a second integrator, is picked up without editing this tool)."""

import copy
import os
import re
import tempfile

from verification.common import sph_runs, yaml_io

_INDEX_RE = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\[(\d+)\]$")


class SceneError(RuntimeError):
    pass


def load(path):
    doc = yaml_io.load_file(path)
    if not isinstance(doc, dict):
        raise SceneError(f"{path}: not a scene (a YAML mapping)")
    return doc


def _walk(doc, key, create):
    parts = key.split(".")
    node = doc
    for part in parts[:-1]:
        m = _INDEX_RE.match(part)
        if m:
            node = node[m.group(1)][int(m.group(2))]
        else:
            if part not in node or node[part] is None:
                if not create:
                    raise KeyError(key)
                node[part] = {}
            node = node[part]
    return node, parts[-1]


def get(doc, key, default=None):
    """The value at a dotted key (``numerics.cfl_number``, ``bodies[0].mass_kg``)."""
    try:
        node, last = _walk(doc, key, create=False)
    except (KeyError, IndexError, TypeError):
        return default
    m = _INDEX_RE.match(last)
    try:
        if m:
            return node[m.group(1)][int(m.group(2))]
        return node.get(last, default) if isinstance(node, dict) else default
    except (KeyError, IndexError, TypeError):
        return default


def set_key(doc, key, value):
    node, last = _walk(doc, key, create=True)
    m = _INDEX_RE.match(last)
    if m:
        node[m.group(1)][int(m.group(2))] = value
    else:
        node[last] = value


def derive(base_doc, overrides, name=None):
    """A copy of base_doc with the overrides ({dotted key: value}) applied."""
    doc = copy.deepcopy(base_doc)
    for k, v in overrides.items():
        set_key(doc, k, v)
    if name is not None:
        doc["name"] = name
    return doc


def scene_text(doc, header_lines):
    return yaml_io.dumps(doc, header="\n".join(header_lines), flow="leaves", width=100)


def write(path, doc, header_lines):
    text = scene_text(doc, header_lines)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return text


def validate(sph, path):
    """(ok, message) of `sph validate PATH`."""
    return sph_runs.validate_scene(sph, path)


def _probe(sph, base_doc, key, value):
    """The loader's message for base_doc with key set to an invalid value."""
    doc = derive(base_doc, {key: value})
    fd, path = tempfile.mkstemp(prefix="stability-probe-", suffix=".yaml")
    os.close(fd)
    try:
        write(path, doc, ["probe of the scene loader's allowed values (verification/stability)"])
        ok, msg = validate(sph, path)
    finally:
        os.unlink(path)
    return ok, msg


def allowed_values(sph, base_doc, key):
    """The values the loader allows for an enumerated key, from its own error message
    (`<file>: numerics.integrator: unknown value '...'; allowed: a | b`, scene_loader.cpp;
    a trailing "; did you mean '...'?" is dropped; ',' separators are read too)."""
    ok, msg = _probe(sph, base_doc, key, "not-a-valid-value")
    m = re.search(re.escape(key) + r": unknown value [^;]*; allowed: ([^;\n]+)", msg)
    if ok or not m:
        raise SceneError(f"could not read the allowed values of {key} from `sph validate` "
                         f"(it said: {msg!r})")
    text = m.group(1).strip()
    return [v.strip() for v in re.split(r"[|,]", text) if v.strip()]


def upper_limit(sph, base_doc, key):
    """The largest value the loader allows for a numeric key (`allowed: 0 < cfl_number <= 1`),
    from its own message for a value far out of range; (limit, inclusive)."""
    ok, msg = _probe(sph, base_doc, key, 1.0e300)
    short = key.split(".")[-1]
    m = re.search(re.escape(short) + r"\s*(<=|<)\s*([-+0-9.eE]+)", msg)
    if ok or not m:
        raise SceneError(f"could not read the upper limit of {key} from `sph validate` "
                         f"(it said: {msg!r})")
    return float(m.group(2)), m.group(1) == "<="
