// TRIAD attitude, dip and complementary gyro integration (ctopt/imu/initialization.hpp).
#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/imu/initialization.hpp"
#include "ctopt/imu/residuals.hpp"

namespace ctopt::imu {

S3 triad_attitude(const Eigen::Vector3d& accel, const Eigen::Vector3d& mag, bool use_magnetometer) {
  if (!(accel.norm() > 0.0) || !accel.allFinite()) {
    throw InvalidArgument("triad_attitude: accelerometer vector " + format_values(accel) +
                          ", expected a finite non-zero vector");
  }
  const Eigen::Vector3d up = accel.normalized();
  if (!use_magnetometer) {
    // Smallest rotation taking u_E to up: C u_E = up.
    return S3::from_rotation_matrix(Eigen::Quaterniond::FromTwoVectors(earth_up(), up).toRotationMatrix());
  }
  const Eigen::Vector3d east_raw = mag.cross(up);
  if (!(east_raw.norm() > 1e-9 * std::max(mag.norm(), 1e-300)) || !mag.allFinite()) {
    throw InvalidArgument("triad_attitude: magnetometer vector " + format_values(mag) +
                          " is zero or parallel to the accelerometer vector " + format_values(accel) +
                          ", expected a field with a horizontal component");
  }
  const Eigen::Vector3d east = east_raw.normalized();
  const Eigen::Vector3d north = up.cross(east);
  Eigen::Matrix3d c;
  c.col(0) = east;
  c.col(1) = north;
  c.col(2) = up;
  return S3::from_rotation_matrix(c);
}

double dip_angle(const Eigen::Vector3d& accel, const Eigen::Vector3d& mag) {
  if (!(accel.norm() > 0.0) || !(mag.norm() > 0.0)) return 0.0;
  const double s = -accel.normalized().dot(mag.normalized());
  return std::asin(std::clamp(s, -1.0, 1.0));
}

std::vector<S3> integrate_attitude(std::span<const ImuSample> samples, const S3& q0, const Eigen::Vector3d& bias,
                                   double dip, bool use_magnetometer, double gain) {
  std::vector<S3> out;
  out.reserve(samples.size());
  if (samples.empty()) return out;
  const Eigen::Vector3d field = earth_field_direction(dip);
  const auto correction = [&](const ImuSample& x, const S3& q) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    if (gain <= 0.0) return c;
    const Eigen::Matrix3d r = q.rotation_matrix();
    if (x.accel.norm() > 0.0) c += x.accel.normalized().cross(r * earth_up());
    if (use_magnetometer && x.mag.norm() > 0.0) c += x.mag.normalized().cross(r * field);
    return Eigen::Vector3d(gain * c);
  };
  S3 q = q0;
  out.push_back(q);
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    const double h = samples[k + 1].t - samples[k].t;
    const Eigen::Vector3d w = 0.5 * (samples[k].gyro + samples[k + 1].gyro) - bias + correction(samples[k], q);
    q = S3::project((S3::exp(-0.5 * h * w) * q).coeffs());
    out.push_back(q);
  }
  return out;
}

}  // namespace ctopt::imu
