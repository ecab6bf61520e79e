# Tests of the spacecraft experiment harness (ctopt::spacecraft_experiments).
set(CTOPT_TESTS_RUN_LONG ON)  # tests of whole estimators: CTOPT_LONG_TEST_COMPILE_OPTIONS (CMakeLists.txt)
# The test files in one executable, four to a translation unit (ctopt_add_test_batch);
# experiment_test.cc and sweep_test.cc have helpers of the same names (FakeEstimator, keys), so they are
# in different translation units.
ctopt_add_test_batch(experiments_tests DEPS ctopt::spacecraft_experiments
  TEST experiments_baselines_test baselines_test.cc
  TEST experiments_initialization_test initialization_test.cc COST 45
  TEST experiments_experiment_test experiment_test.cc COST 17
  TEST experiments_approximation_test approximation_test.cc COST 15
  TEST experiments_sweep_test sweep_test.cc COST 20)
