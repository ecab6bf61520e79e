// The counters of bench/spacecraft/solve_counters.hpp.
#include "solve_counters.hpp"

#include <algorithm>

namespace ctopt::bench {

double SolveCounters::seconds_per_iteration(const Summary& s) {
  // Iterations 1 … N only: iteration 0 (first evaluation and assembly, symbolic analysis) is the
  // one-time set-up, reported as setup_ms.
  const double setup = s.iteration_log.empty() ? 0.0 : s.iteration_log.front().iteration_time_seconds;
  return (s.total_time_seconds - setup) / std::max(1, s.iterations);
}

void SolveCounters::add(const SolveMeasurement& m) {
  ++solves_;
  const Summary& s = m.summary;
  iterations_ += s.iterations;
  accepted_ += s.successful_iterations;
  total_ += s.total_time_seconds;
  eval_ += s.evaluation_time_seconds;
  assembly_ += s.assembly_time_seconds;
  linear_ += s.linear_solver_time_seconds;
  symbolic_ += s.symbolic_analysis_time_seconds;
  build_ += m.build_seconds;
  cpu_ += m.solve_cpu_seconds;
  if (!s.iteration_log.empty()) setup_ += s.iteration_log.front().iteration_time_seconds;
  for (std::size_t i = 1; i < s.iteration_log.size(); ++i) {
    const IterationSummary& it = s.iteration_log[i];
    (it.step_is_successful ? accepted_time_ : rejected_time_) += it.iteration_time_seconds;
    (it.step_is_successful ? accepted_count_ : rejected_count_) += 1;
  }
  last_ = m;
}

void SolveCounters::publish(benchmark::State& state) const {
  if (solves_ == 0) return;
  const double per_iter = 1e3 / std::max(1.0, iterations_);  // ms per iteration of the sums
  const double iter = total_ * per_iter, eval = eval_ * per_iter, assembly = assembly_ * per_iter,
               linear = linear_ * per_iter;
  auto& c = state.counters;
  c["iter_ms"] = iter;  // including the set-up share (total / iterations)
  c["steady_iter_ms"] = (total_ - setup_) * per_iter;  // iterations 1 … N only (the benchmark's Time)
  c["eval_ms"] = eval;
  c["assembly_ms"] = assembly;
  c["linear_ms"] = linear;
  c["cpu_iter_ms"] = cpu_ * per_iter;
  c["other_ms"] = iter - eval - assembly - linear;
  if (iter > 0) {
    c["eval_share"] = eval / iter;
    c["assembly_share"] = assembly / iter;
    c["linear_share"] = linear / iter;
  }
  c["symbolic_ms"] = 1e3 * symbolic_ / solves_;
  c["setup_ms"] = 1e3 * setup_ / solves_;
  c["build_ms"] = 1e3 * build_ / solves_;
  c["lm_iterations"] = iterations_ / solves_;
  c["lm_accepted"] = accepted_ / solves_;
  if (accepted_count_ > 0) c["accepted_iter_ms"] = 1e3 * accepted_time_ / accepted_count_;
  if (rejected_count_ > 0) c["rejected_iter_ms"] = 1e3 * rejected_time_ / rejected_count_;
  c["residual_blocks"] = last_.summary.num_residual_blocks;
  c["vertices"] = last_.control_vertices;
  c["tangent"] = last_.summary.num_tangent_variables;
  c["h_nonzeros"] = static_cast<double>(last_.summary.hessian_nonzeros);
  c["final_cost"] = last_.summary.final_cost;
}

}  // namespace ctopt::bench
