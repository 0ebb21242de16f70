"""The footpad validation study (issue 4): run the cases of a study file, analyse them, fit the
plate-sinkage curve for Bekker's (k_eq, n), run the theory for every case and collect the
comparisons. Definitions and commands: validation/study/README.md.

Modules:
  studyfile   the study YAML format and its validation (StudyError: '<file>: <key>: <message>')
  scenes      the few scene keys the study needs (mass, velocity, diameter, shape, dp, ...)
  rundirs     completeness of a run directory (complete / failed / running / incomplete / ...)
  timeseries  timeseries.csv of a run (docs/OUTPUTS.md)
  metrics     the case table: peaks, times, final depth, provenance (summary.json + time series)
  stages      the two-stage split, energy partition, oscillatory-decay fit
  sinkage     the pressure-sinkage samples of a plate-sinkage run and the fit window
  theory      the sph-theory CLI (impact, fit), the fitted Bekker set, theory curves
  tools       where the executables are (build dir, --sph, --sph-theory)
  pipeline    run, analyse, post-process a whole study (results.json)
"""

import os
import sys

PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
STUDY_DIR = os.path.dirname(PACKAGE_DIR)                 # validation/study
VALIDATION_DIR = os.path.dirname(STUDY_DIR)              # validation
REPO_ROOT = os.path.dirname(VALIDATION_DIR)              # the repository
ANALYSIS_DIR = os.path.join(VALIDATION_DIR, "analysis")  # validation/analysis (sph_analysis)
# verification/python: result_paths, the rule for the paths written into results files
TOOLS_PYTHON_DIR = os.path.join(REPO_ROOT, "verification", "python")

for _p in (ANALYSIS_DIR, TOOLS_PYTHON_DIR):
    if _p not in sys.path:
        sys.path.insert(0, _p)
