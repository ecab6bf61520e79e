# Tests of ctopt::solver: one file per unit.
set(CTOPT_TESTS_RUN_LONG ON)  # tests of whole estimators: CTOPT_LONG_TEST_COMPILE_OPTIONS (CMakeLists.txt)
# The test files in two executables, four to a translation unit (ctopt_add_test_batch): the tests of
# the public interface, and those of the internals of lib/solver/src (its folder on the include path,
# GoogleMock, CHOLMOD's define as the library has it). The allocation test, which replaces malloc and
# operator new, on its own. The public interface's tests and the allocation test solve small problems
# and run in seconds at -O0 under the sanitizers: the template tests' options (COMPILE_BOUND;
# docs/BUILDING.md); the internals' streaming-assembly tests need -O1 there.
ctopt_add_test_batch(solver_tests DEPS ctopt::solver COMPILE_BOUND
  TEST solver_problem_test problem_test.cc manifold_test.cc
  TEST solver_rotation_averaging_test rotation_averaging_test.cc
  TEST solver_robust_loss_test robust_loss_test.cc loss_function_test.cc
  TEST solver_determinism_test determinism_test.cc
  TEST solver_evaluation_callback_test evaluation_callback_test.cc
  TEST solver_test solver_test.cc
  TEST solver_covariance_test covariance_test.cc linear_solver_test.cc)
ctopt_add_test_batch(solver_internal_tests DEPS ctopt::solver GTest::gmock
  TEST solver_failure_modes_test failure_modes_test.cc
  TEST solver_streaming_assembly_test streaming_assembly_test.cc candidate_evaluation_test.cc COST 24
  TEST solver_levenberg_marquardt_policy_test levenberg_marquardt_policy_test.cc
  TEST solver_termination_test termination_test.cc)
target_include_directories(solver_internal_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/solver/src)
if(CTOPT_WITH_CHOLMOD)
  # failure_modes_test.cc provokes CHOLMOD's errors through its headers, which ctopt::solver keeps to itself.
  target_compile_definitions(solver_internal_tests PRIVATE CTOPT_HAVE_CHOLMOD)
  target_link_libraries(solver_internal_tests PRIVATE CHOLMOD::CHOLMOD)
endif()
ctopt_add_test(solver_allocation_test SOURCES allocation_test.cc DEPS ctopt::solver COMPILE_BOUND)
if(CTOPT_WITH_CHOLMOD)
  # The test hooks CHOLMOD's allocator (cholmod.h): CHOLMOD's headers, which ctopt::solver keeps to itself.
  target_compile_definitions(solver_allocation_test PRIVATE CTOPT_TEST_CHOLMOD_MALLOC)
  target_link_libraries(solver_allocation_test PRIVATE CHOLMOD::CHOLMOD)
endif()
