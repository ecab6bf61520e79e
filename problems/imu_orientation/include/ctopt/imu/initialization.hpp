/// \file
/// ctopt/imu/initialization.hpp — the initial attitude of the IMU orientation estimate.
///
///      const S3 q0 = triad_attitude(sample.accel, sample.mag, true);     // q_SE from two bearings
///      const double dip = dip_angle(sample.accel, sample.mag);
///      const std::vector<S3> seq = integrate_attitude(samples, q0, bias, dip, true, 0.5);
///
/// triad_attitude is the TRIAD solution: with up = a/|a| and east = normalize(m × up) in sensor
/// coordinates, C_SE = [east north up] (columns: the images of East, North, Up), north = up × east.
/// Without the magnetometer the heading is unobservable and the tilt-only solution is the smallest
/// rotation that maps the earth's up axis onto a/|a| ("zero heading").
/// integrate_attitude integrates the bias-corrected gyro, q_{k+1} = exp(−½ ω h) q_k (Eq. 36 with a
/// constant rate over a step, ω the mean of the two samples' rates), with a complementary correction
/// ω ← ω + k (â × C(q) u_E) [+ k (m̂ × C(q) m̂_E)] that pulls the predicted bearings towards the
/// measured ones (gain k in rad/s; 0 gives pure gyro integration). The correction keeps the initial
/// sequence within a few degrees when the initial bias is unknown (a drift of 0.05 rad/s would be 3 rad
/// after a minute), which the batch solve, whose bearing terms are robust, needs to start from.
/// Errors: ctopt::InvalidArgument for a zero accelerometer (or, with the magnetometer, a zero or
/// parallel magnetometer) vector, naming the values.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "ctopt/imu/recording.hpp"
#include "ctopt/lie/s3.hpp"

namespace ctopt::imu {

/// q_SE from one accelerometer and one magnetometer vector (TRIAD; tilt only if !use_magnetometer).
S3 triad_attitude(const Eigen::Vector3d& accel, const Eigen::Vector3d& mag, bool use_magnetometer);

/// The dip δ = asin(−â · m̂) (rad) seen by one accelerometer/magnetometer pair (0 for a zero vector).
double dip_angle(const Eigen::Vector3d& accel, const Eigen::Vector3d& mag);

/// The complementary gyro integration over `samples` from q0 at samples.front().t (see header).
std::vector<S3> integrate_attitude(std::span<const ImuSample> samples, const S3& q0, const Eigen::Vector3d& bias,
                                   double dip, bool use_magnetometer, double gain);

}  // namespace ctopt::imu
