#!/usr/bin/env python3
"""Contact onset and energy at the maximum depth of complete runs (contact.py says what each
column is), as a Markdown table sorted by the smoothing length:

    /usr/bin/python3 -m verification.convergence.contact_onset RUN_DIR_OR_RUNS_DIR... [--body NAME]
    /usr/bin/python3 verification/convergence/contact_onset.py ...    (the same, by its path)

A directory without summary.json is searched one level down for run directories (so a study's
`<output_root>/runs` can be given). Exit status 0, or 2 when no complete run was found or a run's
outputs lack what the table needs (the message names the file).
"""
if __name__ == "__main__" and not __package__:
    # Run by its path: run as the module named below, with the repository root (the import
    # root of the tools, pyproject.toml) on PYTHONPATH: same interpreter, options and process.
    import os
    import sys
    _root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    _path = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = _root + (os.pathsep + _path if _path else "")
    _python = sys.orig_argv[:len(sys.orig_argv) - len(sys.argv)]
    os.execvp(_python[0], _python + ["-m", "verification.convergence.contact_onset"] + sys.argv[1:])

import argparse
import os
import sys

from verification.convergence import contact


def run_dirs(paths):
    for p in paths:
        if os.path.isfile(os.path.join(p, "summary.json")):
            yield p
        elif os.path.isdir(p):
            for name in sorted(os.listdir(p)):
                d = os.path.join(p, name)
                if os.path.isfile(os.path.join(d, "summary.json")):
                    yield d


def main(argv=None):
    ap = argparse.ArgumentParser(prog="contact_onset.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="+", help="run directories, or directories holding them")
    ap.add_argument("--body", help="body name (default: the first body of each run)")
    args = ap.parse_args(argv)
    rows = []
    try:
        for d in run_dirs(args.paths):
            rows.append(contact.analyse_run(d, body=args.body))
    except ValueError as err:
        print(f"contact_onset.py: {err}", file=sys.stderr)
        return 2
    if not rows:
        print(f"contact_onset.py: no complete run (summary.json) in {', '.join(args.paths)}",
              file=sys.stderr)
        return 2
    sys.stdout.write(contact.markdown(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
