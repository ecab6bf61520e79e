/// \file
/// ctopt/imu/estimator.hpp — continuous-time batch estimate of a strapdown IMU's orientation.
///
///      const ImuRecording rec = read_imu_csv_file("walk.csv");
///      const OrientationEstimate est = estimate_orientation(rec, ImuSettings::consumer_mems());
///      est.attitude[k]   // q_SE at rec.samples[k].t, [ε; η] (paper's order)
///
/// The model (docs/IMU.md) follows the seed paper's Section IV.A with the IMU's sensors: an S3 spline
/// q_SE(t) and an R³ gyro-bias spline b(t); the gyro term of Eq. (47); the accelerometer as a bearing
/// of gravity and the magnetometer as a bearing of the earth field (Eq. 44) whose dip angle is a
/// design variable estimated with the trajectory; robust losses on both bearings; a random-walk
/// bias-rate term (Eq. 49) and a bias prior. Long recordings are processed in overlapping windows
/// (settings.window_length, settings.window_overlap) joined continuously. Every residual is an
/// expression (lib/expr).
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "ctopt/imu/recording.hpp"
#include "ctopt/imu/settings.hpp"
#include "ctopt/lie/s3.hpp"

namespace ctopt::imu {

/// The result of estimate_orientation.
struct OrientationEstimate {
  /// q_SE at each sample of the screened recording (the input without data.dropped; ctopt/imu/screening.hpp)
  std::vector<S3> attitude;
  std::vector<Eigen::Vector3d> gyro_bias;   ///< estimated gyro bias at the same samples, rad/s
  double dip_angle = 0.0;                   ///< estimated magnetic dip δ, rad (0 without magnetometer)
  int windows = 0;                          ///< number of batch windows solved
  int iterations = 0;                       ///< solver iterations summed over the windows
  bool converged = false;                   ///< every window's solve converged
  int downweighted_accel = 0;               ///< accelerometer samples beyond the robust scale at the solution
  int downweighted_mag = 0;                 ///< magnetometer samples beyond the robust scale at the solution
  ImuDataReport data;                       ///< the bad readings skipped (settings.bad_samples = kSkip)
};

/// Progress report: called after each window with (windows done, windows in all).
using ProgressCallback = std::function<void(int done, int total)>;

/// Estimates the orientation over the whole recording (see header), after screening it with
/// settings.bad_samples (ctopt/imu/screening.hpp). Throws ctopt::InvalidArgument for unsorted times,
/// bad samples under BadSamplePolicy::kReject, a screened recording that fails validate_recording,
/// or settings that fail ImuSettings::validate.
OrientationEstimate estimate_orientation(const ImuRecording& recording, const ImuSettings& settings,
                                         const ProgressCallback& progress = {});

}  // namespace ctopt::imu
