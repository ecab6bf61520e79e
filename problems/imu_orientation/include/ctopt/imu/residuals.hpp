/// \file
/// ctopt/imu/residuals.hpp — the error terms of the IMU orientation problem as expressions (lib/expr),
/// each next to the equation of the seed paper it follows.
///
/// q is the attitude spline q_SE(t) (an S3 spline whose control vertices are design variables, S3 in
/// [ε; η] order), b the gyro-bias spline (R³, its own knots), d the magnetic dip δ (a scalar design
/// variable, an R¹ parameter block). The window problem (src/window_problem.hpp, docs/IMU.md) weights them:
///
///      J_ω = ½ Σ e_ωᵀ e_ω / σ_g²,  e_ω = ϖ − ω_S(t) − b(t)                          gyro_error     (Eq. 47, 48)
///      J_a = ½ Σ ρ_a(|e_a|² / σ_a²), e_a = a/|a| − C(q(t)) u_E, u_E = (0, 0, 1)        accel_error    (Eq. 44 form)
///      J_m = ½ Σ ρ_m(|e_m|² / σ_m²), e_m = m/|m| − C(q(t)) (0, cos δ, −sin δ)          mag_error      (Eq. 44 form)
///      J_b = ½ ∫ ḃᵀ ḃ / σ_u² dt (Simpson)                                           bias_rate_error (Eq. 49, 50)
///      priors at the window start: 2 log(q(t0) μ⁻¹) and b(t0) − μ_b        attitude_prior_error, bias_prior_error
///
/// with C(q) = C_SE of Eq. (32) (rotate(q, x) = C(q) x maps earth to sensor coordinates), ω_S the
/// sensor angular velocity of Eq. (36) (q̇ = −½ (V ω_S) q), ρ the robust losses of settings.loss.
/// The accelerometer measures the specific force, which at rest points along "up" in S; its direction
/// is a bearing of the earth's up axis. The magnetometer's direction is a bearing of the earth field
/// m_E/|m_E| = (0, cos δ, −sin δ) in East-North-Up coordinates (north magnetic, δ > 0 pointing down).
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "ctopt/expr.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/expr/variable.hpp"
#include "ctopt/lie/s3.hpp"

namespace ctopt::imu {

/// The up axis u_E = (0, 0, 1) of East-North-Up coordinates.
inline Eigen::Vector3d earth_up() { return Eigen::Vector3d(0.0, 0.0, 1.0); }

/// m_E/|m_E| = (0, cos δ, −sin δ) for the dip δ (rad), as plain numbers.
inline Eigen::Vector3d earth_field_direction(double dip) {
  return Eigen::Vector3d(0.0, std::cos(dip), -std::sin(dip));
}

/// e = ϖ − ω_S(t) − b(t) for the gyro reading ϖ at t (Eq. 47; ω_S of Eq. 36).
template <int O>
auto gyro_error(const expr::GroupSplineVariables<S3, O>& q, const expr::VectorSplineVariables<3, O>& b, double t,
                const Eigen::Vector3d& gyro) {
  return gyro - q.angular_velocity_body(t) - b.value(t);
}

/// e = â − C(q(t)) u_E for the accelerometer direction â = a/|a| at t (Eq. 44 with the up axis as
/// the reference bearing).
template <int O>
auto accel_error(const expr::GroupSplineVariables<S3, O>& q, double t, const Eigen::Vector3d& accel_direction) {
  return accel_direction - expr::rotate(q.value(t), expr::constant(earth_up(), "u_E"));
}

/// e = m̂ − C(q(t)) (0, cos δ, −sin δ) for the magnetometer direction m̂ = m/|m| at t (Eq. 44 with the
/// earth-field bearing as the reference); δ is the design variable at `dip`.
template <int O>
auto mag_error(const expr::GroupSplineVariables<S3, O>& q, double* dip, double t, const Eigen::Vector3d& mag_direction) {
  const auto d = expr::scalar_variable(dip, "dip");
  const auto reference = expr::cos(d) * expr::constant(Eigen::Vector3d(0.0, 1.0, 0.0), "north") +
                         expr::sin(d) * expr::constant(Eigen::Vector3d(0.0, 0.0, -1.0), "down");
  return mag_direction - expr::rotate(q.value(t), reference);
}

/// e_b(t) = ḃ(t), the bias-motion error (Eq. 49).
template <int O>
auto bias_rate_error(const expr::VectorSplineVariables<3, O>& b, double t) {
  return b.template derivative<1>(t);
}

/// e_A = 2 log(q(t0) μ⁻¹): the rotation vector (rad) of the attitude error in the left chart, for a
/// prior N(μ, P_A) at the window start t0.
template <int O>
auto attitude_prior_error(const expr::GroupSplineVariables<S3, O>& q, double t0, const S3& mean) {
  return 2.0 * expr::log(q.value(t0) * expr::constant(mean.inverse(), "mu_A^-1"));
}

/// e_b0 = b(t0) − μ_b, for a prior N(μ_b, P_b) on the gyro bias at the window start t0.
template <int O>
auto bias_prior_error(const expr::VectorSplineVariables<3, O>& b, double t0, const Eigen::Vector3d& mean) {
  return b.value(t0) - mean;
}

/// e_δ = δ − μ_δ, a prior on the dip carried over from the previous window.
inline auto dip_prior_error(double* dip, double mean) { return expr::scalar_variable(dip, "dip") - mean; }

}  // namespace ctopt::imu
