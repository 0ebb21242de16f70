#!/usr/bin/env python3
"""Run time against error of a convergence study's runs (issue 5, part 2): the Pareto front
(table + plot, with provenance, in the study's results folder under benchmarks/results/) and
the cheapest run that meets a tolerance. The same as `converge.py pareto|cheapest`.

    /usr/bin/python3 verification/convergence/pareto.py STUDY.yaml [--tolerance 0.05]
    /usr/bin/python3 verification/convergence/pareto.py cheapest STUDY.yaml --tolerance 0.05
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
# verification/python: sph_runs, the running of sph that this tool shares with
# verification/stability
sys.path.insert(1, os.path.join(os.path.dirname(HERE), "python"))
os.environ.setdefault("MPLBACKEND", "Agg")

from sph_convergence.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main(prog="pareto.py", default_command="pareto"))
