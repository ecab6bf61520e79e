// ceres_bench — ctopt and Ceres Solver side by side on the two spacecraft problems of
// docs/SPACECRAFT.md, from the same initial state, at spline orders 2, 4, 6 and 9.
//
//     build/h/bench/ceres_bench [--benchmark_out=ceres.json --benchmark_out_format=json]
//                               [--ceres_bench_repetitions=N] [--ceres_bench_skip_check]
//                               [--ceres_bench_start=prior]
//
// Problems: preset_config("default") (T = 0.2 h, 1 Hz sensors, 2 s knots for orders > 2, 1 s for
// order 2), simulate(..., seed 0):
//   gyro      sensors gyro, sun, TAM:  J_y + J_ω + J_b (Simpson) + attitude and bias priors;
//   dynamics  sensors sun, TAM:        J_y + J_d (Simpson) + attitude prior.
// ctopt: SplineAttitudeProblem<O> built as SplineEstimator builds it (effective knot spacing of
// estimator_settings, q-method initialization sequence, rough fit). Ceres: the same objective built
// from the ctopt problem's knots, readings, weights and *initial vertices* (bench/ceres/
// ceres_problem.hpp, ceres_functors.hpp): one AutoDiffCostFunction per reading and per quadrature
// node, S3LeftManifold on the quaternion blocks, SPARSE_NORMAL_CHOLESKY on SuiteSparse, one thread.
//
// Damping matched: ctopt's Levenberg–Marquardt with Damping::kIdentity (what the spacecraft
// estimators use) and λ₀ = 1e-4; Ceres' LEVENBERG_MARQUARDT with jacobi_scaling = false,
// min_lm_diagonal = max_lm_diagonal = 1 (so D = 1 and λ = 1/radius) and initial radius 1e4. Both
// update λ (radius) by the same rule (Nielsen: ×max(1/3, 1 − (2ρ − 1)³) on success, ×ν, ν ← 2ν on
// failure) and both accept a step when ρ > 0, so the two runs follow the same iterates up to
// round-off — the costs after the timed iterations are printed side by side.
//
// Output, in this order:
//  1. the correctness check: S3LeftManifold's invariants (check_manifold), then per case the
//     initial cost of both (same formula at the same point), cost after the
//     timed iterations, and the cost of both solved to convergence (ctopt's default tolerances,
//     at most 100 iterations) with |F_ceres − F_ctopt| / F_ctopt;
//  2. Google Benchmark, one benchmark per (problem, order, library), each repetition a solve of
//     kTimedIterations iterations from the initial state (manual time = the solver's total time),
//     with counters eval_ms (per residual + Jacobian evaluation), solve_ms (per linear solve),
//     solve_steady_ms (per linear solve without the one-time costs, see Timing::solve_steady_ms),
//     iter_ms (per accepted iteration), rejected_iter_ms (per rejected iteration), accepted,
//     res_ms (Ceres: per residual-only evaluation), cost (final), iterations; each time the minimum
//     over the repetitions (the machine may be shared);
//  3. a table of the per-evaluation, per-solve and per-iteration times and the ratios ceres/ctopt.
// The exit status is 1 if the correctness check fails (see check_case).
//
// Definitions: ctopt eval = Summary::evaluation_time_seconds / (iterations + 1) (the evaluation
// part of its passes over the residual blocks: residuals and Jacobians at the start and at every
// candidate after an accepted step; after a rejected step residuals alone, then Jacobians in a
// second pass if the candidate is accepted); ctopt solve = (assembly_time_seconds +
// linear_solver_time_seconds) / iterations (assembly of H and g: the accumulation of each chunk's
// JᵀJ into its partials, fused with the evaluation, their reduction, the one-time build of the
// structure; the one-time symbolic analysis, factorization and solve); Ceres eval =
// jacobian_evaluation_time / num_jacobian_evaluations (residuals + Jacobians; Ceres evaluates the
// Jacobian at the start and at every accepted point, and residuals alone at every candidate:
// residual_evaluation_time, counter res_ms); Ceres solve = linear_solver_time / iterations (forming
// JᵀJ, its symbolic analysis in the first solve, factorization, solve). steady = the same without
// the one-time parts, from the difference of an N-iteration and a 1-iteration run. iter = the mean
// wall time of the accepted iterations among 1 … N of each solver's iteration log, rej that of the
// rejected ones (ctopt: factorization, solve, the candidate's evaluation as above, the reduction
// of H and g if accepted; Ceres: forming JᵀJ, factorization, solve, residual evaluation at the
// candidate, Jacobian evaluation if accepted). From the q-method start the default problems reach
// their cost floor in 3 (order 2: 4) iterations; the remaining iterations of N = 5 are rejected
// steps at round-off level, which Ceres does without a Jacobian evaluation, and ctopt too from the
// second rejection in a row on — hence the two columns. cpu = the process CPU time per
// iteration without the one-time costs, (cpu(N) − cpu(1)) / (N − 1) of whole solves: the measure
// that does not grow when other processes share the cores (every wall time above does).
// With --ceres_bench_start=prior both start from the prior mean (120° off): more iterations do work.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include "ceres_problem.hpp"
#include "s3_left_manifold.hpp"
#include "ctopt/experiments/spacecraft/experiment.hpp"
#include "ctopt/experiments/spacecraft/presets.hpp"
#include "ctopt/solver/solver.hpp"
#include "ctopt/spacecraft/initialization.hpp"
#include "ctopt/spacecraft/simulation.hpp"
#include "ctopt/spacecraft/spline_estimator.hpp"
#include "ctopt/spacecraft/spline_problem.hpp"

