#!/usr/bin/python3
"""Stability stress tests (issue 5, part 3): CFL sweep per integrator, settled bed, impacts up
to 16 m/s and 10 kg, cohesive soil in tension with and without artificial stress. See
verification/stability/README.md; `python3 -m verification.stability.stability --help` from the
repository root (or `verification/stability/stability.py --help` by its path)."""
if __name__ == "__main__" and not __package__:
    # Run by its path: run as the module named below, with the repository root (the import
    # root of the tools, pyproject.toml) on PYTHONPATH: same interpreter, options and process.
    import os
    import sys
    _root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    _path = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = _root + (os.pathsep + _path if _path else "")
    _python = sys.orig_argv[:len(sys.orig_argv) - len(sys.argv)]
    os.execvp(_python[0], _python + ["-m", "verification.stability.stability"] + sys.argv[1:])

import sys

from verification.stability.cli import main

if __name__ == "__main__":
    sys.exit(main())
