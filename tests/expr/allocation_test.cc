// No heap allocation per evaluation of a fixed-size expression residual: malloc, calloc and
// realloc of this executable are interposed and counted (operator new and Eigen's allocator both
// end in malloc), and evaluating ExpressionResidual — with and without Jacobians — must not move
// the count. Covers spline leaves of every kind (value, derivative<3>, rates, jerk; orders up to
// 16; S3, SE3 and an R³ bias spline), shared subexpressions, group operations and integral blocks.
// Sanitizer builds replace malloc themselves, so there the test is skipped.
#include <atomic>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/expr.hpp"
#include "ctopt/expr/integral.hpp"
#include "ctopt/expr/residual.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/lie/se3.hpp"

#if defined(CTOPT_SANITIZED) || defined(__SANITIZE_THREAD__)
#define CTOPT_COUNT_MALLOC 0
#else
#define CTOPT_COUNT_MALLOC 1
#endif

namespace {
std::atomic<long long> g_allocations{0};
}  // namespace

#if CTOPT_COUNT_MALLOC
// glibc exports its allocator under these names; the definitions below interpose the public ones.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace ctopt::expr {
namespace {

/// Buffers for one residual block: parameters at the variables' memory, a Jacobian block each.
struct Evaluator {
  explicit Evaluator(const ResidualBlock& b) : block(b), residual(static_cast<std::size_t>(b.function->residual_dim())) {
    for (const VariableSlot& v : b.variables) {
      params.push_back(v.data);
      storage.emplace_back(static_cast<std::size_t>(b.function->residual_dim() * v.tangent_size), 0.0);
    }
    for (auto& s : storage) jacobians.push_back(s.data());
  }
  bool run(bool with_jacobians) {
    return block.function->evaluate(params.data(), residual.data(), with_jacobians ? jacobians.data() : nullptr);
  }
  const ResidualBlock& block;
  std::vector<const double*> params;
  std::vector<std::vector<double>> storage;
  std::vector<double*> jacobians;
  std::vector<double> residual;
};

/// Allocations during `repeats` evaluations of every block (after one warm-up evaluation each).
long long allocations_during_evaluation(const std::vector<ResidualBlock>& blocks, int repeats) {
  std::vector<Evaluator> evaluators;
  evaluators.reserve(blocks.size());
  for (const ResidualBlock& b : blocks) evaluators.emplace_back(b);
  for (Evaluator& e : evaluators) {
    EXPECT_TRUE(e.run(true)) << e.block.description();
    EXPECT_TRUE(e.run(false)) << e.block.description();
  }
  const long long before = g_allocations.load();
  bool ok = true;
  for (int n = 0; n < repeats; ++n) {
    for (Evaluator& e : evaluators) ok = e.run(n % 2 == 0) && ok;
  }
  const long long after = g_allocations.load();
  EXPECT_TRUE(ok);
  return after - before;
}

template <class G>
std::vector<double> vertex_data(int count, const typename G::Tangent& step) {
  std::vector<double> data;
  G g = G::identity();
  for (int k = 0; k < count; ++k) {
    g = G::exp(step) * g;
    data.insert(data.end(), g.coeffs().data(), g.coeffs().data() + G::kAmbientDim);
  }
  return data;
}

TEST(ExprAllocation, EvaluationDoesNotAllocate) {
  if (!CTOPT_COUNT_MALLOC) GTEST_SKIP() << "the sanitizer runtime owns malloc in this build";
  // The counter sees this test's own allocations.
  {
    const long long before = g_allocations.load();
    std::vector<double>* v = new std::vector<double>(100);
    delete v;
    ASSERT_GT(g_allocations.load(), before) << "malloc interposition is not active";
  }

  const KnotSequence k4 = KnotSequence::uniform(0.0, 10.0, 0.5, 4);
  const KnotSequence k16 = KnotSequence::uniform(0.0, 10.0, 0.5, 16);
  const KnotSequence k6 = KnotSequence::uniform(0.0, 10.0, 0.5, 6);
  std::vector<double> q4 = vertex_data<S3>(k4.num_control_vertices(), Eigen::Vector3d(0.05, -0.02, 0.04));
  std::vector<double> q16 = vertex_data<S3>(k16.num_control_vertices(), Eigen::Vector3d(0.03, 0.02, -0.01));
  Eigen::Matrix<double, 6, 1> step;
  step << 0.1, -0.2, 0.05, 0.02, 0.03, -0.01;
  std::vector<double> x6 = vertex_data<SE3>(k6.num_control_vertices(), step);
  std::vector<double> b4(static_cast<std::size_t>(3 * k4.num_control_vertices()), 1e-3);
  Eigen::Vector4d r = S3::exp(Eigen::Vector3d(0.1, 0.2, 0.3)).coeffs();

  const GroupSplineVariables<S3, 4> q(k4, q4.data(), "q");
  const GroupSplineVariables<S3, 16> qh(k16, q16.data(), "qh");
  const GroupSplineVariables<SE3, 6> x(k6, x6.data(), "x");
  const VectorSplineVariables<3, 4> b(k4, b4.data(), "b");
  const auto r_var = group_variable<S3>(r, "r");
  const Eigen::Matrix3d C_SB = S3::exp(Eigen::Vector3d(0.1, -0.1, 0.2)).rotation_matrix();
  const Eigen::Matrix3d I = Eigen::Vector3d(27, 17, 25).asDiagonal();
  const Eigen::Vector3d y(0.0, 0.6, 0.8), b_I(1.0, 0.0, 0.0), w_meas(0.01, 0.0, -0.02);

  std::vector<ResidualBlock> blocks;
  const double t = 3.7;
  blocks.push_back(make_residual_block(y, normalize(C_SB * rotate(q.value(t), b_I)), Eigen::Matrix3d::Identity()));
  blocks.push_back(make_residual_block(w_meas - (q.angular_velocity_body(t) + b.value(t))));
  const auto w = share(qh.angular_velocity_body(t), "w");
  blocks.push_back(make_residual_block(I * qh.angular_acceleration_body(t) + cross(w, I * w)));
  blocks.push_back(make_residual_block(I * q.angular_jerk_body(t) + q.angular_velocity_inertial(t)));
  blocks.push_back(make_residual_block(x.derivative<3>(t) + x.derivative<1>(t)));
  blocks.push_back(make_residual_block(log(compose(r_var, inverse(q.value(t))))));
  blocks.push_back(make_residual_block(b.derivative<3>(t) + qh.body_rate_derivative<2>(t)));
  const auto dynamics = [&](double tq) {
    return I * q.angular_acceleration_body(tq) + cross(q.angular_velocity_body(tq), I * q.angular_velocity_body(tq));
  };
  for (ResidualBlock& blk : integral_residual_blocks(dynamics, 2.0, 4.0, 5, QuadratureRule::kSimpson,
                                                     Eigen::MatrixXd(Eigen::Matrix3d::Identity()))) {
    blocks.push_back(std::move(blk));
  }
  EXPECT_EQ(allocations_during_evaluation(blocks, 20), 0);
}

}  // namespace
}  // namespace ctopt::expr
