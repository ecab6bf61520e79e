/// \file
/// ctopt/spacecraft/residuals.hpp — the error terms of the spacecraft problems (Section IV) as
/// expressions (lib/expr), written next to the equations they implement.
///
/// q is the attitude spline q_BI(t) (an S3 spline whose control vertices are design variables), b the
/// gyro-bias spline (R³, same order and knots). Every function returns an expression; the problem
/// builders (ctopt/spacecraft/spline_problem.hpp) turn them into weighted residual blocks:
///
///     J_y = ½ Σ e_yᵀ R⁻¹ e_y,  e_y = y − C(q(t_m)) b_I                         bearing_error   (Eq. 44, 45)
///     J_ω = ½ Σ e_ωᵀ R_gω⁻¹ e_ω, e_ω = ϖ_g − ω_b(t_g) − b(t_g)                  gyro_error      (Eq. 47, 48)
///     splVan, instead of J_ω: one step error per pair of consecutive gyro readings,
///         e_k = ½(ϖ_k + ϖ_{k+1}) − b(t_{k+½}) − ω_{k+½},
///         ω_{k+½} = −(2/h) log(q(t_{k+1}) q(t_k)⁻¹), h = t_{k+1} − t_k,           vandersteen_step_error
///       weighted by σ_g² 1 (see vandersteen_step_error; step_angular_velocity_body is ω_{k+½})
///     J_b = ½ ∫ e_bᵀ Q_b⁻¹ e_b dt, e_b = ḃ(t)                                   bias_rate_error (Eq. 49, 50)
///     J_d = ½ ∫ e_dᵀ Q_d⁻¹ e_d dt, e_d = I ω̇ + ω × I ω − u(t)                   dynamics_error  (Eq. 54, 55)
///     priors at t = 0: e_A = rotation vector of q(0) μ_A⁻¹ (= 2 log(q(0) μ_A⁻¹) for S3's half-angle
///     exp), e_b0 = b(0) − μ_b                                      attitude_prior_error, bias_prior_error
///
/// A new sensor is one more function of the same kind; e.g. a star tracker measuring q_SI = q_SB q(t)
/// would contribute e = 2 log(q_meas (q_SB q(t))⁻¹) (docs/SPACECRAFT.md works this example through).
#pragma once

#include <string>

#include <Eigen/Core>

#include "ctopt/attitude/residuals.hpp"
#include "ctopt/expr.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/spacecraft/model.hpp"
#include "ctopt/spacecraft/readings.hpp"

namespace ctopt::spacecraft {

// The terms both attitude problems share (ctopt/attitude/residuals.hpp).
using attitude::attitude_prior_error;
using attitude::bias_prior_error;
using attitude::bias_rate_error;

/// e = y − C(q(t)) b_I for one bearing reading (Eq. 44; h = identity, C_SB = 1).
template <int O>
auto bearing_error(const expr::GroupSplineVariables<S3, O>& q, const BearingReading& reading) {
  return reading.measured - expr::rotate(q.value(reading.t), reading.reference);
}

/// e = ϖ − ω_b(t) − b(t) for one gyroscope reading (Eq. 47; ω_b of Eq. 36).
template <int O>
auto gyro_error(const expr::GroupSplineVariables<S3, O>& q, const expr::VectorSplineVariables<3, O>& b,
                const GyroReading& reading) {
  return reading.rate - q.angular_velocity_body(reading.t) - b.value(reading.t);
}

/// ω_{k+½} = −(2/h) log(q(t1) q(t0)⁻¹), h = t1 − t0 > 0: the constant body rate that carries q(t0) to
/// q(t1) in time h. With q̇ = −½ (V ω_b) q (Eq. 36) and a constant ω the kinematics integrate exactly
/// to q(t1) = exp(−½ ω h) q(t0) (S3 exp, whose rotation angle is 2|φ|), which this inverts. Like the
/// linear spline itself, it needs q(t0) and q(t1) sign-associated (rotation angle of q(t1) q(t0)⁻¹
/// below π; log is undefined at −1).
template <int O>
auto step_angular_velocity_body(const expr::GroupSplineVariables<S3, O>& q, double t0, double t1) {
  return (-2.0 / (t1 - t0)) * expr::log(q.value(t1) * expr::inverse(q.value(t0)));
}

/// The splVan gyro term for the step between consecutive gyro readings `first` (t_k) and `second`
/// (t_{k+1} > t_k), in the manner of Vandersteen et al. 2013's discrete-time estimator:
///     e_k = ½(ϖ_k + ϖ_{k+1}) − b(t_{k+½}) − ω_{k+½},   ω_{k+½} = step_angular_velocity_body(q, t_k, t_{k+1}).
/// The attitude states are q(t_k) (with knots at the readings, the linear spline's control vertices),
/// and the kinematics q̇ = −½ (V ω) q are discretized as one geodesic step per sampling interval whose
/// constant rate is the midpoint rate (the Lie-group midpoint rule, a symplectic one-step scheme), with
/// the midpoint rate measured by the trapezoidal mean of the two readings minus the bias at the
/// midpoint. Weight (the builder's choice, ctopt/spacecraft/spline_problem.hpp): R = σ_g² 1, i.e.
/// one reading's information per step (σ_g² = σ_v²/h, the angle random walk of the step). For a
/// rotation about a fixed axis n with angle θ(t) and noise-free readings, e_k = (½(θ̇_k + θ̇_{k+1}) −
/// (θ_{k+1} − θ_k)/h)·(±n), the trapezoidal rule's error: 0 for a constant rate, a h²/2 for θ = a t³.
template <int O>
auto vandersteen_step_error(const expr::GroupSplineVariables<S3, O>& q, const expr::VectorSplineVariables<3, O>& b,
                            const GyroReading& first, const GyroReading& second) {
  const Eigen::Vector3d mean_reading = 0.5 * (first.rate + second.rate);
  return mean_reading - b.value(0.5 * (first.t + second.t)) - step_angular_velocity_body(q, first.t, second.t);
}

/// e_d(t) = I ω̇ + ω × I ω − u(t), the Euler-dynamics error (Eq. 54). ω = ω_b and ω̇ = α_b come from
/// one shared spline evaluation ([ω_b; α_b], split by head/tail), so its three uses cost one kernel.
template <int O>
auto dynamics_error(const expr::GroupSplineVariables<S3, O>& q, const SpacecraftModel& model, double t) {
  const Eigen::Matrix3d& I = model.inertia;
  const auto rates = expr::share(q.angular_velocity_and_acceleration_body(t), "rates");
  const auto w = expr::share(expr::head<3>(rates), "w");
  return I * expr::tail<3>(rates) + expr::cross(w, I * w) - model.torque(t);
}

}  // namespace ctopt::spacecraft