namespace {

using namespace ctopt;
using namespace ctopt::spacecraft;
using ctopt::bench::CeresSplineProblem;
using ctopt::bench::SideBySideProblem;

constexpr int kTimedIterations = 5;  ///< LM iterations per timed solve
int repetitions = 5;                 ///< timed solves per benchmark (--ceres_bench_repetitions=N)
constexpr std::uint64_t kSeed = 0;   ///< the simulated run
constexpr int kOrders[] = {2, 4, 6, 9};
/// Start from the prior mean, constant (InitialGuess::kConstantAtPrior, Fig. 14), instead of the
/// q-method sequence (--ceres_bench_start=prior): more of the timed iterations do work (seed 0: all
/// 5 accepted in the dynamics form at orders ≥ 4, 3 accepted and 2 rejected LM steps in the gyro form).
bool start_at_prior = false;

/// The two problem forms.
enum class Form { kGyro, kDynamics };
const char* form_name(Form f) { return f == Form::kGyro ? "gyro" : "dynamics"; }

/// ctopt's problem of one order behind a small interface (the order is a template argument).
class CtoptSide {
 public:
  virtual ~CtoptSide() = default;
  /// Solves from the current vertices.
  virtual Summary solve(const SolverOptions& options) = 0;
  /// Restores the initial vertices.
  virtual void reset() = 0;
};

/// CtoptSide for order O: SplineAttitudeProblem<O> and a copy of its initial vertices.
template <int O>
class CtoptSideOrder final : public CtoptSide {
 public:
  /// Builds the problem (rough fit of `init`) and keeps its initial vertices.
  CtoptSideOrder(const SensorReadings& readings, const EstimatorSettings& settings, SplineGrid grid,
                 const AttitudeSequence& init)
      : problem_(readings, settings, grid, init.times, init.attitudes) {
    for (double* v : problem_.attitude_variables().vertices()) q0_.insert(q0_.end(), v, v + 4);
    for (double* v : problem_.bias_variables().vertices()) b0_.insert(b0_.end(), v, v + 3);
  }
  /// Solves from the current vertices.
  Summary solve(const SolverOptions& options) override { return problem_.solve(options); }
  /// Restores the initial vertices.
  void reset() override {
    const auto& q = problem_.attitude_variables().vertices();
    const auto& b = problem_.bias_variables().vertices();
    for (std::size_t k = 0; k < q.size(); ++k) std::copy_n(q0_.data() + 4 * k, 4, q[k]);
    for (std::size_t k = 0; k < b.size(); ++k) std::copy_n(b0_.data() + 3 * k, 3, b[k]);
  }
  /// The ctopt problem.
  const SplineAttitudeProblem<O>& problem() const { return problem_; }
  /// Initial attitude vertices, K × 4 [x, y, z, w].
  const std::vector<double>& q0() const { return q0_; }
  /// Initial bias vertices, K × 3.
  const std::vector<double>& b0() const { return b0_; }

