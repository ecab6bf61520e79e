/// \file
/// ctopt/solver/loss_function.hpp — robust loss functions ρ(s) of the squared residual norm.
///
/// A residual block with loss ρ contributes ½ ρ(s) to the cost, s = |S r|² (S the square-root
/// information). ρ must satisfy ρ(0) = 0, ρ'(0) = 1, ρ' > 0 (the same contract as Ceres).
/// `evaluate(s, rho)` writes rho[0] = ρ(s), rho[1] = ρ'(s), rho[2] = ρ''(s).
///
/// The solver applies the loss the way Ceres does (Triggs et al., "Bundle Adjustment — A Modern
/// Synthesis", Section 4.3): the weighted residual and Jacobian are replaced by a corrected pair
/// (r̃, J̃) with J̃ᵀ r̃ = ρ' Jᵀ r (the exact gradient of ½ρ) and J̃ᵀ J̃ = Jᵀ (ρ' + 2ρ'' r rᵀ) J
/// (the Gauss–Newton Hessian including the curvature of ρ) whenever ρ' + 2ρ'' s > 0; otherwise the
/// curvature term is dropped (J̃ᵀ J̃ = ρ' Jᵀ J). See ctopt/solver/robust_correction.hpp.
///
///  * TrivialLoss:        ρ(s) = s.
///  * HuberLoss(a):       ρ(s) = s for s ≤ a², 2a√s − a² otherwise (quadratic inside |r| ≤ a,
///                        linear outside).
///  * CauchyLoss(b):      ρ(s) = b² log(1 + s / b²) (b is the residual scale).
#pragma once

namespace ctopt {

/// A robust loss ρ(s) of the squared (weighted) residual norm s ≥ 0.
class LossFunction {
 public:
  virtual ~LossFunction() = default;
  /// rho[0] = ρ(s), rho[1] = ρ'(s), rho[2] = ρ''(s) for s ≥ 0. Must be thread-safe.
  virtual void evaluate(double s, double rho[3]) const = 0;
};

/// ρ(s) = s (no robustification; same as passing no loss).
class TrivialLoss final : public LossFunction {
 public:
  void evaluate(double s, double rho[3]) const override;
};

/// Huber loss with threshold a on |r|: ρ(s) = s for s ≤ a², 2a√s − a² beyond.
class HuberLoss final : public LossFunction {
 public:
  /// a > 0 and finite; throws ctopt::InvalidArgument naming a otherwise.
  explicit HuberLoss(double a);
  void evaluate(double s, double rho[3]) const override;
  /// The threshold a.
  double threshold() const { return a_; }

 private:
  double a_;
  double b_;  // a²
};

/// Cauchy loss with scale b on |r|: ρ(s) = b² log(1 + s / b²).
class CauchyLoss final : public LossFunction {
 public:
  /// b > 0 and finite; throws ctopt::InvalidArgument naming b otherwise.
  explicit CauchyLoss(double b);
  void evaluate(double s, double rho[3]) const override;
  /// The scale b.
  double scale() const { return sqrt_b_; }

 private:
  double sqrt_b_;
  double b_;      // b²
  double inv_b_;  // 1 / b²
};

}  // namespace ctopt
