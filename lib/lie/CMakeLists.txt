ctopt_add_module(NAME lie SOURCES src/s3.cc DEPS ctopt::core Eigen3::Eigen)
