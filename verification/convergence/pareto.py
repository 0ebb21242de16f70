#!/usr/bin/env python3
"""Run time against error of a convergence study's runs (issue 5, part 2): the Pareto front
(table + plot, with provenance, in the study's results folder under benchmarks/results/) and
the cheapest run that meets a tolerance. The same as `converge.py pareto|cheapest`.

    /usr/bin/python3 -m verification.convergence.pareto STUDY.yaml [--tolerance 0.05]
    /usr/bin/python3 -m verification.convergence.pareto cheapest STUDY.yaml --tolerance 0.05

(from the repository root; `verification/convergence/pareto.py ...` by its path does the same;
the front itself: pareto_front.py)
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
    os.execvp(_python[0], _python + ["-m", "verification.convergence.pareto"] + sys.argv[1:])

import os
import sys

os.environ.setdefault("MPLBACKEND", "Agg")

from verification.convergence import cli  # noqa: E402


def main(argv=None):
    return cli.main(argv, prog="pareto.py", default_command="pareto")


if __name__ == "__main__":
    sys.exit(main())
