# ctopt — continuous-time batch estimation on Lie groups.
#
# Modules (each a target, each depending only on the ones listed before it):
#   ctopt::core    error types and formatting helpers shared by every module
#   ctopt::lie     Lie groups in the ambient-algebra setting of the seed paper
#   ctopt::spline  Lie-group B-splines (lie)
#   ctopt::solver  block-sparse Gauss-Newton / Levenberg-Marquardt on CHOLMOD (lie)
#   ctopt::expr    expression templates producing solver residual blocks (spline, solver)
#   ctopt::ctopt   umbrella target
cmake_minimum_required(VERSION 3.20)
project(ctopt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CTOPT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CTOPT_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(CTOPT_BUILD_PROBLEMS "Build the problem modules (problems/) and the ctopt program (app/); OFF builds and installs only the libraries" ON)
option(CTOPT_BUILD_EXAMPLES "Build the example programs in examples/ (each also a CTest test)" ON)
option(CTOPT_WITH_CHOLMOD "Use SuiteSparse CHOLMOD (GPL supernodal module) as default linear solver" ON)
option(CTOPT_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang only; scripts/fuzz.sh)" OFF)
option(CTOPT_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(CTOPT_WERROR "Treat warnings as errors" OFF)
# The test executables' own code is compiled at -Og in the optimized build types, and the tests of
# whole estimators at -O1. The template tests (tests/lie, spline, expr, core and the residuals' Jacobian
# checks) spend their time compiling: with g++ 12, -Og compiles them about 20 % faster than -O1, -O1
# 20-27 % faster than -O3, and -O0 is slower than -Og (it emits every inline function). The tests of
# whole estimators (the directories that set CTOPT_TESTS_RUN_LONG: tests/imu, spacecraft, experiments,
# attitude, app, solver) spend their time running, and keep -O1 (docs/BUILDING.md). Either computes
# the same bits as -O3 (no -ffast-math; x86-64 without FMA contraction), and the libraries they test
# keep the build type's flags.
if(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo|MinSizeRel)$")
  set(_ctopt_test_options_default "-Og")
  set(_ctopt_long_test_options_default "-O1")
else()
  set(_ctopt_test_options_default "")
  set(_ctopt_long_test_options_default "")
endif()
set(CTOPT_TEST_COMPILE_OPTIONS "${_ctopt_test_options_default}" CACHE STRING
    "Extra compile options for the test executables only (default -Og in optimized builds; the test script's sanitizer build uses -O0)")
# The sanitizer build of scripts/test.sh gives the tests of whole estimators -O1 and the template tests
# -O0: under ASan/UBSan the sanitizer tests took 429 s instead of 729 s, while the template tests would
# take up to 1.9 times longer to compile at -O1 (docs/BUILDING.md).
set(CTOPT_LONG_TEST_COMPILE_OPTIONS "${_ctopt_long_test_options_default}" CACHE STRING
    "Compile options for the test executables of the directories that set CTOPT_TESTS_RUN_LONG, instead of CTOPT_TEST_COMPILE_OPTIONS (default -O1 in optimized builds; empty: the same)")
# One CTest test per GoogleTest test (the default: `ctest -R Suite.Name`, a failure names its test),
# or one per test executable, all its tests in one process. scripts/test.sh's sanitizer build uses
# the second: every test still runs, but 91 processes start under ASan instead of about 1000, each
# start and LeakSanitizer's check at exit costing 40-75 ms there, and the build runs no test
# executable to list its tests (docs/BUILDING.md, "One process per test executable").
option(CTOPT_TEST_PER_EXECUTABLE "Register each test executable as one CTest test instead of one per GoogleTest test" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CtoptHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.70 REQUIRED)  # header-only: Boost.Hana
if(CTOPT_WITH_CHOLMOD)
  find_package(CHOLMOD REQUIRED)
endif()
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra)
if(CTOPT_WERROR)
  add_compile_options(-Werror)
endif()
if(CTOPT_BUILD_FUZZERS)  # coverage instrumentation for libFuzzer in every library (clang)
  add_compile_options(-fsanitize=fuzzer-no-link)
  # No comparison tracing (trace-cmp) in the numeric code: lib/lie, spline, solver, expr, problems/,
  # experiments/ and tests/ add CTOPT_NUMERIC_COVERAGE_OPTIONS to their directories. There every
  # integer comparison, the sanitizers' own checks among them, was a call into libFuzzer, which made
  # the estimators' tests 3.1x slower under ASan/UBSan (docs/BUILDING.md, "Comparison tracing only
  # where the input is parsed"). The parsers keep it, where it guides libFuzzer to the values the
  # input is compared with: lib/core, app/ and the fuzz targets by default, and the file readers in
  # those directories, which have fuzz targets of their own, through CTOPT_PARSER_COVERAGE_OPTIONS.
  set(CTOPT_NUMERIC_COVERAGE_OPTIONS -fno-sanitize-coverage=trace-cmp)
  set(CTOPT_PARSER_COVERAGE_OPTIONS -fsanitize-coverage=trace-cmp)
  # No coverage instrumentation at all in the test programs of tests/ (CTOPT_TEST_COVERAGE_OPTIONS):
  # no fuzz target links them (tests/fuzz/CMakeLists.txt builds the fuzzers from the libraries and
  # the targets' own sources), so their counters guided nothing and cost compile and run time
  # (docs/BUILDING.md, "No coverage counters in the test programs"). The sanitizers' checks are
  # unchanged there.
  set(CTOPT_TEST_COVERAGE_OPTIONS -fno-sanitize=fuzzer-no-link)
endif()
if(CTOPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # What the tests read to run a smaller case under the sanitizers (g++ defines __SANITIZE_ADDRESS__,
  # clang does not: one macro for both compilers).
  add_compile_definitions(CTOPT_SANITIZED=1)
endif()

add_subdirectory(lib/core)
add_subdirectory(lib/lie)
add_subdirectory(lib/spline)
add_subdirectory(lib/solver)
add_subdirectory(lib/expr)
if(CTOPT_BUILD_PROBLEMS)
  add_subdirectory(problems)
  add_subdirectory(experiments)
endif()

add_library(ctopt_umbrella INTERFACE)
set_target_properties(ctopt_umbrella PROPERTIES EXPORT_NAME ctopt)
target_link_libraries(ctopt_umbrella INTERFACE ctopt_core ctopt_lie ctopt_spline ctopt_solver ctopt_expr)
add_library(ctopt::ctopt ALIAS ctopt_umbrella)

if(CTOPT_BUILD_PROBLEMS)
  add_subdirectory(app)
endif()

if(CTOPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CTOPT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CTOPT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(CTOPT_BUILD_EXAMPLES)
  enable_testing()
  add_subdirectory(examples)
endif()
add_subdirectory(python)  # the Python package ctopt: option CTOPT_BUILD_PYTHON (python/CMakeLists.txt)

# ---- install / package config --------------------------------------------------------------
install(TARGETS ctopt_umbrella EXPORT ctoptTargets)
install(EXPORT ctoptTargets NAMESPACE ctopt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ctopt)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/ctoptConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ctoptConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ctopt)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ctoptConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ctoptConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ctoptConfigVersion.cmake
              cmake/FindCHOLMOD.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ctopt)
