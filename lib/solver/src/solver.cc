#include "ctopt/solver/solver.hpp"

#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "minimizer.hpp"

namespace ctopt {
namespace {

void check_option(bool ok, const std::string& name, double value, const char* expected) {
  if (!ok) {
    throw InvalidArgument("SolverOptions: " + name + " = " + format_double(value) + " is invalid, expected " + expected);
  }
}

void validate(const SolverOptions& o) {
  check_option(o.max_iterations >= 0, "max_iterations", o.max_iterations, ">= 0");
  check_option(std::isfinite(o.function_tolerance) && o.function_tolerance >= 0, "function_tolerance",
               o.function_tolerance, "finite and >= 0");
  check_option(std::isfinite(o.parameter_tolerance) && o.parameter_tolerance >= 0, "parameter_tolerance",
               o.parameter_tolerance, "finite and >= 0");
  check_option(std::isfinite(o.gradient_tolerance) && o.gradient_tolerance >= 0, "gradient_tolerance",
               o.gradient_tolerance, "finite and >= 0");
  if (o.max_wall_time_seconds) {
    check_option(std::isfinite(*o.max_wall_time_seconds) && *o.max_wall_time_seconds > 0, "max_wall_time_seconds",
                 *o.max_wall_time_seconds, "finite and > 0");
  }
  check_option(std::isfinite(o.initial_lambda) && o.initial_lambda > 0, "initial_lambda", o.initial_lambda,
               "finite and > 0");
  check_option(o.max_lambda > o.initial_lambda, "max_lambda", o.max_lambda, "> initial_lambda");
  check_option(std::isfinite(o.min_relative_decrease) && o.min_relative_decrease >= 0 && o.min_relative_decrease < 1,
               "min_relative_decrease", o.min_relative_decrease, "in [0, 1)");
  check_option(std::isfinite(o.min_diagonal) && o.min_diagonal > 0, "min_diagonal", o.min_diagonal, "finite and > 0");
  check_option(o.max_diagonal >= o.min_diagonal, "max_diagonal", o.max_diagonal, ">= min_diagonal");
  check_option(o.num_threads >= 1, "num_threads", o.num_threads, ">= 1");
  check_option(std::isfinite(o.rank_deficiency_threshold) && o.rank_deficiency_threshold >= 0 &&
                   o.rank_deficiency_threshold < 1,
               "rank_deficiency_threshold", o.rank_deficiency_threshold, "in [0, 1)");
}

}  // namespace

Summary solve(Problem& problem, const SolverOptions& options) {
  const auto start = detail::Clock::now();
  validate(options);
  problem.check_parameters_finite();
  return detail::Minimizer(problem, options, start).minimize();
}

}  // namespace ctopt
