"""Tests of validation.paraview (paraview_units, paraview_xdmf)."""
