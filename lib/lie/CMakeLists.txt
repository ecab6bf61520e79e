ctopt_add_module(NAME lie
  SOURCES
    src/rotation_matrix.cc
    src/s3.cc
    src/so3.cc
    src/se3.cc
    src/s1.cc
  DEPS ctopt::core Eigen3::Eigen)
