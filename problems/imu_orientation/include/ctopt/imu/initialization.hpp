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
///
/// The batch estimator starts from orientation_filter, an offline forward–backward pass of our own
/// that borrows the ideas of VQF (Laidig & Seel, Information Fusion 91, 2023) and keeps it simple:
///
///  1. rest: detect_rest marks the samples where, for at least kRestMinDuration, the gyro and the
///     accelerometer stay within kRestGyroThreshold / kRestAccelThreshold of their zero-phase
///     low-passed values (time constant kRestFilterTau) and the low-passed rate is below
///     kRestMaxRate per axis (a slow constant rotation is not rest); rest_bias takes the mean gyro
///     of each rest stretch as the bias there and interpolates linearly between stretches.
///  2. tilt: the bias-corrected gyro is integrated (strapdown) into q_SI, the attitude relative to an
///     inertial frame I fixed at the start; the specific force is rotated into I, low-passed there by a
///     zero-phase second-order Butterworth filter of time constant tau_accel (linear accelerations of a
///     hand-held sensor average out, gravity does not), and the smallest rotation taking the up axis
///     onto its direction gives the tilt at every sample.
///  3. heading: the field in the tilt-corrected frame gives a heading per sample; samples whose field
///     norm or dip leave the window's robust reference (detect_magnetic_disturbance) get weight 0, the
///     others are smoothed zero-phase (first order, time constant tau_mag) as unit vectors, so that a
///     disturbed stretch is bridged by the gyro.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "ctopt/imu/preintegration.hpp"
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

inline constexpr double kRestGyroThreshold = 0.0349;   ///< rad/s (2 °/s), deviation from the low-passed gyro
inline constexpr double kRestAccelThreshold = 0.5;     ///< m/s², deviation from the low-passed accelerometer
inline constexpr double kRestMaxRate = 0.0349;         ///< rad/s (2 °/s), low-passed rate per axis at rest
inline constexpr double kRestMinDuration = 1.5;        ///< s, shortest rest stretch
inline constexpr double kRestFilterTau = 0.5;          ///< s, time constant of the rest detector's low-pass

/// The rest flags of detect_rest (see header): true where the sensor is at rest.
std::vector<bool> detect_rest(std::span<const ImuSample> samples);

/// The gyro bias at every sample from the rest stretches (see header); the linearly interpolated mean
/// gyro of the stretches, constant before the first and after the last; zero without rest.
std::vector<Eigen::Vector3d> rest_bias(std::span<const ImuSample> samples, const std::vector<bool>& rest);

/// The field seen in the earth frame and its robust reference (detect_magnetic_disturbance).
struct MagneticDisturbance {
  std::vector<bool> disturbed;  ///< per sample: the field's norm or dip is off its reference (or no reading)
  double reference_norm = 0.0;  ///< median field norm (the unit of the magnetometer)
  double reference_dip = 0.0;   ///< median dip, rad
};

/// Marks the samples whose field, rotated into the earth frame with `attitude` (q_SE per sample) and
/// low-passed over 0.05 s, has a norm off the median norm by more than norm_tolerance (relative) or a
/// dip off the median dip by more than dip_tolerance (rad); the marks are widened by 0.5 s on either
/// side. Samples without a magnetometer reading are marked too. Throws ctopt::InvalidArgument for
/// mismatched sizes.
MagneticDisturbance detect_magnetic_disturbance(std::span<const ImuSample> samples, std::span<const S3> attitude,
                                                double norm_tolerance, double dip_tolerance);

/// The delay of the magnetometer behind the gyro, a whole number of samples from 0 to max_samples:
/// the one for which the field direction propagated by the gyro over 30 samples best matches the
/// measured direction 30 samples later (median angle over the samples rotating faster than 0.5 rad/s;
/// a magnetometer sampled late reads the field of an earlier attitude). 0 if fewer than 200 such
/// samples exist. Returns the delay in samples.
int estimate_magnetometer_delay(std::span<const ImuSample> samples, GyroTiming timing, int max_samples);

/// Options of orientation_filter.
struct OrientationFilterSettings {
  bool use_magnetometer = true;                        ///< false: tilt only, heading from the gyro (0 at the start)
  GyroTiming timing = GyroTiming::kPrecedingInterval;  ///< gyro sample convention (ctopt/imu/preintegration.hpp)
  double tau_accel = 3.0;                              ///< s, low-pass of the specific force in the inertial frame
  double tau_mag = 9.0;                                ///< s, low-pass of the heading
  double mag_norm_tolerance = 0.1;                     ///< relative, detect_magnetic_disturbance
  double mag_dip_tolerance = 0.1745;                   ///< rad (10°), detect_magnetic_disturbance
  int mag_delay_samples = 0;                           ///< magnetometer delay behind the gyro, samples
};

/// What orientation_filter found.
struct OrientationFilterResult {
  std::vector<S3> attitude;                  ///< q_SE at every sample
  std::vector<bool> rest;                    ///< detect_rest
  std::vector<Eigen::Vector3d> bias;         ///< rest_bias, rad/s
  MagneticDisturbance field;                 ///< detect_magnetic_disturbance on the tilt-only attitude
};

/// The forward–backward filter pass (see header) over a screened recording's samples (at least two,
/// increasing times). Throws ctopt::InvalidArgument for fewer than two samples or non-positive time
/// constants.
OrientationFilterResult orientation_filter(std::span<const ImuSample> samples, const OrientationFilterSettings& settings);

}  // namespace ctopt::imu
