// S3LeftManifold (s3_left_manifold.hpp): ctopt's left chart on unit quaternions for Ceres.
#include "s3_left_manifold.hpp"

#include <cmath>

#include <Eigen/Core>

#include "ctopt/lie/s3.hpp"

namespace ctopt::bench {

namespace {

using RowMajor43 = Eigen::Matrix<double, 4, 3, Eigen::RowMajor>;
using RowMajor34 = Eigen::Matrix<double, 3, 4, Eigen::RowMajor>;

bool finite_nonzero(const Eigen::Vector4d& q) { return q.allFinite() && q.squaredNorm() > 0.0; }

}  // namespace

bool S3LeftManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Eigen::Vector4d> xa(x);
  const Eigen::Map<const Eigen::Vector3d> d(delta);
  if (!finite_nonzero(xa) || !d.allFinite()) return false;
  // As ctopt's LieGroupManifold<S3>::plus: project(exp(δ) · project(x)).
  const S3 updated = S3::exp(d) * S3::project(xa);
  Eigen::Map<Eigen::Vector4d> out(x_plus_delta);
  out = S3::project(updated.coeffs()).coeffs();
  return true;
}

bool S3LeftManifold::PlusJacobian(const double* x, double* jacobian) const {
  const Eigen::Map<const Eigen::Vector4d> xa(x);
  // d/dδ (exp(δ) x) at 0 = d/dδ (V δ) x = x^R V.
  Eigen::Map<RowMajor43> J(jacobian);
  J = S3::right_matrix(xa) * S3::V();
  return true;
}

bool S3LeftManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Map<const Eigen::Vector4d> ya(y), xa(x);
  if (!finite_nonzero(ya) || !finite_nonzero(xa)) return false;
  const S3 r = S3::project(ya) * S3::project(xa).inverse();
  if (r.vec().squaredNorm() == 0.0 && r.w() < 0.0) return false;  // log undefined at −1
  Eigen::Map<Eigen::Vector3d> out(y_minus_x);
  out = r.log();
  return true;
}

bool S3LeftManifold::MinusJacobian(const double* x, double* jacobian) const {
  const Eigen::Map<const Eigen::Vector4d> xa(x);
  const Eigen::Vector4d x_inverse(-xa(0), -xa(1), -xa(2), xa(3));
  // d/dy log(y x⁻¹) at y = x = W (x⁻¹)^R (the left inverse of x^R V for |x| = 1).
  Eigen::Map<RowMajor34> J(jacobian);
  J = S3::W() * S3::right_matrix(x_inverse);
  return true;
}

}  // namespace ctopt::bench
