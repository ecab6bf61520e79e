#include "iteration_log.hpp"

#include <cstdio>

namespace ctopt::detail {
namespace {

/// "" for iteration 0 and an accepted step, else why the step was not accepted.
const char* step_note(const IterationSummary& it) {
  if (it.iteration == 0 || it.step_is_successful) return "";
  if (it.linear_solver_failed) return "  (not PD)";
  if (it.step_is_non_finite) return "  (non-finite, rejected)";
  return "  (rejected)";
}

}  // namespace

void write_log_header(std::ostream& os) {
  os << "iter      cost      cost_change  |gradient|   |step|     lambda    iter_time  total_time\n";
}

void write_log_line(std::ostream& os, const IterationSummary& it) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%4d % 14.6e  % 10.2e  % 10.2e  % 9.2e  % 9.2e  % 9.2e  % 10.2e%s\n", it.iteration,
                it.cost, it.cost_change, it.gradient_max_norm, it.step_norm, it.lambda, it.iteration_time_seconds,
                it.cumulative_time_seconds, step_note(it));
  os << buf;
}

}  // namespace ctopt::detail
