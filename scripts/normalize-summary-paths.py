#!/usr/bin/env python3
"""Rewrites `scene.file` of committed summary.json files to the form sph now writes: the
scene's path relative to the run directory (e.g. "../dp-8mm.yaml" for runs/X/runs/dp-8mm
whose scene is runs/X/runs/dp-8mm.yaml). Only that value changes: the file keeps its key
order, its formatting and every other byte.

    /usr/bin/python3 scripts/normalize-summary-paths.py PATH... [--from-root DIR] [--check]

PATH: summary.json files, or folders searched for them. The scene an old value names is
looked for in this tree, in this order, and must be a scene whose `name:` is the summary's
`scene.name`:
  1. the value itself, relative to the run directory (already normalised: left alone);
  2. the scene beside the run directory under the old value's file name (the convergence
     tool's layout, `runs/<label>.yaml` beside `runs/<label>/`, copied with the run);
  3. the old value relative to --from-root (the repository root on the machine that made the
     run; default this repository's root), taken relative to this repository's root (a
     relative old value is taken as relative to that root, where the tools run sph from).
A summary whose scene is found nowhere is reported and left unchanged.

--check: change nothing; exit 1 when a file would change. Standard library only.
Exit status: 0 done (or nothing to do), 1 a scene not found (or, with --check, a file to
change), 2 a file that is not a summary.json with a scene.
"""

import argparse
import json
import os
import re
import sys

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NAME_LINE = re.compile(r"^name:\s*['\"]?(.*?)['\"]?\s*$", re.M)


class NotASummary(Exception):
    pass


def summaries(paths):
    for p in paths:
        if os.path.isdir(p):
            for d, _, files in sorted(os.walk(p)):
                if "summary.json" in files:
                    yield os.path.join(d, "summary.json")
        else:
            yield p


def scene_name(path):
    try:
        with open(path, encoding="utf-8") as f:
            m = NAME_LINE.search(f.read())
    except OSError:
        return None
    return m.group(1) if m else None


def candidates(old, run_dir, from_root):
    yield os.path.join(run_dir, old)
    yield os.path.join(os.path.dirname(run_dir), os.path.basename(old))
    rel = os.path.relpath(old, from_root) if os.path.isabs(old) else old
    if not rel.startswith(os.pardir):
        yield os.path.join(REPO_ROOT, rel)


def normalized(path, from_root):
    """(old value, new value or None when not found, new text)."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    try:
        doc = json.loads(text)
        scene = doc["scene"]
        old, name = scene["file"], scene["name"]
    except (json.JSONDecodeError, KeyError, TypeError) as err:
        raise NotASummary(f"{path}: not a summary.json with scene.file and scene.name ({err})")
    run_dir = os.path.dirname(os.path.abspath(path))
    found = next((c for c in candidates(old, run_dir, from_root)
                  if os.path.isfile(c) and scene_name(c) == name), None)
    if found is None:
        return old, None, text
    new = os.path.relpath(os.path.normpath(found), run_dir)
    line = f'"file": {json.dumps(old, ensure_ascii=False)}'
    if text.count(line) != 1:
        raise NotASummary(f"{path}: {line} does not occur exactly once")
    new_text = text.replace(line, f'"file": {json.dumps(new, ensure_ascii=False)}')
    doc["scene"]["file"] = new
    assert json.loads(new_text) == doc, path
    return old, new, new_text


def main(argv=None):
    ap = argparse.ArgumentParser(prog="normalize-summary-paths.py",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="+", metavar="PATH")
    ap.add_argument("--from-root", default=REPO_ROOT,
                    help="the repository root where the runs were made (default: this one's)")
    ap.add_argument("--check", action="store_true", help="change nothing; exit 1 if needed")
    args = ap.parse_args(argv)
    rc = 0
    for path in summaries(args.paths):
        try:
            old, new, text = normalized(path, os.path.abspath(args.from_root))
        except (NotASummary, OSError) as err:
            print(f"normalize-summary-paths.py: {err}", file=sys.stderr)
            return 2
        if new is None:
            print(f"{path}: scene {old!r} not found (left unchanged)", file=sys.stderr)
            rc = 1
        elif new != old:
            print(f"{path}: {old} -> {new}")
            if args.check:
                rc = 1
            else:
                tmp = path + ".tmp"
                with open(tmp, "w", encoding="utf-8") as f:
                    f.write(text)
                os.replace(tmp, path)
    return rc


if __name__ == "__main__":
    sys.exit(main())
