# Tests of the spacecraft problem module.
set(CTOPT_TESTS_RUN_LONG ON)  # tests of whole estimators: CTOPT_LONG_TEST_COMPILE_OPTIONS (CMakeLists.txt)
# The test files in two executables, four to a translation unit (ctopt_add_test_batch): the
# simulator's tests link the simulator alone (they need no estimator), the estimators' tests the
# whole module.
ctopt_add_test_batch(spacecraft_sim_tests DEPS ctopt::spacecraft_sim
  TEST spacecraft_simulation_test model_test.cc random_test.cc readings_test.cc environment_test.cc
                                  simulation_test.cc)
ctopt_add_test_batch(spacecraft_tests DEPS ctopt::spacecraft
  TEST spacecraft_metric_test metric_test.cc qmethod_test.cc
  TEST spacecraft_iterates_test iterates_test.cc
  TEST spacecraft_bad_data_test bad_data_test.cc
  TEST spacecraft_initial_state_search_test initial_state_search_test.cc COST 12
  TEST spacecraft_uncertainty_test uncertainty_test.cc COST 31
  TEST spacecraft_readings_file_test readings_file_test.cc model_file_test.cc
  TEST spacecraft_telemetry_estimate_test telemetry_estimate_test.cc
  TEST spacecraft_vandersteen_test vandersteen_test.cc
  TEST spacecraft_mekf_test mekf_test.cc sampled_trajectory_test.cc COST 29
  TEST spacecraft_estimator_test estimator_test.cc spline_problem_test.cc initialization_test.cc COST 18
  TEST spacecraft_accuracy_test accuracy_test.cc COST 20
  TEST spacecraft_star_tracker_example_test star_tracker_example_test.cc COST 37)
# The residuals' Jacobian checks spend their time compiling, not running.
ctopt_add_test(spacecraft_residuals_test SOURCES residuals_test.cc DEPS ctopt::spacecraft COMPILE_BOUND)
