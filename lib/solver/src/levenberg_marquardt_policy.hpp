// Internal: the Levenberg–Marquardt policy of solve() — the damping, the damped step, the model
// decrease, the acceptance test and the update of λ after an accepted or a rejected step.
//
// At the accepted point x, with H and g of the normal equations there, a step solves
//
//     (H + λ D) δ = −g,   D = diag(H) clamped to [min_diagonal, max_diagonal]   (Damping::kScaledDiagonal)
//                         D = 1                                                 (Damping::kIdentity),
//
// and the candidate x ⊞ δ is judged by the gain ratio ρ = (F(x) − F(x ⊞ δ)) / (L(0) − L(δ)) of the
// actual to the predicted decrease, L(0) − L(δ) = ½ δᵀ(λ D δ − g) (the model_decrease). It is
// accepted if the model and the cost both decrease and ρ > min_relative_decrease. Then (Nielsen
// 1999; Madsen, Nielsen, Tingleff, "Methods for non-linear least squares problems", Sec. 3.2)
//
//     accepted:  λ ← λ · max(1/3, 1 − (2ρ − 1)³),  ν ← 2;
//     rejected:  λ ← λ ν,  ν ← 2 ν;
//
// starting from λ = initial_lambda, ν = 2. A run of rejections grows λ geometrically, and the solve
// ends (kDampingLimit) once λ exceeds max_lambda (damping_limit_exceeded). Gauss–Newton is the same
// policy without damping: λ = 0, and every step whose candidate is finite is accepted (so λ is
// never updated).
//
// The policy is the LM part of the minimizer only; when the candidate is evaluated, what a
// rejection restores and when the solve ends are the minimizer's (minimizer.hpp). It writes the
// damped diagonal into H (NormalEquations::set_damped_diagonal) and calls the linear solver, which
// its unit test replaces by a fake (tests/solver/levenberg_marquardt_policy_test.cc). No allocation
// after construction: the damping and the right-hand side are held here.
#pragma once

#include <string>
#include <vector>

#include "ctopt/solver/linear_solver.hpp"
#include "ctopt/solver/solver_options.hpp"

namespace ctopt::detail {

class NormalEquations;

/// How computing a step ended.
enum class StepStatus {
  kOk,                   ///< δ solves the damped system and is finite
  kNotPositiveDefinite,  ///< H + λD is not positive definite (more damping may mend it)
  kNonFiniteStep,        ///< the linear solve returned a non-finite δ (more damping may mend it)
  kBackendFailure,       ///< the backend failed in the factorization or the solve (damping cannot mend it)
};

class LevenbergMarquardtPolicy {
 public:
  /// Damping, λ₀, max_lambda and min_relative_decrease from `options` (validated by solve());
  /// Gauss–Newton if options.algorithm is kGaussNewton. `num_tangent`: columns of H.
  LevenbergMarquardtPolicy(const SolverOptions& options, int num_tangent);

  /// True for Gauss–Newton: no damping, every finite candidate accepted.
  bool gauss_newton() const { return gauss_newton_; }
  /// λ for the next step (0 for Gauss–Newton).
  double lambda() const { return gauss_newton_ ? 0.0 : lambda_; }

  /// Computes the step δ (num_tangent doubles) at the point whose H, g and diag(H) `normal` holds:
  /// writes λD into `damping()` and diag(H) + λD into H's diagonal, factorizes and solves with
  /// `linear_solver`. On a status other than kOk, `message` says what failed (the backend's message,
  /// or "the linear solve produced a non-finite step").
  StepStatus compute_step(NormalEquations& normal, LinearSolver& linear_solver, double* delta, std::string& message);
  /// λD per column of the last compute_step (0 for Gauss–Newton).
  const std::vector<double>& damping() const { return damping_; }

  /// L(0) − L(δ) = ½ δᵀ(λDδ − g) for the δ of the last compute_step, g at the accepted point.
  double model_decrease(const double* delta, const std::vector<double>& gradient) const;
  /// ρ = cost_change / model_decrease if the model decreases, else 0.
  static double gain_ratio(double cost_change, double model_decrease) {
    return model_decrease > 0.0 ? cost_change / model_decrease : 0.0;
  }
  /// Whether a finite candidate is accepted: Gauss–Newton always; LM if the model and the cost
  /// decrease (cost_change = F(x) − F(x ⊞ δ) > 0) and ρ > min_relative_decrease.
  bool is_step_acceptable(double model_decrease, double cost_change, double relative_decrease) const;

  /// After an accepted step of gain ratio ρ: λ ← λ · max(1/3, 1 − (2ρ − 1)³), ν ← 2 (LM).
  void step_accepted(double relative_decrease);
  /// After a rejected step (no decrease, a non-finite candidate, H + λD not positive definite or a
  /// non-finite δ): λ ← λν, ν ← 2ν (LM).
  void step_rejected();
  /// LM: λ > max_lambda (also for a λ that is not a number): no acceptable step is left to find.
  bool damping_limit_exceeded() const { return !gauss_newton_ && !(lambda_ <= max_lambda_); }

 private:
  /// Fills damping_ with λD from diag(H).
  void set_damping(const std::vector<double>& diagonal);

  bool gauss_newton_;
  Damping damping_kind_;
  double min_diagonal_;
  double max_diagonal_;
  double max_lambda_;
  double min_relative_decrease_;
  double lambda_;
  double nu_ = 2.0;
  std::vector<double> damping_;  // λD per column
  std::vector<double> rhs_;      // −g
};

}  // namespace ctopt::detail
