"""Puts verification/stability on sys.path and names the repository root."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE_DIR = os.path.dirname(HERE)
REPO_ROOT = os.path.dirname(os.path.dirname(PACKAGE_DIR))
FAKE_SPH = os.path.join(HERE, "fake_sph.py")
if PACKAGE_DIR not in sys.path:
    sys.path.insert(0, PACKAGE_DIR)
os.environ.setdefault("MPLBACKEND", "Agg")
