/// \file
/// ctopt/spacecraft/model.hpp — the spacecraft of the seed paper's Section IV: rigid body, thruster,
/// process noise.
///
/// Euler's equation in the body frame (Eq. 52):
///
///     I ω̇(t) + ω(t) × I ω(t) = u(t) + w(t),     w ~ GP(0, δ(t − t') Q_d)          (Eq. 52, 53)
///
/// with I = diag(27, 17, 25) kg m² (Eq. 62) and Q_d = (1 µN m)²/s · 1. The known input u is the
/// sinusoidal thruster torque of Eq. (57–61),
///
///     τ(t) = f_τ (a_τ sin(t ω_τ + φ_τ) + τ_0)   (componentwise sine),
///
/// a_τ = [0.001, 0.0005, 0.00075] N m, ω_τ = [0.1, 0.05, 0.075] rad/s, φ_τ = [0, π/2, −π/4] rad,
/// τ_0 = [0.005, −0.005, 0] N m, scaled by the thruster (power) factor f_τ (0 = off, 1 = 100 %).
///
/// Attitude kinematics (the conventions of docs/CONVENTIONS.md): q = q_BI, ω = ω_b the body angular
/// velocity, ω_b = −2 W(q̇ q⁻¹) (Eq. 36), i.e. q̇ = −½ (V ω_b) q (Hamilton product, V ω = [ω; 0]).
#pragma once

#include <Eigen/Core>

namespace ctopt::spacecraft {

/// The rigid body and its known input (see header).
struct SpacecraftModel {
  /// Inertia tensor in the body frame, kg m² (Eq. 62).
  Eigen::Matrix3d inertia = Eigen::Vector3d(27.0, 17.0, 25.0).asDiagonal();
  /// Thruster power factor f_τ of Eq. (61); 0 switches the thruster off.
  double thruster_factor = 0.0;
  /// Standard deviation of the process-noise torque density, N m /√s: Q_d = σ² 1 (Eq. 53).
  double torque_noise_density = 1e-6;

  /// The known input u(t) = τ(t) of Eq. (61), N m (exactly zero when thruster_factor = 0).
  Eigen::Vector3d torque(double t) const;
  /// ω̇ from Euler's equation (Eq. 52) for body rate ω and the total torque `torque` = u + w (known
  /// input plus noise torque): I⁻¹(u + w − ω × I ω).
  Eigen::Vector3d angular_acceleration(const Eigen::Vector3d& omega, const Eigen::Vector3d& torque) const;
};

}  // namespace ctopt::spacecraft
