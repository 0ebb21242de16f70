# validation/paraview: ParaView as the real client of a run's snapshots.xdmf (issue 15, item 8).
# Python only, no build step; pvpython comes from Debian's paraview and python3-paraview
# (scripts/install-deps.sh --with-paraview, with xvfb for the renders). Tests, with the
# interpreter validation/analysis chose (SPH_ANALYSIS_PYTHON, default /usr/bin/python3):
#   paraview_units  (unit) what needs no ParaView: the launcher, colour ranges, snapshot
#                   selection, the body outline's raster, the XDMF-against-HDF5 comparison on
#                   synthetic files and readings (seconds)
#   paraview_xdmf   (paraview) a tiny run of the real sph, every XDMF reader of ParaView at its
#                   first and last time against the HDF5 files and summary.json, the check
#                   failing on damaged indexes, the section renders (about 40 s on 2 cores);
#                   skipped (77) with the reason without pvpython (SPH_REQUIRE_PARAVIEW=1: fails
#                   instead) or without the sph executable. Not in scripts/test.sh's default
#                   labels: CI's install-deps.sh installs no ParaView (1.2 GiB); run it with
#                   `ctest --preset paraview`, or SPH_TEST_LABELS="... paraview" bash scripts/test.sh
#                   (which then installs ParaView).
if(NOT SPH_BUILD_TESTS)
  return()
endif()
include(${PROJECT_SOURCE_DIR}/cmake/SphPythonChecks.cmake)
sph_python_has_modules(_sph_paraview_python_ok WHO validation/paraview PYTHON_VARIABLE SPH_ANALYSIS_PYTHON
                       MODULES numpy h5py matplotlib yaml)
if(NOT _sph_paraview_python_ok)
  return()
endif()

set(_sph_paraview_env "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1" "PYTHONPATH=${CMAKE_SOURCE_DIR}")
add_test(NAME paraview_units
         COMMAND "${SPH_ANALYSIS_PYTHON}" -B -m unittest -v validation.paraview.tests.test_units
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(paraview_units PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT "${_sph_paraview_env}")

if(TARGET sph)
  add_test(NAME paraview_xdmf
           COMMAND "${SPH_ANALYSIS_PYTHON}" -B -m validation.paraview.tests.test_paraview
                   --sph $<TARGET_FILE:sph> --source-dir ${CMAKE_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(paraview_xdmf PROPERTIES LABELS paraview TIMEOUT 900 SKIP_RETURN_CODE 77
                       ENVIRONMENT "${_sph_paraview_env}")
endif()