 private:
  SplineAttitudeProblem<O> problem_;
  std::vector<double> q0_, b0_;
};

/// One (problem, order): both libraries' problems from the same initial state.
struct Case {
  Form form = Form::kGyro;
  int order = 0;
  std::unique_ptr<CtoptSide> ctopt;
  std::unique_ptr<SideBySideProblem> spec;
  std::unique_ptr<CeresSplineProblem> ceres;
  int ctopt_residual_blocks = 0;
  int num_vertices = 0;
};

/// The simulated data and settings of one form.
struct FormData {
  ExperimentConfig config;
  SimulatedData data;
};

FormData make_form_data(Form form) {
  FormData f{preset_config("default"), {}};
  if (form == Form::kDynamics) f.config.sensors = SensorSet{false, true, true};
  f.data = simulate(simulation_config(f.config), kSeed);
  return f;
}

template <int O>
Case make_case(Form form, const FormData& f) {
  EstimatorSettings settings = estimator_settings(f.config, f.data);
  // The spline grid needs the spacing itself: the order's default where the configuration says 0.
  settings.knot_spacing = *SplineEstimator(O).knot_spacing(settings, f.data.readings.sensor_period);
  const SensorReadings& readings = f.data.readings;
  const double T = readings.duration;
  // Both forms use the sun sensor and the TAM: the q-method sequence (Section IV.E, strategy 1), or
  // with --ceres_bench_start=prior the prior mean at every reading time (as SplineEstimator does for
  // InitialGuess::kConstantAtPrior).
  const AttitudeSequence init =
      start_at_prior ? constant_sequence(bearing_times(readings, settings.sensors, T), settings.prior_attitude_mean)
                     : qmethod_sequence(readings, settings.noise, T);
  auto side = std::make_unique<CtoptSideOrder<O>>(readings, settings, SplineGrid{T, settings.knot_spacing}, init);
  const SplineAttitudeProblem<O>& p = side->problem();
  Case c;
  c.form = form;
  c.order = O;
  c.spec = std::make_unique<SideBySideProblem>(bench::make_side_by_side(
      readings, settings, p.knots(), T, p.attitude().value(0.0), side->q0(), side->b0()));
  const SplineProblemTerms& t = p.terms();
  c.ctopt_residual_blocks = t.bearing + t.gyro + t.bias_rate + t.dynamics + t.priors;
  c.num_vertices = p.knots().num_control_vertices();
  const int nodes = static_cast<int>(c.spec->nodes.size());
  if ((p.gyro_based() ? t.bias_rate : t.dynamics) != nodes || t.bearing != static_cast<int>(c.spec->bearings.size()) ||
      t.gyro != static_cast<int>(c.spec->gyro.size())) {
    throw InvalidArgument("ceres_bench: the Ceres problem's terms differ from ctopt's (" +
                          std::to_string(nodes) + " quadrature nodes, " + std::to_string(c.spec->bearings.size()) +
                          " bearings, " + std::to_string(c.spec->gyro.size()) + " gyro readings)");
  }
  c.ceres = bench::build_ceres_problem(O, *c.spec);
  c.ctopt = std::move(side);
  return c;
}

Case make_case(Form form, int order, const FormData& f) {
  switch (order) {
    case 2: return make_case<2>(form, f);
    case 4: return make_case<4>(form, f);
    case 6: return make_case<6>(form, f);
    case 9: return make_case<9>(form, f);
    default: throw InvalidArgument("ceres_bench: order " + std::to_string(order) + ", expected 2, 4, 6 or 9");
  }
}

/// ctopt's options: the spacecraft estimators' LM (identity damping, λ₀ = 1e-4), one thread; with
/// `converge` ctopt's default tolerances and 100 iterations, else exactly `iterations` iterations.
SolverOptions ctopt_options(bool converge, int iterations) {
  SolverOptions o;
  o.algorithm = Algorithm::kLevenbergMarquardt;
  o.damping = Damping::kIdentity;
  o.initial_lambda = 1e-4;
  o.num_threads = 1;
  o.check_rank = false;
  o.max_iterations = iterations;
  if (!converge) {
    o.function_tolerance = 0.0;
    o.parameter_tolerance = 0.0;
    o.gradient_tolerance = 0.0;
  }
  return o;
}

/// Ceres' options matching ctopt_options (see the header comment for the damping match).
ceres::Solver::Options ceres_options(bool converge, int iterations) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  o.num_threads = 1;
  o.max_num_iterations = iterations;
  o.minimizer_progress_to_stdout = false;
  o.logging_type = ceres::SILENT;
  // D = 1, λ = 1/radius: Levenberg's identity damping with λ₀ = 1e-4, accept when ρ > 0.
  o.jacobi_scaling = false;
  o.min_lm_diagonal = 1.0;
  o.max_lm_diagonal = 1.0;
  o.initial_trust_region_radius = 1e4;
  o.min_relative_decrease = 0.0;
  if (converge) {
    o.function_tolerance = 1e-10;
    o.parameter_tolerance = 1e-10;
    o.gradient_tolerance = 1e-12;
  } else {
    o.function_tolerance = 0.0;
    o.parameter_tolerance = 0.0;
    o.gradient_tolerance = 0.0;
  }
  return o;
}

