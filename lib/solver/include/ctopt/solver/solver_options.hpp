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

/// Options of solve(); see the header comment for the exact meaning of each rule.
struct SolverOptions {
  Algorithm algorithm = Algorithm::kLevenbergMarquardt;           ///< Levenberg–Marquardt or Gauss–Newton
  LinearSolverType linear_solver = default_linear_solver_type();  ///< sparse Cholesky backend
  int max_iterations = 50;                      ///< stop after this many iterations (accepted or not)
  double function_tolerance = 1e-10;   ///< relative cost change
  double parameter_tolerance = 1e-10;  ///< relative step norm
  double gradient_tolerance = 1e-12;   ///< max-norm of the gradient
  std::optional<double> max_wall_time_seconds;  ///< optional budget for the whole solve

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

  /// If set, a Ceres-style iteration log is written here.
  std::ostream* log = nullptr;
  /// Called after each iteration, in order.
  std::vector<IterationCallback> callbacks;
};

}  // namespace ctopt
