// estimate_orientation (ctopt/imu/estimator.hpp) with ImuSettings::consumer_mems() on synthetic
// recordings (ctopt/imu/simulation.hpp): BM_EstimateOrientation/<duration s>/<rate Hz>. The
// recording is generated outside the timed region; counters: samples, windows, LM iterations, and
// the RMS / max orientation error during motion (degrees). The 1 h / 200 Hz case is the run-time
// requirement of docs/IMU.md (run it with --benchmark_filter=3600).
#include <algorithm>
#include <cmath>
#include <numbers>

#include <benchmark/benchmark.h>

#include "ctopt/imu/estimator.hpp"
#include "ctopt/imu/simulation.hpp"

namespace {

using namespace ctopt;
using namespace ctopt::imu;

void BM_EstimateOrientation(benchmark::State& state) {
  SimulationSettings cfg;
  cfg.duration = static_cast<double>(state.range(0));
  cfg.rate = static_cast<double>(state.range(1));
  const SimulatedRecording sim = simulate_recording(cfg);
  const ImuSettings settings = ImuSettings::consumer_mems();
  OrientationEstimate est;
  for (auto _ : state) {
    est = estimate_orientation(sim.recording, settings);
    benchmark::DoNotOptimize(est.attitude.data());
  }
  double sum = 0.0, max = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < sim.truth.size(); ++k) {
    if (!sim.in_motion[k]) continue;
    const double e = (est.attitude[k] * sim.truth[k].inverse()).rotation_angle() * 180.0 / std::numbers::pi;
    sum += e * e;
    max = std::max(max, e);
    ++count;
  }
  state.counters["samples"] = static_cast<double>(sim.recording.size());
  state.counters["windows"] = est.windows;
  state.counters["iterations"] = est.iterations;
  state.counters["rms_deg"] = count > 0 ? std::sqrt(sum / count) : 0.0;
  state.counters["max_deg"] = max;
}
BENCHMARK(BM_EstimateOrientation)->Args({180, 100})->Args({3600, 200})->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
