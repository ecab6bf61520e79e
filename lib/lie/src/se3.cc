#include "ctopt/lie/se3.hpp"

#include <ostream>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/lie/detail/rotation_matrix.hpp"

namespace ctopt {

template class GenericJacobians<SE3, 16, 6>;

namespace {

using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

SE3::Ambient vec(const Mat4& m) { return Eigen::Map<const SE3::Ambient>(m.data()); }
Mat4 unvec(const SE3::Ambient& a) { return Eigen::Map<const Mat4>(a.data()); }

}  // namespace

SE3 SE3::from_parts(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() = r;
  m.topRightCorner<3, 1>() = t;
  return SE3(vec(m), Unchecked{});
}

SE3::SE3(const SO3& rotation, const Eigen::Vector3d& translation)
    : SE3(from_parts(rotation.matrix(), translation)) {
  if (!all_finite(translation)) {
    throw InvalidArgument("SE3: translation " + format_values(translation) +
                          " has a non-finite coordinate");
  }
}

SE3 SE3::from_coeffs(const Ambient& coeffs, double tolerance) {
  const Mat4 m = unvec(coeffs);
  if (!all_finite(coeffs)) {
    throw InvalidArgument("SE3::from_coeffs: matrix " + format_values(m) +
                          " has a non-finite entry");
  }
  const double bottom = (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
  if (!(bottom <= tolerance)) {
    throw InvalidArgument("SE3::from_coeffs: matrix " + format_values(m) + " has bottom row " +
                          format_values(m.row(3)) + ", expected [0, 0, 0, 1] within " +
                          format_double(tolerance));
  }
  detail::check_rotation_matrix(m.topLeftCorner<3, 3>(), tolerance,
                                "SE3::from_coeffs (rotation block)");
  return from_parts(m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>());
}

SE3 SE3::from_matrix(const Eigen::Matrix4d& m, double tolerance) {
  return from_coeffs(vec(m), tolerance);
}

SE3 SE3::project(const Ambient& coeffs) {
  const Mat4 m = unvec(coeffs);
  if (!all_finite(coeffs)) {
    throw InvalidArgument("SE3::project: matrix " + format_values(m) + " has a non-finite entry");
  }
  return from_parts(detail::nearest_rotation_matrix(m.topLeftCorner<3, 3>(), "SE3::project"),
                    m.topRightCorner<3, 1>());
}

Eigen::Matrix3d SE3::rotation_matrix() const {
  Mat3 r;
  r.col(0) = m_.segment<3>(0);
  r.col(1) = m_.segment<3>(4);
  r.col(2) = m_.segment<3>(8);
  return r;
}

SO3 SE3::rotation() const {
  const Mat3 r = rotation_matrix();
  return SO3(Eigen::Map<const SO3::Ambient>(r.data()), SO3::Unchecked{});
}

SE3 SE3::operator*(const SE3& other) const {
  const Mat3 r = rotation_matrix();
  return from_parts(r * other.rotation_matrix(), r * other.translation() + translation());
}

SE3 SE3::inverse() const {
  const Mat3 rt = rotation_matrix().transpose();
  return from_parts(rt, -(rt * translation()));
}

SE3 SE3::exp(const Tangent& xi) {
  if (!all_finite(xi)) {
    throw InvalidArgument("SE3::exp: tangent vector " + format_values(xi) +
                          " has a non-finite coordinate");
  }
  const Eigen::Vector3d rho = xi.head<3>(), theta = xi.tail<3>();
  return from_parts(SO3::exp(theta).matrix(), SO3::exp_jacobian(theta) * rho);
}

SE3::Tangent SE3::log() const {
  const Eigen::Vector3d theta = rotation().log();
  Tangent xi;
  xi.head<3>() = SO3::exp_jacobian_inverse(theta) * translation();
  xi.tail<3>() = theta;
  return xi;
}

SE3::Ambient SE3::algebra_identity() { return vec(Mat4::Identity()); }

SE3::Ambient SE3::algebra_product(const Ambient& a, const Ambient& b) {
  return vec(unvec(a) * unvec(b));
}

SE3::VMatrix SE3::V() {
  VMatrix v;
  for (int i = 0; i < 6; ++i) v.col(i) = hat(Tangent::Unit(i));
  return v;
}

SE3::WMatrix SE3::W() {
  const VMatrix v = V();
  Eigen::Matrix<double, 6, 1> scale;
  scale << 1.0, 1.0, 1.0, 0.5, 0.5, 0.5;  // (VᵀV)⁻¹: ρ appears once, θ twice in hat ξ
  return scale.asDiagonal() * v.transpose();
}

SE3::Ambient SE3::hat(const Tangent& xi) {
  Mat4 m = Mat4::Zero();
  m.topLeftCorner<3, 3>() = skew(xi.tail<3>());
  m.topRightCorner<3, 1>() = xi.head<3>();
  return vec(m);
}

SE3::TangentMatrix SE3::ad(const Tangent& xi) {
  TangentMatrix a = TangentMatrix::Zero();
  const Mat3 theta_x = skew(xi.tail<3>());
  a.topLeftCorner<3, 3>() = theta_x;
  a.topRightCorner<3, 3>() = skew(xi.head<3>());
  a.bottomRightCorner<3, 3>() = theta_x;
  return a;
}

std::ostream& operator<<(std::ostream& os, const SE3& g) {
  return os << "SE3" << format_values(g.matrix());
}

}  // namespace ctopt
