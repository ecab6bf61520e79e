/// \file
/// bench/ceres/s3_jet.hpp — ctopt's S3 algebra (ctopt/lie/s3.hpp) written for any scalar T, so that
/// the Ceres autodiff functors of the side-by-side benchmark run it on ceres::Jet.
///
/// Conventions exactly those of ctopt::S3 (seed paper Section III.I, docs/CONVENTIONS.md):
///  * coefficients q = [ε; η] stored [x, y, z, w] (vector part first), Hamilton product (ij = k);
///  * exp(φ) = [sin|φ| φ/|φ|; cos|φ|] (Eq. 33): the rotation angle of exp(φ) is 2|φ|;
///  * log(q) = atan2(|ε|, η)/|ε| · ε, with the same series as ctopt near the identity
///    ((1 − x²/3 + x⁴/5)/η, x = |ε|/η, for |ε| < 1e-4 η); undefined at q = −1 (returns false);
///  * Rot_q(x) = W(q (V x) q⁻¹) (Eq. 31), computed as x + η t + ε × t with t = 2 ε × x, which is
///    also Ad(q) x (the adjoint of S3 is its rotation matrix).
///
/// Only smooth operations (no |φ| at φ = 0 on a Jet: both exp and log switch to their series on the
/// squared norm, so the derivative parts stay finite). The vertices are used as the solver passes
/// them (not renormalized inside a residual), as ctopt's spline leaves do. No heap allocation.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace ctopt::bench {

template <typename T>
using Quat = Eigen::Matrix<T, 4, 1>;  ///< [x, y, z, w] = [ε; η]
template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;  ///< a tangent vector or a 3-vector

/// The quaternion whose coefficients start at p (p[0 … 3] = [x, y, z, w]).
template <typename T>
Quat<T> quat_at(const T* p) {
  return Quat<T>(p[0], p[1], p[2], p[3]);
}

/// Hamilton product a b (ctopt::S3::algebra_product).
template <typename T>
Quat<T> quat_product(const Quat<T>& a, const Quat<T>& b) {
  const Vec3<T> ea = a.template head<3>(), eb = b.template head<3>();
  Quat<T> r;
  r.template head<3>() = a(3) * eb + b(3) * ea + ea.cross(eb);
  r(3) = a(3) * b(3) - ea.dot(eb);
  return r;
}

/// The conjugate [−ε; η] (the inverse of a unit quaternion, Eq. 29).
template <typename T>
Quat<T> quat_conjugate(const Quat<T>& q) {
  return Quat<T>(-q(0), -q(1), -q(2), q(3));
}

/// exp(φ) = [sin|φ| φ/|φ|; cos|φ|] (Eq. 33), with Taylor series for |φ| < 1e-4.
template <typename T>
Quat<T> s3_exp(const Vec3<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta2 = phi.squaredNorm();
  T sinc, c;
  if (theta2 < 1e-8) {
    sinc = T(1.0) - theta2 / 6.0 + theta2 * theta2 / 120.0;
    c = T(1.0) - theta2 / 2.0 + theta2 * theta2 / 24.0;
  } else {
    const T theta = sqrt(theta2);
    sinc = sin(theta) / theta;
    c = cos(theta);
  }
  return Quat<T>(sinc * phi(0), sinc * phi(1), sinc * phi(2), c);
}

/// log(q): the φ with |φ| < π and exp(φ) = q (ctopt::S3::log). Returns false at q = −1 (ε = 0, η < 0).
template <typename T>
bool s3_log(const Quat<T>& q, Vec3<T>& phi) {
  using std::atan2;
  using std::sqrt;
  const Vec3<T> e = q.template head<3>();
  const T n2 = e.squaredNorm();
  const T& eta = q(3);
  if (eta > 0.0 && n2 < 1e-8 * eta * eta) {
    const T x2 = n2 / (eta * eta);
    phi = ((T(1.0) - x2 / 3.0 + x2 * x2 / 5.0) / eta) * e;
    return true;
  }
  if (n2 == 0.0) return false;  // η < 0: q = −1
  const T n = sqrt(n2);
  phi = (atan2(n, eta) / n) * e;
  return true;
}

/// Rot_q(x) = W(q (V x) q⁻¹) (Eq. 31) = Ad(q) x.
template <typename T, typename X>
Vec3<T> quat_rotate(const Quat<T>& q, const X& x) {
  const Vec3<T> e = q.template head<3>();
  const Vec3<T> xt = x.template cast<T>();
  const Vec3<T> t = T(2.0) * e.cross(xt);
  return xt + q(3) * t + e.cross(t);
}

}  // namespace ctopt::bench