/// Per-iteration times of one solve, ms, and its outcome.
struct Timing {
  double eval_ms = 0.0;      ///< per residual + Jacobian evaluation
  double residual_ms = 0.0;  ///< Ceres: per residual-only evaluation (0 for ctopt)
  double solve_ms = 0.0;     ///< per linear solve
  double solve_total_ms = 0.0;  ///< all linear solves (ctopt: with the assemblies of H and g)
  /// Per linear solve without the one-time costs: (solve_total(N) − solve_total(1)) / (N − 1) from
  /// runs of N = kTimedIterations and of 1 iteration, each the minimum over the repetitions (set by
  /// bench_case only).
  double solve_steady_ms = 0.0;
  double iter_ms = 0.0;      ///< per accepted iteration (mean over the accepted ones of 1 … N)
  double rejected_iter_ms = 0.0;  ///< per rejected iteration (mean over the rejected ones; 0 if none)
  int accepted = 0;          ///< accepted iterations
  double all_iter_ms = 0.0;  ///< per iteration, mean over all iterations 1 … N
  double cpu_ms = 0.0;       ///< process CPU time of the whole solve (set by run_ctopt / run_ceres)
  /// CPU time per iteration without the one-time costs: (cpu(N) − cpu(1)) / (N − 1), each the
  /// minimum over the repetitions (set by bench_case only). Unlike the wall times it does not grow
  /// when other processes share the cores.
  double cpu_iter_ms = 0.0;
  double total_ms = 0.0;     ///< the solver's total time
  double cost = 0.0;         ///< final cost
  int iterations = 0;        ///< iterations performed
};

/// Mean wall time of the accepted and of the rejected iterations of one solve.
struct IterationMeans {
  double accepted_seconds = 0.0, rejected_seconds = 0.0;
  int accepted = 0, rejected = 0;
  void add(bool successful, double seconds) {
    (successful ? accepted_seconds : rejected_seconds) += seconds;
    ++(successful ? accepted : rejected);
  }
  void store(Timing& t) const {
    t.iter_ms = accepted > 0 ? 1e3 * accepted_seconds / accepted : 0.0;
    t.rejected_iter_ms = rejected > 0 ? 1e3 * rejected_seconds / rejected : 0.0;
    t.accepted = accepted;
    t.all_iter_ms = accepted + rejected > 0 ? 1e3 * (accepted_seconds + rejected_seconds) / (accepted + rejected) : 0.0;
  }
};

