# Problem modules built on the libraries (seed paper Section IV); nothing in lib/ depends on them.
add_compile_options(${CTOPT_NUMERIC_COVERAGE_OPTIONS})  # fuzzer builds: no trace-cmp here (CMakeLists.txt)
add_subdirectory(attitude)
add_subdirectory(spacecraft)
add_subdirectory(imu_orientation)
