#include "ctopt/lie/s3.hpp"

#include <algorithm>
#include <ostream>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/lie/detail/rotation_matrix.hpp"
#include "ctopt/lie/detail/trig_series.hpp"

namespace ctopt {

S3 S3::from_coeffs(const Ambient& q, double tolerance) {
  if (!all_finite(q)) {
    throw InvalidArgument("S3::from_coeffs: quaternion " + format_values(q) +
                          " has a non-finite coefficient");
  }
  const double n = q.norm();
  if (!(std::abs(n - 1.0) <= tolerance)) {
    throw InvalidArgument("S3::from_coeffs: quaternion " + format_values(q) + " has norm " +
                          format_double(n) + ", expected 1 within " + format_double(tolerance) +
                          " (use S3::project to normalize)");
  }
  return S3(q, Unchecked{});
}

S3 S3::project(const Ambient& q) {
  if (!all_finite(q)) {
    throw InvalidArgument("S3::project: quaternion " + format_values(q) +
                          " has a non-finite coefficient");
  }
  const double n = q.norm();
  if (!(n > 1e-150)) {
    throw InvalidArgument("S3::project: quaternion " + format_values(q) +
                          " has norm " + format_double(n) + ", cannot normalize a zero quaternion");
  }
  return S3(q / n, Unchecked{});
}

S3 S3::from_rotation_matrix(const Eigen::Matrix3d& r, double tolerance) {
  detail::check_rotation_matrix(r, tolerance, "S3::from_rotation_matrix");
  return S3(detail::quaternion_from_rotation_matrix(r), Unchecked{});
}

S3::AmbientMatrix S3::left_matrix(const Ambient& a) {
  AmbientMatrix m;
  m.topLeftCorner<3, 3>() = a(3) * Eigen::Matrix3d::Identity() + skew(a.head<3>());
  m.topRightCorner<3, 1>() = a.head<3>();
  m.bottomLeftCorner<1, 3>() = -a.head<3>().transpose();
  m(3, 3) = a(3);
  return m;
}

S3::AmbientMatrix S3::right_matrix(const Ambient& a) {
  AmbientMatrix m;
  m.topLeftCorner<3, 3>() = a(3) * Eigen::Matrix3d::Identity() - skew(a.head<3>());
  m.topRightCorner<3, 1>() = a.head<3>();
  m.bottomLeftCorner<1, 3>() = -a.head<3>().transpose();
  m(3, 3) = a(3);
  return m;
}

void S3::throw_non_finite_exp(const Tangent& phi) {
  throw InvalidArgument("S3::exp: tangent vector " + format_values(phi) + " has a non-finite coordinate");
}

void S3::throw_log_undefined(const Ambient& q) {
  throw DomainError("S3::log: undefined at q = -1 (coefficients " + format_values(q) +
                    "); the logarithm exists only for q != -1");
}

double S3::rotation_angle() const {
  return 2.0 * std::atan2(q_.head<3>().norm(), std::abs(q_(3)));
}

double rotation_angle_between(const S3& a, const S3& b) { return a.between(b).rotation_angle(); }

std::ostream& operator<<(std::ostream& os, const S3& q) {
  return os << "S3" << format_values(q.coeffs());
}

}  // namespace ctopt