Timing ctopt_timing(const Summary& s) {
  Timing t;
  const int n = std::max(1, s.iterations);
  t.eval_ms = 1e3 * s.evaluation_time_seconds / (s.iterations + 1);
  t.solve_total_ms = 1e3 * (s.assembly_time_seconds + s.linear_solver_time_seconds);
  t.solve_ms = t.solve_total_ms / n;
  IterationMeans means;
  for (const IterationSummary& it : s.iteration_log) {
    if (it.iteration > 0) means.add(it.step_is_successful, it.iteration_time_seconds);
  }
  means.store(t);
  t.total_ms = 1e3 * s.total_time_seconds;
  t.cost = s.final_cost;
  t.iterations = s.iterations;
  return t;
}

Timing ceres_timing(const ceres::Solver::Summary& s) {
  Timing t;
  // Ceres counts iteration 0 (the initial evaluation) among num_successful_steps: the iterations
  // performed are the entries 1 … N of its iteration log.
  int iterations = 0;
  for (const ceres::IterationSummary& it : s.iterations) iterations += it.iteration > 0 ? 1 : 0;
  t.eval_ms = 1e3 * s.jacobian_evaluation_time_in_seconds / std::max(1, s.num_jacobian_evaluations);
  t.residual_ms = 1e3 * s.residual_evaluation_time_in_seconds / std::max(1, s.num_residual_evaluations);
  t.solve_total_ms = 1e3 * s.linear_solver_time_in_seconds;
  t.solve_ms = t.solve_total_ms / std::max(1, iterations);
  IterationMeans means;
  for (const ceres::IterationSummary& it : s.iterations) {
    if (it.iteration > 0) means.add(it.step_is_successful, it.iteration_time_in_seconds);
  }
  means.store(t);
  t.total_ms = 1e3 * s.total_time_in_seconds;
  t.cost = s.final_cost;
  t.iterations = iterations;
  return t;
}

/// Process CPU time, ms.
double cpu_now_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

Timing run_ctopt(Case& c, bool converge, int iterations) {
  c.ctopt->reset();
  const SolverOptions options = ctopt_options(converge, iterations);
  const double cpu0 = cpu_now_ms();
  const Summary summary = c.ctopt->solve(options);
  const double cpu = cpu_now_ms() - cpu0;
  Timing t = ctopt_timing(summary);
  t.cpu_ms = cpu;
  return t;
}

Timing run_ceres(Case& c, bool converge, int iterations, ceres::Solver::Summary* out = nullptr) {
  c.ceres->reset(*c.spec);
  const ceres::Solver::Options options = ceres_options(converge, iterations);
  ceres::Solver::Summary summary;
  const double cpu0 = cpu_now_ms();
  ceres::Solve(options, &c.ceres->problem(), &summary);
  const double cpu = cpu_now_ms() - cpu0;
  if (out != nullptr) *out = summary;
  Timing t = ceres_timing(summary);
  t.cpu_ms = cpu;
  return t;
}

/// Ceres' cost ½ Σ |r|² at the initial vertices.
double ceres_initial_cost(Case& c) {
  c.ceres->reset(*c.spec);
  double cost = 0.0;
  c.ceres->problem().Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  return cost;
}

double relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

/// Timings of the benchmark repetitions (minimum per quantity), by "form/order/library".
std::map<std::string, Timing>& measured() {
  static std::map<std::string, Timing> m;
  return m;
}

std::string key(const Case& c, const char* library) {
  return std::string(form_name(c.form)) + "/" + std::to_string(c.order) + "/" + library;
}

void set_counters(benchmark::State& state, const Timing& best) {
  state.counters["eval_ms"] = best.eval_ms;
  state.counters["solve_ms"] = best.solve_ms;
  state.counters["solve_steady_ms"] = best.solve_steady_ms;
  state.counters["iter_ms"] = best.iter_ms;
  state.counters["res_ms"] = best.residual_ms;
  state.counters["rejected_iter_ms"] = best.rejected_iter_ms;
  state.counters["accepted"] = best.accepted;
  state.counters["all_iter_ms"] = best.all_iter_ms;
  state.counters["cpu_iter_ms"] = best.cpu_iter_ms;
  state.counters["cost"] = best.cost;
  state.counters["iterations"] = best.iterations;
}

