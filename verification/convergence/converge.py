#!/usr/bin/env python3
"""Convergence studies of sph runs (issue 5): see verification/convergence/README.md.

    /usr/bin/python3 -m verification.convergence.converge data/studies/convergence-ci.yaml
    /usr/bin/python3 -m verification.convergence.converge check data/studies/convergence-ci.yaml
    /usr/bin/python3 -m verification.convergence.converge cheapest STUDY.yaml --tolerance 0.05

(from the repository root; `verification/convergence/converge.py ...` does the same)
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
    os.execvp(_python[0], _python + ["-m", "verification.convergence.converge"] + sys.argv[1:])

import os
import sys

os.environ.setdefault("MPLBACKEND", "Agg")

from verification.convergence import cli  # noqa: E402


def main(argv=None):
    return cli.main(argv, prog="converge.py", default_command="all")


if __name__ == "__main__":
    sys.exit(main())
