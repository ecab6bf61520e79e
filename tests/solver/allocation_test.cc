// No heap allocation per iteration after the first (CHOLMOD backend): global operator new and
// SuiteSparse's malloc/calloc/realloc hooks are counted, and the count must not change between
// the callbacks of iterations 2 … K.
// The replacement operator new/delete below are a matching malloc/free pair; g++ 12 cannot see
// that through inlining and warns (-Wmismatched-new-delete) in optimized builds.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/solver/solver.hpp"
#include "test_residuals.hpp"

namespace {
std::atomic<long long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

#ifdef CTOPT_TEST_CHOLMOD_MALLOC
#include <SuiteSparse_config.h>
namespace {
void* counting_malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n);
}
void* counting_calloc(std::size_t n, std::size_t s) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::calloc(n, s);
}
void* counting_realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::realloc(p, n);
}
void install_cholmod_hooks() {
  SuiteSparse_config.malloc_func = counting_malloc;
  SuiteSparse_config.calloc_func = counting_calloc;
  SuiteSparse_config.realloc_func = counting_realloc;
}
}  // namespace
#else
namespace {
void install_cholmod_hooks() {}
}  // namespace
#endif

namespace ctopt {
namespace {

TEST(Allocation, NoAllocationPerIterationAfterTheFirst) {
  const int n = 300;
  std::vector<double> x(static_cast<std::size_t>(2 * n), 0.5);
  Problem p;
  std::vector<ParameterBlockId> ids;
  for (int i = 0; i < n; ++i) ids.push_back(p.add_parameter_block(x.data() + 2 * i, 2));
  // Nonlinear chain: r_i = [sin(x_i0) + x_{i+1,1} − 0.3, x_i1 x_{i+1,0} − 0.1], plus a prior.
  class Chain final : public ResidualFunction {
   public:
    int residual_dim() const override { return 2; }
    bool evaluate(const double* const* v, double* r, double* const* j) const override {
      r[0] = std::sin(v[0][0]) + v[1][1] - 0.3;
      r[1] = v[0][1] * v[1][0] - 0.1;
      if (j) {
        if (j[0]) { j[0][0] = std::cos(v[0][0]); j[0][1] = 0; j[0][2] = 0; j[0][3] = v[1][0]; }
        if (j[1]) { j[1][0] = 0; j[1][1] = 1; j[1][2] = v[0][1]; j[1][3] = 0; }
      }
      return true;
    }
  };
  const auto chain = std::make_shared<Chain>();
  const auto prior = std::make_shared<test::LinearResidual>(std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Identity(2, 2)},
                                                            Eigen::VectorXd::Zero(2));
  for (int i = 0; i + 1 < n; ++i) p.add_residual_block(chain, {ids[static_cast<std::size_t>(i)], ids[static_cast<std::size_t>(i) + 1]}, {}, std::make_shared<CauchyLoss>(1.0));
  for (int i = 0; i < n; ++i) p.add_residual_block(prior, {ids[static_cast<std::size_t>(i)]}, Eigen::MatrixXd::Identity(2, 2) * 0.1);

  for (const LinearSolverType type : {LinearSolverType::kCholmod}) {
    if (!cholmod_available()) GTEST_SKIP() << "the no-allocation guarantee is for the CHOLMOD backend";
    install_cholmod_hooks();
    std::vector<long long> counts;
    counts.reserve(64);
    SolverOptions o;
    o.linear_solver = type;
    o.num_threads = 2;
    o.max_iterations = 6;
    o.function_tolerance = o.parameter_tolerance = o.gradient_tolerance = 0.0;
    o.initial_lambda = 1e3;  // small accepted steps: every iteration does the full work
    o.callbacks.push_back([&](const IterationSummary&) {
      counts.push_back(g_allocations.load());
      return CallbackReturn::kContinue;
    });
    const Summary s = solve(p, o);
    ASSERT_EQ(s.iterations, 6) << s.full_report();
    ASSERT_GE(counts.size(), 4u);
    for (std::size_t k = 3; k < counts.size(); ++k) EXPECT_EQ(counts[k], counts[2]) << "iteration " << k;
  }
}

}  // namespace
}  // namespace ctopt
