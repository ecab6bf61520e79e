// tests/imu/motion_test_support.hpp — a noise-free synthetic IMU recording of a smooth tumbling
// motion, with its true orientation, for the filter and command-line tests.
//
// The angular velocity ω_S(t) is a fixed sum of sinusoids; the truth q_SE(t) integrates
// q̇ = −½ (V ω_S) ⊗ q with midpoint exponential steps of 0.5 ms (error below 1e-5 rad over a
// minute); the readings are exact: gyro ω_S(t_k) (+ a constant bias if asked), accelerometer
// C(q) (0, 0, g), magnetometer C(q) |m| (0, cos δ, −sin δ).
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "ctopt/imu/recording.hpp"
#include "ctopt/lie/s3.hpp"

namespace ctopt::imu::test_motion {

inline constexpr double kGravity = 9.81;           ///< m/s²
inline constexpr double kFieldStrength = 48.0;     ///< µT
inline constexpr double kDip = 65.0 * M_PI / 180;  ///< rad (central Europe)

/// The earth field in ENU.
inline Eigen::Vector3d field_E() { return kFieldStrength * Eigen::Vector3d(0.0, std::cos(kDip), -std::sin(kDip)); }

/// The angular velocity of the motion at t, rad/s.
inline Eigen::Vector3d tumbling_rate(double t) {
  return Eigen::Vector3d(0.6 * std::sin(0.7 * t), 0.4 * std::cos(0.45 * t + 0.3), 0.5 * std::sin(0.3 * t + 1.0));
}

/// A recording with its truth.
struct SyntheticMotion {
  ImuRecording recording;
  std::vector<S3> truth;  ///< q_SE at each sample
};

/// Readings of attitude q at time t (exact, gyro from `rate`).
inline ImuSample exact_sample(double t, const S3& q, const Eigen::Vector3d& rate, const Eigen::Vector3d& bias) {
  ImuSample s;
  s.t = t;
  s.gyro = rate + bias;
  s.accel = q.act(Eigen::Vector3d(0.0, 0.0, kGravity));
  s.mag = q.act(field_E());
  return s;
}

/// `duration` s of the tumbling motion sampled at `rate_hz`, starting at attitude q0; `still` makes
/// it static (zero rate) instead.
inline SyntheticMotion tumbling_motion(double duration, double rate_hz, const S3& q0,
                                       const Eigen::Vector3d& bias = Eigen::Vector3d::Zero(), bool still = false) {
  SyntheticMotion m;
  const int samples = static_cast<int>(std::lround(duration * rate_hz)) + 1;
  const int substeps = std::max(1, static_cast<int>(std::lround(2e3 / rate_hz)));
  const auto rate = [still](double t) { return still ? Eigen::Vector3d::Zero().eval() : tumbling_rate(t); };
  S3 q = q0;
  for (int k = 0; k < samples; ++k) {
    const double t = k / rate_hz;
    if (k > 0) {
      const double h = (1.0 / rate_hz) / substeps;
      const double t0 = (k - 1) / rate_hz;
      for (int j = 0; j < substeps; ++j) q = (S3::exp(-0.5 * h * rate(t0 + (j + 0.5) * h)) * q).normalized();
    }
    m.recording.samples.push_back(exact_sample(t, q, rate(t), bias));
    m.truth.push_back(q);
  }
  return m;
}

/// The angle in rad between the "up" directions C(a)(0, 0, 1) and C(b)(0, 0, 1) (tilt error).
inline double tilt_error(const S3& a, const S3& b) {
  const Eigen::Vector3d ua = a.act(Eigen::Vector3d::UnitZ()), ub = b.act(Eigen::Vector3d::UnitZ());
  return std::atan2(ua.cross(ub).norm(), ua.dot(ub));
}

}  // namespace ctopt::imu::test_motion
