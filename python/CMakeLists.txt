# The Python package `ctopt` (docs/PYTHON.md): the extension module ctopt._ctopt (pybind11,
# python/src/) and the pure-Python layer (python/ctopt/).
#
# CTOPT_BUILD_PYTHON is ON by default when Debian's python3 with its development headers and numpy
# (python3-dev, python3-numpy) and pybind11 (pybind11-dev) are found and the build has the problem
# modules; it is OFF by default in sanitizer and fuzzer builds, whose libraries would need the
# sanitizer runtime preloaded into python3 (CTOPT_BUILD_PYTHON=ON is then an error).
#
# Build tree: ${CMAKE_BINARY_DIR}/python is an import path (PYTHONPATH=build/release/python): the
# .py and .pyi files are copied into its ctopt/ at configure time and the module is built next to
# them. The pytest suite (python/tests) runs as CTest tests "python.<file>" with that PYTHONPATH.
# Install: <prefix>/${CTOPT_PYTHON_INSTALL_DIR}/ctopt, by default lib/python3.X/dist-packages, which
# Debian's python3 searches for the prefixes /usr and /usr/local (any other prefix: PYTHONPATH).

# Debian's interpreter unless one is named: its dist-packages are the install target, and numpy and
# pytest are its packages (a python3 earlier on PATH, e.g. pyenv's, may have neither).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()

set(_ctopt_python_missing "")
if(NOT CTOPT_BUILD_PROBLEMS)
  set(_ctopt_python_missing "CTOPT_BUILD_PROBLEMS is OFF (the module binds the problem modules)")
elseif(CTOPT_SANITIZE OR CTOPT_BUILD_FUZZERS)
  set(_ctopt_python_missing "a sanitizer or fuzzer build (python3 would need the sanitizer runtime preloaded)")
else()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
    execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy"
                    RESULT_VARIABLE _ctopt_numpy_status OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(NOT Python_FOUND)
    set(_ctopt_python_missing "no Python 3 interpreter with development headers (Debian: python3-dev)")
  elseif(NOT pybind11_FOUND)
    set(_ctopt_python_missing "no pybind11 (Debian: pybind11-dev)")
  elseif(NOT _ctopt_numpy_status EQUAL 0)
    set(_ctopt_python_missing "no numpy for ${Python_EXECUTABLE} (Debian: python3-numpy)")
  endif()
endif()

if(_ctopt_python_missing STREQUAL "")
  option(CTOPT_BUILD_PYTHON "Build the Python package ctopt (pybind11; docs/PYTHON.md)" ON)
else()
  option(CTOPT_BUILD_PYTHON "Build the Python package ctopt (pybind11; docs/PYTHON.md)" OFF)
endif()
if(NOT CTOPT_BUILD_PYTHON)
  if(NOT _ctopt_python_missing STREQUAL "")
    message(STATUS "ctopt: Python package not built: ${_ctopt_python_missing}")
  endif()
  return()
endif()
if(NOT _ctopt_python_missing STREQUAL "")
  message(FATAL_ERROR "CTOPT_BUILD_PYTHON is ON, but ${_ctopt_python_missing}")
endif()
set(CTOPT_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the Python package ctopt, relative to the prefix")
message(STATUS "ctopt: Python package for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION}), "
               "installed into <prefix>/${CTOPT_PYTHON_INSTALL_DIR}")

# The instantiations of the spline groups are spread over several files (spline_groups_*.cc) so
# that they compile in parallel; Rⁿ splines are made of R3 and R1 splines (src/rn_spline_handle.hpp),
# so the module compiles 2 Rⁿ groups, not 16.
pybind11_add_module(ctopt_python MODULE NO_EXTRAS
  src/module.cc
  src/errors.cc
  src/arrays.cc
  src/spline_handle.cc
  src/spline_groups_s3.cc
  src/spline_groups_so3_se3_r3.cc
  src/spline_groups_r1.cc
  src/rn_spline_handle.cc
  src/spline_binding.cc
  src/spacecraft_binding.cc
  src/imu_binding.cc
  src/bench_binding.cc)
set(_ctopt_python_package ${CMAKE_CURRENT_BINARY_DIR}/ctopt)
set_target_properties(ctopt_python PROPERTIES OUTPUT_NAME _ctopt LIBRARY_OUTPUT_DIRECTORY ${_ctopt_python_package})
target_link_libraries(ctopt_python PRIVATE ctopt::ctopt ctopt::spacecraft_experiments ctopt::imu ctopt_app_commands)
target_compile_definitions(ctopt_python PRIVATE CTOPT_PYTHON_VERSION="${PROJECT_VERSION}")
# The static libraries end up in a shared object: every one must be position-independent. The
# ctopt modules are (ctopt_add_module); the command library of app/ is set here.
set_target_properties(ctopt_app_commands PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The pure-Python layer, copied into the build tree's package (CMake re-runs when one changes).
set(_ctopt_python_sources
  ctopt/__init__.py ctopt/__init__.pyi ctopt/_options.py ctopt/_records.py
  ctopt/spacecraft.py ctopt/spacecraft.pyi ctopt/imu.py ctopt/imu.pyi ctopt/_ctopt.pyi ctopt/py.typed)
foreach(file IN LISTS _ctopt_python_sources)
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
  list(APPEND _ctopt_python_installed ${CMAKE_CURRENT_BINARY_DIR}/${file})
endforeach()

# Component python: `cmake --install <build> --component python` installs the package alone
# (python/tests/test_install.py does that into a temporary prefix).
install(TARGETS ctopt_python LIBRARY DESTINATION ${CTOPT_PYTHON_INSTALL_DIR}/ctopt COMPONENT python)
install(FILES ${_ctopt_python_installed} DESTINATION ${CTOPT_PYTHON_INSTALL_DIR}/ctopt COMPONENT python)

# ---- tests: pytest (Debian: python3-pytest), one CTest test per file -------------------------
if(CTOPT_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest"
                  RESULT_VARIABLE _ctopt_pytest_status OUTPUT_QUIET ERROR_QUIET)
  file(GLOB _ctopt_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file IN LISTS _ctopt_python_tests)
    get_filename_component(test_name ${test_file} NAME_WE)
    string(REGEX REPLACE "^test_" "" test_name ${test_name})
    if(_ctopt_pytest_status EQUAL 0)
      add_test(NAME python.${test_name}
               COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
    else()  # fails, rather than a silently missing suite
      add_test(NAME python.${test_name}
               COMMAND ${CMAKE_COMMAND} -E echo "no pytest for ${Python_EXECUTABLE}: install python3-pytest (bash scripts/install-deps.sh)")
      set_tests_properties(python.${test_name} PROPERTIES WILL_FAIL ON)
    endif()
    set_tests_properties(python.${test_name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;CTOPT_CLI=$<TARGET_FILE:ctopt_cli>;CTOPT_SOURCE_DIR=${PROJECT_SOURCE_DIR};CTOPT_BUILD_DIR=${CMAKE_BINARY_DIR};CTOPT_PYTHON_INSTALL_DIR=${CTOPT_PYTHON_INSTALL_DIR};CTOPT_CMAKE=${CMAKE_COMMAND}"
      TIMEOUT 900)
  endforeach()
endif()
