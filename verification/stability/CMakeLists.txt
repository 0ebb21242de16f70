# verification/stability: stability stress tests (issue 5, part 3) - a Python tool
# (stability.py, the package verification.stability; numpy, h5py, PyYAML, matplotlib), no build step.
#   unit: the metrics (non-affine disorder, clumping, nearest neighbours, surface drift, kernel
#         sums against SPEC.md's lattice values, the disorder bound's justification), the
#         ladder + bisection, derived scenes and the loader probes (with the real `sph
#         validate` on every shipped and derived scene), the pipeline with a stand-in sph;
#   stability: the four studies on the real CPU engine, from scratch, with their bounds: the
#         CFL sweep, the settled bed (1 s), the impacts (16 m/s, 10 kg), the tension pair
#         (measured times in README.md). Their own label, not in scripts/test.sh's default list
#         (CI): together they take longer than CI's budget allows on 2 cores (the settled bed
#         ran past its 1800 s timeout in a fresh-clone run of .ci/run sharing the cores);
#         `ctest --preset default -L stability` or SPH_TEST_LABELS="... stability" runs them.
if(NOT SPH_BUILD_TESTS)
  return()
endif()
set(SPH_STABILITY_PYTHON "/usr/bin/python3" CACHE FILEPATH
    "Python 3 with numpy, h5py, PyYAML and matplotlib for verification/stability")
include(${PROJECT_SOURCE_DIR}/cmake/SphPythonChecks.cmake)
sph_python_has_modules(_sph_stability_python_ok WHO verification/stability
                       PYTHON_VARIABLE SPH_STABILITY_PYTHON MODULES numpy h5py yaml matplotlib)
if(NOT _sph_stability_python_ok)
  return()
endif()

set(_sph_stability_env "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1" "PYTHONPATH=${CMAKE_SOURCE_DIR}")
if(TARGET sph)
  list(APPEND _sph_stability_env "SPH_EXECUTABLE=$<TARGET_FILE:sph>")
endif()
foreach(module metrics search scenes pipeline)
  add_test(NAME stability_${module}
           COMMAND "${SPH_STABILITY_PYTHON}" -B -m unittest -v verification.stability.tests.test_${module}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(stability_${module} PROPERTIES LABELS unit TIMEOUT 600
                       ENVIRONMENT "${_sph_stability_env}")
endforeach()

if(TARGET sph)
  # the studies on the real CPU engine, from scratch; skipped (77) when sph is not built yet
  # (the CI sweep runs the short 4 m/s scene only; `stability.py cfl` adds the 16 m/s one)
  set(_sph_stability_ci ${CMAKE_CURRENT_BINARY_DIR}/stability-ci)
  set(_sph_stability_args_cfl --scene data/scenes/stability/cfl-impact.yaml)
  foreach(study cfl bed impact tension)
    add_test(NAME stability_study_${study}
             COMMAND "${SPH_STABILITY_PYTHON}" -B -m verification.stability.stability
                     ${study} ${_sph_stability_args_${study}} --sph $<TARGET_FILE:sph>
                     --skip-if-no-sph --fresh
                     --root ${CMAKE_SOURCE_DIR} --output-root ${_sph_stability_ci}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(stability_study_${study} PROPERTIES LABELS stability TIMEOUT 3600
                         SKIP_RETURN_CODE 77
                         ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_SOURCE_DIR}")
  endforeach()
endif()
