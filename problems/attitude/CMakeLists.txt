# ctopt::attitude — the attitude layer both attitude problem modules share (spacecraft, imu): the
# error terms whose math is the same in both (the gyro-bias random walk, the rotation and vector
# priors at the start of a window), the isotropic weights, and the policy for bad input data. It
# depends only on the libraries below (expr, spline, lie, core); the problem modules depend on it.
ctopt_add_module(NAME attitude
  SOURCES
    src/bad_data_policy.cc
    src/weights.cc
  DEPS ctopt::expr ctopt::spline ctopt::lie ctopt::core)
