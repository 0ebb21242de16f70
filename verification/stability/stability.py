#!/usr/bin/python3
"""Stability stress tests (issue 5, part 3): CFL sweep per integrator, settled bed, impacts up
to 16 m/s and 10 kg, cohesive soil in tension with and without artificial stress. See
verification/stability/README.md; `stability.py --help`."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
# verification/python: sph_runs, the running of sph that this tool shares with
# verification/convergence
sys.path.insert(1, os.path.join(os.path.dirname(HERE), "python"))

from sph_stability.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
