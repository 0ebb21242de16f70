"""The validation report (issue 4): figures (matplotlib, Agg) and one HTML page from a study's
run outputs and OUTPUT_ROOT/study/results.json (validation/study). See
validation/report/README.md.

Modules:
  inputs    the files beside results.json the report reads, and the note when one is missing
  figures   every figure of the report, each from results.json and the run directories
  html      the HTML page (tables, figures, provenance, marked gaps)
  build     the whole report: post-process (validation/study), figures, HTML (with the
            ParaView sections of validation/paraview where pvpython is installed)
"""

import os
import sys

PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
REPORT_DIR = os.path.dirname(PACKAGE_DIR)
VALIDATION_DIR = os.path.dirname(REPORT_DIR)
STUDY_DIR = os.path.join(VALIDATION_DIR, "study")
ANALYSIS_DIR = os.path.join(VALIDATION_DIR, "analysis")
PARAVIEW_DIR = os.path.join(VALIDATION_DIR, "paraview")     # sph_paraview
REPO_ROOT = os.path.dirname(VALIDATION_DIR)
TOOLS_PYTHON_DIR = os.path.join(REPO_ROOT, "verification", "python")   # result_paths

for _p in (STUDY_DIR, ANALYSIS_DIR, PARAVIEW_DIR, TOOLS_PYTHON_DIR):
    if _p not in sys.path:
        sys.path.insert(0, _p)
