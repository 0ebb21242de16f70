# verification/committed_results: the documented commands that work on committed results
# (validation/results/, verification/convergence/results/, benchmarks/results/), run on
# temporary copies: each exits with its documented status and prints no traceback; which
# commands are covered and which are not (and why) is listed in test_documented_commands.py.
# Python only, no build step; about a minute on 2 cores: label verification.
if(NOT SPH_BUILD_TESTS)
  return()
endif()
set(SPH_COMMITTED_RESULTS_PYTHON "/usr/bin/python3" CACHE FILEPATH
    "Python 3 with numpy, h5py, PyYAML and matplotlib for verification/committed_results")
include(${PROJECT_SOURCE_DIR}/cmake/SphPythonChecks.cmake)
sph_python_has_modules(_sph_committed_results_python_ok WHO verification/committed_results
                       PYTHON_VARIABLE SPH_COMMITTED_RESULTS_PYTHON
                       MODULES numpy h5py yaml matplotlib)
if(NOT _sph_committed_results_python_ok)
  return()
endif()

add_test(NAME committed_results_commands
         COMMAND "${SPH_COMMITTED_RESULTS_PYTHON}" -B -m unittest -v
                 verification.committed_results.test_documented_commands
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(committed_results_commands PROPERTIES LABELS verification TIMEOUT 900
                     ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_SOURCE_DIR}")
