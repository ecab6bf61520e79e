/// \file
/// ctopt/lie/so3.hpp — the rotation group SO(3) as 3×3 matrices, embedded in A = R^{3×3}.
///
/// Seed paper Assumption 1 with G = SO(3), A = R^{3×3} (matrix product). Coordinates of an element of A
/// are its 9 entries in column-major order (Eigen's storage order), so coeffs() of R is
/// [R00, R10, R20, R01, ..., R22]. The Lie algebra so(3) has the standard generators
/// E_i = e_i^× as basis B_g, so hat(φ) = φ^× and
///  * exp(φ) is the Rodrigues rotation by the angle |φ| about φ/|φ|; log returns |φ| ≤ π, defined for
///    every rotation (at angle π either of the two opposite axes), accurate at every angle;
///  * ad_φ = φ^× (the bracket [φ^×, ψ^×] = (φ × ψ)^×);
///  * V (9×3) has the columns vec(E_i); W = ½ Vᵀ (it returns the axial vector of the skew part),
///    W V = 1 (Eq. 30);
///  * a^L = 1 ⊗ A and a^R = Aᵀ ⊗ 1 (Kronecker products acting on column-major vec, Eq. 28);
///  * S(φ) = 1 + (1 − cos θ)/θ² φ^× + (θ − sin θ)/θ³ φ^×² (θ = |φ|, the left Jacobian of SO(3),
///    Eq. 21 in the left chart), L(R) = S(log R)⁻¹ = 1 − ½ φ^× + (1/θ² − cot(θ/2)/(2θ)) φ^×², finite
///    up to and including θ = π;
///  * C(R) = W R^L (R⁻¹)^R V = R (Eq. 23): R exp(φ) Rᵀ = exp(R φ).
/// Relation to S3: SO3::exp(2φ) = S3::exp(φ).rotation_matrix().
/// Chart and Jacobian conventions: ctopt/lie/lie_group.hpp (left chart exp(φ) R̄).
#pragma once

#include <iosfwd>
#include <string_view>

#include <Eigen/Core>

#include "ctopt/lie/lie_group.hpp"
#include "ctopt/lie/skew.hpp"

namespace ctopt {

/// A rotation matrix R ∈ SO(3) ⊂ R^{3×3}, stored as its 9 column-major entries.
class SO3 : public LieGroupTypes<9, 3> {
 public:
  static constexpr std::string_view kName = "SO3";  ///< the group's name in messages and spline files
  /// Default largest accepted max |RᵀR − 1| in from_coeffs / from_matrix.
  static constexpr double kOrthogonalityTolerance = 1e-8;

  /// The identity rotation.
  SO3() : r_(algebra_identity()) {}

  /// The identity rotation.
  static SO3 identity() { return SO3(); }
  /// Checked construction from the 9 column-major entries; throws ctopt::InvalidArgument naming the
  /// matrix if an entry is not finite, max |RᵀR − 1| > tolerance, or det R ≤ 0.
  static SO3 from_coeffs(const Ambient& coeffs, double tolerance = kOrthogonalityTolerance);
  /// Checked construction from a matrix (same checks as from_coeffs).
  static SO3 from_matrix(const Eigen::Matrix3d& r, double tolerance = kOrthogonalityTolerance);
  /// The rotation nearest to the matrix with these column-major entries in the Frobenius norm (SVD,
  /// with the sign fix that makes det = +1). Throws ctopt::InvalidArgument for non-finite or zero input.
  static SO3 project(const Ambient& coeffs);
  /// project for a matrix argument.
  static SO3 project_matrix(const Eigen::Matrix3d& m);

  /// The 9 column-major entries.
  const Ambient& coeffs() const { return r_; }
  /// The rotation matrix R.
  Eigen::Matrix3d matrix() const { return Eigen::Map<const Eigen::Matrix3d>(r_.data()); }
  /// Same as matrix() (name shared with S3).
  Eigen::Matrix3d rotation_matrix() const { return matrix(); }

  /// Matrix product (group operation).
  SO3 operator*(const SO3& other) const { return SO3(algebra_product(r_, other.r_), Unchecked{}); }
  /// Same as operator*.
  SO3 compose(const SO3& other) const { return *this * other; }
  /// Inverse = transpose.
  SO3 inverse() const;
  /// this⁻¹ · other (Eq. 12b's left fraction).
  SO3 between(const SO3& other) const { return inverse() * other; }

  /// Rodrigues: exp(φ) = 1 + sin θ/θ φ^× + (1 − cos θ)/θ² φ^×², θ = |φ|; series near 0. Throws
  /// ctopt::InvalidArgument naming φ if it is not finite.
  static SO3 exp(const Tangent& phi);
  /// The rotation vector φ, |φ| ≤ π, with exp(φ) = R (through Shepperd's quaternion, accurate at every
  /// angle including π). Defined for every rotation.
  Tangent log() const;

  /// The identity matrix as 9 entries.
  static Ambient algebra_identity();
  /// Product of two 3×3 matrices given by their column-major entries.
  static Ambient algebra_product(const Ambient& a, const Ambient& b);
  /// a^L = 1 ⊗ A (Eq. 28): coeffs(A B) = a^L coeffs(B).
  static AmbientMatrix left_matrix(const Ambient& a);
  /// a^R = Aᵀ ⊗ 1 (Eq. 28): coeffs(B A) = a^R coeffs(B).
  static AmbientMatrix right_matrix(const Ambient& a);
  /// V (Eq. 30): column i = vec(e_i^×).
  static VMatrix V();
  /// W = ½ Vᵀ (Eq. 30): the axial vector of the skew-symmetric part; W V = 1.
  static WMatrix W() { return 0.5 * V().transpose(); }
  /// V φ = vec(φ^×).
  static Ambient hat(const Tangent& phi);
  /// ad_φ = φ^×: the bracket [φ^×, ψ^×] = (φ × ψ)^×.
  static TangentMatrix ad(const Tangent& phi) { return skew(phi); }

  /// S(φ) = 1 + (1 − cos θ)/θ² φ^× + (θ − sin θ)/θ³ φ^×² (Eq. 21, left chart); accurate at all θ.
  static TangentMatrix exp_jacobian(const Tangent& phi);
  /// S(φ)⁻¹ = 1 − ½ φ^× + (1/θ² − cot(θ/2)/(2θ)) φ^×², finite for θ < 2π.
  static TangentMatrix exp_jacobian_inverse(const Tangent& phi);
  /// L(R) = S(log R)⁻¹ (Section III.F.2): log(exp(δ) R) ≈ log R + L(R) δ.
  TangentMatrix log_jacobian() const { return exp_jacobian_inverse(log()); }
  /// C(R) = W R^L (R⁻¹)^R V = R (Eq. 23).
  TangentMatrix adjoint() const { return matrix(); }

  /// R x.
  Eigen::Vector3d act(const Eigen::Vector3d& x) const { return matrix() * x; }
  /// Same as act.
  Eigen::Vector3d rotate(const Eigen::Vector3d& x) const { return act(x); }
  /// The rotation angle in [0, π].
  double rotation_angle() const { return log().norm(); }

 private:
  friend class SE3;  // builds its rotation block without re-checking it
  struct Unchecked {};
  SO3(const Ambient& r, Unchecked) : r_(r) {}
  Ambient r_;
};

/// Prints "SO3[[r00, r01, r02], [r10, ...], [...]]" (the matrix, row by row).
std::ostream& operator<<(std::ostream& os, const SO3& r);

}  // namespace ctopt
