/// \file
/// ctopt/lie/s3.hpp — the unit quaternions S3 embedded in the quaternion algebra H.
///
/// Seed paper Section III.I. Coordinates q = [ε; η] (vector part first, scalar last, Eq. 27),
/// Hamilton product (ij = k), basis (i, j, k, 1) of H, Lie-algebra basis (i, j, k).
///
///  * exp(φ) = [sin|φ| φ/|φ|; cos|φ|] (Eq. 33). The rotation angle of exp(φ) is 2|φ|, so the tangent
///    coordinates of S3 are half the rotation vector (ad_φ = 2 φ^×, Appendix B).
///  * log(q) is defined for q ≠ -1 and returns |φ| < π; it raises ctopt::DomainError at q = -1.
///  * Rot_q(x) = W(q (V x) q⁻¹) (Eq. 31) with matrix C(q) = W q^L (q⁻¹)^R V (Eq. 32), which is also
///    the adjoint of Eq. (23). q and -q give the same rotation.
///  * Chart and Jacobian conventions: see ctopt/lie/lie_group.hpp (left chart exp(φ) ḡ).
///  * Relation to SO3: S3::exp(φ).rotation_matrix() == SO3::exp(2φ).matrix(); the map q ↦ C(q) is
///    the double cover S3 → SO(3). S3::from_rotation_matrix goes back (choosing η ≥ 0).
#pragma once

#include <cmath>
#include <iosfwd>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ctopt/core/format.hpp"
#include "ctopt/lie/detail/trig_series.hpp"
#include "ctopt/lie/lie_group.hpp"
#include "ctopt/lie/skew.hpp"

namespace ctopt {

/// Unit-length quaternion q = [ε; η] ∈ S3 ⊂ H (seed paper Section III.I).
class S3 : public LieGroupTypes<4, 3> {
 public:
  static constexpr std::string_view kName = "S3";  ///< the group's name in messages and spline files
  /// Largest accepted | |q| - 1 | in from_coeffs.
  static constexpr double kUnitTolerance = 1e-8;

  /// The identity ι = [0, 0, 0, 1].
  S3() : q_(0.0, 0.0, 0.0, 1.0) {}

  /// The identity element ι.
  static S3 identity() { return S3(); }

  /// Checked construction from coefficients [x, y, z, w] = [ε; η]; throws ctopt::InvalidArgument
  /// naming the value if a coefficient is not finite or | |q| - 1 | > tolerance.
  static S3 from_coeffs(const Ambient& q, double tolerance = kUnitTolerance);

  /// The unit quaternion nearest to q (q / |q|); throws ctopt::InvalidArgument for non-finite or
  /// (numerically) zero q.
  static S3 project(const Ambient& q);
  /// The unit quaternion with η ≥ 0 whose rotation matrix (Eq. 32) is r (Shepperd's method, accurate
  /// at every angle). Throws ctopt::InvalidArgument naming r if it is not finite, not orthogonal
  /// within `tolerance` (max |rᵀr − 1|) or has det ≤ 0.
  static S3 from_rotation_matrix(const Eigen::Matrix3d& r, double tolerance = kUnitTolerance);

  /// Coefficients [ε; η] in the basis (i, j, k, 1).
  const Ambient& coeffs() const { return q_; }
  /// Vector part ε.
  Eigen::Vector3d vec() const { return q_.head<3>(); }
  /// Scalar part η.
  double w() const { return q_(3); }

  /// Hamilton product (group operation).
  S3 operator*(const S3& other) const { return S3(algebra_product(q_, other.q_), Unchecked{}); }
  /// Same as operator*.
  S3 compose(const S3& other) const { return *this * other; }
  /// Inverse = conjugate [-ε; η] (Eq. 29).
  S3 inverse() const { return S3(Ambient(-q_(0), -q_(1), -q_(2), q_(3)), Unchecked{}); }
  /// this⁻¹ · other, the "left fraction" of Eq. (12b).
  S3 between(const S3& other) const { return inverse() * other; }
  /// The element renormalized to unit length (removes round-off drift after many products).
  S3 normalized() const { return S3(q_ / q_.norm(), Unchecked{}); }

