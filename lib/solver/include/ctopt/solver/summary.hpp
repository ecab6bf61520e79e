/// \file
/// ctopt/solver/summary.hpp — what solve() reports.
///
/// Failure modes (docs/GUIDE.md, "Solver failure modes"):
///  * a residual block that cannot be evaluated or is not finite (evaluate() returned false, a
///    NaN/inf residual, Jacobian entry or robust cost) is named by index and name and iteration:
///    "residual block 17 ('sun reading at t = 17 s'): residual[1] = nan is not finite at iteration 4".
///    At the initial point the solve ends with kInvalidInitialPoint. During the iterations LM rejects
///    such a candidate, restores the state bit for bit and raises λ (counted in
///    num_non_finite_steps, the last message in last_non_finite_message); Gauss–Newton ends with
///    kNonFiniteStep. A candidate whose residuals and Jacobians are finite but whose H or g
///    overflows is treated the same way. A candidate's Jacobians are evaluated before it is
///    accepted (in the same pass, or in a second one after its cost was found lower), so the
///    returned state is always the last accepted one and always finite.
///  * a singular or indefinite damped system: LM raises λ; Gauss–Newton (λ = 0) ends with
///    kLinearSolverFailure naming the parameter block and tangent coordinate of the first failing pivot.
///  * a backend failure (CHOLMOD out of memory, integer overflow, invalid input): both algorithms
///    end with kLinearSolverFailure and the backend's message in words; the state is the last
///    accepted one.
///  * rank deficiency at the returned point (an unobservable direction, e.g. rotation about the
///    axis of a single bearing with no prior): the termination reason is unchanged (LM converges on
///    the observable part); rank_deficient is set and rank_message names the parameter block and
///    tangent coordinate. See SolverOptions::check_rank for the test and its threshold.
#pragma once

#include <string>
#include <vector>

#include "ctopt/solver/iteration_callback.hpp"

namespace ctopt {

/// Why solve() stopped.
enum class TerminationReason {
  kFunctionTolerance,     ///< converged: relative cost change below function_tolerance
  kParameterTolerance,    ///< converged: relative step norm below parameter_tolerance
  kGradientTolerance,     ///< converged: gradient max-norm below gradient_tolerance
  kNoVariables,           ///< nothing to optimize (no variable block touched by a residual)
  kMaxIterations,         ///< iteration limit reached
  kMaxWallTime,           ///< wall-time budget exhausted
  kUserRequested,         ///< a callback returned kStop
  kInvalidInitialPoint,   ///< a residual block is not evaluable/finite at the initial point
  kNonFiniteStep,         ///< Gauss–Newton: the step led to a non-evaluable/non-finite point
  kLinearSolverFailure,   ///< H not positive definite (Gauss–Newton), or the backend failed (either algorithm)
  kDampingLimit,          ///< LM: λ exceeded max_lambda without an acceptable step
};

/// "FUNCTION_TOLERANCE", "MAX_ITERATIONS", …
const char* to_string(TerminationReason reason);

/// True for the three convergence criteria and kNoVariables.
bool is_converged(TerminationReason reason);

/// The result of a solve.
struct Summary {
  TerminationReason termination_reason = TerminationReason::kMaxIterations;  ///< why the solve stopped
  /// Human-readable reason naming the criterion and its threshold, or the failing residual block.
  std::string message;
  double initial_cost = 0.0;       ///< F(x) = ½ Σ ρ(|S r|²) at the initial point
  double final_cost = 0.0;         ///< F(x) at the returned point
  int iterations = 0;             ///< iterations performed (accepted + rejected), not counting 0
  int successful_iterations = 0;  ///< accepted steps
  int num_parameter_blocks = 0;    ///< parameter blocks of the problem
  int num_variable_blocks = 0;     ///< of them not held constant
  int num_residual_blocks = 0;     ///< residual blocks of the problem
  long long num_residuals = 0;     ///< Σ residual_dim over all residual blocks
  int num_tangent_variables = 0;   ///< Σ tangent_size over the variable blocks (unknowns)
  long long hessian_nonzeros = 0;  ///< stored (upper-triangle) entries of H
  std::string linear_solver;      ///< backend name
  int num_threads = 1;             ///< threads used for evaluation and assembly

  /// Residual + Jacobian evaluation. The evaluation and the assembly of H and g run fused, chunk
  /// by chunk; the wall time of that pass is split between the two by their CPU times.
  double evaluation_time_seconds = 0.0;
  double assembly_time_seconds = 0.0;       ///< forming H and g (its share of the fused pass, the reduction, the set-up)
  double linear_solver_time_seconds = 0.0;  ///< analysis + factorization + solve
  double symbolic_analysis_time_seconds = 0.0;  ///< the one-time analysis (part of the above)
  double total_time_seconds = 0.0;              ///< wall time of the whole solve

  std::vector<IterationSummary> iteration_log;  ///< one entry per iteration, including 0

  /// LM candidates rejected because a residual block could not be evaluated or was not finite
  /// there (or H, g overflowed); each such rejection raised λ. (Gauss–Newton stops at the first: 1.)
  int num_non_finite_steps = 0;
  /// The failure of the last such candidate, naming the residual block and the iteration, e.g.
  /// "residual block 0 ('range at t = 3 s'): residual[0] = nan is not finite at iteration 2".
  std::string last_non_finite_message;

  /// True if the rank check ran (SolverOptions::check_rank, a variable block exists, and the
  /// backend did not fail).
  bool rank_checked = false;
  /// True if the undamped H = J̃ᵀJ̃ at the returned point is singular (a pivot ≤ 0) or its
  /// reciprocal condition estimate is below SolverOptions::rank_deficiency_threshold.
  bool rank_deficient = false;
  /// min_k D_kk / H_kk over the pivots D of H at the returned point, i.e. min/max of the pivots of
  /// the unit-diagonal scaled matrix diag(H)^-½ H diag(H)^-½ (in (0, 1]; 0 if singular, or not checked).
  double reciprocal_condition_estimate = 0.0;
  /// The rank report: "full rank: …", or what is deficient, naming the parameter block and tangent
  /// coordinate ("… at tangent coordinate 2 of parameter block 0 …"); empty if not checked.
  std::string rank_message;

  /// True if is_converged(termination_reason).
  bool converged() const { return is_converged(termination_reason); }
  /// One line: "ctopt::solve: cost 1.2e+03 -> 4.5e-02 in 7 iterations (5 accepted), FUNCTION_TOLERANCE,
  /// 0.12 s", followed by ", RANK DEFICIENT: <rank_message>" if rank_deficient.
  std::string brief_report() const;
  /// A multi-line report in the style of Ceres' FullReport.
  std::string full_report() const;
};

}  // namespace ctopt
