#include "rank_check.hpp"

#include <cstdlib>
#include <vector>

#include "normal_equations.hpp"
#include "program.hpp"
#include "short_scientific.hpp"
#include "stopwatch.hpp"

namespace ctopt::detail {
namespace {

/// The report for a factor with positive pivots d: rcond = min_c d_c / H_cc and where it is.
void report_condition(Summary& summary, const SolverOptions& options, const Program& program,
                      const NormalEquations& normal, const std::vector<double>& pivots) {
  double rcond = 1.0;
  int worst = 0;
  for (int c = 0; c < program.num_tangent(); ++c) {
    const double h = normal.diagonal()[static_cast<std::size_t>(c)];
    const double ratio = h > 0.0 ? pivots[static_cast<std::size_t>(c)] / h : 0.0;
    if (ratio < rcond) {
      rcond = ratio;
      worst = c;
    }
  }
  summary.reciprocal_condition_estimate = rcond;
  if (rcond < options.rank_deficiency_threshold) {
    summary.rank_deficient = true;
    summary.rank_message = "H = J^T J at the returned point is numerically rank deficient: reciprocal condition "
                           "estimate " + short_scientific(rcond) + " < rank_deficiency_threshold = " +
                           short_scientific(options.rank_deficiency_threshold) + " at " +
                           program.describe_tangent_column(worst) + " (that direction is almost unobserved)";
  } else {
    summary.rank_message = "full rank: reciprocal condition estimate " + short_scientific(rcond) + " (smallest at " +
                           program.describe_tangent_column(worst) + ") >= rank_deficiency_threshold = " +
                           short_scientific(options.rank_deficiency_threshold);
  }
}

}  // namespace

std::string failing_pivot(const Program& program, const std::string& factorization_message) {
  const auto pos = factorization_message.find("column ");
  if (pos == std::string::npos) return {};
  const int col = std::atoi(factorization_message.c_str() + pos + 7);
  if (col < 0 || col >= program.num_tangent()) return {};
  return "; first failing pivot at " + program.describe_tangent_column(col);
}

void check_rank(Summary& summary, const SolverOptions& options, const Program& program, NormalEquations& normal,
                LinearSolver& linear_solver) {
  const auto t0 = Clock::now();
  const int n = program.num_tangent();
  normal.set_damped_diagonal(std::vector<double>(static_cast<std::size_t>(n), 0.0));
  std::string message;
  const FactorizationStatus status = linear_solver.factorize(normal.matrix(), &message);
  if (status == FactorizationStatus::kFailure) {
    summary.rank_message = "rank check not done: " + message;
  } else if (status == FactorizationStatus::kNotPositiveDefinite) {
    summary.rank_checked = true;
    summary.rank_deficient = true;
    summary.reciprocal_condition_estimate = 0.0;
    summary.rank_message = "H = J^T J at the returned point is singular (" + message + failing_pivot(program, message) +
                           "): a direction the residuals do not observe (gauge freedom, an unobserved block or "
                           "axis, a missing prior)";
  } else {
    summary.rank_checked = true;
    std::vector<double> pivots(static_cast<std::size_t>(n), 0.0);
    linear_solver.pivots(pivots.data());
    report_condition(summary, options, program, normal, pivots);
  }
  summary.linear_solver_time_seconds += seconds_since(t0);
}

}  // namespace ctopt::detail
