// Time per LM iteration on 1 and 2 threads (SolverOptions::num_threads: parallel evaluation and
// assembly) for two configurations, and the check that the result does not depend on the thread
// count:
//   BM_Threads/0/<threads>  the Fig. 13 configuration at its target point: dynamics-based, sun + TAM,
//                           T = 0.2 h at 1 Hz, order 6, 2 s knots, 10 LM iterations per solve
//   BM_Threads/1/<threads>  the gyro-based problem (gyro + sun + TAM) over 1 h at 10 Hz, order 6,
//                           0.2 s knots (the default), 5 LM iterations per solve
// Counters as bench/spacecraft/solve_counters.hpp, plus bit_identical: 1 if the solve on <threads>
// threads gave exactly (bit for bit) the cost after every iteration and the final attitude vertices
// of a solve on 1 thread of the same case, else 0. The 1-thread reference solve runs once per case
// before the timed loop.
#include <cstring>

#include <benchmark/benchmark.h>

#include "spacecraft/fixed_iteration_solve.hpp"
#include "spacecraft/solve_counters.hpp"

namespace {

using namespace ctopt::bench;

BenchCase threads_case(int which) {
  BenchCase c;
  c.order = 6;
  if (which == 0) {
    c.sensors = {false, true, true};
    c.duration = 720.0;
    c.sensor_period = 1.0;
    c.knot_spacing = 2.0;
    c.accel_penalty = 1e6;
    c.lm_iterations = 10;
  } else {
    c.sensors = {true, true, true};
    c.duration = 3600.0;
    c.sensor_period = 0.1;
    c.knot_spacing = 0.0;  // the default: 0.2 s
    c.lm_iterations = 5;
  }
  return c;
}

/// True if both solves gave the same bits: every iteration's cost and the final vertices.
bool bit_identical(const SolveMeasurement& a, const SolveMeasurement& b) {
  return a.state_hash == b.state_hash && a.costs.size() == b.costs.size() &&
         (a.costs.empty() || std::memcmp(a.costs.data(), b.costs.data(), a.costs.size() * sizeof(double)) == 0);
}

void BM_Threads(benchmark::State& state) {
  const BenchCase c = threads_case(static_cast<int>(state.range(0)));
  const int threads = static_cast<int>(state.range(1));
  const PreparedCase data = prepare_case(c);
  const SolveMeasurement reference = solve_fixed_iterations(c, data, 1);
  SolveCounters counters;
  bool identical = true;
  for (auto _ : state) {
    const SolveMeasurement m = solve_fixed_iterations(c, data, threads);
    state.SetIterationTime(SolveCounters::seconds_per_iteration(m.summary));
    identical = identical && bit_identical(m, reference);
    counters.add(m);
  }
  counters.publish(state);
  state.counters["threads"] = threads;
  state.counters["bit_identical"] = identical ? 1.0 : 0.0;
}
BENCHMARK(BM_Threads)->Args({0, 1})->Args({0, 2})->UseManualTime()->Iterations(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Threads)->Args({1, 1})->Args({1, 2})->UseManualTime()->Iterations(2)->Unit(benchmark::kMillisecond);

}  // namespace
