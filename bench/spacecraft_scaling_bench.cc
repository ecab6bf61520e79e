// Scaling of the gyro-based problem (gyroscope + sun sensor + TAM, Section IV.A) with the length of
// the batch: order 6, T = 0.2, 0.5, 1, 2, 4, 8, 12, 24 h, all sensors at 1 Hz or at 10 Hz, the knot
// spacing of the default estimator (SplineEstimator::knot_spacing: twice the sensor period, i.e. 2 s
// or 0.2 s), seed 0, one thread.
//
// BM_Scaling/<T in s>/<rate in Hz>: one solve of 5 LM iterations (Iterations(1); the manual time is
// the time per LM iteration) with the counters of bench/spacecraft/solve_counters.hpp, plus
//   simulate_s, init_s        simulate() and the q-method sequence (not timed by the benchmark)
//   peak_rss_MB               VmHWM at the end (the peak of the whole benchmark: simulation, build,
//                             solve; reset at its start where the kernel allows it, see
//                             process_memory.hpp) — run ONE size per process for a clean figure:
//                             --benchmark_filter='BM_Scaling/86400/10/' (bench/run does)
//   rss_sim_MB, rss_build_MB, rss_setup_MB   VmRSS after simulation (truth still held), after the
//                             problem build, after iteration 0 of the solver (buffers, H, analysis)
//   heap_*_MB                 the heap bytes in use at the same points (exact, see process_memory.hpp),
//   heap_build_MB = heap after build − before build, heap_setup_MB = after iteration 0 − after build
//   truth_MB                  the 10 Hz ground truth the simulator kept (dropped before the build)
//   *_B_per_block             per-residual-block storage (bench/spacecraft/problem_storage.hpp):
//                             layout (the solver's tables, measured), normal (H, g, the chunk
//                             partials and reduction lists, measured), names, record (Problem's
//                             record, id lists, sqrt information) and the measured heap deltas per
//                             block of the build (heap_build_B_per_block) and of the solver's set-up
//                             (heap_setup_B_per_block).
#include <algorithm>

#include <benchmark/benchmark.h>

#include "spacecraft/fixed_iteration_solve.hpp"
#include "spacecraft/process_memory.hpp"
#include "spacecraft/solve_counters.hpp"

namespace {

using namespace ctopt::bench;

constexpr double kMB = 1e6;

void BM_Scaling(benchmark::State& state) {
  reset_peak_rss();
  const MemorySnapshot at_start = memory_snapshot();
  BenchCase c;
  c.sensors = {true, true, true};
  c.order = 6;
  c.duration = static_cast<double>(state.range(0));
  c.sensor_period = 1.0 / static_cast<double>(state.range(1));
  c.knot_spacing = 0.0;  // the default estimator's spacing
  c.lm_iterations = 5;
  const PreparedCase data = prepare_case(c);
  SolveCounters counters;
  SolveMeasurement m;
  for (auto _ : state) {
    m = solve_fixed_iterations(c, data, 1);
    state.SetIterationTime(SolveCounters::seconds_per_iteration(m.summary));
    counters.add(m);
  }
  const MemorySnapshot at_end = memory_snapshot();
  counters.publish(state);
  auto& k = state.counters;
  k["knot_spacing_s"] = data.knot_spacing;
  k["readings_per_sensor"] = static_cast<double>(data.data.readings.gyro.size());
  k["simulate_s"] = data.simulate_seconds;
  k["init_s"] = data.init_seconds;
  k["peak_rss_MB"] = at_end.peak_rss_bytes / kMB;
  k["rss_start_MB"] = at_start.rss_bytes / kMB;
  k["rss_sim_MB"] = data.after_simulation.rss_bytes / kMB;
  k["rss_build_MB"] = m.after_build.rss_bytes / kMB;
  k["rss_setup_MB"] = m.after_setup.rss_bytes / kMB;
  k["heap_sim_MB"] = data.after_simulation.heap_bytes / kMB;
  k["heap_before_build_MB"] = m.before_build.heap_bytes / kMB;
  k["heap_build_MB"] = (m.after_build.heap_bytes - m.before_build.heap_bytes) / kMB;
  k["heap_setup_MB"] = (m.after_setup.heap_bytes - m.after_build.heap_bytes) / kMB;
  k["truth_MB"] = data.truth_bytes / kMB;
  const ProblemStorage& s = m.storage;
  const double blocks = std::max<double>(1.0, static_cast<double>(s.residual_blocks));
  k["layout_B_per_block"] = s.program_layout_bytes / blocks;
  k["normal_B_per_block"] = s.normal_equations_bytes / blocks;
  k["names_B_per_block"] = s.name_heap_bytes / blocks;
  k["record_B_per_block"] = s.problem_record_bytes / blocks;
  k["heap_build_B_per_block"] = (m.after_build.heap_bytes - m.before_build.heap_bytes) / blocks;
  k["heap_setup_B_per_block"] = (m.after_setup.heap_bytes - m.after_build.heap_bytes) / blocks;
  k["layout_MB"] = s.program_layout_bytes / kMB;
  k["normal_MB"] = s.normal_equations_bytes / kMB;
  k["names_MB"] = s.name_heap_bytes / kMB;
  k["record_MB"] = s.problem_record_bytes / kMB;
}

void scaling_args(benchmark::internal::Benchmark* b) {
  for (int rate : {1, 10}) {
    for (int seconds : {720, 1800, 3600, 7200, 14400, 28800, 43200, 86400}) b->Args({seconds, rate});
  }
}
BENCHMARK(BM_Scaling)->Apply(scaling_args)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
