/// \file
/// ctopt/solver/summary.hpp — what solve() reports.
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
  kLinearSolverFailure,   ///< Gauss–Newton: H not positive definite (singular system)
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

  double evaluation_time_seconds = 0.0;     ///< residual + Jacobian evaluation
  double assembly_time_seconds = 0.0;       ///< forming H and g
  double linear_solver_time_seconds = 0.0;  ///< analysis + factorization + solve
  double symbolic_analysis_time_seconds = 0.0;  ///< the one-time analysis (part of the above)
  double total_time_seconds = 0.0;              ///< wall time of the whole solve

  std::vector<IterationSummary> iteration_log;  ///< one entry per iteration, including 0

  /// True if is_converged(termination_reason).
  bool converged() const { return is_converged(termination_reason); }
  /// One line: "LM: cost 1.2e+03 -> 4.5e-02 in 7 iterations (FUNCTION_TOLERANCE), 0.12 s".
  std::string brief_report() const;
  /// A multi-line report in the style of Ceres' FullReport.
  std::string full_report() const;
};

}  // namespace ctopt
