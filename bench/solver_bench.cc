// Benchmarks of ctopt::solver on a banded problem shaped like a spline estimation: N blocks of 3
// (control vertices), each residual (dimension 3) touching O consecutive blocks, plus a prior
// residual on every block. Reported per Gauss–Newton iteration: residual evaluation, assembly of
// H = Σ JᵀJ and g, and the linear solver (numeric factorization + solve); the one-time set-up
// (structure, pattern, symbolic analysis) is reported separately.
#include <ctime>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "ctopt/solver/solver.hpp"

namespace {

using RowMatrix3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

/// r = Σ_k A_k x_k − b with fixed 3×3 A_k (cheap evaluation: the benchmark measures the solver).
class BandResidual final : public ctopt::ResidualFunction {
 public:
  BandResidual(std::vector<RowMatrix3> a, Eigen::Vector3d b) : a_(std::move(a)), b_(b) {}
  int residual_dim() const override { return 3; }
  bool evaluate(const double* const* p, double* r, double* const* j) const override {
    Eigen::Vector3d sum = -b_;
    for (std::size_t k = 0; k < a_.size(); ++k) {
      sum += a_[k] * Eigen::Map<const Eigen::Vector3d>(p[k]);
      if (j && j[k]) Eigen::Map<RowMatrix3>{j[k]} = a_[k];
    }
    Eigen::Map<Eigen::Vector3d>{r} = sum;
    return true;
  }

 private:
  std::vector<RowMatrix3> a_;
  Eigen::Vector3d b_;
};

struct BandedProblem {
  std::vector<double> x;
  ctopt::Problem problem;
  BandedProblem(int n, int order) : x(static_cast<std::size_t>(3 * n), 0.0) {
    std::mt19937 rng(1);
    std::normal_distribution<double> n01(0.0, 1.0);
    std::vector<ctopt::ParameterBlockId> ids;
    for (int i = 0; i < n; ++i) ids.push_back(problem.add_parameter_block(x.data() + 3 * i, 3));
    for (int i = 0; i + order <= n; ++i) {
      std::vector<RowMatrix3> a(static_cast<std::size_t>(order));
      for (auto& m : a) m = RowMatrix3::NullaryExpr([&] { return n01(rng); });
      std::vector<ctopt::ParameterBlockId> blocks(ids.begin() + i, ids.begin() + i + order);
      problem.add_residual_block(std::make_shared<BandResidual>(std::move(a), Eigen::Vector3d::NullaryExpr([&] { return n01(rng); })),
                                 std::move(blocks));
    }
    const auto prior = std::make_shared<BandResidual>(std::vector<RowMatrix3>{RowMatrix3::Identity()}, Eigen::Vector3d::Zero());
    for (int i = 0; i < n; ++i) problem.add_residual_block(prior, {ids[static_cast<std::size_t>(i)]});
  }
};

void BM_BandedIteration(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int order = static_cast<int>(state.range(1));
  const auto type = static_cast<ctopt::LinearSolverType>(state.range(2));
  const int threads = static_cast<int>(state.range(3));
  constexpr int kIterations = 5;
  BandedProblem b(n, order);
  ctopt::SolverOptions o;
  // LM with a huge initial damping: every step is accepted but small, so all kIterations run
  // (each does evaluation, assembly, numeric factorization and solve, like a GN iteration).
  o.algorithm = ctopt::Algorithm::kLevenbergMarquardt;
  o.initial_lambda = 1e8;
  o.linear_solver = type;
  o.max_iterations = kIterations;
  o.function_tolerance = o.parameter_tolerance = o.gradient_tolerance = 0.0;  // run all iterations
  o.num_threads = threads;
  // Each run solves twice: with max_iterations = 0 (set-up only: structure, first evaluation and
  // assembly, symbolic analysis) and with kIterations; per-iteration figures are the differences.
  double eval = 0, assembly = 0, linear = 0, total = 0, setup = 0, analysis = 0, cpu = 0;
  ctopt::SolverOptions o0 = o;
  o0.max_iterations = 0;
  for (auto _ : state) {
    std::fill(b.x.begin(), b.x.end(), 0.0);
    const ctopt::Summary s0 = ctopt::solve(b.problem, o0);
    std::fill(b.x.begin(), b.x.end(), 0.0);
    const std::clock_t c0 = std::clock();
    const ctopt::Summary s = ctopt::solve(b.problem, o);
    const std::clock_t c1 = std::clock();
    if (s.iterations != kIterations) state.SkipWithError(s.message.c_str());
    eval += s.evaluation_time_seconds - s0.evaluation_time_seconds;
    assembly += s.assembly_time_seconds - s0.assembly_time_seconds;
    linear += s.linear_solver_time_seconds - s.symbolic_analysis_time_seconds;
    total += s.total_time_seconds - s.iteration_log.front().cumulative_time_seconds;
    setup += s0.total_time_seconds;
    analysis += s0.symbolic_analysis_time_seconds;
    cpu += static_cast<double>(c1 - c0) / CLOCKS_PER_SEC;
  }
  const double runs = static_cast<double>(state.iterations()) * kIterations;
  state.counters["eval_ms_per_iter"] = 1e3 * eval / runs;
  state.counters["assembly_ms_per_iter"] = 1e3 * assembly / runs;
  state.counters["linsolve_ms_per_iter"] = 1e3 * linear / runs;  // numeric factorization + solve
  state.counters["iter_ms"] = 1e3 * total / runs;
  state.counters["iter_us_per_block"] = 1e6 * total / runs / n;
  state.counters["setup_ms"] = 1e3 * setup / static_cast<double>(state.iterations());  // from the K = 0 solve
  state.counters["analyze_ms"] = 1e3 * analysis / static_cast<double>(state.iterations());
  state.counters["solve_cpu_ms"] = 1e3 * cpu / static_cast<double>(state.iterations());
  state.counters["solve_wall_ms"] = 1e3 * (total + setup) / static_cast<double>(state.iterations());
}

void Args(benchmark::internal::Benchmark* b) {
  const int cholmod = static_cast<int>(ctopt::LinearSolverType::kCholmod);
  const int eigen = static_cast<int>(ctopt::LinearSolverType::kEigenSimplicialLDLT);
  for (const int order : {4, 8}) {
    for (const int n : {1000, 10000, 100000}) {
      if (ctopt::cholmod_available()) b->Args({n, order, cholmod, 1});
      b->Args({n, order, eigen, 1});
    }
    if (ctopt::cholmod_available()) b->Args({100000, order, cholmod, 2});
  }
  b->ArgNames({"N", "O", "backend", "threads"})->Unit(benchmark::kMillisecond)->Iterations(2);
}

BENCHMARK(BM_BandedIteration)->Apply(Args);

}  // namespace
