"""Where the convergence tests find the tool's folder and the repository root."""
import os

from verification.common import REPO_ROOT  # noqa: F401  (used as _paths.REPO_ROOT)

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE_DIR = os.path.dirname(HERE)          # verification/convergence
os.environ.setdefault("MPLBACKEND", "Agg")
