// The MEKF's error-state models (ctopt/spacecraft/mekf_model.hpp).
#include "ctopt/spacecraft/mekf_model.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "ctopt/lie/skew.hpp"

namespace ctopt::spacecraft::mekf {

S3 rotation_exp(const Eigen::Vector3d& rotation_vector) { return S3::exp(0.5 * rotation_vector); }

Eigen::Vector3d rotation_log(const S3& q) { return 2.0 * q.log(); }

Matrix36d bearing_jacobian(const S3& attitude, const Eigen::Vector3d& reference) {
  Matrix36d h = Matrix36d::Zero();
  h.leftCols<3>() = -skew(attitude.act(reference));
  return h;
}

Propagation propagate_gyro(const S3& attitude, const Eigen::Vector3d& omega_hat, double dt, double sigma_v,
                           double sigma_u) {
  const S3 delta = rotation_exp(-dt * omega_hat);  // exact for ω̂ held over the step
  Propagation p;
  p.attitude = (delta * attitude).normalized();
  p.omega = omega_hat;
  // Γ = ∫₀^Δt exp(−s ω̂^×) ds; its coefficients (1 − cos θ)/|ω|² and (Δt − sin θ/|ω|)/|ω|² by their
  // series for small θ = |ω| Δt, where the closed forms cancel.
  const double w2 = omega_hat.squaredNorm();
  const double theta2 = w2 * dt * dt;
  double c1 = 0.0, c2 = 0.0;
  if (theta2 < 1e-6) {
    c1 = dt * dt * (0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0);
    c2 = dt * dt * dt * (1.0 / 6.0 - theta2 / 120.0 + theta2 * theta2 / 5040.0);
  } else {
    const double w = std::sqrt(w2), theta = w * dt;
    c1 = (1.0 - std::cos(theta)) / w2;
    c2 = (dt - std::sin(theta) / w) / w2;
  }
  const Eigen::Matrix3d wx = skew(omega_hat);
  p.transition.topLeftCorner<3, 3>() = delta.rotation_matrix();
  p.transition.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity() - c1 * wx + c2 * wx * wx;
  const double sv2 = sigma_v * sigma_v, su2 = sigma_u * sigma_u;
  const Eigen::Matrix3d one = Eigen::Matrix3d::Identity();
  p.process_noise.topLeftCorner<3, 3>() = (sv2 * dt + su2 * dt * dt * dt / 3.0) * one;
  p.process_noise.topRightCorner<3, 3>() = (su2 * dt * dt / 2.0) * one;
  p.process_noise.bottomLeftCorner<3, 3>() = (su2 * dt * dt / 2.0) * one;
  p.process_noise.bottomRightCorner<3, 3>() = (su2 * dt) * one;
  return p;
}

namespace {

/// The mean state of the dynamics form and its derivative.
struct MeanState {
  Eigen::Vector4d q;
  Eigen::Vector3d omega;
};

}  // namespace

DynamicsPropagation::DynamicsPropagation(const SpacecraftModel& model, double max_substep)
    : model_(model), max_substep_(max_substep), inertia_inverse_(model.inertia.inverse()), noise_density_(Matrix6d::Zero()) {
  const double qd = model.torque_noise_density * model.torque_noise_density;
  noise_density_.bottomRightCorner<3, 3>() = qd * inertia_inverse_ * inertia_inverse_.transpose();
}

int DynamicsPropagation::substeps(double dt, double max_substep) {
  const double ratio = dt / max_substep;
  return std::max(1, static_cast<int>(std::ceil(ratio - 1e-12 * ratio)));
}

Matrix6d DynamicsPropagation::error_jacobian(const Eigen::Vector3d& omega) const {
  Matrix6d f = Matrix6d::Zero();
  f.topLeftCorner<3, 3>() = -skew(omega);
  f.topRightCorner<3, 3>() = -Eigen::Matrix3d::Identity();
  f.bottomRightCorner<3, 3>() = inertia_inverse_ * (skew(model_.inertia * omega) - skew(omega) * model_.inertia);
  return f;
}

Propagation DynamicsPropagation::step(const S3& attitude, const Eigen::Vector3d& omega, double t, double dt,
                                      bool process_noise) const {
  const Eigen::Matrix3d& inertia = model_.inertia;
  // q̇ = −½ (V ω) q (Eq. 36), ω̇ = I⁻¹ (u − ω × I ω) (Eq. 52 with w = 0).
  const auto derivative = [&](const MeanState& x, const Eigen::Vector3d& torque) {
    return MeanState{-0.5 * S3::algebra_product(S3::hat(x.omega), x.q),
                     inertia_inverse_ * (torque - x.omega.cross(inertia * x.omega))};
  };
  const auto shifted = [](const MeanState& x, const MeanState& k, double a) {
    return MeanState{x.q + a * k.q, x.omega + a * k.omega};
  };
  Propagation p;
  MeanState x{attitude.coeffs(), omega};
  const int n = dt > 0.0 ? substeps(dt, max_substep_) : 0;
  const double h = n > 0 ? dt / n : 0.0;
  for (int j = 0; j < n; ++j) {
    const double t0 = t + j * h;
    const Eigen::Vector3d u0 = model_.torque(t0), u_half = model_.torque(t0 + 0.5 * h), u1 = model_.torque(t0 + h);
    const MeanState k1 = derivative(x, u0);
    const MeanState k2 = derivative(shifted(x, k1, 0.5 * h), u_half);
    const MeanState k3 = derivative(shifted(x, k2, 0.5 * h), u_half);
    const MeanState k4 = derivative(shifted(x, k3, h), u1);
    MeanState next{x.q + (h / 6.0) * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q),
                   x.omega + (h / 6.0) * (k1.omega + 2.0 * k2.omega + 2.0 * k3.omega + k4.omega)};
    next.q /= next.q.norm();
    // Φ_h = exp(F h) (Taylor to the 4th power) and Q_h (Taylor to h³), F at the mean rate.
    const Matrix6d a = error_jacobian(0.5 * (x.omega + next.omega)) * h;
    const Matrix6d a2 = a * a;
    const Matrix6d phi = Matrix6d::Identity() + a + a2 / 2.0 + a2 * a / 6.0 + a2 * a2 / 24.0;
    p.transition = phi * p.transition;
    if (process_noise) {
      const Matrix6d am = a * noise_density_;  // F M h
      const Matrix6d q_h = h * (noise_density_ + (am + am.transpose()) / 2.0 +
                                (a * am + 2.0 * am * a.transpose() + (a * am).transpose()) / 6.0);
      p.process_noise = phi * p.process_noise * phi.transpose() + q_h;
    }
    x = next;
  }
  p.attitude = S3::project(x.q);
  p.omega = x.omega;
  return p;
}

}  // namespace ctopt::spacecraft::mekf
