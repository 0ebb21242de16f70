# validation/report: figures and one HTML report of a validation study (Python 3 with numpy,
# h5py, matplotlib; make_report.py, the package validation.report; no build step). Tests under label
# unit with the interpreter validation/analysis chose (SPH_ANALYSIS_PYTHON):
#   report_gaps   the report from synthetic run outputs with missing/failed runs (seconds)
#   report_missing_inputs  the report from study/results.json alone, as committed: complete
#                 runs whose time series and figures are absent are marked gaps (seconds)
#   report_variants  a matrix study's report: each variant combination its own series and row,
#                 and a study without a matrix unchanged (seconds)
#   report_smoke  data/studies/smoke.yaml end to end: tiny CPU runs through the real sph and
#                 sph-theory, analyze_run.py, the fit, the theory, then the report (about a
#                 minute on 2 cores); skipped (77) when either executable is not built
if(NOT SPH_BUILD_TESTS)
  return()
endif()
include(${PROJECT_SOURCE_DIR}/cmake/SphPythonChecks.cmake)
sph_python_has_modules(_sph_report_python_ok WHO validation/report PYTHON_VARIABLE SPH_ANALYSIS_PYTHON
                       MODULES numpy h5py matplotlib yaml)
if(NOT _sph_report_python_ok)
  return()
endif()

set(_sph_report_env "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1" "PYTHONPATH=${CMAKE_SOURCE_DIR}")
add_test(NAME report_gaps
         COMMAND "${SPH_ANALYSIS_PYTHON}" -B -m unittest -v validation.report.tests.test_report
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(report_gaps PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT "${_sph_report_env}")
add_test(NAME report_missing_inputs
         COMMAND "${SPH_ANALYSIS_PYTHON}" -B -m unittest -v validation.report.tests.test_missing_inputs
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(report_missing_inputs PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT "${_sph_report_env}")
add_test(NAME report_variants
         COMMAND "${SPH_ANALYSIS_PYTHON}" -B -m unittest -v validation.report.tests.test_variants
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(report_variants PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT "${_sph_report_env}")

if(TARGET sph AND TARGET sph_theory_cli)
  add_test(NAME report_smoke
           COMMAND "${SPH_ANALYSIS_PYTHON}" -B -m validation.report.tests.test_smoke
                   --sph $<TARGET_FILE:sph> --sph-theory $<TARGET_FILE:sph_theory_cli>
                   --source-dir ${CMAKE_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(report_smoke PROPERTIES LABELS unit TIMEOUT 900 SKIP_RETURN_CODE 77
                       ENVIRONMENT "${_sph_report_env}")
endif()
