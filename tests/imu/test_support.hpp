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
