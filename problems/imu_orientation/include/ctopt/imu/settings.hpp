/// \file
/// ctopt/imu/settings.hpp — the sensor model and the estimator options of the IMU orientation module.
///
/// One struct, shared by the library call (ctopt/imu/estimator.hpp) and the command line
/// (`ctopt imu`, one flag per field). The defaults describe a consumer MEMS IMU and are chosen and
/// justified in docs/IMU.md; every field says its unit.
#pragma once

#include <string>

#include "ctopt/imu/screening.hpp"
#include "ctopt/solver/robust_loss_kind.hpp"

namespace ctopt::imu {

// The robust loss applied to the accelerometer and magnetometer residuals, by name ("none",
// "huber", "cauchy"): ctopt/solver/robust_loss_kind.hpp.
using ctopt::parse_robust_loss;
using ctopt::RobustLoss;
using ctopt::to_string;

/// Sensor model and estimator options (see header; defaults in docs/IMU.md).
struct ImuSettings {
  // --- sensor model ---
  double gyro_noise_density = 0.0;     ///< gyro white noise, rad/s/√Hz (σ per sample = density·√rate)
  double gyro_bias_walk = 0.0;         ///< gyro bias random walk, rad/s/√s (= rad/s²/√Hz)
  double accel_noise = 0.0;            ///< σ of the accelerometer's gravity direction per sample, rad
  double mag_noise = 0.0;              ///< σ of the magnetometer's field direction per sample, rad
  double initial_bias_sigma = 0.0;     ///< prior σ of the gyro bias at the start, rad/s
  // --- model ---
  int order = 0;                       ///< spline order (degree + 1) of the attitude and bias splines
  double knot_spacing = 0.0;           ///< attitude knot spacing, s
  double bias_knot_spacing = 0.0;      ///< gyro-bias knot spacing, s
  bool use_magnetometer = true;        ///< false: heading only from the gyro (`--no-mag`)
  RobustLoss loss = RobustLoss::kCauchy;  ///< loss on the accelerometer and magnetometer residuals
  double accel_loss_scale = 0.0;       ///< robust scale of the accelerometer residual, in units of accel_noise
  double mag_loss_scale = 0.0;         ///< robust scale of the magnetometer residual, in units of mag_noise
  /// Norm-based inflation of the accelerometer σ: σ_a = accel_noise · (1 + |‖a‖ − g| / (tol · g)), with
  /// g the median ‖a‖ of the window; dimensionless (0 disables the inflation).
  double accel_norm_tolerance = 0.0;
  double bearing_rate = 0.0;           ///< rate at which accelerometer/magnetometer samples enter the problem, Hz
  // --- processing ---
  double window_length = 0.0;          ///< length of one batch window, s
  double window_overlap = 0.0;         ///< overlap of consecutive windows, s
  int max_iterations = 0;              ///< Levenberg–Marquardt iterations per window
  int threads = 1;                     ///< worker threads of the solver (results do not depend on it)
  /// Non-finite values and repeated times: skip and report them (the default) or reject the
  /// recording (ctopt/imu/screening.hpp; `--bad-samples`).
  BadSamplePolicy bad_samples = BadSamplePolicy::kSkip;

  // The spline orders estimate_orientation supports (one instantiation each, src/problem_o*.cc).
  static constexpr int kMinOrder = 3;  ///< the lowest supported spline order
  static constexpr int kMaxOrder = 6;  ///< the highest supported spline order

  /// The defaults for a consumer MEMS IMU (docs/IMU.md).
  static ImuSettings consumer_mems();
  /// Throws ctopt::InvalidArgument naming the field, its value and the expected range if a field is
  /// not finite, not positive where it must be, an unsupported order, or an overlap ≥ window length.
  void validate() const;
};

}  // namespace ctopt::imu
