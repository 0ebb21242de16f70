"""The verification layer's Python tools (the package `verification`; pyproject.toml):

  verification.common       what every tool shares: run markers, running sph, result paths,
                            YAML
  verification.convergence  convergence studies: observed order, Richardson, GCI, Pareto front
                            (python3 -m verification.convergence.converge)
  verification.stability    stability stress tests (python3 -m verification.stability.stability)

Import root: the repository root (ctest sets PYTHONPATH to it; `python3 -m ...` from the root
needs nothing). See README.md, "Python tools".
"""
