/// \file
/// bench/ceres/s3_left_manifold.hpp — a ceres::Manifold for unit quaternions with ctopt's left chart
/// (ctopt/solver/lie_group_manifold.hpp, seed paper Section III.D, Algorithm 1 line 7):
///
///     x ⊞ δ = project(exp(δ) project(x)),   y ⊟ x = log(y x⁻¹),
///
/// with ctopt's S3 (ctopt/lie/s3.hpp): coefficients [x, y, z, w], exp(δ) = [sin|δ| δ/|δ|; cos|δ|]
/// (rotation angle 2|δ|), so that a Ceres step δ is the same tangent vector as a ctopt step.
/// At δ = 0: ∂(x ⊞ δ)/∂δ = x^R V (4 × 3) and ∂(y ⊟ x)/∂y at y = x is W (x⁻¹)^R (3 × 4), with
/// q^R the right-multiplication matrix of Eq. (28) and V, W of Eq. (30). Jacobians row-major, as
/// Ceres expects. Stateless: one object serves every quaternion block.
#pragma once

#include <ceres/manifold.h>

namespace ctopt::bench {

/// S3 with the left chart exp(δ) x (see header). Ambient size 4, tangent size 3.
class S3LeftManifold final : public ceres::Manifold {
 public:
  /// 4: [x, y, z, w].
  int AmbientSize() const override { return 4; }
  /// 3: the S3 tangent (half the rotation vector).
  int TangentSize() const override { return 3; }
  /// x ⊞ δ = project(exp(δ) project(x)); false if x is not finite or zero or δ not finite.
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  /// ∂(x ⊞ δ)/∂δ at δ = 0 = x^R V, 4 × 3 row-major.
  bool PlusJacobian(const double* x, double* jacobian) const override;
  /// y ⊟ x = log(y x⁻¹); false at y x⁻¹ = −1.
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  /// ∂(y ⊟ x)/∂y at y = x = W (x⁻¹)^R, 3 × 4 row-major.
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace ctopt::bench
