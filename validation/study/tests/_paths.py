"""Where the study tests find the tools, and the executables ctest passes through the
environment (SPH_EXECUTABLE, SPH_THEORY_EXECUTABLE)."""
import os

from verification.common import REPO_ROOT  # noqa: F401  (used as _paths.REPO_ROOT)

HERE = os.path.dirname(os.path.abspath(__file__))
STUDY_DIR = os.path.dirname(HERE)

SPH = os.environ.get("SPH_EXECUTABLE") or None
SPH_THEORY = os.environ.get("SPH_THEORY_EXECUTABLE") or None
RUN_STUDY = os.path.join(STUDY_DIR, "run_study.py")


def have(exe):
    return bool(exe) and os.path.isfile(exe) and os.access(exe, os.X_OK)