/// Benchmark body: `repetitions` solves of kTimedIterations iterations by one library. The machine
/// may be shared: every reported time is the minimum over the repetitions (the least disturbed
/// run), per quantity; the manual time of each repetition is the solver's total time.
void bench_case(benchmark::State& state, Case* c, bool ceres_side) {
  const double inf = std::numeric_limits<double>::infinity();
  Timing best;
  best.eval_ms = best.residual_ms = best.solve_ms = best.solve_total_ms = best.iter_ms = best.total_ms = inf;
  best.rejected_iter_ms = best.all_iter_ms = inf;
  double best_total_1 = inf;  // linear solves of the 1-iteration runs
  double best_cpu_1 = inf;    // CPU time of the 1-iteration runs
  best.cpu_ms = inf;
  for (auto _ : state) {
    const Timing t = ceres_side ? run_ceres(*c, false, kTimedIterations) : run_ctopt(*c, false, kTimedIterations);
    state.SetIterationTime(t.total_ms / 1e3);
    // Untimed: one iteration from the same start, for the one-time part of the linear solves.
    const Timing t1 = ceres_side ? run_ceres(*c, false, 1) : run_ctopt(*c, false, 1);
    best_total_1 = std::min(best_total_1, t1.solve_total_ms);
    best_cpu_1 = std::min(best_cpu_1, t1.cpu_ms);
    best.cpu_ms = std::min(best.cpu_ms, t.cpu_ms);
    best.eval_ms = std::min(best.eval_ms, t.eval_ms);
    best.residual_ms = std::min(best.residual_ms, t.residual_ms);
    best.solve_ms = std::min(best.solve_ms, t.solve_ms);
    best.solve_total_ms = std::min(best.solve_total_ms, t.solve_total_ms);
    best.iter_ms = std::min(best.iter_ms, t.iter_ms);
    best.rejected_iter_ms = std::min(best.rejected_iter_ms, t.rejected_iter_ms);
    best.all_iter_ms = std::min(best.all_iter_ms, t.all_iter_ms);
    best.accepted = t.accepted;
    best.total_ms = std::min(best.total_ms, t.total_ms);
    best.cost = t.cost;
    best.iterations = t.iterations;
  }
  best.solve_steady_ms = (best.solve_total_ms - best_total_1) / (kTimedIterations - 1);
  best.cpu_iter_ms = (best.cpu_ms - best_cpu_1) / (kTimedIterations - 1);
  set_counters(state, best);
  measured()[key(*c, ceres_side ? "ceres" : "ctopt")] = best;
}

/// Part 1 of the output (see header): same start, same cost, same iterates, same minimum. Returns
/// false if the initial costs differ by more than 1e-12 (relative), the costs after the timed
/// iterations by more than 1e-4 (the same LM path; from the prior-mean start the early, badly
/// conditioned steps amplify round-off to ~1e-6), or the converged costs by more than 1e-6 when both
/// converged.
bool check_case(Case& c) {
  const double f0_ceres = ceres_initial_cost(c);
  const Timing ct5 = run_ctopt(c, false, kTimedIterations);
  const Timing ce5 = run_ceres(c, false, kTimedIterations);
  c.ctopt->reset();
  const Summary s = c.ctopt->solve(ctopt_options(true, 100));
  ceres::Solver::Summary cs;
  const Timing ce = run_ceres(c, true, 100, &cs);
  const bool both_converged = s.converged() && cs.termination_type == ceres::CONVERGENCE;
  const double r0 = relative(f0_ceres, s.initial_cost), r5 = relative(ce5.cost, ct5.cost),
               rc = relative(ce.cost, s.final_cost);
  const bool ok = r0 <= 1e-12 && r5 <= 1e-4 && (!both_converged || rc <= 1e-6);
  std::printf("%-8s O=%d: K = %d vertices, %d residual blocks (ctopt %d)%s\n", form_name(c.form), c.order,
              c.num_vertices, c.ceres->num_residual_blocks(), c.ctopt_residual_blocks, ok ? "" : "  ** CHECK FAILED **");
  std::printf("    initial cost     ctopt %.12e  ceres %.12e  rel %.1e\n", s.initial_cost, f0_ceres, r0);
  std::printf("    after %d iter.    ctopt %.12e  ceres %.12e  rel %.1e\n", kTimedIterations, ct5.cost, ce5.cost, r5);
  std::printf("    converged        ctopt %.12e  ceres %.12e  rel %.1e  (ctopt %d it. %s, ceres %d it. %s)%s\n",
              s.final_cost, ce.cost, rc, s.iterations, to_string(s.termination_reason), ce.iterations,
              ceres::TerminationTypeToString(cs.termination_type),
              both_converged ? "" : "  [not both converged within 100 iterations]");
  return ok;
}

