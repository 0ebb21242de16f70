#!/usr/bin/env python3
"""Convergence studies of sph runs (issue 5): see verification/convergence/README.md.

    /usr/bin/python3 verification/convergence/converge.py data/studies/convergence-ci.yaml
    /usr/bin/python3 verification/convergence/converge.py check data/studies/convergence-ci.yaml
    /usr/bin/python3 verification/convergence/converge.py cheapest STUDY.yaml --tolerance 0.05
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
    sys.exit(main(prog="converge.py", default_command="all"))
