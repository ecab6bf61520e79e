/// \file
/// ctopt/spacecraft/mekf_model.hpp — the error-state models of the MEKF (ctopt/spacecraft/mekf.hpp):
/// the attitude chart, the measurement Jacobian, and one propagation step of the gyro form and of
/// the dynamics form with its transition matrix Φ and process covariance Q.
///
/// Chart. The filter keeps a reference attitude q̂ = q̂_BI and a 6-dimensional error state x whose
/// first three components δθ are the rotation vector of the attitude error in the left chart,
///
///     q_BI = Exp(δθ) q̂,     Exp(δθ) = S3::exp(δθ / 2)
///
/// (the rotation by the angle |δθ| about δθ; S3::exp(φ) rotates by 2|φ|, Eq. 33), so that
/// C(q) = C(Exp(δθ)) C(q̂) ≈ (1 + δθ^×) C(q̂): δθ is a small rotation of the body axes, in body
/// coordinates. The last three components are additive:
///
///     gyro form      x = [δθ; Δb],  b = b̂ + Δb     (gyro bias, rad/s)
///     dynamics form  x = [δθ; δω],  ω = ω̂ + δω     (body angular velocity ω_b, rad/s)
///
/// Measurement (Eq. 43): a bearing y = C(q) r + n (sun: unit vector; TAM: field in nT) has
///
///     y ≈ C(q̂) r + H_θ δθ,   H_θ = −[C(q̂) r]^×,   H = [H_θ, 0]  (3 × 6)
///
/// (the opposite sign of Crassidis & Markley's H = [A(q̂) r ×], whose error quaternion multiplies
/// with the reversed product and whose A(δq) ≈ 1 − [δα×]; here δθ = −δα).
///
/// Kinematics (Eq. 36): q̇ = −½ (V ω) q, i.e. Ċ = −ω^× C, so the error obeys
///
///     δθ̇ = −ω̂^× δθ − δω          (δω = ω − ω̂).
///
/// Gyro form: ω = ϖ − b − n_v, ω̂ = ϖ − b̂, so δω = −Δb − n_v and, with Δḃ = n_u,
///
///     δθ̇ = −ω̂^× δθ + Δb + n_v,   F = [[−ω̂^×, 1], [0, 0]],   G = 1,
///     E[n_v n_vᵀ] = σ_v² δ(t) 1,   E[n_u n_uᵀ] = σ_u² δ(t) 1.
///
/// With ω̂ held constant over a step of length Δt (the standard discrete MEKF, Crassidis & Markley,
/// "Optimal Estimation of Dynamic Systems", Table 7.1) the mean and Φ are exact:
///
///     q̂' = Exp(−ω̂ Δt) q̂,   Φ = [[C(Exp(−ω̂ Δt)), Γ], [0, 1]],   Γ = ∫₀^Δt exp(−s ω̂^×) ds
///        = Δt 1 − (1 − cos θ)/|ω̂|² ω̂^× + (Δt − sin θ/|ω̂|)/|ω̂|² ω̂^×ω̂^×,   θ = |ω̂| Δt,
///
/// (series in θ below 1e-3), and Q is the standard one (exact for ω̂ = 0, the rotation of the noise
/// within one step neglected as in Table 7.1):
///
///     Q = [[(σ_v² Δt + σ_u² Δt³/3) 1, (σ_u² Δt²/2) 1], [(σ_u² Δt²/2) 1, σ_u² Δt 1]].
///
/// The off-diagonal block is +σ_u² Δt²/2 here (Crassidis & Markley's −σ_u² Δt²/2 with their chart:
/// the sign follows that of Φ's bias block).
///
/// Dynamics form (Euler's equation, Eq. 52): I ω̇ + ω × I ω = u(t) + w, E[w wᵀ] = Q_d δ(t),
///
///     F(ω̂) = [[−ω̂^×, −1], [0, J(ω̂)]],   J(ω) = I⁻¹ ((I ω)^× − ω^× I),   G = [0; I⁻¹].
///
/// The mean (q̂, ω̂) is integrated with the classical RK4 on the joint ODE with w = 0 and the known
/// torque u at the stage times (q̂ renormalized after each substep), in n = ⌈Δt / 0.1 s⌉ equal
/// substeps (10 at the default sensor period of 1 s). Over each substep of length h, F is taken at
/// the mean of the substep's start and end rates (second order), Φ_h is the Taylor series of
/// exp(F h) to the fourth power (|F h| ≈ 1e-3 here, so the truncation is ~1e-14) and Q_h the
/// Taylor series of ∫₀^h e^{Fs} M e^{Fᵀs} ds to third order, M = G Q_d Gᵀ:
///
///     Q_h = M h + (F M + M Fᵀ) h²/2 + (F² M + 2 F M Fᵀ + M F²ᵀ) h³/6
///
/// (exact in its leading terms: Q_θθ = N h³/3, Q_θω = −N h²/2, Q_ωω = N h with N = I⁻¹ Q_d I⁻ᵀ).
/// The step's Φ and Q are the products and sums over the substeps (P' = Φ P Φᵀ + Q).
///
/// Everything is fixed-size Eigen; nothing here allocates.
#pragma once

