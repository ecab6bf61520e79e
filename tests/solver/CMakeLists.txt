# Tests of ctopt::solver: one file per unit; closely related units share an executable.
set(CTOPT_TESTS_RUN_LONG ON)  # tests of whole estimators: CTOPT_LONG_TEST_COMPILE_OPTIONS (CMakeLists.txt)
ctopt_add_test(solver_test SOURCES solver_test.cc DEPS ctopt::solver)
# The small test files in one executable, four to a translation unit (ctopt_add_test_batch).
ctopt_add_test_batch(solver_tests DEPS ctopt::solver
  TEST solver_problem_test problem_test.cc manifold_test.cc
  TEST solver_rotation_averaging_test rotation_averaging_test.cc
  TEST solver_robust_loss_test robust_loss_test.cc loss_function_test.cc
  TEST solver_determinism_test determinism_test.cc
  TEST solver_evaluation_callback_test evaluation_callback_test.cc)
ctopt_add_test(solver_covariance_test SOURCES covariance_test.cc linear_solver_test.cc DEPS ctopt::solver)
ctopt_add_test(solver_allocation_test SOURCES allocation_test.cc DEPS ctopt::solver)
if(CTOPT_WITH_CHOLMOD)
  target_compile_definitions(solver_allocation_test PRIVATE CTOPT_TEST_CHOLMOD_MALLOC)
endif()
# Failure modes (issue 13); reaches the internal backends and the test-only factory seam in lib/solver/src.
ctopt_add_test(solver_failure_modes_test SOURCES failure_modes_test.cc DEPS ctopt::solver GTest::gmock)
target_include_directories(solver_failure_modes_test PRIVATE ${PROJECT_SOURCE_DIR}/lib/solver/src)
if(CTOPT_WITH_CHOLMOD)
  target_compile_definitions(solver_failure_modes_test PRIVATE CTOPT_HAVE_CHOLMOD)
endif()
# The streamed normal equations and the candidate evaluation policy; reaches lib/solver/src.
ctopt_add_test(solver_streaming_assembly_test SOURCES streaming_assembly_test.cc candidate_evaluation_test.cc DEPS ctopt::solver GTest::gmock COST 24)
target_include_directories(solver_streaming_assembly_test PRIVATE ${PROJECT_SOURCE_DIR}/lib/solver/src)
# The Levenberg–Marquardt policy against a fake linear solver, and the stopping rules; reach lib/solver/src.
ctopt_add_test(solver_levenberg_marquardt_policy_test SOURCES levenberg_marquardt_policy_test.cc DEPS ctopt::solver)
target_include_directories(solver_levenberg_marquardt_policy_test PRIVATE ${PROJECT_SOURCE_DIR}/lib/solver/src)
ctopt_add_test(solver_termination_test SOURCES termination_test.cc DEPS ctopt::solver)
target_include_directories(solver_termination_test PRIVATE ${PROJECT_SOURCE_DIR}/lib/solver/src)
