/// \file
/// ctopt/solver/robust_correction.hpp — applying a loss ρ to a residual and its Jacobian.
///
/// Given a weighted residual r (m values, s = |r|²), its Jacobian J (m × n, row-major) and
/// rho = [ρ(s), ρ'(s), ρ''(s)], the correction replaces them by
///
///     r̃ = √ρ' / (1 − α) r,       J̃ = √ρ' (1 − α r rᵀ / s) J,
///
/// where α solves ½α² − α − (ρ''/ρ') s = 0 (the smaller root, α = 1 − √(1 + 2sρ''/ρ')). Then
///
///     J̃ᵀ r̃ = ρ' Jᵀ r                      (gradient of ½ρ(|r|²)),
///     J̃ᵀ J̃ = Jᵀ (ρ' 1 + 2ρ'' r rᵀ) J        (Triggs et al. 2000, Eq. 10 / Ceres' Corrector).
///
/// The curvature term is used only while it keeps the model convex and well scaled,
/// i.e. when D = 1 + 2sρ''/ρ' > kMinCurvatureFactor (at D → 0, e.g. Huber beyond its threshold
/// where D = 0 exactly, r̃ would blow up); otherwise α = 0 (r̃ = √ρ' r, J̃ = √ρ' J). For s = 0,
/// α = 0 as well. Ceres applies the term only for ρ'' > 0; ctopt also applies it for ρ'' < 0 when
/// D is safely positive (e.g. Cauchy inside its scale), which is the exact Triggs Hessian there.
#pragma once

namespace ctopt {

/// Smallest D = 1 + 2sρ''/ρ' for which the curvature term is applied.
inline constexpr double kMinCurvatureFactor = 1e-3;

/// The scalars of the correction for one residual block (see the header comment).
struct RobustCorrection {
  double sqrt_rho1 = 1.0;         ///< √ρ'
  double residual_scaling = 1.0;  ///< √ρ' / (1 − α)
  double alpha_sq_norm = 0.0;     ///< α / s

  /// Computes the correction for s = |r|² and rho = [ρ, ρ', ρ'']. If ρ' ≤ 0 (or not finite) the
  /// block is switched off (all factors 0).
  RobustCorrection(double s, const double rho[3]);

  /// J ← √ρ' (J − (α/s) r (rᵀ J)) for a row-major m × n block J; r is the UNCORRECTED residual.
  /// Call for every Jacobian block before correct_residual().
  void correct_jacobian(int m, int n, const double* residual, double* jacobian) const;
  /// r ← √ρ'/(1 − α) r.
  void correct_residual(int m, double* residual) const;
};

}  // namespace ctopt
