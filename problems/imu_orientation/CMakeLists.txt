# ctopt::imu — orientation of a strapdown IMU (gyroscope, accelerometer, magnetometer) as a
# continuous-time batch estimate (docs/IMU.md): recording and settings checks, the synthetic
# recording generator, the residuals (expressions), the windowed spline problem (one translation
# unit per supported order, 3 … 6) and estimate_orientation; the CSV reader and writer, and the
# Madgwick filter baseline.
ctopt_add_module(NAME imu
  SOURCES
    src/recording.cc
    src/screening.cc
    src/settings.cc
    src/simulation.cc
    src/initialization.cc
    src/preintegration.cc
    src/estimator.cc
    src/problem_o3.cc
    src/problem_o4.cc
    src/problem_o5.cc
    src/problem_o6.cc
    src/csv.cc
    src/filter_baseline.cc
    src/time_base.cc
  DEPS ctopt::attitude ctopt::expr ctopt::solver ctopt::spline ctopt::lie ctopt::core)
set_source_files_properties(src/csv.cc PROPERTIES COMPILE_OPTIONS "${CTOPT_PARSER_COVERAGE_OPTIONS}")  # fuzz_imu_csv
