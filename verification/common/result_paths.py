"""How the Python tools write file paths into the results files they leave (results.json,
results.csv, results.md, figures.json, report.html, crater.json, ...), so that a results file
says the same on every machine and a regenerated one differs from the committed one only where
a number does.

The rule (`recorded`): a path inside the repository is written relative to the repository
root; a path outside it but inside the output root the file belongs to (a study's output root,
a report's folder, a run directory) relative to that output root; any other path (an
executable installed elsewhere) stays absolute. The output root itself is written by the same
rule: relative to the repository root when inside it, else "." (relative to itself).

A reader finds a file a results file names with `resolved`: the recorded path taken relative
to the output root's own recorded form, from where that output root is now. This reads both a
results file written inside the repository and one written elsewhere, and a folder of results
moved as a whole.

Standard library only (verification.common.result_paths).
"""

import os
import re


def _inside(path, root):
    rel = os.path.relpath(path, root)
    return rel == os.curdir or not (rel == os.pardir or rel.startswith(os.pardir + os.sep))


def recorded(path, repo_root, output_root=None):
    """The form of `path` written into a results file (see the module's rule). Relative paths
    and anything that is not a string are returned as they are."""
    if not isinstance(path, str) or not os.path.isabs(path):
        return path
    p = os.path.normpath(path)
    for root in (repo_root, output_root):
        if root and _inside(p, os.path.abspath(root)):
            return os.path.relpath(p, os.path.abspath(root))
    return path


def recorded_in(obj, repo_root, output_root=None):
    """A copy of obj (dicts, lists, tuples, strings, numbers) with every string that is an
    absolute path replaced by its recorded form, and the paths in every other string by
    recorded_text."""
    if isinstance(obj, dict):
        return {k: recorded_in(v, repo_root, output_root) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [recorded_in(v, repo_root, output_root) for v in obj]
    if isinstance(obj, str):
        path = recorded(obj, repo_root, output_root)
        return path if path is not obj else recorded_text(obj, repo_root, output_root)
    return obj


def recorded_text(text, repo_root, output_root=None):
    """Running text (a message, a command line, a Markdown or HTML page) with every path that
    starts with the repository root, or with an output root outside the repository, written by
    the same rule: that root and its separator are dropped, and the root itself (followed by
    a space, a quote, a comma, a bracket or the end) becomes "."."""
    repo = os.path.abspath(repo_root)
    roots = [repo]
    if output_root and not _inside(os.path.abspath(output_root), repo):
        roots.append(os.path.abspath(output_root))
    for root in roots:
        pattern = re.escape(root) + r"(?:" + re.escape(os.sep) + r"|(?=[\s\"'`,;)<\]]|$))"
        text = re.sub(pattern, lambda m: "" if m.group(0).endswith(os.sep) else os.curdir,
                      text)
    return text


def resolved(path, recorded_output_root, output_root_now):
    """The file a results file names: `path` as recorded there, `recorded_output_root` the
    output root as the same file recorded it, `output_root_now` where that output root is."""
    if os.path.isabs(path):
        return path
    return os.path.normpath(os.path.join(output_root_now,
                                         os.path.relpath(path, recorded_output_root or ".")))
