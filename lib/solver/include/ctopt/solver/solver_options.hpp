/// \file
/// ctopt/solver/solver_options.hpp — options of ctopt::solve().
///
/// Stopping rules (checked in this order; the Summary names the one that fired and its threshold):
///  * gradient_tolerance:  |Jᵀ W r|∞ ≤ gradient_tolerance at the current point;
///  * parameter_tolerance: |δ|₂ ≤ parameter_tolerance · (|x|₂ + parameter_tolerance), x the stacked
///                         ambient values of the variable blocks (the step is not applied);
///  * function_tolerance:  |F_old − F_new| ≤ function_tolerance · F_old after an accepted step;
///  * max_iterations:      iterations (accepted or not) reach max_iterations;
///  * max_wall_time_seconds (if set): total time exceeds the budget after an iteration.
///
/// Levenberg–Marquardt (Nielsen 1999, Madsen/Nielsen/Tingleff "Methods for non-linear least squares
/// problems" Section 3.2): the step solves (H + λ D) δ = −g with
///
///     D = diag(H) clamped to [min_diagonal, max_diagonal] (Damping::kScaledDiagonal, default,
///         Marquardt's scale-invariant choice) or D = 1 (Damping::kIdentity);
///
/// gain ratio ρ = (F(x) − F(x ⊞ δ)) / (L(0) − L(δ)) with L(0) − L(δ) = ½ δᵀ(λ D δ − g); accept if
/// ρ > min_relative_decrease, then λ ← λ · max(1/3, 1 − (2ρ − 1)³), ν ← 2; otherwise restore the
/// previous state bit for bit and set λ ← λ ν, ν ← 2ν. Starting λ = initial_lambda.
/// Gauss–Newton: λ = 0, every finite step is accepted.
///
/// Rank check (check_rank, default on): after the solve, H = J̃ᵀJ̃ at the returned point is
/// factorized once more WITHOUT damping (cost: one numeric factorization with the solve's backend,
/// plus O(n)). A pivot ≤ 0 (singular H) or a reciprocal condition estimate
///
///     rcond = min_k D_kk / H_kk   (D the pivots of L D Lᵀ, or L_kk² of L Lᵀ)
///
/// below rank_deficiency_threshold sets Summary::rank_deficient, and Summary::rank_message names the
/// parameter block and tangent coordinate of the worst pivot. D_kk / H_kk is the fraction of the
/// information about coordinate k that the coordinates before it do not already carry (1 − the
/// squared multiple correlation of column k of J̃ with the earlier columns); it does not depend on
/// the units of the blocks (it is the pivot of the unit-diagonal scaling of H, whose largest pivot
/// is 1). The default threshold 1e-10 flags a direction determined ~1e5 times worse than its
/// coordinate's own information says (a column of J̃ equal to a combination of the others up to a
/// relative 1e-5), well above round-off (~1e-16 for an exactly unobservable direction) and well
/// below well-posed problems (the spacecraft accuracy-test problems give ~1e-6, at a bias vertex).
#pragma once

#include <optional>
#include <ostream>
#include <vector>

#include "ctopt/solver/iteration_callback.hpp"
#include "ctopt/solver/linear_solver.hpp"

namespace ctopt {

/// The outer iteration.
enum class Algorithm { kGaussNewton, kLevenbergMarquardt };

/// The LM damping matrix D in (H + λ D) δ = −g.
enum class Damping { kScaledDiagonal, kIdentity };

/// Options of solve(); see the header comment for the exact meaning of each rule. Every member has a
/// default, so designated initializers name only what they change: SolverOptions{.max_iterations = 30}.
struct SolverOptions {
  Algorithm algorithm = Algorithm::kLevenbergMarquardt;           ///< Levenberg–Marquardt or Gauss–Newton
  LinearSolverType linear_solver = default_linear_solver_type();  ///< sparse Cholesky backend
  int max_iterations = 50;                      ///< stop after this many iterations (accepted or not)
  double function_tolerance = 1e-10;   ///< relative cost change
  double parameter_tolerance = 1e-10;  ///< relative step norm
  double gradient_tolerance = 1e-12;   ///< max-norm of the gradient
  std::optional<double> max_wall_time_seconds{};  ///< optional budget for the whole solve

  // Levenberg–Marquardt
  Damping damping = Damping::kScaledDiagonal;  ///< D in (H + λ D) δ = −g
  double initial_lambda = 1e-4;                ///< λ at the first iteration
  double max_lambda = 1e32;            ///< stop (kDampingLimit) beyond this
  double min_relative_decrease = 0.0;  ///< accept a step if ρ > this (Nielsen: 0)
  double min_diagonal = 1e-6;          ///< clamp of diag(H) in kScaledDiagonal
  double max_diagonal = 1e32;                  ///< upper clamp of diag(H) in kScaledDiagonal

  /// Threads for residual/Jacobian evaluation and assembly; the result is bit-identical for every
  /// value (each residual block is evaluated into its own storage, sums run in a fixed order).
  int num_threads = 1;

  /// Factorize the undamped H once at the returned point and report its rank (see the header).
  bool check_rank = true;
  /// Summary::rank_deficient if min_k D_kk / H_kk is below this (in [0, 1); see the header).
  double rank_deficiency_threshold = 1e-10;

  /// If set, a Ceres-style iteration log is written here.
  std::ostream* log = nullptr;
  /// Called after each iteration, in order.
  std::vector<IterationCallback> callbacks{};
};

}  // namespace ctopt
