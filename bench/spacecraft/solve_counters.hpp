// bench/spacecraft/solve_counters.hpp — the Google Benchmark counters of the spacecraft benchmarks,
// from the fixed-iteration solves of one benchmark run (bench/spacecraft/fixed_iteration_solve.hpp).
//
//     SolveCounters counters;
//     for (auto _ : state) { const SolveMeasurement m = ...; counters.add(m); state.SetIterationTime(...); }
//     counters.publish(state);
//
// The benchmark's Time is steady_iter_ms: (total − iteration 0) / iterations, iteration 0 being the
// one-time set-up (setup_ms). Per LM iteration, averaged over the solves (milliseconds): iter_ms (Summary::total_time_seconds /
// iterations, the figure of Fig. 13), eval_ms, assembly_ms, linear_ms (analysis + factorization +
// solve; the analysis is included, nothing is subtracted), other_ms = iter − the three (setting up
// the solver's layout, applying steps, bookkeeping); the same as shares of iter_ms (eval_share, …);
// cpu_iter_ms (process CPU time of the solve / iterations, all threads; on one thread the figure to
// trust when the machine is loaded, as the wall times then include waiting for a core). Per solve:
// setup_ms (the wall time of iteration 0: the solver's layout, the first evaluation and assembly,
// the symbolic analysis; part of the total), symbolic_ms (the one-time analysis, part of linear_ms
// and of setup_ms), build_ms (the problem constructor), lm_iterations and lm_accepted (LM
// iterations, accepted steps), accepted_iter_ms and rejected_iter_ms (the mean wall time of the
// accepted and of the rejected iterations among 1 … N, from the iteration log: an accepted
// iteration evaluates the Jacobians and assembles H, a rejected one after a rejection only the
// cost, so these two compare sizes whose solves accept different numbers of steps). Sizes: residual_blocks, vertices (attitude control vertices), tangent
// (unknowns), h_nonzeros; final_cost of the last solve.
#pragma once

#include <benchmark/benchmark.h>

#include "fixed_iteration_solve.hpp"

namespace ctopt::bench {

/// Sums of the figures of several solves of one benchmark (see header).
class SolveCounters {
 public:
  /// Adds one solve.
  void add(const SolveMeasurement& m);
  /// Writes the counters (see header) into state.counters; nothing if no solve was added.
  void publish(benchmark::State& state) const;
  /// Seconds per LM iteration of one solve, iterations 1 … N: (total_time_seconds − iteration 0) / iterations.
  static double seconds_per_iteration(const Summary& s);

 private:
  int solves_ = 0;
  double iterations_ = 0, accepted_ = 0, total_ = 0, eval_ = 0, assembly_ = 0, linear_ = 0;
  double symbolic_ = 0, setup_ = 0, build_ = 0, cpu_ = 0;
  double accepted_time_ = 0, accepted_count_ = 0, rejected_time_ = 0, rejected_count_ = 0;
  SolveMeasurement last_;
};

}  // namespace ctopt::bench