/// The manifold's own invariants at a few points (the LM steps use only Plus and PlusJacobian, which
/// the matching iterates check; Minus and MinusJacobian are checked here): Minus(Plus(x, δ), x) = δ,
/// MinusJacobian(x) · PlusJacobian(x) = 1, and PlusJacobian against central differences of Plus.
/// Returns the largest error of the identities (expected ~1e-15) and of the central differences
/// (h = 1e-6, expected ~1e-10).
std::pair<double, double> check_manifold() {
  const bench::S3LeftManifold m;
  double worst = 0.0, worst_fd = 0.0;
  const Eigen::Vector3d deltas[] = {{0.1, -0.2, 0.3}, {1e-7, 2e-7, -1e-7}, {1.2, 0.4, -0.9}};
  const Eigen::Vector4d points[] = {S3::exp(Eigen::Vector3d(0.3, 0.1, -0.7)).coeffs(), S3().coeffs(),
                                    S3::exp(Eigen::Vector3d(-1.4, 0.2, 0.5)).coeffs()};
  for (const Eigen::Vector4d& x : points) {
    Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus_j;
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor> minus_j;
    m.PlusJacobian(x.data(), plus_j.data());
    m.MinusJacobian(x.data(), minus_j.data());
    worst = std::max(worst, (minus_j * plus_j - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff());
    for (const Eigen::Vector3d& d : deltas) {
      Eigen::Vector4d y;
      Eigen::Vector3d back;
      m.Plus(x.data(), d.data(), y.data());
      m.Minus(y.data(), x.data(), back.data());
      worst = std::max(worst, (back - d).cwiseAbs().maxCoeff());
    }
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e(k) = h;
      Eigen::Vector4d yp, ym;
      const Eigen::Vector3d me = -e;
      m.Plus(x.data(), e.data(), yp.data());
      m.Plus(x.data(), me.data(), ym.data());
      worst_fd = std::max(worst_fd, ((yp - ym) / (2 * h) - plus_j.col(k)).cwiseAbs().maxCoeff());
    }
  }
  return {worst, worst_fd};
}

