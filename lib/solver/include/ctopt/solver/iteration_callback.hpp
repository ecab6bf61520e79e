/// \file
/// ctopt/solver/iteration_callback.hpp — per-iteration information and user callbacks.
///
/// After every iteration (accepted or rejected step) solve() fills an IterationSummary, writes
/// the log line if SolverOptions::log is set, and calls every callback in
/// SolverOptions::callbacks in order — also for an iteration that ends the solve (a tolerance
/// reached, a linear-solver failure), so there is one call per entry of Summary::iteration_log
/// (a kStop returned on such an iteration changes nothing). The parameter blocks hold the state after the iteration
/// (the new point if the step was accepted, the restored old point if it was rejected), so a
/// callback can record the state per iteration. Returning CallbackReturn::kStop ends the solve
/// with TerminationReason::kUserRequested. Iteration 0 is the initial point (no step).
#pragma once

#include <functional>

namespace ctopt {

/// What solve() reports after each iteration.
struct IterationSummary {
  int iteration = 0;            ///< 0 = initial point, then 1, 2, …
  double cost = 0.0;            ///< F at the current point (after accept/reject)
  double cost_change = 0.0;     ///< F_old − F_candidate (0 for iteration 0; candidate's change if rejected)
  double gradient_max_norm = 0.0;  ///< |Jᵀ r|∞ at the point the step was computed from
  double step_norm = 0.0;       ///< |δ|₂ of the tangent step (0 if no step was computed)
  double relative_decrease = 0.0;  ///< gain ratio ρ = actual / model decrease (LM); 0 if none
  double lambda = 0.0;          ///< LM damping used for this step (0 for Gauss–Newton)
  bool step_is_successful = false;  ///< the step was accepted
  bool linear_solver_failed = false;  ///< factorization not positive definite for this damping, or the backend failed
  bool step_is_non_finite = false;    ///< the candidate could not be evaluated (non-finite / false)
  double iteration_time_seconds = 0.0;   ///< wall time of this iteration
  double cumulative_time_seconds = 0.0;  ///< wall time since the start of solve()
};

/// What a callback returns.
enum class CallbackReturn { kContinue, kStop };

/// A callback run after each iteration; see the header comment.
using IterationCallback = std::function<CallbackReturn(const IterationSummary&)>;

}  // namespace ctopt
