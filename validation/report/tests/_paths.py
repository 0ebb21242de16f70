"""Where the report tests find the tools they run, and the study tests' synthetic run outputs
(validation.study.tests.synthetic: the report draws from the same kind of runs)."""
import os

from validation.study.tests import synthetic  # noqa: F401  (used as _paths.synthetic)
from verification.common import REPO_ROOT

HERE = os.path.dirname(os.path.abspath(__file__))
REPORT_DIR = os.path.dirname(HERE)
STUDY_DIR = os.path.join(REPO_ROOT, "validation", "study")
MAKE_REPORT = os.path.join(REPORT_DIR, "make_report.py")
RUN_STUDY = os.path.join(STUDY_DIR, "run_study.py")
