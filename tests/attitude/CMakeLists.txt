# Tests of the attitude layer both problem modules share (problems/attitude).
ctopt_add_test(attitude_residuals_test SOURCES residuals_test.cc DEPS ctopt::attitude)
ctopt_add_test(attitude_policy_and_weights_test SOURCES bad_data_policy_test.cc weights_test.cc DEPS ctopt::attitude)
