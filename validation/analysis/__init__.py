"""Crater and failure-surface analysis of `sph run` output directories.

The validation layer's post-processing (SPEC.md section 3, "What a run reports": crater and
failure surface; paper sections 3.1 and 3.3, Figs. 7, 10 and 13-17). One concept per module:

  snapshots        read a run directory: snapshots (HDF5), scene.resolved.yaml, summary.json,
                   timeseries.csv; refuse failed or unfinished runs
  midplane         SPH (Shepard) interpolation of particle fields onto a regular (x, z) grid in
                   the vertical mid-plane y = y_axis
  crater           free-surface profile z(r), crater depth, rim-to-rim width
  failure_surface  the 10 % accumulated-plastic-strain contour, bowl/urn classification
  components       neighbour pairs on a cell grid and connected components (union-find)
  blocks           detached soil clusters (blocks spalling from the crater wall)
  stress_slice     stress measures (sigma_zz, mean stress, von Mises) in the mid-plane
  plots            headless matplotlib figures of all of the above
  report           the whole analysis of one snapshot, as the dictionary written to crater.json

Every length is in metres, in the run's coordinates: the bed occupies [0, Lx] x [0, Ly] x
[0, Lz] and its undisturbed surface is z = Lz (data/scenes/README.md, "domain"). Depths are
positive downward from the undisturbed surface. Definitions are in each module's docstring and
in validation/analysis/README.md.
"""

__all__ = [
    "snapshots", "midplane", "crater", "failure_surface", "components", "blocks",
    "stress_slice", "plots", "report",
]
