# Tests of the IMU orientation module.
set(CTOPT_TESTS_RUN_LONG ON)  # tests of whole estimators: CTOPT_LONG_TEST_COMPILE_OPTIONS (CMakeLists.txt)
# The small test files in one executable, four to a translation unit (ctopt_add_test_batch); the
# template-heavy residual checks on their own.
ctopt_add_test_batch(imu_tests DEPS ctopt::imu
  TEST imu_settings_test settings_test.cc recording_test.cc estimator_test.cc initialization_test.cc
  TEST imu_simulation_test simulation_test.cc
  TEST imu_accuracy_test accuracy_test.cc COST 22
  TEST imu_accel_bias_test accel_bias_test.cc COST 30
  TEST imu_windowing_test windowing_test.cc COST 26
  TEST imu_no_mag_test no_mag_test.cc COST 15
  TEST imu_csv_test csv_test.cc
  TEST imu_filter_baseline_test filter_baseline_test.cc
  TEST imu_comparison_test comparison_test.cc COST 8
  TEST imu_bad_data_test bad_data_test.cc COST 18
  TEST imu_preintegration_test preintegration_test.cc COST 15
  TEST imu_time_base_test time_base_test.cc COST 8
  TEST imu_real_effects_test real_effects_test.cc COST 12)
# The residuals' Jacobian checks spend their time compiling, not running.
ctopt_add_test(imu_residuals_test SOURCES residuals_test.cc DEPS ctopt::imu COMPILE_BOUND)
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
