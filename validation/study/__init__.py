"""The footpad validation study (issue 4): run the cases of a study file, analyse them, fit the
plate-sinkage curve for Bekker's (k_eq, n), run the theory for every case and collect the
comparisons. Definitions and commands: validation/study/README.md.

Modules:
  studyfile   the study YAML format and its validation (StudyError: '<file>: <key>: <message>')
  scenes      the few scene keys the study needs (mass, velocity, diameter, shape, dp, ...)
  overrides   scene overrides and the matrix of a study file; derived scenes, sph validate
  rundirs     completeness of a run directory (complete / failed / running / incomplete / ...)
  timeseries  timeseries.csv of a run (docs/OUTPUTS.md)
  metrics     the case table: peaks, times, final depth, provenance (summary.json + time series)
  stages      the two-stage split, energy partition, oscillatory-decay fit
  sinkage     the pressure-sinkage samples of a plate-sinkage run and the fit window
  theory      the sph-theory CLI (impact, fit), the fitted Bekker set, theory curves
  tools       where the executables are (build dir, --sph, --sph-theory)
  pipeline    run, analyse, post-process a whole study (results.json)
"""

from verification.common import REPO_ROOT  # noqa: F401  (the study's default root)
