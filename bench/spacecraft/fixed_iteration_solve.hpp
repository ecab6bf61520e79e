// bench/spacecraft/fixed_iteration_solve.hpp — one spacecraft spline problem of Section IV solved
// for a fixed number of Levenberg–Marquardt iterations, with its build time, phase times and
// memory, for the spacecraft benchmarks (bench/spacecraft_*_bench.cc).
//
//     const BenchCase c{.sensors = {false, true, true}, .order = 6, .duration = 720.0,
//                       .sensor_period = 1.0, .knot_spacing = 2.0};
//     const PreparedCase data = prepare_case(c);            // simulate + q-method initialization
//     const SolveMeasurement m = solve_fixed_iterations(c, data, /*threads*/ 1);
//     m.summary.evaluation_time_seconds / m.summary.iterations  // s per iteration in evaluation
//
// prepare_case simulates seed c.seed with the paper's defaults (ctopt/spacecraft/simulation.hpp:
// 10 Hz truth, integration steps of at most 0.01 s) at the case's duration and sensor period, drops
// the ground truth (the benchmarks need no metric; its size is reported), builds the estimator
// settings as ctopt/experiments/spacecraft/experiment.hpp's estimator_settings does (sensors and acceleration
// penalty from the case; noise, model and prior mean from the simulation) and the q-method attitude
// sequence of Section IV.E (both cases have sun sensor and TAM, so no sub-batch solves). The knot
// spacing is c.knot_spacing, or with 0 SplineEstimator::knot_spacing's default (the sensor period
// at order 2, twice it otherwise).
//
// solve_fixed_iterations builds SplineAttitudeProblem<c.order> from that sequence (timed: knots,
// rough fit, every residual block) and runs ctopt::solve with the options of the spline estimator
// (Levenberg–Marquardt, identity damping, initial λ 1e-4, CHOLMOD) except: max_iterations =
// c.lm_iterations, every tolerance 0 (so all iterations run unless λ overflows), check_rank off,
// and the given thread count. Nothing is subtracted from the Summary's times: per-iteration figures
// are the Summary's totals (which include iteration 0: the first evaluation, the first assembly and
// the symbolic analysis) divided by Summary::iterations. Memory snapshots are taken after the build
// and in the solver's callback after iteration 0 (the two evaluation buffers, H and the analysis
// exist then). The process CPU time of the solve is measured too (on a loaded machine the wall
// times include waiting for a core; on one thread the CPU time does not). Errors:
// ctopt::InvalidArgument from the simulator or the problem for a bad case.
#pragma once

#include <cstdint>
#include <vector>

#include "ctopt/solver/summary.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/initialization.hpp"
#include "ctopt/spacecraft/simulation.hpp"
#include "ctopt/spacecraft/spline_problem.hpp"
#include "problem_storage.hpp"
#include "process_memory.hpp"

namespace ctopt::bench {

/// One benchmark configuration (see header).
struct BenchCase {
  spacecraft::SensorSet sensors{false, true, true};  ///< sensors used (sun and TAM required)
  int order = 6;                  ///< spline order O, 2 … 16
  double duration = 720.0;        ///< T, s
  double sensor_period = 1.0;     ///< s
  double knot_spacing = 0.0;      ///< s; 0 = SplineEstimator's default for the order
  double accel_penalty = 1e4;     ///< rough-fit acceleration penalty (Section III.G)
  int lm_iterations = 10;         ///< Levenberg–Marquardt iterations per solve
  std::uint64_t seed = 0;         ///< simulation seed
};

/// Simulated data and initial attitude sequence of a case (see header).
struct PreparedCase {
  spacecraft::SimulatedData data;          ///< the simulation, truth dropped
  spacecraft::EstimatorSettings settings;  ///< the estimator settings of the case
  spacecraft::AttitudeSequence init;       ///< q-method sequence (Section IV.E)
  double knot_spacing = 0.0;               ///< the spacing used, s
  double simulate_seconds = 0.0;           ///< wall time of simulate()
  double init_seconds = 0.0;               ///< wall time of the q-method sequence
  std::int64_t truth_bytes = 0;            ///< capacity of the dropped truth vector
  MemorySnapshot after_simulation;         ///< before the truth was dropped
};

/// The result of one fixed-iteration solve (see header).
struct SolveMeasurement {
  Summary summary;                         ///< the solver's summary (times, iterations, cost)
  double build_seconds = 0.0;              ///< wall time of the SplineAttitudeProblem constructor
  double solve_cpu_seconds = 0.0;          ///< CPU time of the process (all threads) during solve()
  spacecraft::SplineProblemTerms terms;    ///< residual blocks per term
  int control_vertices = 0;                ///< attitude-spline control vertices K
  ProblemStorage storage;                  ///< counted per-block storage of the built problem
  MemorySnapshot before_build;             ///< just before the problem is built
  MemorySnapshot after_build;              ///< just after
  MemorySnapshot after_setup;              ///< in the callback after iteration 0
  MemorySnapshot at_end;                   ///< after solve returned (problem still alive)
  std::uint64_t state_hash = 0;            ///< FNV-1a of the bits of every final attitude vertex
  std::vector<double> costs;               ///< cost after every iteration (iteration_log order)
};

/// Simulates and initializes `c` (see header).
PreparedCase prepare_case(const BenchCase& c);

/// Builds the problem of `c` on `prepared` and solves it for c.lm_iterations iterations on
/// `threads` threads (see header).
SolveMeasurement solve_fixed_iterations(const BenchCase& c, const PreparedCase& prepared, int threads);

}  // namespace ctopt::bench
