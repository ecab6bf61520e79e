// One batch window of the IMU orientation problem (internal to the module; see docs/IMU.md).
//
//   WindowInput in{...};                                   // samples, priors, initial sequence
//   WindowSolution sol = solve_window(settings.order, in, settings);
//
// WindowProblem<O> owns the design variables of one window [t0, t1]: the attitude spline q_SE(t)
// (order O, uniform knots settings.knot_spacing from t0), the gyro-bias spline b(t) (order O, its own
// knots settings.bias_knot_spacing from t0) and, with the magnetometer, the dip δ (one R¹ block). Its
// residual blocks are the terms of ctopt/imu/residuals.hpp:
//   gyro_error at every sample (σ_g = gyro_noise_density · √rate),
//   accel_error / mag_error at every bearing sample (global sample index divisible by
//     bearing_step), σ_a = accel_noise · (1 + |‖a‖ − g| / (accel_norm_tolerance · g)) and σ_m = mag_noise,
//     under the robust loss settings.loss with scale accel_loss_scale / mag_loss_scale (in σ units),
//   bias_rate_error by Simpson's rule with 2 I + 1 nodes over [t0, t1] (I bias knots), σ_u = gyro_bias_walk,
//   priors at t0 on the attitude (N(μ_A, σ_A² 1)), the bias (N(μ_b, σ_b² 1)) and optionally the dip.
// Samples with a zero accelerometer or magnetometer vector have no direction and are skipped.
// The orders 3 … 6 are instantiated one per translation unit (src/problem_o*.cc).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "ctopt/expr/residual.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/imu/recording.hpp"
#include "ctopt/imu/settings.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/solver/problem.hpp"
#include "ctopt/solver/solver.hpp"
#include "ctopt/spline/knot_sequence.hpp"

namespace ctopt::imu::detail {

/// Everything one window needs besides the settings.
struct WindowInput {
  std::span<const ImuSample> samples;   ///< the window's samples, t0 = front().t, t1 = back().t
  std::size_t first_index = 0;          ///< index of samples.front() in the recording (for decimation)
  int bearing_step = 1;                 ///< a sample is a bearing sample if its global index % step == 0
  double gyro_sigma = 0.0;              ///< σ_g per sample, rad/s
  double gravity = 0.0;                 ///< g for the norm-based accelerometer inflation (median ‖a‖)
  std::vector<S3> initial_attitude;     ///< initial q_SE at each sample (fitted to the spline)
  Eigen::Vector3d initial_bias = Eigen::Vector3d::Zero();  ///< initial (constant) bias, rad/s
  double initial_dip = 0.0;             ///< initial δ, rad
  S3 prior_attitude;                    ///< μ_A at t0
  double prior_attitude_sigma = 1.0;    ///< σ_A, rad
  Eigen::Vector3d prior_bias = Eigen::Vector3d::Zero();  ///< μ_b at t0
  double prior_bias_sigma = 1.0;        ///< σ_b, rad/s
  bool dip_prior = false;               ///< whether to add the dip prior
  double prior_dip_sigma = 1.0;         ///< σ_δ, rad
};

/// The solved window, evaluated at each of its samples.
struct WindowSolution {
  std::vector<S3> attitude;              ///< q_SE at each sample
  std::vector<Eigen::Vector3d> bias;     ///< b at each sample
  double dip = 0.0;                      ///< δ
  int iterations = 0;                    ///< solver iterations
  bool converged = false;                ///< the solver reported convergence (function, parameter or gradient tolerance)
  int accel_blocks = 0;                  ///< accelerometer residual blocks
  int mag_blocks = 0;                    ///< magnetometer residual blocks
};

/// σ_a of one accelerometer sample (see header); accel_norm_tolerance = 0 disables the inflation.
double accel_sigma(const ImuSettings& settings, double accel_norm, double gravity);

/// Builds and solves the window with the order-O problem. Throws ctopt::InvalidArgument for an
/// unsupported order.
WindowSolution solve_window(int order, const WindowInput& input, const ImuSettings& settings);

/// The order-O window problem (see header).
template <int O>
class WindowProblem {
 public:
  WindowProblem(const WindowInput& input, const ImuSettings& settings);
  WindowProblem(const WindowProblem&) = delete;
  WindowProblem& operator=(const WindowProblem&) = delete;
  /// Solves in place and returns the solution at the window's samples.
  WindowSolution solve(const SolverOptions& options);
  /// Number of residual blocks.
  int num_residual_blocks() const { return problem_.num_residual_blocks(); }

 private:
  const WindowInput& in_;
  const ImuSettings& s_;
  KnotSequence q_knots_, b_knots_;
  std::vector<double> q_data_, b_data_;
  double dip_ = 0.0;
  expr::GroupSplineVariables<S3, O> q_;
  expr::VectorSplineVariables<3, O> b_;
  Problem problem_;
  expr::ParameterBlockRegistry registry_;
  int accel_blocks_ = 0, mag_blocks_ = 0;
};

template <int O>
WindowSolution solve_window_order(const WindowInput& input, const ImuSettings& settings);

#define CTOPT_IMU_EXTERN_WINDOW(O)         \
  extern template class WindowProblem<O>; \
  extern template WindowSolution solve_window_order<O>(const WindowInput&, const ImuSettings&);
CTOPT_IMU_EXTERN_WINDOW(3)
CTOPT_IMU_EXTERN_WINDOW(4)
CTOPT_IMU_EXTERN_WINDOW(5)
CTOPT_IMU_EXTERN_WINDOW(6)
#undef CTOPT_IMU_EXTERN_WINDOW

}  // namespace ctopt::imu::detail