  /// Exponential map, Eq. (33): exp(φ) = [sin|φ| φ/|φ|; cos|φ|]; exact at φ = 0. Throws
  /// ctopt::InvalidArgument naming φ if a coordinate is not finite.
  static S3 exp(const Tangent& phi);
  /// Logarithm, Eq. (33): the φ with |φ| < π and exp(φ) = q; throws ctopt::DomainError at q = -1.
  Tangent log() const;

  /// Coefficients of the algebra identity 1 ∈ H.
  static Ambient algebra_identity() { return Ambient(0.0, 0.0, 0.0, 1.0); }
  /// Hamilton product of two (not necessarily unit) quaternions in H.
  static Ambient algebra_product(const Ambient& a, const Ambient& b) {
    const Eigen::Vector3d ea = a.head<3>(), eb = b.head<3>();
    Ambient r;
    r.head<3>() = a(3) * eb + b(3) * ea + ea.cross(eb);
    r(3) = a(3) * b(3) - ea.dot(eb);
    return r;
  }
  /// Left-multiplication matrix a^L = [η1 + ε^×, ε; -εᵀ, η] (Eq. 28).
  static AmbientMatrix left_matrix(const Ambient& a);
  /// Right-multiplication matrix a^R = [η1 - ε^×, ε; -εᵀ, η] (Eq. 28).
  static AmbientMatrix right_matrix(const Ambient& a);
  /// V = [1; 0ᵀ] (Eq. 30): tangent coordinates to pure quaternions.
  static VMatrix V() {
    VMatrix v = VMatrix::Zero();
    v.topRows<3>().setIdentity();
    return v;
  }
  /// W = Vᵀ (Eq. 30): the vector part.
  static WMatrix W() { return V().transpose(); }
  /// V φ = [φ; 0].
  static Ambient hat(const Tangent& phi) { return Ambient(phi(0), phi(1), phi(2), 0.0); }
  /// Matrix of ad_φ: w ↦ [φ, w] = 2 φ × w (Appendix B).
  static TangentMatrix ad(const Tangent& phi) { return 2.0 * skew(phi); }

  /// S(φ), the left-chart Jacobian of exp (Eq. 39 with the left-chart sign, see lie_group.hpp):
  /// S = 1 + sin²|φ|/|φ|² φ^× + (1 - sin(2|φ|)/(2|φ|))/|φ|² φ^×φ^×; series near 0.
  static TangentMatrix exp_jacobian(const Tangent& phi);
  /// exp(φ) and S(φ) = exp_jacobian(φ) together (one sin and one cos); throws like exp.
  static S3 exp_with_jacobian(const Tangent& phi, TangentMatrix& jacobian);
  /// S(φ)⁻¹ in closed form: 1 - φ^× + (1 - |φ| cot|φ|)/|φ|² φ^×φ^× (cf. Eq. 40).
  static TangentMatrix exp_jacobian_inverse(const Tangent& phi);
  /// L(q) = S(log q)⁻¹ (Eq. 40 with the left-chart sign); throws ctopt::DomainError at q = -1.
  TangentMatrix log_jacobian() const { return exp_jacobian_inverse(log()); }
  /// C(q) = W q^L (q⁻¹)^R V (Eq. 23, 32): the rotation matrix of Rot_q, equal to the adjoint.
  TangentMatrix adjoint() const { return rotation_matrix(); }

  /// The direction cosine matrix C of Eq. (32): C x = Rot_q(x).
  Eigen::Matrix3d rotation_matrix() const;
  /// Rot_q(x) = W(q (V x) q⁻¹) (Eq. 31).
  Eigen::Vector3d act(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d e = q_.head<3>();
    const Eigen::Vector3d t = 2.0 * e.cross(x);
    return x + q_(3) * t + e.cross(t);
  }
  /// Same as act (name used in the paper: the rotation Rot_q).
  Eigen::Vector3d rotate(const Eigen::Vector3d& x) const { return act(x); }
  /// The rotation angle of Rot_q in [0, π] (invariant under q → -q).
  double rotation_angle() const;