#include <Eigen/Core>

#include "ctopt/lie/s3.hpp"
#include "ctopt/spacecraft/model.hpp"

namespace ctopt::spacecraft::mekf {

/// 6-vector of the error state.
using Vector6d = Eigen::Matrix<double, 6, 1>;
/// 6 × 6 matrix of the error state (covariance, Φ, Q, F).
using Matrix6d = Eigen::Matrix<double, 6, 6>;
/// The 3 × 6 measurement Jacobian H of one bearing reading.
using Matrix36d = Eigen::Matrix<double, 3, 6>;

/// Exp(δθ) = S3::exp(δθ / 2): the rotation by the angle |δθ| about δθ (see header).
S3 rotation_exp(const Eigen::Vector3d& rotation_vector);
/// The rotation vector of q: 2 log q (|result| < 2π; the inverse of rotation_exp). Throws
/// ctopt::DomainError at q = −1.
Eigen::Vector3d rotation_log(const S3& q);

/// H = [−[C(q̂) r]^×, 0], the Jacobian of the bearing C(Exp(δθ) q̂) r with respect to the error
/// state at x = 0 (see header), for the reference vector r in the inertial frame.
Matrix36d bearing_jacobian(const S3& attitude, const Eigen::Vector3d& reference);

/// One propagation step of the mean and of the error state (see header).
struct Propagation {
  S3 attitude;                                     ///< q̂ at the end of the step
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();  ///< ω̂ at the end of the step, rad/s
  Matrix6d transition = Matrix6d::Identity();      ///< Φ
  Matrix6d process_noise = Matrix6d::Zero();       ///< Q
};

/// Gyro form: the step of length dt ≥ 0 with the estimated rate omega_hat = ϖ − b̂ held constant;
/// sigma_v in rad/s^½ and sigma_u in rad/s^{3/2} (see header). Returns omega = omega_hat.
Propagation propagate_gyro(const S3& attitude, const Eigen::Vector3d& omega_hat, double dt, double sigma_v,
                           double sigma_u);

/// Dynamics form: Euler's equation (Eq. 52) with the known torque of `model` (see header).
class DynamicsPropagation {
 public:
  /// Longest RK4 substep of the filter, s.
  static constexpr double kMaxSubstep = 0.1;
  /// For model.inertia symmetric positive definite (not checked here; the estimator checks it), with
  /// RK4 substeps of at most max_substep > 0 s (the filter's kMaxSubstep by default; the
  /// initial-state search of ctopt/spacecraft/initial_state_search.hpp uses longer ones).
  explicit DynamicsPropagation(const SpacecraftModel& model, double max_substep = kMaxSubstep);
  /// The step from (attitude, omega) at time t over dt ≥ 0 (⌈dt / max_substep⌉ substeps); with
  /// process_noise = false Q is left zero (its Taylor series is not evaluated).
  Propagation step(const S3& attitude, const Eigen::Vector3d& omega, double t, double dt,
                   bool process_noise = true) const;
  /// F(ω̂) of the error state (see header).
  Matrix6d error_jacobian(const Eigen::Vector3d& omega) const;
  /// The substeps used for a step of length dt with the filter's kMaxSubstep.
  static int substeps(double dt) { return substeps(dt, kMaxSubstep); }
  /// The substeps used for a step of length dt with substeps of at most max_substep s.
  static int substeps(double dt, double max_substep);

 private:
  SpacecraftModel model_;
  double max_substep_;
  Eigen::Matrix3d inertia_inverse_;
  Matrix6d noise_density_;  // M = G Q_d Gᵀ
};

}  // namespace ctopt::spacecraft::mekf
