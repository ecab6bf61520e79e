// Per-segment caching through the expression layer (GroupSplineVariables::cache_segments): a
// spline problem solved with the cache gives bit-identical iterates, costs and final vertices to
// the same problem without it, for S3 and SO3 splines and 1 or 2 threads; leaves built before
// cache_segments() stay uncached; cached leaves evaluated at other points (finite differences,
// trial points in other memory) still give correct values and Jacobians.
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/expr.hpp"
#include "ctopt/expr/residual.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/lie/so3.hpp"
#include "ctopt/solver/solver.hpp"
#include "expr_test_util.hpp"

namespace ctopt::expr {
namespace {

using testing::expect_jacobians_match_fd;
using testing::random_vector;

/// A rotation-spline fitting problem: bearings b_I seen at many times, plus gyro readings of a
/// smooth truth, on a spline of order O over 12 uniform segments; the vertices start perturbed.
template <class G, int O>
struct RotationFit {
  KnotSequence knots = KnotSequence::uniform(0.0, 12.0, 1.0, O);
  std::vector<double> data;
  GroupSplineVariables<G, O> q;
  Problem problem;
  ParameterBlockRegistry registry;

  explicit RotationFit(bool cached, unsigned seed = 5) : data(initial(knots, seed)), q(knots, data.data(), "q") {
    if (cached) q.cache_segments(problem);
    std::mt19937 rng(seed + 1);
    for (int i = 0; i <= 240; ++i) {
      const double t = knots.t_min() + (knots.t_max() - knots.t_min()) * i / 240.0;
      const Eigen::Vector3d truth_rate(0.1 * std::sin(0.3 * t), 0.05, -0.02 * t);
      const Eigen::Vector3d b_I = random_vector<3>(rng).normalized();
      const Eigen::Vector3d y = b_I + 0.01 * random_vector<3>(rng);
      registry.add(problem, make_residual_block(y - rotate(q.value(t), b_I)));
      registry.add(problem, make_residual_block(truth_rate - q.angular_velocity_body(t)));
      if (i % 3 == 0) registry.add(problem, make_residual_block(q.angular_acceleration_body(t)));
    }
  }
  static std::vector<double> initial(const KnotSequence& knots, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<double> d;
    for (int k = 0; k < knots.num_control_vertices(); ++k) {
      const G g = G::exp(0.3 * random_vector<G::kDof>(rng));
      d.insert(d.end(), g.coeffs().data(), g.coeffs().data() + G::kAmbientDim);
    }
    return d;
  }
};

template <class G, int O>
void expect_bit_identical_solves(int threads) {
  RotationFit<G, O> plain(false), cached(true);
  ASSERT_EQ(plain.q.segment_cache(), nullptr);
  ASSERT_NE(cached.q.segment_cache(), nullptr);
  SolverOptions o;
  o.num_threads = threads;
  o.max_iterations = 8;
  const Summary a = solve(plain.problem, o), b = solve(cached.problem, o);
  EXPECT_GT(cached.q.segment_cache()->num_refreshes(), 1);
  ASSERT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(std::memcmp(&a.final_cost, &b.final_cost, sizeof(double)), 0) << a.final_cost << " vs " << b.final_cost;
  ASSERT_EQ(a.iteration_log.size(), b.iteration_log.size());
  for (std::size_t k = 0; k < a.iteration_log.size(); ++k) {
    EXPECT_EQ(std::memcmp(&a.iteration_log[k].cost, &b.iteration_log[k].cost, sizeof(double)), 0) << "iteration " << k;
  }
  ASSERT_EQ(plain.data.size(), cached.data.size());
  EXPECT_EQ(std::memcmp(plain.data.data(), cached.data.data(), sizeof(double) * plain.data.size()), 0);
  EXPECT_LT(b.final_cost, b.initial_cost);
}

TEST(SegmentCacheExpr, S3SolveIsBitIdenticalOrder4OneThread) { expect_bit_identical_solves<S3, 4>(1); }
TEST(SegmentCacheExpr, S3SolveIsBitIdenticalOrder6TwoThreads) { expect_bit_identical_solves<S3, 6>(2); }
TEST(SegmentCacheExpr, SO3SolveIsBitIdenticalOrder3TwoThreads) { expect_bit_identical_solves<SO3, 3>(2); }

TEST(SegmentCacheExpr, OnlyLeavesBuiltAfterTheCallUseTheCache) {
  const KnotSequence knots = KnotSequence::uniform(0.0, 5.0, 1.0, 4);
  std::vector<double> data = RotationFit<S3, 4>::initial(knots, 9);
  GroupSplineVariables<S3, 4> q(knots, data.data(), "q");
  Problem problem;
  const auto before = q.angular_velocity_body(1.0);
  q.cache_segments(problem);
  const auto after = q.angular_velocity_body(1.0);
  EXPECT_FALSE(before.uses_segment_cache());
  EXPECT_TRUE(after.uses_segment_cache());
  EXPECT_EQ(problem.evaluation_callbacks().size(), 1u);
}

TEST(SegmentCacheExpr, CachedLeavesAreRightAtOtherPoints) {
  // The cache is refreshed at the stored vertices; finite differences perturb them (the lookup then
  // refuses and the leaf computes), and the Jacobians must still match.
  const KnotSequence knots = KnotSequence::uniform(0.0, 6.0, 1.0, 5);
  std::vector<double> data = RotationFit<S3, 5>::initial(knots, 11);
  GroupSplineVariables<S3, 5> q(knots, data.data(), "q");
  Problem problem;
  q.cache_segments(problem);
  problem.prepare_for_evaluation(true);
  const Eigen::Vector3d b_I(0.3, -0.5, 0.81);
  expect_jacobians_match_fd(q.angular_velocity_body(2.3), 1e-6);
  expect_jacobians_match_fd(q.angular_jerk_body(3.1), 1e-5);
  expect_jacobians_match_fd(rotate(q.value(1.7), b_I), 1e-6);
  // After the perturbations the values are restored: the cache hits again and agrees bit for bit.
  const auto w = q.angular_velocity_body(2.3);
  const auto uncached_w = GroupSplineVariables<S3, 5>(knots, data.data(), "q").angular_velocity_body(2.3);
  const Eigen::Vector3d a = evaluate(w), b = evaluate(uncached_w);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * 3), 0);
}

}  // namespace
}  // namespace ctopt::expr
