// Fig. 13 of the seed paper: time per solver iteration over the knot spacing, per spline order, for
// the dynamics-based problem (sun sensor + TAM, Section IV.B) over T = 0.2 h at 1 Hz (720 readings
// per sensor, seed 0, the default preset otherwise), on one thread.
//
// BM_Fig13/<order>/<segments>: knot spacing 720 s / segments. The segment counts are those of the
// paper's Fig. 12/13 axis (N = 115 … 8, spacings 6.26 … 90 s, the values of the fig12 preset) and
// N = 360 (2 s, the default spacing of Section IV.E; the target: order 6 under 2 ms per iteration).
// Orders 2 … 13 (the paper's Fig. 12/13 range; the dynamics form of order 2 is timed although it does
// not converge, Sec. V.B). Acceleration penalty 1e6 as in the fig12/fig13 presets.
//
// Each of the 5 benchmark iterations builds the problem from the same q-method initialization (not
// timed) and runs 10 LM iterations (bench/spacecraft/fixed_iteration_solve.hpp); the manual time is the
// solver's time for iterations 1 … 10 / 10 (iteration 0, the one-time set-up, is the setup_ms
// counter), so the reported Time is the time per iteration, and the counters split it into
// evaluation, assembly and linear solver (bench/spacecraft/solve_counters.hpp).
// BM_Fig13NoSegmentCache/<order>/<segments>: the same with per-segment caching off
// (EstimatorSettings::cache_segments = false), for orders 4, 6, 9 at 2 s and 24 s: what the cache
// saves per iteration (the results are bit-identical).
#include <benchmark/benchmark.h>

#include "spacecraft/fixed_iteration_solve.hpp"
#include "spacecraft/solve_counters.hpp"

namespace {

using namespace ctopt::bench;

constexpr double kDuration = 720.0;
constexpr int kIterations = 10;

BenchCase fig13_case(int order, int segments) {
  BenchCase c;
  c.sensors = {false, true, true};
  c.order = order;
  c.duration = kDuration;
  c.sensor_period = 1.0;
  c.knot_spacing = kDuration / segments;
  c.accel_penalty = 1e6;
  c.lm_iterations = kIterations;
  return c;
}

/// The simulation and initialization are the same for every order and spacing: done once.
const PreparedCase& fig13_data() {
  static const PreparedCase data = prepare_case(fig13_case(6, 360));
  return data;
}

/// BM_Fig13 (cached = true) and BM_Fig13NoSegmentCache (the same problem with
/// EstimatorSettings::cache_segments = false: what per-segment caching saves per iteration).
void fig13(benchmark::State& state, bool cached) {
  const BenchCase c = fig13_case(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  PreparedCase data = fig13_data();
  data.knot_spacing = c.knot_spacing;
  data.settings.cache_segments = cached;
  SolveCounters counters;
  for (auto _ : state) {
    const SolveMeasurement m = solve_fixed_iterations(c, data, 1);
    state.SetIterationTime(SolveCounters::seconds_per_iteration(m.summary));
    counters.add(m);
  }
  counters.publish(state);
  state.counters["knot_spacing_s"] = c.knot_spacing;
}

template <int FirstOrder, int LastOrder>
void fig13_args(benchmark::internal::Benchmark* b) {
  for (int order = FirstOrder; order <= LastOrder; ++order) {
    for (int segments : {360, 115, 90, 72, 60, 48, 40, 30, 24, 20, 16, 12, 10, 9, 8}) b->Args({order, segments});
  }
  b->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);
}
void BM_Fig13(benchmark::State& state) { fig13(state, true); }
void BM_Fig13NoSegmentCache(benchmark::State& state) { fig13(state, false); }

// Two registrations of 90 each (Google Benchmark warns about families of more than 100).
BENCHMARK(BM_Fig13)->Apply(fig13_args<2, 7>);
BENCHMARK(BM_Fig13)->Apply(fig13_args<8, 13>);
// Without the cache: orders 4, 6, 9 at 2 s and 24 s.
BENCHMARK(BM_Fig13NoSegmentCache)
    ->ArgsProduct({{4, 6, 9}, {360, 30}})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

}  // namespace
