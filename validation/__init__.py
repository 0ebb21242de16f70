"""The validation layer's Python tools (the package `validation`; pyproject.toml): after runs,
reading their output files, never the engines.

  validation.analysis  crater, failure surface, blocks, stress mid-plane of one run
                       (python3 -m validation.analysis.analyze_run RUN_DIR)
  validation.study     the footpad validation study (python3 -m validation.study.run_study)
  validation.report    figures and the HTML report (python3 -m validation.report.make_report)
  validation.paraview  ParaView as the client of snapshots.xdmf (check_xdmf, render_sections)

They use verification.common (run markers, result paths, YAML). Import root: the repository
root. See README.md, "Python tools".
"""
