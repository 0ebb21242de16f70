# Python interpreters for the tests of the Python tools (verification/convergence and
# stability; validation/analysis, report and study): one check, so that every tool skips its
# tests the same way, with the same message, when its interpreter is missing or lacks a module.
include_guard(GLOBAL)

# sph_python_has_modules(<result-var> WHO <folder> PYTHON_VARIABLE <cache variable>
#                        MODULES <module>...)
# Sets <result-var> to TRUE when the interpreter named by the cache variable exists and can
# import every module; otherwise FALSE, with a status line saying why the tests of <folder>
# are not registered and what to install or set. A check at configure time rather than a
# failing test, because a machine without these modules still builds and tests the rest.
# The Debian package named for each module is python3-<module> (true of numpy, h5py, yaml
# and matplotlib, the modules asked for today).
function(sph_python_has_modules result_var)
  cmake_parse_arguments(ARG "" "WHO;PYTHON_VARIABLE" "MODULES" ${ARGN})
  if(NOT ARG_WHO OR NOT ARG_PYTHON_VARIABLE OR NOT ARG_MODULES)
    message(FATAL_ERROR "sph_python_has_modules: WHO, PYTHON_VARIABLE and MODULES are required")
  endif()
  set(python "${${ARG_PYTHON_VARIABLE}}")
  set(${result_var} FALSE PARENT_SCOPE)
  if(NOT EXISTS "${python}")
    message(STATUS "${ARG_WHO}: no tests: no Python at ${python} (set ${ARG_PYTHON_VARIABLE})")
    return()
  endif()
  # "import a, b, c" for Python; "a, b and c" and "python3-a python3-b" for the message.
  list(JOIN ARG_MODULES ", " import_list)
  list(POP_BACK ARG_MODULES last_module)
  if(ARG_MODULES)
    list(JOIN ARG_MODULES ", " spoken_list)
    string(APPEND spoken_list " and ${last_module}")
  else()
    set(spoken_list "${last_module}")
  endif()
  list(APPEND ARG_MODULES ${last_module})
  list(TRANSFORM ARG_MODULES PREPEND "python3-" OUTPUT_VARIABLE debian_packages)
  list(JOIN debian_packages " " debian_packages)
  execute_process(COMMAND "${python}" -c "import ${import_list}"
                  RESULT_VARIABLE import_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT import_rc EQUAL 0)
    message(STATUS "${ARG_WHO}: no tests: ${python} cannot import ${spoken_list} "
                   "(Debian: ${debian_packages})")
    return()
  endif()
  set(${result_var} TRUE PARENT_SCOPE)
endfunction()
