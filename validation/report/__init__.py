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

from verification.common import REPO_ROOT  # noqa: F401  (paths shown relative to it)
