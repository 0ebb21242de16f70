# Crater and failure-surface analysis of run outputs (Python 3: numpy, h5py, matplotlib).
# No build step: the package validation.analysis (this folder; the tools are one package whose
# import root is the repository, pyproject.toml), the CLI analyze_run.py. Like every Python test
# of the project, the tests run as modules from the repository root with PYTHONPATH set to it.
# Tests (unittest) run with Debian's /usr/bin/python3 by default: the first python3 on PATH
# may be a pyenv one without numpy, which is why find_package(Python3)'s pick is only the
# fallback. Definitions and outputs: README.md here.

set(_sph_analysis_default_python "")
if(EXISTS /usr/bin/python3)
  set(_sph_analysis_default_python /usr/bin/python3)
else()
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    set(_sph_analysis_default_python ${Python3_EXECUTABLE})
  endif()
endif()
set(SPH_ANALYSIS_PYTHON "${_sph_analysis_default_python}" CACHE FILEPATH
    "Python 3 interpreter with numpy, h5py, matplotlib and PyYAML for validation/analysis")

if(NOT SPH_BUILD_TESTS)
  return()
endif()

include(${PROJECT_SOURCE_DIR}/cmake/SphPythonChecks.cmake)
sph_python_has_modules(_sph_analysis_ok WHO validation/analysis PYTHON_VARIABLE SPH_ANALYSIS_PYTHON
                       MODULES numpy h5py matplotlib yaml)
if(NOT _sph_analysis_ok)
  return()
endif()
message(STATUS "validation/analysis: tests use ${SPH_ANALYSIS_PYTHON}")

set(_sph_analysis_env "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1"
    "PYTHONPATH=${CMAKE_SOURCE_DIR}")
foreach(module snapshots crater failure_surface blocks stress_slice plots cli treatment_table)
  add_test(NAME analysis_${module}
           COMMAND "${SPH_ANALYSIS_PYTHON}" -B -m unittest -v validation.analysis.tests.test_${module}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(analysis_${module} PROPERTIES LABELS unit TIMEOUT 300
                       ENVIRONMENT "${_sph_analysis_env}")
endforeach()

if(TARGET sph)
  # a real tiny run of the program (seconds), then the CLI on it; skipped (exit 77) when the
  # executable has not been built yet
  add_test(NAME analysis_end_to_end
           COMMAND "${SPH_ANALYSIS_PYTHON}" -B -m validation.analysis.tests.test_end_to_end
                   --sph $<TARGET_FILE:sph> --source-dir ${CMAKE_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(analysis_end_to_end PROPERTIES LABELS unit TIMEOUT 600
                       SKIP_RETURN_CODE 77 ENVIRONMENT "${_sph_analysis_env}")
endif()
