#include "ctopt/solver/summary.hpp"

#include <cstdio>
#include <string>

namespace ctopt {

const char* to_string(TerminationReason reason) {
  switch (reason) {
    case TerminationReason::kFunctionTolerance: return "FUNCTION_TOLERANCE";
    case TerminationReason::kParameterTolerance: return "PARAMETER_TOLERANCE";
    case TerminationReason::kGradientTolerance: return "GRADIENT_TOLERANCE";
    case TerminationReason::kNoVariables: return "NO_VARIABLES";
    case TerminationReason::kMaxIterations: return "MAX_ITERATIONS";
    case TerminationReason::kMaxWallTime: return "MAX_WALL_TIME";
    case TerminationReason::kUserRequested: return "USER_REQUESTED";
    case TerminationReason::kInvalidInitialPoint: return "INVALID_INITIAL_POINT";
    case TerminationReason::kNonFiniteStep: return "NON_FINITE_STEP";
    case TerminationReason::kLinearSolverFailure: return "LINEAR_SOLVER_FAILURE";
    case TerminationReason::kDampingLimit: return "DAMPING_LIMIT";
  }
  return "UNKNOWN";
}

bool is_converged(TerminationReason reason) {
  return reason == TerminationReason::kFunctionTolerance || reason == TerminationReason::kParameterTolerance ||
         reason == TerminationReason::kGradientTolerance || reason == TerminationReason::kNoVariables;
}

namespace {
std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}
}  // namespace

std::string Summary::brief_report() const {
  return "ctopt::solve: cost " + fmt("%.6e", initial_cost) + " -> " + fmt("%.6e", final_cost) + " in " +
         std::to_string(iterations) + " iterations (" + std::to_string(successful_iterations) + " accepted), " +
         to_string(termination_reason) + ", " + fmt("%.3g", total_time_seconds) + " s" +
         (rank_deficient ? ", RANK DEFICIENT: " + rank_message : std::string());
}

std::string Summary::full_report() const {
  std::string s;
  s += "ctopt solver report\n";
  s += "-------------------\n";
  s += "Parameter blocks      " + std::to_string(num_parameter_blocks) + " (" + std::to_string(num_variable_blocks) +
       " variable, " + std::to_string(num_tangent_variables) + " tangent variables)\n";
  s += "Residual blocks       " + std::to_string(num_residual_blocks) + " (" + std::to_string(num_residuals) +
       " residuals)\n";
  s += "Hessian nonzeros      " + std::to_string(hessian_nonzeros) + " (upper triangle)\n";
  s += "Linear solver         " + linear_solver + "\n";
  s += "Threads               " + std::to_string(num_threads) + "\n\n";
  s += "Cost:\n";
  s += "Initial               " + fmt("%.6e", initial_cost) + "\n";
  s += "Final                 " + fmt("%.6e", final_cost) + "\n";
  s += "Change                " + fmt("%.6e", initial_cost - final_cost) + "\n\n";
  s += "Iterations            " + std::to_string(iterations) + " (" + std::to_string(successful_iterations) +
       " successful, " + std::to_string(iterations - successful_iterations) + " unsuccessful)\n";
  s += "Non-finite candidates " + std::to_string(num_non_finite_steps) +
       (num_non_finite_steps > 0 ? " rejected (last: " + last_non_finite_message + ")" : std::string()) + "\n";
  s += "Rank check            " +
       (rank_checked ? std::string(rank_deficient ? "RANK DEFICIENT: " : "") + rank_message
                     : (rank_message.empty() ? std::string("not done") : rank_message)) +
       "\n\n";
  s += "Time (in seconds):\n";
  s += "  Residual + Jacobian evaluation  " + fmt("%.6f", evaluation_time_seconds) + "\n";
  s += "  Normal-equation assembly        " + fmt("%.6f", assembly_time_seconds) + "\n";
  s += "  Linear solver                   " + fmt("%.6f", linear_solver_time_seconds) + " (symbolic analysis " +
       fmt("%.6f", symbolic_analysis_time_seconds) + ")\n";
  s += "Total                             " + fmt("%.6f", total_time_seconds) + "\n\n";
  s += "Termination:          " + std::string(to_string(termination_reason)) + " (" + message + ")\n";
  return s;
}

}  // namespace ctopt
