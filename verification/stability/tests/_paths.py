"""Where the stability tests find the tool's folder, the repository root and the stand-in sph."""
import os

from verification.common import REPO_ROOT  # noqa: F401  (used as _paths.REPO_ROOT)

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE_DIR = os.path.dirname(HERE)          # verification/stability
FAKE_SPH = os.path.join(HERE, "fake_sph.py")
os.environ.setdefault("MPLBACKEND", "Agg")
