"""YAML for every tool (scene files, study files, scene.resolved.yaml): PyYAML's safe loader
(Debian's python3-yaml, installed by scripts/install-deps.sh), read the way the program reads
its scenes (yaml-cpp), and written back so that it reads the same.

Reading (loads, load_file) is yaml.SafeLoader with three changes:
  - numbers in exponent form without a dot or without the exponent's sign (`3.0e6`, `1e-05`,
    `2e3`) are floats, as in YAML 1.2 and yaml-cpp (PyYAML's YAML 1.1 rules make them strings);
  - no timestamps: `2026-12-13` stays a string (yaml-cpp has no such type);
  - a key given twice in one mapping is an error (YAML forbids it; PyYAML keeps the last one
    silently, which would hide a typo in a study file).
Every error is a YamlError (a ValueError) whose message starts `<file>:<line>: ` (the line of the
problem, or of the construct it is in when the problem is the end of the file).

Writing (dumps) is yaml.SafeDumper in block style, sequences of scalars in flow style
(`bed_size_m: [0.6, 0.6, 0.35]`; flow="leaves": mappings of scalars too, `{alpha: 0.1}`), keys
in their order, floats by repr (they read back to the same double), strings quoted where they
would read as another type (by the rules above), optional `#` header lines.
"""

import re

import yaml

_FLOAT_TAG = "tag:yaml.org,2002:float"
_TIMESTAMP_TAG = "tag:yaml.org,2002:timestamp"
# YAML 1.2's core-schema floats that YAML 1.1's resolver misses: an exponent without a dot in
# the mantissa or without a sign (3e6, 3.0e6, 1e-05); the rest are PyYAML's own.
_FLOAT_12 = re.compile(r"""^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$""")


class YamlError(ValueError):
    """A YAML text that cannot be read; str() is '<file>:<line>: <problem>', and the parts are
    the attributes filename, line (None when unknown) and problem."""

    def __init__(self, filename, line, problem):
        self.filename, self.line, self.problem = str(filename), line, problem
        super().__init__(f"{self.filename}:{line}: {problem}" if line is not None
                         else f"{self.filename}: {problem}")

    def where(self):
        """'line N: <problem>' (or the problem alone): for a message that names the file
        itself."""
        return f"line {self.line}: {self.problem}" if self.line is not None else self.problem


def _without_timestamps(resolvers):
    return {first: [(tag, regexp) for tag, regexp in entries if tag != _TIMESTAMP_TAG]
            for first, entries in resolvers.items()}


class _Loader(yaml.SafeLoader):
    filename = "<string>"

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=True)
                try:
                    duplicate = key in seen
                except TypeError:     # an unhashable key: PyYAML refuses it below
                    continue
                if duplicate:
                    raise YamlError(self.filename, key_node.start_mark.line + 1,
                                    f"key '{key}' given twice")
                seen.add(key)
        return super().construct_mapping(node, deep=deep)


class _Dumper(yaml.SafeDumper):
    pass


for _cls in (_Loader, _Dumper):
    _cls.yaml_implicit_resolvers = _without_timestamps(yaml.SafeLoader.yaml_implicit_resolvers)
    _cls.add_implicit_resolver(_FLOAT_TAG, _FLOAT_12, list("-+0123456789."))


def _flow_lists(dumper, data):
    flow = all(not isinstance(v, (dict, list, tuple)) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_Dumper.add_representer(list, _flow_lists)
_Dumper.add_representer(tuple, _flow_lists)


def _error(err, filename, text):
    """The YamlError of a PyYAML error: the line of its problem, or of the construct it is in
    when the problem is the end of the text."""
    mark = getattr(err, "problem_mark", None)
    context_mark = getattr(err, "context_mark", None)
    at_end = mark is not None and mark.index >= len(text.rstrip())
    if context_mark is not None and (mark is None or at_end):
        mark = context_mark
    parts = [p for p in (getattr(err, "context", None), getattr(err, "problem", None)) if p]
    what = ", ".join(parts) if parts else str(err).splitlines()[0]
    return YamlError(filename, mark.line + 1 if mark is not None else None, what)


def loads(text, filename="<string>"):
    """The document of a YAML text (dicts, lists, scalars); YamlError on any problem."""
    loader = _Loader(text)
    loader.filename = str(filename)
    try:
        return loader.get_single_data()
    except YamlError:
        raise
    except yaml.YAMLError as err:
        raise _error(err, filename, text) from err
    finally:
        loader.dispose()


def load_file(path):
    """The document of a YAML file; YamlError (naming the file) when it cannot be read."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as err:
        raise YamlError(path, None, f"cannot read: {err.strerror or err}") from err
    except UnicodeDecodeError as err:
        raise YamlError(path, None, f"not UTF-8 text ({err})") from err
    return loads(text, filename=str(path))


def dumps(value, header=None, flow="lists", width=1 << 16):
    """Block-style YAML text of value; header: lines written as `#` comments on top; flow:
    "lists" (sequences of scalars in flow style) or "leaves" (mappings of scalars too); width:
    where PyYAML may fold a long flow collection."""
    if flow not in ("lists", "leaves"):
        raise ValueError(f"flow: 'lists' or 'leaves', not {flow!r}")
    out = []
    if header:
        out += ["# " + line if line else "#" for line in header.splitlines()]
    body = yaml.dump(value, Dumper=_Dumper, default_flow_style=None if flow == "leaves" else False,
                     sort_keys=False, allow_unicode=True, width=width)
    return "\n".join(out + [body.rstrip("\n")]) + "\n"
