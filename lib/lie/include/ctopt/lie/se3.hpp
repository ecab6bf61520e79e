/// \file
/// ctopt/lie/se3.hpp — rigid motions SE(3) as 4×4 matrices, embedded in A = R^{4×4}.
///
/// Seed paper Assumption 1 with G = SE(3) = {[R t; 0ᵀ 1]}, A = R^{4×4} (matrix product). Coordinates
/// of an element of A are its 16 entries in column-major order. The tangent vector is ξ = [ρ; θ]
/// (translational part ρ FIRST, rotational part θ second, as in Sophus), hat(ξ) = [θ^× ρ; 0ᵀ 0].
///
/// SE3 is the example of the GENERIC path (ctopt/lie/generic_jacobians.hpp): it supplies closed-form
/// exp and log, the bracket ad and the algebra product, and inherits from GenericJacobians
///  * exp_jacobian S(ξ) = Σ_k ad_ξ^k/(k+1)! (Eq. 21, left chart),
///  * log_jacobian L(g) = S(log g)⁻¹,
///  * adjoint C(g) = W g^L (g⁻¹)^R V (Eq. 23), which equals [R, t^× R; 0, R],
///  * left_matrix / right_matrix from the algebra product.
/// Closed forms: exp([ρ; θ]) = [exp_SO3(θ), J(θ) ρ; 0ᵀ 1] with J = SO3::exp_jacobian (the "V matrix"
/// of the SE(3) literature); log inverts it with J⁻¹ = SO3::exp_jacobian_inverse, which stays finite
/// at rotation angle π, so log is accurate up to and including angle π (where the rotation axis sign is
/// ambiguous). ad_ξ = [θ^×, ρ^×; 0, θ^×]. V (16×6) has the columns vec(hat(e_i)); W = (VᵀV)⁻¹Vᵀ, W V = 1.
/// act(p) = R p + t (points); rotate(v) = R v (directions).
#pragma once

#include <iosfwd>
#include <string_view>

#include <Eigen/Core>

#include "ctopt/lie/generic_jacobians.hpp"
#include "ctopt/lie/so3.hpp"

namespace ctopt {

/// A rigid motion [R t; 0ᵀ 1] ∈ SE(3) ⊂ R^{4×4}, stored as its 16 column-major entries.
class SE3 : public GenericJacobians<SE3, 16, 6> {
 public:
  static constexpr std::string_view kName = "SE3";  ///< the group's name in messages and spline files
  /// Default tolerance of from_coeffs: max |RᵀR − 1| and max |bottom row − [0 0 0 1]|.
  static constexpr double kTolerance = 1e-8;

  /// The identity motion.
  SE3() : m_(algebra_identity()) {}
  /// The motion x ↦ R x + t.
  SE3(const SO3& rotation, const Eigen::Vector3d& translation);

  /// The identity motion.
  static SE3 identity() { return SE3(); }
  /// Checked construction from the 16 column-major entries; throws ctopt::InvalidArgument naming the
  /// matrix if an entry is not finite, the bottom row differs from [0 0 0 1] by more than tolerance,
  /// or the rotation block is not a rotation (max |RᵀR − 1| > tolerance or det R ≤ 0).
  static SE3 from_coeffs(const Ambient& coeffs, double tolerance = kTolerance);
  /// Checked construction from a 4×4 matrix (same checks as from_coeffs).
  static SE3 from_matrix(const Eigen::Matrix4d& m, double tolerance = kTolerance);
  /// The nearest motion: rotation block projected to SO(3) (SVD, det fix), translation kept, bottom
  /// row set to [0 0 0 1]. Throws ctopt::InvalidArgument for non-finite or zero rotation block.
  static SE3 project(const Ambient& coeffs);

  /// The 16 column-major entries.
  const Ambient& coeffs() const { return m_; }
  /// The 4×4 matrix.
  Eigen::Matrix4d matrix() const { return Eigen::Map<const Eigen::Matrix4d>(m_.data()); }
  /// The rotation block R as 3×3 matrix.
  Eigen::Matrix3d rotation_matrix() const;
  /// The rotation block as an SO3 element.
  SO3 rotation() const;
  /// The translation t.
  Eigen::Vector3d translation() const { return m_.segment<3>(12); }

  /// Matrix product (group operation): (R1, t1)(R2, t2) = (R1 R2, R1 t2 + t1).
  SE3 operator*(const SE3& other) const;
  /// Inverse (Rᵀ, −Rᵀ t).
  SE3 inverse() const;

  /// exp([ρ; θ]) = [exp_SO3(θ), J(θ) ρ; 0ᵀ 1] (closed form). Throws ctopt::InvalidArgument naming ξ
  /// if it is not finite.
  static SE3 exp(const Tangent& xi);
  /// log = [J(θ)⁻¹ t; θ] with θ = log_SO3(R), |θ| ≤ π; defined for every motion.
  Tangent log() const;

  /// The 4×4 identity as 16 entries.
  static Ambient algebra_identity();
  /// Product of two 4×4 matrices given by their column-major entries.
  static Ambient algebra_product(const Ambient& a, const Ambient& b);
  /// V (Eq. 30): column i = vec(hat(e_i)).
  static VMatrix V();
  /// W = (VᵀV)⁻¹Vᵀ: reads ρ from the last column and θ from the skew part; W V = 1.
  static WMatrix W();
  /// hat([ρ; θ]) = [θ^× ρ; 0ᵀ 0] as 16 entries.
  static Ambient hat(const Tangent& xi);
  /// ad_ξ = [θ^×, ρ^×; 0, θ^×]: the bracket [hat ξ, hat η] = hat(ad_ξ η).
  static TangentMatrix ad(const Tangent& xi);

  /// R p + t.
  Eigen::Vector3d act(const Eigen::Vector3d& p) const { return rotation_matrix() * p + translation(); }
  /// R v (a direction: no translation).
  Eigen::Vector3d rotate(const Eigen::Vector3d& v) const { return rotation_matrix() * v; }

 private:
  struct Unchecked {};
  SE3(const Ambient& m, Unchecked) : m_(m) {}
  static SE3 from_parts(const Eigen::Matrix3d& r, const Eigen::Vector3d& t);
  Ambient m_;
};

/// Prints "SE3[[r00, r01, r02, t0], ..., [0, 0, 0, 1]]" (the matrix, row by row).
std::ostream& operator<<(std::ostream& os, const SE3& g);

// The generic Jacobians of SE3 are compiled once, in se3.cc.
extern template class GenericJacobians<SE3, 16, 6>;

}  // namespace ctopt
