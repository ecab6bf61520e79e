# Tests of the IMU orientation module (one ctopt_add_test per test file).
set(CTOPT_TESTS_RUN_LONG ON)  # tests of whole estimators: CTOPT_LONG_TEST_COMPILE_OPTIONS (CMakeLists.txt)
ctopt_add_test(imu_settings_test SOURCES settings_test.cc recording_test.cc estimator_test.cc initialization_test.cc DEPS ctopt::imu)
ctopt_add_test(imu_simulation_test SOURCES simulation_test.cc DEPS ctopt::imu)
ctopt_add_test(imu_residuals_test SOURCES residuals_test.cc DEPS ctopt::imu)
ctopt_add_test(imu_accuracy_test SOURCES accuracy_test.cc DEPS ctopt::imu COST 22)
ctopt_add_test(imu_accel_bias_test SOURCES accel_bias_test.cc DEPS ctopt::imu COST 30)
ctopt_add_test(imu_windowing_test SOURCES windowing_test.cc DEPS ctopt::imu COST 26)
ctopt_add_test(imu_no_mag_test SOURCES no_mag_test.cc DEPS ctopt::imu COST 15)
ctopt_add_test(imu_csv_test SOURCES csv_test.cc DEPS ctopt::imu)
ctopt_add_test(imu_filter_baseline_test SOURCES filter_baseline_test.cc DEPS ctopt::imu)
ctopt_add_test(imu_comparison_test SOURCES comparison_test.cc DEPS ctopt::imu COST 8)
ctopt_add_test(imu_bad_data_test SOURCES bad_data_test.cc DEPS ctopt::imu COST 18)
ctopt_add_test(imu_preintegration_test SOURCES preintegration_test.cc DEPS ctopt::imu COST 15)
ctopt_add_test(imu_time_base_test SOURCES time_base_test.cc DEPS ctopt::imu COST 8)
ctopt_add_test(imu_real_effects_test SOURCES real_effects_test.cc DEPS ctopt::imu COST 12)
# bench/imu_real.sh on real recordings with the accuracy bounds of docs/IMU.md ("Real recordings"),
# when the environment variable CTOPT_IMU_REAL_DIR names a directory of them (.ci/run may set it where
# the data exist; scripts/test.sh does for its Release tests); skipped, with a message, otherwise (exit
# 77). Not in the sanitizer build: it checks the estimate's accuracy on data, which the Release build
# does, and would run ten 3-minute trials under ASan.
if(TARGET ctopt_cli AND NOT CTOPT_SANITIZE)
  add_test(NAME imu.real_recordings
           COMMAND bash -c "exec \"$0\" --check --ctopt \"$1\" \"\${CTOPT_IMU_REAL_DIR:-}\""
                   ${PROJECT_SOURCE_DIR}/bench/imu_real.sh $<TARGET_FILE:ctopt_cli>)
  set_tests_properties(imu.real_recordings PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800 COST 80)
  # The same trials without the magnetometer: every run converges at the defaults (exit 0; at an
  # iteration cap of 30 for the final stage trials 04 and 06 did not, docs/IMU.md "Defaults").
  add_test(NAME imu.real_recordings_no_mag
           COMMAND bash -c "exec \"$0\" --no-madgwick --ctopt \"$1\" \"\${CTOPT_IMU_REAL_DIR:-}\" -- --no-mag"
                   ${PROJECT_SOURCE_DIR}/bench/imu_real.sh $<TARGET_FILE:ctopt_cli>)
  set_tests_properties(imu.real_recordings_no_mag PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800 COST 70)
endif()
# bench/imu_real.sh itself on a tiny fixture: the clock offset it passes, its table, its usage errors.
if(TARGET ctopt_cli)
  add_test(NAME imu.real_script
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/imu_real_script_test.sh ${PROJECT_SOURCE_DIR}/bench/imu_real.sh
                   $<TARGET_FILE:ctopt_cli>)
endif()
