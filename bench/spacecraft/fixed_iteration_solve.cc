// The fixed-iteration solve of bench/spacecraft/fixed_iteration_solve.hpp.
#include "fixed_iteration_solve.hpp"

#include <chrono>
#include <ctime>
#include <cstring>
#include <utility>

#include "ctopt/core/error.hpp"
#include "ctopt/solver/solver_options.hpp"
#include "ctopt/spacecraft/spline_estimator.hpp"
#include "ctopt/spline/order_dispatch.hpp"

namespace ctopt::bench {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// CPU time of the process, all threads, s.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// FNV-1a over the bits of every coefficient of every vertex.
template <class Vertices>
std::uint64_t hash_vertices(const Vertices& vertices) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& v : vertices) {
    for (int i = 0; i < v.coeffs().size(); ++i) {
      std::uint64_t bits = 0;
      const double x = v.coeffs()[i];
      std::memcpy(&bits, &x, sizeof bits);
      for (int b = 0; b < 8; ++b) {
        h ^= (bits >> (8 * b)) & 0xffu;
        h *= 1099511628211ull;
      }
    }
  }
  return h;
}

}  // namespace

PreparedCase prepare_case(const BenchCase& c) {
  if (!c.sensors.sun || !c.sensors.tam) {
    throw InvalidArgument("BenchCase.sensors: the benchmarks initialize by the q-method, expected sun sensor and TAM");
  }
  PreparedCase p;
  spacecraft::SimulationConfig config;
  config.duration = c.duration;
  config.sensor_period = c.sensor_period;
  auto t0 = Clock::now();
  p.data = spacecraft::simulate(config, c.seed);
  p.simulate_seconds = seconds_since(t0);
  p.after_simulation = memory_snapshot();
  p.truth_bytes = static_cast<std::int64_t>(p.data.truth.capacity() * sizeof(spacecraft::TruthSample));
  std::vector<spacecraft::TruthSample>().swap(p.data.truth);

  spacecraft::EstimatorSettings& s = p.settings;
  s.sensors = c.sensors;
  s.accel_penalty = c.accel_penalty;
  s.noise = p.data.noise;
  s.model = p.data.config.model;
  s.prior_attitude_mean = p.data.prior_attitude_mean;
  s.knot_spacing = c.knot_spacing;
  p.knot_spacing = *spacecraft::SplineEstimator(c.order).knot_spacing(s, p.data.readings.sensor_period);

  t0 = Clock::now();
  p.init = spacecraft::qmethod_sequence(p.data.readings, s.noise, p.data.readings.duration);
  p.init_seconds = seconds_since(t0);
  return p;
}

SolveMeasurement solve_fixed_iterations(const BenchCase& c, const PreparedCase& prepared, int threads) {
  SolverOptions options;
  options.damping = Damping::kIdentity;  // as the spline estimator (src/estimator.cc)
  options.max_iterations = c.lm_iterations;
  options.function_tolerance = options.parameter_tolerance = options.gradient_tolerance = 0.0;
  options.check_rank = false;
  options.num_threads = threads;

  SolveMeasurement m;
  options.callbacks.push_back([&m](const IterationSummary& it) {
    if (it.iteration == 0) m.after_setup = memory_snapshot();
    return CallbackReturn::kContinue;
  });
  const spacecraft::SplineGrid grid{prepared.data.readings.duration, prepared.knot_spacing};
  dispatch_order(c.order, [&](auto order_constant) {
    constexpr int O = decltype(order_constant)::value;
    m.before_build = memory_snapshot();
    const auto t0 = Clock::now();
    spacecraft::SplineAttitudeProblem<O> problem(prepared.data.readings, prepared.settings, grid,
                                                 prepared.init.times, prepared.init.attitudes);
    m.build_seconds = seconds_since(t0);
    m.after_build = memory_snapshot();
    m.terms = problem.terms();
    m.storage = problem_storage(problem.problem());
    const double cpu0 = process_cpu_seconds();
    m.summary = problem.solve(options);
    m.solve_cpu_seconds = process_cpu_seconds() - cpu0;
    m.at_end = memory_snapshot();
    const auto attitude = problem.attitude();
    m.control_vertices = attitude.num_control_vertices();
    m.state_hash = hash_vertices(attitude.control_vertices());
  });
  for (const IterationSummary& it : m.summary.iteration_log) m.costs.push_back(it.cost);
  return m;
}

}  // namespace ctopt::bench
