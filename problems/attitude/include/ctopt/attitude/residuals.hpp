/// \file
/// ctopt/attitude/residuals.hpp — the error terms the attitude problems share, as expressions
/// (lib/expr), each next to the equation of the seed paper it implements.
///
/// q is an attitude spline (an S3 spline whose control vertices are design variables), b a gyro-bias
/// spline (R³, order O, its own knots or the attitude's):
///
///     J_b = ½ ∫ e_bᵀ Q_b⁻¹ e_b dt,  e_b = ḃ(t)                               bias_rate_error      (Eq. 49, 50)
///     e_A = 2 log(q(t0) μ_A⁻¹)  (the rotation vector of the prior's error)      attitude_prior_error (Sec. IV.E)
///     e_b0 = b(t0) − μ_b                                                       bias_prior_error     (Sec. IV.E)
///
/// The factor 2 turns S3's half-angle logarithm into the rotation vector (angle in rad), so that a
/// prior σ is an angle. Both problem modules (ctopt/spacecraft/residuals.hpp, ctopt/imu/residuals.hpp)
/// use these; their own terms (bearings, dynamics, pre-integrated increments) stay with them.
#pragma once

#include <Eigen/Core>

#include "ctopt/expr.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/lie/s3.hpp"

namespace ctopt::attitude {

/// e_b(t) = ḃ(t), the bias-motion error of the random-walk model ḃ = w_b (Eq. 49).
template <int O>
auto bias_rate_error(const expr::VectorSplineVariables<3, O>& b, double t) {
  return b.template derivative<1>(t);
}

/// e_A = 2 log(q(t0) μ⁻¹): the rotation vector (angle in rad) of the attitude error in the left
/// chart, for the prior N(μ, P_A) on SO(3) at t0 (Section IV.E).
template <int O>
auto attitude_prior_error(const expr::GroupSplineVariables<S3, O>& q, double t0, const S3& mean) {
  return 2.0 * expr::log(q.value(t0) * expr::constant(mean.inverse(), "mu_A^-1"));
}

/// e_b0 = b(t0) − μ_b, for the prior N(μ_b, P_b) on the gyro bias at t0 (Section IV.E).
template <int O>
auto bias_prior_error(const expr::VectorSplineVariables<3, O>& b, double t0, const Eigen::Vector3d& mean) {
  return b.value(t0) - mean;
}

}  // namespace ctopt::attitude
