# Tests of the IMU orientation module (one ctopt_add_test per test file).
ctopt_add_test(imu_settings_test SOURCES settings_test.cc DEPS ctopt::imu)
ctopt_add_test(imu_simulation_test SOURCES simulation_test.cc DEPS ctopt::imu)
ctopt_add_test(imu_residuals_test SOURCES residuals_test.cc DEPS ctopt::imu)
ctopt_add_test(imu_accuracy_test SOURCES accuracy_test.cc DEPS ctopt::imu)
ctopt_add_test(imu_windowing_test SOURCES windowing_test.cc DEPS ctopt::imu)
ctopt_add_test(imu_no_mag_test SOURCES no_mag_test.cc DEPS ctopt::imu)
