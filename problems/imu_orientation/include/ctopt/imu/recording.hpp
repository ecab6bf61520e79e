/// \file
/// ctopt/imu/recording.hpp — a strapdown IMU recording: gyroscope, accelerometer and magnetometer
/// samples on one time base.
///
/// Plain data, produced by the CSV reader (ctopt/imu/csv.hpp), the synthetic-recording generator
/// (ctopt/imu/simulation.hpp) or a user's own code, consumed by the estimators
/// (ctopt/imu/estimator.hpp, ctopt/imu/filter_baseline.hpp).
///
/// Frames and units (docs/IMU.md):
///
///      * S, the sensor frame: the frame of all three triads (they are assumed aligned and calibrated).
///      * E, the earth frame: East-North-Up (x east, y north, z up), north being magnetic north.
///      * gyro   ϖ = ω_S + b(t) + n_g        rad/s, the angular velocity of S relative to E in S
///      * accel  a = C_SE (p̈_E − g_E) + n_a  m/s², the specific force; g_E = (0, 0, −g), so at rest a
///                                            reads +g along the image of "up" in S
///      * mag    m = C_SE m_E + n_m          any unit; m_E = |m| (0, cos δ, −sin δ) with the dip δ
///                                            (positive when the field points down, northern hemisphere)
///
/// The orientation q(t) = q_SE(t) maps earth coordinates to sensor coordinates, C_SE = C(q) of the
/// seed paper's Eq. (32) with E in the role of the paper's inertial frame I.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace ctopt::imu {

/// One sample of all three triads at time t (see header for frames and units).
struct ImuSample {
  double t = 0.0;                                 ///< time, s (strictly increasing in a recording)
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();  ///< ϖ, rad/s, sensor frame
  Eigen::Vector3d accel = Eigen::Vector3d::Zero(); ///< specific force a, m/s², sensor frame
  Eigen::Vector3d mag = Eigen::Vector3d::Zero();   ///< magnetic field m, any unit, sensor frame
};

/// A recording: samples sorted by strictly increasing time (checked by validate_recording).
struct ImuRecording {
  std::vector<ImuSample> samples;  ///< the samples, in time order
  /// Number of samples.
  std::size_t size() const { return samples.size(); }
  /// Duration t_last − t_first in s (0 for fewer than two samples).
  double duration() const { return samples.size() < 2 ? 0.0 : samples.back().t - samples.front().t; }
};

/// Checks that a recording has at least two samples, finite values everywhere and strictly
/// increasing times (the estimators first screen a raw recording into this form,
/// ctopt/imu/screening.hpp); throws ctopt::InvalidArgument naming the first offending sample (its index, time
/// and value) and what was expected.
void validate_recording(const ImuRecording& recording);

}  // namespace ctopt::imu
