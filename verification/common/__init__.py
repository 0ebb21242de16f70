"""What every Python tool shares (validation/ too, the layer above):

  run_markers   the files `sph run` marks a run directory's state with (RUNNING, FAILED,
                INTERRUPTED, summary.json, the *.incomplete names): one list
  sph_runs      running `sph` (validate, run with a log and a timeout, interrupt), reading a
                run's summary, removing only run directories
  result_paths  how paths are written into results files (relative to the repository root,
                else to the output root) and read back
  yaml_io       YAML through PyYAML, read as the program reads its scenes (errors name the
                file and line; a repeated key is one), written back to read the same

Standard library and PyYAML only.
"""

import os

#: the repository root (the import root of the packages validation and verification)
REPO_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
