"""Convergence studies of sph runs (issue 5): study files, derived scenes, runs, observed order,
Richardson extrapolation, GCI, sensitivity, plots, and the run-time/error Pareto front."""
