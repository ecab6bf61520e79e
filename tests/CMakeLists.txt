add_compile_options(${CTOPT_TEST_COVERAGE_OPTIONS})  # fuzzer builds: no coverage counters in the tests (CMakeLists.txt)
find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(core)
add_subdirectory(lie)
add_subdirectory(spline)
add_subdirectory(solver)
add_subdirectory(expr)
if(CTOPT_BUILD_PROBLEMS)
  add_subdirectory(attitude)
  add_subdirectory(spacecraft)
  add_subdirectory(experiments)
  add_subdirectory(imu)
  add_subdirectory(app)
endif()
include(${PROJECT_SOURCE_DIR}/tests/fuzz/replay.cmake)

# The project's shell scripts (the README's two commands, CI, bench/run) must not contain a pipeline
# that can fail at random under pipefail (tests/scripts/no_early_exit_in_pipelines.sh says why).
file(GLOB ctopt_shell_scripts CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/scripts/*.sh ${PROJECT_SOURCE_DIR}/tests/scripts/no_early_exit_in_pipelines.sh)
add_test(NAME scripts.no_early_exit_in_pipelines
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/no_early_exit_in_pipelines.sh
                 ${ctopt_shell_scripts} ${PROJECT_SOURCE_DIR}/bench/run ${PROJECT_SOURCE_DIR}/.ci/run)
# ... and the check must find the pattern: its fixture has one such line (line 5) and one safe one.
add_test(NAME scripts.no_early_exit_in_pipelines_finds_the_race
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/no_early_exit_in_pipelines.sh
                 ${PROJECT_SOURCE_DIR}/tests/scripts/early_exit_fixture.sh)
set_tests_properties(scripts.no_early_exit_in_pipelines_finds_the_race PROPERTIES
  PASS_REGULAR_EXPRESSION "early_exit_fixture.sh:5: '\\| grep -q' ends a pipeline early"
  FAIL_REGULAR_EXPRESSION "early_exit_fixture.sh:6:")

# scripts/test.sh's usage errors (an unknown argument, a bad CTOPT_SANITIZE_LINE_TABLES) and its --help.
add_test(NAME scripts.test_sh_usage
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/test_sh_usage_test.sh ${PROJECT_SOURCE_DIR}/scripts/test.sh)

# No compile definition may hold the checkout's or the build folder's path: such an object is
# compiled again in every fresh clone, ccache cannot reuse it (tests/scripts/no_checkout_paths_in_definitions.py).
find_program(CTOPT_TEST_PYTHON3 NAMES python3)
if(CTOPT_TEST_PYTHON3 AND CMAKE_EXPORT_COMPILE_COMMANDS AND CMAKE_GENERATOR MATCHES "Ninja|Makefiles")
  add_test(NAME scripts.no_checkout_paths_in_definitions
           COMMAND ${CTOPT_TEST_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/scripts/no_checkout_paths_in_definitions.py
                   ${PROJECT_BINARY_DIR}/compile_commands.json ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  # ... and the check must find one: its fixture has one such definition (a.cc) and two harmless ones.
  add_test(NAME scripts.no_checkout_paths_in_definitions_finds_one
           COMMAND ${CTOPT_TEST_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/scripts/no_checkout_paths_in_definitions.py
                   ${PROJECT_SOURCE_DIR}/tests/scripts/checkout_path_fixture.json /CHECKOUT /CHECKOUT/build)
  set_tests_properties(scripts.no_checkout_paths_in_definitions_finds_one PROPERTIES
    PASS_REGULAR_EXPRESSION "/CHECKOUT/a.cc: -DNAME=/CHECKOUT/scripts/x.py holds an absolute path"
    FAIL_REGULAR_EXPRESSION "b.cc")
endif()
