# Tests of the spacecraft problem module (one ctopt_add_test per test file).
ctopt_add_test(spacecraft_environment_test SOURCES environment_test.cc DEPS ctopt::spacecraft_sim)
ctopt_add_test(spacecraft_simulation_test SOURCES simulation_test.cc DEPS ctopt::spacecraft_sim)
ctopt_add_test(spacecraft_metric_test SOURCES metric_test.cc qmethod_test.cc DEPS ctopt::spacecraft_estimators)
ctopt_add_test(spacecraft_estimator_test SOURCES estimator_test.cc DEPS ctopt::spacecraft_estimators)
ctopt_add_test(spacecraft_accuracy_test SOURCES accuracy_test.cc DEPS ctopt::spacecraft_estimators)
ctopt_add_test(spacecraft_star_tracker_example_test SOURCES star_tracker_example_test.cc DEPS ctopt::spacecraft_estimators)
