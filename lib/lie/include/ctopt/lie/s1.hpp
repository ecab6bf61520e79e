/// \file
/// ctopt/lie/s1.hpp — the unit complex numbers S1 (planar rotations) embedded in C = R².
///
/// Seed paper Assumption 1 with G = S1 = {z ∈ C : |z| = 1}, A = C. Coordinates of z = x + i y are
/// [y; x] (imaginary part first, real part LAST, in the manner of S3's [ε; η]); basis (i, 1) of C; the
/// Lie algebra iR has basis (i), so
///  * exp(φ) = [sin φ; cos φ] (rotation by the angle φ), log z = atan2(y, x) ∈ (−π, π]; log is defined
///    everywhere (log(−1) = π) and log∘exp = id for |φ| < π;
///  * the group is abelian: ad = 0, S = L = 1, C = 1;
///  * V = [1; 0], W = [1, 0] (Eq. 30).
/// S1 goes through the generic path (ctopt/lie/generic_jacobians.hpp) like SE3: it supplies exp, log,
/// ad and the complex product and inherits left_matrix, right_matrix, exp_jacobian, log_jacobian and
/// adjoint from GenericJacobians.
#pragma once

#include <iosfwd>
#include <string_view>

#include <Eigen/Core>

#include "ctopt/lie/generic_jacobians.hpp"

namespace ctopt {

/// A unit complex number z = [y; x] = [sin φ; cos φ] ∈ S1 ⊂ C.
class S1 : public GenericJacobians<S1, 2, 1> {
 public:
  static constexpr std::string_view kName = "S1";  ///< the group's name in messages and spline files
  /// Default largest accepted | |z| − 1 | in from_coeffs.
  static constexpr double kUnitTolerance = 1e-8;

  /// The identity 1 = [0; 1].
  S1() : z_(0.0, 1.0) {}

  /// The identity 1 = [0; 1].
  static S1 identity() { return S1(); }
  /// Checked construction from [y; x]; throws ctopt::InvalidArgument naming z if a coefficient is not
  /// finite or | |z| − 1 | > tolerance.
  static S1 from_coeffs(const Ambient& z, double tolerance = kUnitTolerance);
  /// z/|z|; throws ctopt::InvalidArgument for non-finite or zero z.
  static S1 project(const Ambient& z);
  /// The rotation by `angle` radians (= exp([angle])).
  static S1 from_angle(double angle);

  /// Coefficients [y; x] = [sin φ; cos φ].
  const Ambient& coeffs() const { return z_; }
  /// The angle φ = atan2(y, x) ∈ (−π, π].
  double angle() const;
  /// The 2×2 rotation matrix [x −y; y x].
  Eigen::Matrix2d rotation_matrix() const;

  /// Complex product (group operation).
  S1 operator*(const S1& other) const { return S1(algebra_product(z_, other.z_), Unchecked{}); }
  /// Complex conjugate [−y; x].
  S1 inverse() const { return S1(Ambient(-z_(0), z_(1)), Unchecked{}); }

  /// exp(φ) = [sin φ; cos φ]. Throws ctopt::InvalidArgument if φ is not finite.
  static S1 exp(const Tangent& phi);
  /// log z = atan2(y, x) ∈ (−π, π].
  Tangent log() const { return Tangent(angle()); }

  /// The algebra unit 1 = [0; 1].
  static Ambient algebra_identity() { return Ambient(0.0, 1.0); }
  /// Complex product in coordinates [y; x].
  static Ambient algebra_product(const Ambient& a, const Ambient& b) {
    return Ambient(a(1) * b(0) + a(0) * b(1), a(1) * b(1) - a(0) * b(0));
  }
  /// V = [1; 0] (Eq. 30).
  static VMatrix V() { return VMatrix(1.0, 0.0); }
  /// W = [1, 0] (Eq. 30).
  static WMatrix W() { return WMatrix(1.0, 0.0); }
  /// V φ = [φ; 0] = i φ.
  static Ambient hat(const Tangent& phi) { return Ambient(phi(0), 0.0); }
  /// ad = 0 (abelian).
  static TangentMatrix ad(const Tangent&) { return TangentMatrix::Zero(); }

  /// Rotation of a planar vector by φ.
  Eigen::Vector2d act(const Eigen::Vector2d& p) const { return rotation_matrix() * p; }
  /// Same as act.
  Eigen::Vector2d rotate(const Eigen::Vector2d& p) const { return act(p); }

 private:
  struct Unchecked {};
  S1(const Ambient& z, Unchecked) : z_(z) {}
  Ambient z_;
};

/// Prints "S1[y, x]" (the coefficients).
std::ostream& operator<<(std::ostream& os, const S1& z);

// The generic Jacobians of S1 are compiled once, in s1.cc.
extern template class GenericJacobians<S1, 2, 1>;

}  // namespace ctopt
