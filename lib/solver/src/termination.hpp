// Internal: the stopping rules of solve() (solver_options.hpp), one predicate each.
//
// Each predicate returns the Termination it names — the reason and the message the Summary
// carries, naming the rule's quantity and threshold — if its rule fires, else nothing. The
// minimizer (minimizer.hpp) checks them where the rules say:
//  * gradient_tolerance_reached:  |g|∞ ≤ gradient_tolerance at the accepted point (at iteration 0
//    and after every accepted step);
//  * parameter_tolerance_reached: |δ|₂ ≤ parameter_tolerance · (|x|₂ + parameter_tolerance), before
//    the step is applied;
//  * function_tolerance_reached:  |F_old − F_new| ≤ function_tolerance · F_old after an accepted
//    step;
//  * damping_limit_reached:       LM, after a rejected step: λ > max_lambda
//    (LevenbergMarquardtPolicy::damping_limit_exceeded);
//  * max_iterations_reached:      before an iteration, when max_iterations have been done;
//  * wall_time_exhausted:         after an iteration, when the solve has run longer than
//    max_wall_time_seconds (if set).
// The other endings (an invalid initial point, a linear-solver failure, a non-finite Gauss–Newton
// step, a callback's request) are failures or requests, not rules, and are made where they happen.
#pragma once

#include <optional>
#include <string>

#include "ctopt/solver/solver_options.hpp"
#include "ctopt/solver/summary.hpp"

namespace ctopt::detail {

class LevenbergMarquardtPolicy;

/// How a solve ends: Summary::termination_reason and Summary::message.
struct Termination {
  TerminationReason reason = TerminationReason::kMaxIterations;  ///< the rule or failure
  std::string message;                                            ///< what fired, with its threshold
};

/// kGradientTolerance if gradient_max_norm ≤ options.gradient_tolerance.
std::optional<Termination> gradient_tolerance_reached(double gradient_max_norm, const SolverOptions& options);

/// kParameterTolerance if step_norm ≤ parameter_tolerance · (state_norm + parameter_tolerance),
/// state_norm = |x|₂ over the ambient values of the variable blocks.
std::optional<Termination> parameter_tolerance_reached(double step_norm, double state_norm,
                                                       const SolverOptions& options);

/// kFunctionTolerance if |old_cost − new_cost| ≤ function_tolerance · old_cost (an accepted step).
std::optional<Termination> function_tolerance_reached(double old_cost, double new_cost, const SolverOptions& options);

/// kDampingLimit if the policy's λ exceeds max_lambda (after a rejected step); `last_failure` is
/// appended to the message (" (last candidate: …)" / " (last: …)" or empty).
std::optional<Termination> damping_limit_reached(const LevenbergMarquardtPolicy& policy, const SolverOptions& options,
                                                 const std::string& last_failure);

/// kMaxIterations if `iterations` (done so far, not counting iteration 0) ≥ max_iterations.
std::optional<Termination> max_iterations_reached(int iterations, const SolverOptions& options);

/// kMaxWallTime if max_wall_time_seconds is set and elapsed_seconds exceeds it.
std::optional<Termination> wall_time_exhausted(double elapsed_seconds, const SolverOptions& options);

}  // namespace ctopt::detail
