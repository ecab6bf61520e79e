#include "termination.hpp"

#include <cmath>

#include "levenberg_marquardt_policy.hpp"
#include "short_scientific.hpp"

namespace ctopt::detail {

std::optional<Termination> gradient_tolerance_reached(double gradient_max_norm, const SolverOptions& options) {
  if (!(gradient_max_norm <= options.gradient_tolerance)) return std::nullopt;
  return Termination{TerminationReason::kGradientTolerance,
                     "Gradient tolerance reached: |gradient|_inf = " + short_scientific(gradient_max_norm) +
                         " <= gradient_tolerance = " + short_scientific(options.gradient_tolerance)};
}

std::optional<Termination> parameter_tolerance_reached(double step_norm, double state_norm,
                                                       const SolverOptions& options) {
  const double tolerance = options.parameter_tolerance;
  if (!(step_norm <= tolerance * (state_norm + tolerance))) return std::nullopt;
  return Termination{TerminationReason::kParameterTolerance,
                     "Parameter tolerance reached: |step| = " + short_scientific(step_norm) +
                         " <= parameter_tolerance * (|x| + parameter_tolerance) = " +
                         short_scientific(tolerance * (state_norm + tolerance)) +
                         " (parameter_tolerance = " + short_scientific(tolerance) + ")"};
}

std::optional<Termination> function_tolerance_reached(double old_cost, double new_cost, const SolverOptions& options) {
  if (!(std::abs(old_cost - new_cost) <= options.function_tolerance * old_cost)) return std::nullopt;
  return Termination{TerminationReason::kFunctionTolerance,
                     "Function tolerance reached: |cost change| / cost = " +
                         short_scientific(old_cost > 0 ? std::abs(old_cost - new_cost) / old_cost : 0.0) +
                         " <= function_tolerance = " + short_scientific(options.function_tolerance)};
}

std::optional<Termination> damping_limit_reached(const LevenbergMarquardtPolicy& policy, const SolverOptions& options,
                                                 const std::string& last_failure) {
  if (!policy.damping_limit_exceeded()) return std::nullopt;
  return Termination{TerminationReason::kDampingLimit,
                     "Levenberg-Marquardt: lambda = " + short_scientific(policy.lambda()) + " exceeded max_lambda = " +
                         short_scientific(options.max_lambda) + " without an acceptable step" + last_failure};
}

std::optional<Termination> max_iterations_reached(int iterations, const SolverOptions& options) {
  if (iterations < options.max_iterations) return std::nullopt;
  return Termination{TerminationReason::kMaxIterations,
                     "Maximum number of iterations reached: " + std::to_string(iterations) +
                         " (max_iterations = " + std::to_string(options.max_iterations) + ")"};
}

std::optional<Termination> wall_time_exhausted(double elapsed_seconds, const SolverOptions& options) {
  if (!options.max_wall_time_seconds || !(elapsed_seconds > *options.max_wall_time_seconds)) return std::nullopt;
  return Termination{TerminationReason::kMaxWallTime,
                     "Wall-time budget exhausted: " + short_scientific(elapsed_seconds) +
                         " s > max_wall_time_seconds = " + short_scientific(*options.max_wall_time_seconds)};
}

}  // namespace ctopt::detail