void print_table() {
  std::printf("\nTimes in ms (minimum over %d solves of %d LM iterations each from the same start, one thread); "
              "ratio = ceres/ctopt.\n"
              "eval = per residual+Jacobian evaluation; solve = per linear solve incl. one-time structure/analysis; "
              "steady = per linear solve without them;\niter = per accepted iteration; rej = per rejected iteration; "
              "all = per iteration over all N; cpu = CPU time per iteration 2 … N;\nacc = accepted iterations (ctopt/ceres, last solve); res = Ceres per residual-only evaluation\n",
              repetitions, kTimedIterations);
  std::printf("%-8s %2s | %8s %8s %6s | %7s %7s %5s | %7s %7s %5s | %8s %8s %6s | %7s %7s %6s | %8s %8s %6s | "
              "%8s %8s %6s | %3s | %6s\n",
              "problem", "O", "eval ct", "eval ce", "ratio", "solv ct", "solv ce", "ratio", "stdy ct", "stdy ce", "ratio",
              "iter ct", "iter ce", "ratio", "rej ct", "rej ce", "ratio", "all ct", "all ce", "ratio", "cpu ct", "cpu ce",
              "ratio", "acc", "res ce");
  const auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
  for (const Form form : {Form::kGyro, Form::kDynamics}) {
    for (const int order : kOrders) {
      const std::string base = std::string(form_name(form)) + "/" + std::to_string(order) + "/";
      const auto a = measured().find(base + "ctopt"), b = measured().find(base + "ceres");
      if (a == measured().end() || b == measured().end()) continue;
      const Timing& x = a->second;
      const Timing& y = b->second;
      std::printf("%-8s %2d | %8.3f %8.3f %6.2f | %7.3f %7.3f %5.2f | %7.3f %7.3f %5.2f | %8.3f %8.3f %6.2f | "
                  "%7.3f %7.3f %6.2f | %8.3f %8.3f %6.2f | %8.3f %8.3f %6.2f | %d/%d | %6.3f\n",
                  form_name(form), order, x.eval_ms, y.eval_ms, ratio(y.eval_ms, x.eval_ms), x.solve_ms, y.solve_ms,
                  ratio(y.solve_ms, x.solve_ms), x.solve_steady_ms, y.solve_steady_ms,
                  ratio(y.solve_steady_ms, x.solve_steady_ms), x.iter_ms, y.iter_ms, ratio(y.iter_ms, x.iter_ms),
                  x.rejected_iter_ms, y.rejected_iter_ms, ratio(y.rejected_iter_ms, x.rejected_iter_ms), x.all_iter_ms,
                  y.all_iter_ms, ratio(y.all_iter_ms, x.all_iter_ms), x.cpu_iter_ms, y.cpu_iter_ms,
                  ratio(y.cpu_iter_ms, x.cpu_iter_ms), x.accepted,
                  y.accepted, y.residual_ms);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  // Own flags (after Google Benchmark removed its own): --ceres_bench_skip_check (no part 1, e.g.
  // for profiling), --ceres_bench_repetitions=N (timed solves per benchmark, default 5) and
  // --ceres_bench_start=prior (see start_at_prior).
  bool skip_check = false;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const std::string rep = "--ceres_bench_repetitions=";
    if (arg == "--ceres_bench_skip_check") {
      skip_check = true;
    } else if (arg == "--ceres_bench_start=prior") {
      start_at_prior = true;
    } else if (arg.rfind(rep, 0) == 0 && std::atoi(arg.c_str() + rep.size()) > 0) {
      repetitions = std::atoi(arg.c_str() + rep.size());
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::vector<std::unique_ptr<Case>> cases;
  bool all_ok = true;
  std::printf("ctopt vs Ceres %s: default preset, seed %llu, start: %s; correctness check (costs are 1/2 sum |S r|^2)\n",
              CERES_VERSION_STRING, static_cast<unsigned long long>(kSeed),
              start_at_prior ? "prior mean, constant (Fig. 14)" : "q-method sequence (Section IV.E)");
  if (!skip_check) {
    const auto [identity_error, fd_error] = check_manifold();
    const bool manifold_ok = identity_error <= 1e-12 && fd_error <= 1e-8;
    std::printf("S3LeftManifold: Minus(Plus(x, d), x) = d and MinusJacobian PlusJacobian = 1 to %.1e, "
                "PlusJacobian = central differences to %.1e%s\n",
                identity_error, fd_error, manifold_ok ? "" : "  ** CHECK FAILED **");
    all_ok = manifold_ok && all_ok;
  }
  for (const Form form : {Form::kGyro, Form::kDynamics}) {
    const FormData data = make_form_data(form);
    for (const int order : kOrders) {
      cases.push_back(std::make_unique<Case>(make_case(form, order, data)));
      if (!skip_check) all_ok = check_case(*cases.back()) && all_ok;
      std::fflush(stdout);
    }
  }
  for (const std::unique_ptr<Case>& c : cases) {
    for (const bool ceres_side : {false, true}) {
      const std::string name = "ceres_vs_ctopt/" + key(*c, ceres_side ? "ceres" : "ctopt");
      benchmark::RegisterBenchmark(name.c_str(), bench_case, c.get(), ceres_side)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->Iterations(repetitions);
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_table();
  if (!all_ok) std::printf("\nceres_bench: the correctness check FAILED (see above)\n");
  return all_ok ? 0 : 1;
}
