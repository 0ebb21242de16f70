# validation/study: the footpad validation study (Python 3 with numpy, h5py, matplotlib; the
# package validation.study, the CLI run_study.py; no build step). Tests (unittest) under label unit,
# with the interpreter validation/analysis chose (SPH_ANALYSIS_PYTHON, default /usr/bin/python3).
# The tests that need sph-theory get it as $<TARGET_FILE:sph_theory_cli>, study_overrides sph as
# $<TARGET_FILE:sph> (skipped without them).
if(NOT SPH_BUILD_TESTS)
  return()
endif()
include(${PROJECT_SOURCE_DIR}/cmake/SphPythonChecks.cmake)
sph_python_has_modules(_sph_study_python_ok WHO validation/study PYTHON_VARIABLE SPH_ANALYSIS_PYTHON
                       MODULES numpy h5py matplotlib yaml)
if(NOT _sph_study_python_ok)
  return()
endif()

set(_sph_study_env "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1" "PYTHONPATH=${CMAKE_SOURCE_DIR}")
if(TARGET sph_theory_cli)
  list(APPEND _sph_study_env "SPH_THEORY_EXECUTABLE=$<TARGET_FILE:sph_theory_cli>")
endif()
if(TARGET sph)   # study_overrides checks derived scenes with the real `sph validate`
  list(APPEND _sph_study_env "SPH_EXECUTABLE=$<TARGET_FILE:sph>")
endif()
foreach(module timeseries stages sinkage studyfile rundirs pipeline bearing_capacity bearing
               overrides)
  add_test(NAME study_${module}
           COMMAND "${SPH_ANALYSIS_PYTHON}" -B -m unittest -v validation.study.tests.test_${module}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(study_${module} PROPERTIES LABELS unit TIMEOUT 300
                       ENVIRONMENT "${_sph_study_env}")
endforeach()
