// Helpers shared by the IMU tests: orientation errors against the simulator's truth.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "ctopt/imu/estimator.hpp"
#include "ctopt/imu/residuals.hpp"
#include "ctopt/imu/simulation.hpp"

namespace ctopt::imu::test {

/// The must-show recording of accuracy_test.cc and comparison_test.cc: 3 min at 100 Hz (seed 11) with
/// consumer-MEMS noise and bias, optionally with the 30° magnetic disturbance for 20 s and the
/// 2 m/s² acceleration bursts; by default 40 s with a 5 s disturbance under ASan.
#if defined(CTOPT_SANITIZED)
inline constexpr double kStandardDuration = 40.0;     ///< s
inline constexpr double kStandardDisturbance = 5.0;   ///< s
#else
inline constexpr double kStandardDuration = 180.0;    ///< s
inline constexpr double kStandardDisturbance = 20.0;  ///< s
#endif

inline SimulationSettings standard_recording(bool disturbed, double duration = kStandardDuration,
                                             double disturbance = kStandardDisturbance) {
  SimulationSettings s;
  s.duration = duration;
  s.rate = 100.0;
  s.seed = 11;
  s.magnetic_disturbance = disturbed;
  s.acceleration_bursts = disturbed;
  s.disturbance_duration = disturbance;
  return s;
}

/// Angle of q_est q_true⁻¹ in degrees (the Riemannian distance on SO(3)).
inline double angle_deg(const S3& est, const S3& truth) {
  return (est * truth.inverse()).rotation_angle() * 180.0 / std::numbers::pi;
}

/// Angle between the estimated and the true up axis in sensor coordinates, degrees (heading-free).
inline double tilt_deg(const S3& est, const S3& truth) {
  const Eigen::Vector3d a = est.rotation_matrix() * earth_up(), b = truth.rotation_matrix() * earth_up();
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

/// RMS and max of an error over the samples in motion.
struct ErrorStats {
  double rms = 0.0, max = 0.0;
  int count = 0;
};

template <class F>
ErrorStats motion_errors(const SimulatedRecording& sim, const OrientationEstimate& est, F&& error) {
  ErrorStats s;
  double sum = 0.0;
  for (std::size_t k = 0; k < sim.truth.size(); ++k) {
    if (!sim.in_motion[k]) continue;
    const double e = error(est.attitude[k], sim.truth[k]);
    sum += e * e;
    s.max = std::max(s.max, e);
    ++s.count;
  }
  s.rms = s.count > 0 ? std::sqrt(sum / s.count) : 0.0;
  return s;
}

}  // namespace ctopt::imu::test
