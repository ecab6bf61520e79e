add_compile_options(${CTOPT_NUMERIC_COVERAGE_OPTIONS})  # fuzzer builds: no trace-cmp here (CMakeLists.txt)
ctopt_add_module(NAME lie
  SOURCES
    src/rotation_matrix.cc
    src/s3.cc
    src/so3.cc
    src/se3.cc
    src/s1.cc
  DEPS ctopt::core Eigen3::Eigen)
