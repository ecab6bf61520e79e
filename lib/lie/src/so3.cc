#include "ctopt/lie/so3.hpp"

#include <ostream>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/lie/detail/rotation_matrix.hpp"
#include "ctopt/lie/detail/trig_series.hpp"

namespace ctopt {
namespace {

using Mat3 = Eigen::Matrix3d;

SO3::Ambient vec(const Mat3& m) { return Eigen::Map<const SO3::Ambient>(m.data()); }
Mat3 unvec(const SO3::Ambient& a) { return Eigen::Map<const Mat3>(a.data()); }

}  // namespace

SO3 SO3::from_coeffs(const Ambient& coeffs, double tolerance) {
  detail::check_rotation_matrix(unvec(coeffs), tolerance, "SO3::from_coeffs");
  return SO3(coeffs, Unchecked{});
}

SO3 SO3::from_matrix(const Eigen::Matrix3d& r, double tolerance) {
  detail::check_rotation_matrix(r, tolerance, "SO3::from_matrix");
  return SO3(vec(r), Unchecked{});
}

SO3 SO3::project(const Ambient& coeffs) {
  return SO3(vec(detail::nearest_rotation_matrix(unvec(coeffs), "SO3::project")), Unchecked{});
}

SO3 SO3::project_matrix(const Eigen::Matrix3d& m) {
  return SO3(vec(detail::nearest_rotation_matrix(m, "SO3::project_matrix")), Unchecked{});
}

SO3 SO3::inverse() const { return SO3(vec(matrix().transpose()), Unchecked{}); }

SO3 SO3::exp(const Tangent& phi) {
  if (!all_finite(phi)) {
    throw InvalidArgument("SO3::exp: tangent vector " + format_values(phi) +
                          " has a non-finite coordinate");
  }
  const double theta = phi.norm();
  const double a = detail::sinc(theta);                  // sin θ/θ
  const double h = detail::sinc(0.5 * theta);
  const double b = 0.5 * h * h;                          // (1 − cos θ)/θ²
  const Mat3 k = skew(phi);
  return SO3(vec(Mat3::Identity() + a * k + b * k * k), Unchecked{});
}

SO3::Tangent SO3::log() const {
  // R → unit quaternion with η ≥ 0 (angle/2 ∈ [0, π/2]) → 2 atan2(|ε|, η) ε/|ε|.
  const Eigen::Vector4d q = detail::quaternion_from_rotation_matrix(matrix());
  const Eigen::Vector3d e = q.head<3>();
  const double n = e.norm();
  const double eta = q(3);
  if (n == 0.0) return Tangent::Zero();
  double factor;  // atan2(n, η)/n
  if (n < 1e-4 * eta) {
    const double x2 = (n / eta) * (n / eta);
    factor = (1.0 - x2 / 3.0 + x2 * x2 / 5.0) / eta;
  } else {
    factor = std::atan2(n, eta) / n;
  }
  return 2.0 * factor * e;
}

SO3::Ambient SO3::algebra_identity() { return vec(Mat3::Identity()); }

SO3::Ambient SO3::algebra_product(const Ambient& a, const Ambient& b) {
  return vec(unvec(a) * unvec(b));
}

SO3::AmbientMatrix SO3::left_matrix(const Ambient& a) {
  AmbientMatrix m = AmbientMatrix::Zero();
  const Mat3 am = unvec(a);
  for (int j = 0; j < 3; ++j) m.block<3, 3>(3 * j, 3 * j) = am;
  return m;
}

SO3::AmbientMatrix SO3::right_matrix(const Ambient& a) {
  // vec(B A) = (Aᵀ ⊗ 1) vec(B): block (i, j) = A(j, i) 1.
  AmbientMatrix m;
  const Mat3 am = unvec(a);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m.block<3, 3>(3 * i, 3 * j) = am(j, i) * Mat3::Identity();
  }
  return m;
}

SO3::VMatrix SO3::V() {
  VMatrix v;
  for (int i = 0; i < 3; ++i) v.col(i) = vec(skew(Eigen::Vector3d::Unit(i)));
  return v;
}

SO3::Ambient SO3::hat(const Tangent& phi) { return vec(skew(phi)); }

SO3::TangentMatrix SO3::exp_jacobian(const Tangent& phi) {
  const double theta = phi.norm();
  const double h = detail::sinc(0.5 * theta);
  const double c1 = 0.5 * h * h;                          // (1 − cos θ)/θ²
  const double c2 = detail::x_minus_sin_over_x3(theta);   // (θ − sin θ)/θ³
  const Mat3 k = skew(phi);
  return Mat3::Identity() + c1 * k + c2 * k * k;
}

SO3::TangentMatrix SO3::exp_jacobian_inverse(const Tangent& phi) {
  // 1/θ² − cot(θ/2)/(2θ) = ¼ (1 − u cot u)/u² with u = θ/2.
  const double c2 = 0.25 * detail::one_minus_x_cot_x_over_x2(0.5 * phi.norm());
  const Mat3 k = skew(phi);
  return Mat3::Identity() - 0.5 * k + c2 * k * k;
}

std::ostream& operator<<(std::ostream& os, const SO3& r) {
  return os << "SO3" << format_values(r.matrix());
}

}  // namespace ctopt
