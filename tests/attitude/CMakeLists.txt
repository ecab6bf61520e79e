# Tests of the attitude layer both problem modules share (problems/attitude).
set(CTOPT_TESTS_RUN_LONG ON)  # tests of whole estimators: CTOPT_LONG_TEST_COMPILE_OPTIONS (CMakeLists.txt)
# The policy and weights tests and the residuals' Jacobian checks spend their time compiling, not
# running (COMPILE_BOUND).
ctopt_add_test(attitude_policy_and_weights_test SOURCES bad_data_policy_test.cc weights_test.cc DEPS ctopt::attitude
               COMPILE_BOUND)
ctopt_add_test(attitude_residuals_test SOURCES residuals_test.cc DEPS ctopt::attitude COMPILE_BOUND)
