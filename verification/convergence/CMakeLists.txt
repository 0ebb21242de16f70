# verification/convergence: convergence studies (issue 5) - a Python tool (converge.py,
# pareto.py, the package verification.convergence; matplotlib for the figures), no build step.
#   unit: the mathematics (observed order, Richardson, GCI incl. Celik et al. 2008 Table 1,
#         Pareto front), the YAML reader, study-file validation, plans, the pipeline with a
#         stand-in sph, `sph validate` of every scene the shipped studies derive, the precision
#         ladder (labels, --precision, stale runs), the warnings of collected runs, and
#         recheck.py: the committed paper-case results recomputed from their raw outputs;
#   slow: the CI ladder data/studies/convergence-ci.yaml on the CPU engine, run from scratch,
#         with the observed-order bands of its study file (about 15 min on two cores).
if(NOT SPH_BUILD_TESTS)
  return()
endif()
set(SPH_CONVERGENCE_PYTHON "/usr/bin/python3" CACHE FILEPATH
    "Python 3 with numpy, matplotlib and PyYAML for verification/convergence")
include(${PROJECT_SOURCE_DIR}/cmake/SphPythonChecks.cmake)
sph_python_has_modules(_sph_convergence_python_ok WHO verification/convergence
                       PYTHON_VARIABLE SPH_CONVERGENCE_PYTHON MODULES numpy matplotlib yaml)
if(NOT _sph_convergence_python_ok)
  return()
endif()

set(_sph_convergence_env "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1"
    "SPH_EXECUTABLE=$<TARGET_FILE:sph>" "PYTHONPATH=${CMAKE_SOURCE_DIR}")
foreach(module richardson pareto yamlio studyfile plan pipeline shipped precision collect_run
               contact recheck)
  add_test(NAME convergence_${module}
           COMMAND "${SPH_CONVERGENCE_PYTHON}" -B -m unittest -v verification.convergence.tests.test_${module}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(convergence_${module} PROPERTIES LABELS unit TIMEOUT 600
                       ENVIRONMENT "${_sph_convergence_env}")
endforeach()

set(_sph_convergence_ci ${CMAKE_CURRENT_BINARY_DIR}/convergence-ci)
add_test(NAME convergence_ci_ladder
         COMMAND "${SPH_CONVERGENCE_PYTHON}" -B -m verification.convergence.converge check
                 ${CMAKE_SOURCE_DIR}/data/studies/convergence-ci.yaml
                 --sph $<TARGET_FILE:sph> --fresh
                 --output-root ${_sph_convergence_ci}
                 --results-dir ${_sph_convergence_ci}/pareto
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(convergence_ci_ladder PROPERTIES LABELS slow TIMEOUT 3000
                     ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_SOURCE_DIR}")
