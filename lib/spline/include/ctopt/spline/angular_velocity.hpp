/// \file
/// ctopt/spline/angular_velocity.hpp — angular velocity and acceleration of an S3 spline (Section III.J).
///
/// The quaternion q = q_BI maps inertial coordinates to body coordinates (Eq. 34, NOTES.md). From the
/// value q and its time derivatives q̇, q̈ (ambient quaternions):
///
///     ω_b = −2 W(q̇ q⁻¹)   body angular velocity (Eq. 36)
///     ω_a = −2 W(q⁻¹ q̇)   inertial angular velocity (Eq. 35), ω_a = C(q)ᵀ ω_b
///     α_b = −2 W(q̈ q⁻¹)   body angular acceleration dω_b/dt (Eq. 37/38)
///
/// and their Jacobians w.r.t. the control vertices (Eq. 41/42, written with the multiplication
/// matrices of Eq. 28): with ∂(q⁻¹) = diag(−1, −1, −1, 1) ∂q for unit q,
///
///     ∂ω_b = −2 W ((q⁻¹)^R ∂q̇ + q̇^L ∂(q⁻¹)),  ∂ω_a = −2 W ((q⁻¹)^L ∂q̇ + q̇^R ∂(q⁻¹)),
///     ∂α_b = −2 W ((q⁻¹)^R ∂q̈ + q̈^L ∂(q⁻¹)).
///
/// The functions taking a LieSplineEvaluation<S3, O> need it evaluated with enough derivatives /
/// Jacobians (SplineRequest{1, -1} for ω, {2, -1} for α, {1, 1} for J_omega_*, {2, 2} for
/// J_alpha_body) and throw ctopt::InvalidArgument otherwise.
#pragma once

#include <Eigen/Core>

#include "ctopt/lie/s3.hpp"
#include "ctopt/spline/spline_evaluation.hpp"

namespace ctopt {

/// ω_b = −2 W(q̇ q⁻¹) (Eq. 36).
Eigen::Vector3d angular_velocity_body(const S3& q, const S3::Ambient& q_dot);
/// ω_a = −2 W(q⁻¹ q̇) (Eq. 35).
Eigen::Vector3d angular_velocity_inertial(const S3& q, const S3::Ambient& q_dot);
/// α_b = −2 W(q̈ q⁻¹) (Eq. 37).
Eigen::Vector3d angular_acceleration_body(const S3& q, const S3::Ambient& q_ddot);

namespace detail {
/// Writes the 3 × 4 matrices A, B with ∂out = A ∂ẋ + B ∂q for out = −2 W(ẋ q⁻¹) (body = true)
/// or −2 W(q⁻¹ ẋ) (body = false), ẋ = q̇ or q̈.
void angular_rate_jacobian_factors(const S3& q, const S3::Ambient& x_dot, bool body,
                                   Eigen::Matrix<double, 3, 4>& A, Eigen::Matrix<double, 3, 4>& B);
/// Throws ctopt::InvalidArgument if the evaluation lacks derivatives/Jacobians (names `what`).
void check_evaluation(int num_derivatives, int num_jacobians, int needed_derivatives,
                      int needed_jacobians, const char* what);

template <int Order>
ControlVertexJacobian<3, 3, Order> angular_rate_jacobian(const LieSplineEvaluation<S3, Order>& e,
                                                         int k, bool body) {
  Eigen::Matrix<double, 3, 4> A, B;
  angular_rate_jacobian_factors(e.value, e.derivatives[k], body, A, B);
  ControlVertexJacobian<3, 3, Order> J;
  J.first_vertex = e.first_vertex;
  for (int j = 0; j < Order; ++j) {
    J.blocks[j].noalias() = A * e.J_derivative[k].blocks[j];
    J.blocks[j].noalias() += B * e.J_derivative[0].blocks[j];
  }
  return J;
}
}  // namespace detail

/// ω_b of an evaluated S3 spline (needs derivatives ≥ 1), Eq. (36).
template <int Order>
Eigen::Vector3d angular_velocity_body(const LieSplineEvaluation<S3, Order>& e) {
  detail::check_evaluation(e.num_derivatives, e.num_jacobians, 1, -1, "angular_velocity_body");
  return angular_velocity_body(e.value, e.derivatives[1]);
}

/// ω_a of an evaluated S3 spline (needs derivatives ≥ 1), Eq. (35).
template <int Order>
Eigen::Vector3d angular_velocity_inertial(const LieSplineEvaluation<S3, Order>& e) {
  detail::check_evaluation(e.num_derivatives, e.num_jacobians, 1, -1, "angular_velocity_inertial");
  return angular_velocity_inertial(e.value, e.derivatives[1]);
}

/// α_b of an evaluated S3 spline (needs derivatives ≥ 2), Eq. (37).
template <int Order>
Eigen::Vector3d angular_acceleration_body(const LieSplineEvaluation<S3, Order>& e) {
  detail::check_evaluation(e.num_derivatives, e.num_jacobians, 2, -1, "angular_acceleration_body");
  return angular_acceleration_body(e.value, e.derivatives[2]);
}

/// ∂ω_b/∂φ of an evaluated S3 spline (needs jacobians ≥ 1), Eq. (41) in the body frame.
template <int Order>
ControlVertexJacobian<3, 3, Order> J_omega_body_phi(const LieSplineEvaluation<S3, Order>& e) {
  detail::check_evaluation(e.num_derivatives, e.num_jacobians, 1, 1, "J_omega_body_phi");
  return detail::angular_rate_jacobian(e, 1, true);
}

/// ∂ω_a/∂φ of an evaluated S3 spline (needs jacobians ≥ 1), Eq. (41).
template <int Order>
ControlVertexJacobian<3, 3, Order> J_omega_inertial_phi(const LieSplineEvaluation<S3, Order>& e) {
  detail::check_evaluation(e.num_derivatives, e.num_jacobians, 1, 1, "J_omega_inertial_phi");
  return detail::angular_rate_jacobian(e, 1, false);
}

/// ∂α_b/∂φ of an evaluated S3 spline (needs jacobians ≥ 2), Eq. (42) in the body frame.
template <int Order>
ControlVertexJacobian<3, 3, Order> J_alpha_body_phi(const LieSplineEvaluation<S3, Order>& e) {
  detail::check_evaluation(e.num_derivatives, e.num_jacobians, 2, 2, "J_alpha_body_phi");
  return detail::angular_rate_jacobian(e, 2, true);
}

}  // namespace ctopt
