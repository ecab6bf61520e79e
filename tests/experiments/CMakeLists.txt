# Tests of the spacecraft experiment harness (ctopt::spacecraft_experiments).
set(CTOPT_TESTS_RUN_LONG ON)  # tests of whole estimators: CTOPT_LONG_TEST_COMPILE_OPTIONS (CMakeLists.txt)
ctopt_add_test(experiments_experiment_test SOURCES experiment_test.cc DEPS ctopt::spacecraft_experiments COST 17)
ctopt_add_test(experiments_sweep_test SOURCES sweep_test.cc DEPS ctopt::spacecraft_experiments COST 20)
ctopt_add_test(experiments_approximation_test SOURCES approximation_test.cc DEPS ctopt::spacecraft_experiments COST 15)
# The two small files in one translation unit (ctopt_add_test_batch).
ctopt_add_test_batch(experiments_tests DEPS ctopt::spacecraft_experiments
  TEST experiments_baselines_test baselines_test.cc
  TEST experiments_initialization_test initialization_test.cc COST 45)
