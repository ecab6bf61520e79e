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

S3 S3::exp(const Tangent& phi) {
  if (!all_finite(phi)) {
    throw InvalidArgument("S3::exp: tangent vector " + format_values(phi) +
                          " has a non-finite coordinate");
  }
  const double theta = phi.norm();
  const double sinc = detail::sinc(theta);
  return S3(Ambient(sinc * phi(0), sinc * phi(1), sinc * phi(2), std::cos(theta)), Unchecked{});
}

S3::Tangent S3::log() const {
  const Eigen::Vector3d e = q_.head<3>();
  const double n = e.norm();
  const double eta = q_(3);
  if (n == 0.0) {
    if (eta < 0.0) {
      throw DomainError("S3::log: undefined at q = -1 (coefficients " + format_values(q_) +
                        "); the logarithm exists only for q != -1");
    }
    return Tangent::Zero();
  }
  // atan2(n, η)/n is accurate for every angle; near the identity use its series.
  double factor;
  if (eta > 0.0 && n < 1e-4 * eta) {
    const double x2 = (n / eta) * (n / eta);
    factor = (1.0 - x2 / 3.0 + x2 * x2 / 5.0) / eta;
  } else {
    factor = std::atan2(n, eta) / n;
  }
  return factor * e;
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

S3::TangentMatrix S3::exp_jacobian(const Tangent& phi) {
  // S = Σ_k (2φ^×)^k/(k+1)! = 1 + sin²θ/θ² φ^× + (1 − sin 2θ/(2θ))/θ² φ^×², θ = |φ|.
  const double theta = phi.norm();
  const double s = detail::sinc(theta);
  const double c1 = s * s;
  const double c2 = 4.0 * detail::x_minus_sin_over_x3(2.0 * theta);
  const Eigen::Matrix3d k = skew(phi);
  return Eigen::Matrix3d::Identity() + c1 * k + c2 * k * k;
}

S3::TangentMatrix S3::exp_jacobian_inverse(const Tangent& phi) {
  // S⁻¹ = 1 − φ^× + (1 − θ cot θ)/θ² φ^×²; infinite at θ = π (S is singular there).
  const double c2 = detail::one_minus_x_cot_x_over_x2(phi.norm());
  const Eigen::Matrix3d k = skew(phi);
  return Eigen::Matrix3d::Identity() - k + c2 * k * k;
}

Eigen::Matrix3d S3::rotation_matrix() const {
  const Eigen::Vector3d e = q_.head<3>();
  const double eta = q_(3);
  return (eta * eta - e.squaredNorm()) * Eigen::Matrix3d::Identity() +
         2.0 * e * e.transpose() + 2.0 * eta * skew(e);
}

double S3::rotation_angle() const {
  return 2.0 * std::atan2(q_.head<3>().norm(), std::abs(q_(3)));
}

double rotation_angle_between(const S3& a, const S3& b) { return a.between(b).rotation_angle(); }

std::ostream& operator<<(std::ostream& os, const S3& q) {
  return os << "S3" << format_values(q.coeffs());
}

}  // namespace ctopt
