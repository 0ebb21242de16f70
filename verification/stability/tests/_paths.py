"""Puts verification/stability and verification/python on sys.path and names the repository
root."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE_DIR = os.path.dirname(HERE)
REPO_ROOT = os.path.dirname(os.path.dirname(PACKAGE_DIR))
FAKE_SPH = os.path.join(HERE, "fake_sph.py")
# verification/python: sph_runs, the running of sph that this tool shares with
# verification/convergence
SHARED_PYTHON_DIR = os.path.join(os.path.dirname(PACKAGE_DIR), "python")
for d in (SHARED_PYTHON_DIR, PACKAGE_DIR):
    if d not in sys.path:
        sys.path.insert(0, d)
os.environ.setdefault("MPLBACKEND", "Agg")