 private:
  struct Unchecked {};
  S3(const Ambient& q, Unchecked) : q_(q) {}
  [[noreturn]] static void throw_non_finite_exp(const Tangent& phi);
  [[noreturn]] static void throw_log_undefined(const Ambient& q);
  Ambient q_;
};

// The hot maps are defined inline: the spline kernels call them O times per evaluation.

inline S3 S3::exp(const Tangent& phi) {
  if (!all_finite(phi)) throw_non_finite_exp(phi);
  const double theta = phi.norm();
  const double sinc = detail::sinc(theta);
  return S3(Ambient(sinc * phi(0), sinc * phi(1), sinc * phi(2), std::cos(theta)), Unchecked{});
}

inline S3::Tangent S3::log() const {
  const Eigen::Vector3d e = q_.head<3>();
  const double n = e.norm();
  const double eta = q_(3);
  if (n == 0.0) {
    if (eta < 0.0) throw_log_undefined(q_);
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

namespace detail {
/// c0 1 + c1 φ^× + c2 φ^×φ^× written out (φ^×φ^× = φφᵀ − |φ|² 1).
inline Eigen::Matrix3d s3_skew_polynomial(const Eigen::Vector3d& p, double c0, double c1, double c2) {
  const double d = c0 - c2 * p.squaredNorm();
  const double x = p(0), y = p(1), z = p(2);
  Eigen::Matrix3d m;
  m << d + c2 * x * x, c2 * x * y - c1 * z, c2 * x * z + c1 * y,  //
      c2 * x * y + c1 * z, d + c2 * y * y, c2 * y * z - c1 * x,   //
      c2 * x * z - c1 * y, c2 * y * z + c1 * x, d + c2 * z * z;
  return m;
}
}  // namespace detail

inline S3::TangentMatrix S3::exp_jacobian(const Tangent& phi) {
  // S = Σ_k (2φ^×)^k/(k+1)! = 1 + sin²θ/θ² φ^× + (1 − sin 2θ/(2θ))/θ² φ^×², θ = |φ|.
  const double theta = phi.norm();
  const double s = detail::sinc(theta);
  return detail::s3_skew_polynomial(phi, 1.0, s * s, 4.0 * detail::x_minus_sin_over_x3(2.0 * theta));
}

inline S3 S3::exp_with_jacobian(const Tangent& phi, TangentMatrix& jacobian) {
  if (!all_finite(phi)) throw_non_finite_exp(phi);
  // One sin and one cos for both: sin 2θ = 2 sin θ cos θ.
  const double theta = phi.norm();
  double sinc, c2;
  const double c = std::cos(theta);
  if (theta < 0.5) {
    sinc = detail::sinc(theta);
    c2 = 4.0 * detail::x_minus_sin_over_x3(2.0 * theta);
  } else {
    const double s = std::sin(theta);
    sinc = s / theta;
    c2 = (2.0 * theta - 2.0 * s * c) / (2.0 * theta * theta * theta);  // 4 (x − sin x)/x³ at x = 2θ
  }
  jacobian = detail::s3_skew_polynomial(phi, 1.0, sinc * sinc, c2);
  return S3(Ambient(sinc * phi(0), sinc * phi(1), sinc * phi(2), c), Unchecked{});
}

inline S3::TangentMatrix S3::exp_jacobian_inverse(const Tangent& phi) {
  // S⁻¹ = 1 − φ^× + (1 − θ cot θ)/θ² φ^×²; infinite at θ = π (S is singular there).
  return detail::s3_skew_polynomial(phi, 1.0, -1.0, detail::one_minus_x_cot_x_over_x2(phi.norm()));
}

inline Eigen::Matrix3d S3::rotation_matrix() const {
  // (η² − |ε|²) 1 + 2 εεᵀ + 2η ε^× (Eq. 32), written out.
  const double x = q_(0), y = q_(1), z = q_(2), w = q_(3);
  const double xx = x * x, yy = y * y, zz = z * z, ww = w * w;
  const double xy = 2.0 * x * y, xz = 2.0 * x * z, yz = 2.0 * y * z;
  const double wx = 2.0 * w * x, wy = 2.0 * w * y, wz = 2.0 * w * z;
  Eigen::Matrix3d r;
  r << ww + xx - yy - zz, xy - wz, xz + wy,  //
      xy + wz, ww - xx + yy - zz, yz - wx,   //
      xz - wy, yz + wx, ww - xx - yy + zz;
  return r;
}

/// Angle in radians between the rotations of a and b (invariant under a → -a, b → -b).
double rotation_angle_between(const S3& a, const S3& b);

/// Prints "S3[x, y, z, w]" (the coefficients [ε; η], full precision).
std::ostream& operator<<(std::ostream& os, const S3& q);

}  // namespace ctopt
