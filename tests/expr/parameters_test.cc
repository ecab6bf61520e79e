// The owning design variables and the helpers for new problems (ctopt/expr/spline_parameters.hpp,
// parameter.hpp, rotation_error.hpp, add_residual in residual.hpp):
//   * SplineParameters / VectorSplineParameters own their vertices, are the leaf factories of them,
//     survive a move, start from a fit equal to fit_control_vertices / fit_additive_spline, and read
//     the solved curve back (to_spline, evaluate) bit for bit as the typed spline does;
//   * GroupParameter / VectorParameter are leaves whose copies share one memory;
//   * add_residual adds each distinct memory once, and reuses a block added by hand;
//   * rotation_measurement_error associates the measured quaternion's sign, is 2 log(q̃ q̂⁻¹), and
//     its Jacobians match finite differences (S3 and SO3);
//   * a small solve with these objects only; every error path with its message.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/expr.hpp"
#include "ctopt/expr/parameter.hpp"
#include "ctopt/expr/residual.hpp"
#include "ctopt/expr/rotation_error.hpp"
#include "ctopt/expr/spline_parameters.hpp"
#include "ctopt/solver/solver.hpp"
#include "expr_test_util.hpp"

namespace ctopt::expr {
namespace {

using test_support::expect_invalid;
using testing::expect_jacobians_match_fd;
using testing::random_vector;

std::vector<S3> random_vertices(std::mt19937& rng, int k) {
  std::vector<S3> out;
  S3 q = S3::identity();
  for (int i = 0; i < k; ++i) out.push_back(q = S3::exp(0.2 * random_vector<3>(rng)) * q);
  return out;
}

TEST(SplineParameters, OwnTheirVerticesAndAreTheLeafFactory) {
  std::mt19937 rng(3);
  const KnotSequence knots = KnotSequence::uniform(0.0, 5.0, 0.5, 4);
  const std::vector<S3> v = random_vertices(rng, knots.num_control_vertices());
  SplineParameters<S3, 4> q(knots, v, "q");
  ASSERT_EQ(q.num_vertices(), knots.num_control_vertices());
  const LieSpline<S3, 4> typed(knots, v);
  for (double t : {0.0, 1.3, 2.5, 4.99}) {
    EXPECT_TRUE(evaluate(q.value(t)).coeffs().isApprox(typed.value(t).coeffs(), 1e-14)) << t;
    EXPECT_TRUE(q.to_spline().value(t).coeffs().isApprox(typed.value(t).coeffs(), 1e-15)) << t;
  }
  // vertex() projects onto S3 (as the read-back after a solve must): equal up to that round-off.
  for (int k = 0; k < q.num_vertices(); ++k) EXPECT_TRUE(q.vertex(k).coeffs().isApprox(v[k].coeffs(), 1e-15)) << k;
  // set() writes in place: a leaf built before sees the new vertices.
  const auto leaf = q.angular_velocity_body(2.0);
  std::vector<S3> w = v;
  for (S3& x : w) x = S3::exp(Eigen::Vector3d(0.0, 0.0, 0.1)) * x;
  q.set(w);
  EXPECT_TRUE(evaluate(leaf).isApprox(LieSpline<S3, 4>(knots, w).angular_velocity_body(2.0), 1e-12));
}

TEST(SplineParameters, AMoveKeepsLeavesAndProblemsPointingAtTheVertices) {
  std::mt19937 rng(4);
  const KnotSequence knots = KnotSequence::uniform(0.0, 3.0, 0.5, 3);
  SplineParameters<S3, 3> a(knots, random_vertices(rng, knots.num_control_vertices()));
  const auto leaf = a.value(1.7);
  const S3 before = evaluate(leaf);
  Problem problem;
  add_residual(problem, rotation_measurement_error(before, a.value(1.7)));
  const SplineParameters<S3, 3> b(std::move(a));
  EXPECT_EQ(evaluate(leaf).coeffs(), before.coeffs());
  EXPECT_EQ(evaluate(b.value(1.7)).coeffs(), before.coeffs());
  ASSERT_EQ(problem.num_parameter_blocks(), 3);  // the order-3 leaf's vertices, still b's memory
  for (int i = 0; i < problem.num_parameter_blocks(); ++i) {
    const double* block = problem.parameter_block_values(ParameterBlockId{i});
    EXPECT_NE(std::find(b.vertices().begin(), b.vertices().end(), block), b.vertices().end()) << i;
  }
}

TEST(SplineParameters, FitEqualsFitControlVertices) {
  std::mt19937 rng(5);
  const KnotSequence knots = KnotSequence::uniform(0.0, 4.0, 1.0, 4);
  std::vector<double> times;
  std::vector<S3> samples;
  for (int k = 0; k <= 40; ++k) {
    times.push_back(0.1 * k);
    samples.push_back(S3::exp(Eigen::Vector3d(0.1 * k, 0.05, -0.02 * k)) * S3::exp(1e-3 * random_vector<3>(rng)));
  }
  const auto q = SplineParameters<S3, 4>::fit(knots, times, samples, "q");
  const std::vector<S3> expected = fit_control_vertices<S3>(knots, times, samples);
  for (int k = 0; k < q.num_vertices(); ++k) EXPECT_TRUE(q.vertex(k).coeffs().isApprox(expected[k].coeffs(), 1e-15)) << k;
}

TEST(VectorSplineParameters, EvaluateEqualsTheLeavesAndFitEqualsTheAdditiveFit) {
  std::mt19937 rng(6);
  const KnotSequence knots = KnotSequence::uniform(0.0, 4.0, 0.5, 5);
  std::vector<double> times;
  std::vector<Eigen::Vector3d> samples;
  Eigen::Matrix3Xd columns(3, 21);
  for (int k = 0; k <= 20; ++k) {
    times.push_back(0.2 * k);
    samples.push_back(Eigen::Vector3d(std::sin(0.2 * k), 0.1 * k, 1.0) + 1e-3 * random_vector<3>(rng));
    columns.col(k) = samples.back();
  }
  const auto b = VectorSplineParameters<3, 5>::fit(knots, times, samples, "b");
  const auto c = VectorSplineParameters<3, 5>::fit(knots, times, columns, "c");
  const Eigen::MatrixXd expected = fit_additive_spline(knots, times, columns);
  for (int k = 0; k < b.num_vertices(); ++k) {
    EXPECT_EQ(b.vertex(k), Eigen::Vector3d(expected.col(k))) << k;
    EXPECT_EQ(c.vertex(k), b.vertex(k)) << k;
  }
  for (double t : {0.0, 0.7, 3.2, 4.0}) {
    EXPECT_TRUE(b.evaluate(t).isApprox(evaluate(b.value(t)), 1e-14)) << t;
    EXPECT_TRUE(b.evaluate(t, 1).isApprox(evaluate(b.derivative<1>(t)), 1e-12)) << t;
    EXPECT_TRUE(b.evaluate(t, 2).isApprox(evaluate(b.derivative<2>(t)), 1e-12)) << t;
    EXPECT_TRUE(b.evaluate(t, 3).isApprox(evaluate(b.derivative<3>(t)), 1e-12)) << t;
  }
  const VectorSplineParameters<3, 5> constant(knots, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_TRUE(constant.evaluate(1.1).isApprox(Eigen::Vector3d(1.0, 2.0, 3.0), 1e-14));
  EXPECT_LT(constant.evaluate(1.1, 1).norm(), 1e-14);
}

TEST(SplineParameters, ErrorsNameTheValue) {
  const KnotSequence knots = KnotSequence::uniform(0.0, 3.0, 0.5, 4);
  const int K = knots.num_control_vertices();
  const std::vector<S3> three(3, S3::identity());
  expect_invalid([&] { SplineParameters<S3, 4>(knots, three); },
                 "SplineParameters::set: 3 control vertices, expected " + std::to_string(K));
  SplineParameters<S3, 4> q(knots, std::vector<S3>(static_cast<std::size_t>(K), S3::identity()));
  expect_invalid([&] { (void)q.vertex(K); }, "SplineParameters::vertex: index " + std::to_string(K) + ", expected 0");
  expect_invalid([&] { (void)q.value(3.5); }, "3.5");
  VectorSplineParameters<2, 4> b(knots, Eigen::Vector2d::Zero());
  const std::vector<Eigen::Vector2d> two(2, Eigen::Vector2d::Zero());
  expect_invalid([&] { b.set(two); }, "VectorSplineParameters::set: 2 control vertices, expected");
  expect_invalid([&] { (void)b.vertex(-1); }, "VectorSplineParameters::vertex: index -1");
  expect_invalid([&] { (void)b.evaluate(1.0, 4); }, "VectorSplineParameters::evaluate: derivative order 4, expected 0");
  const std::vector<double> times{0.0, 1.0};
  const std::vector<Eigen::Vector2d> one(1, Eigen::Vector2d::Zero());
  expect_invalid([&] { (void)VectorSplineParameters<2, 4>::fit(knots, times, one); },
                 "VectorSplineParameters::fit: 2 times but 1 samples, expected one sample per time");
  expect_invalid([&] { (void)SplineParameters<S3, 4>::fit(knots, times, three); }, "2 times but 3 samples");
}

TEST(Parameters, CopiesShareOneDesignVariable) {
  const GroupParameter<S3> q(S3::exp(Eigen::Vector3d(0.1, 0.2, 0.3)), "q");
  const VectorParameter<3> b(Eigen::Vector3d(1.0, 2.0, 3.0), "b");
  auto e = rotate(q, b);  // holds copies of both leaves
  const Eigen::Vector3d before = evaluate(e);
  GroupParameter<S3> q_handle = q;
  q_handle.set(S3::identity());
  EXPECT_EQ(q.get().coeffs(), S3::identity().coeffs());
  EXPECT_EQ(evaluate(e), Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_NE(evaluate(e), before);
  EXPECT_EQ(q.data(), q_handle.data());
  EXPECT_EQ(to_string(e), "rotate(q, b)");
  expect_jacobians_match_fd(rotate(GroupParameter<S3>(S3::exp(Eigen::Vector3d(0.3, -0.2, 0.1))), b));
}

TEST(AddResidual, AddsEachMemoryOnceAndReusesABlockAddedByHand) {
  const KnotSequence knots = KnotSequence::uniform(0.0, 3.0, 1.0, 3);
  const SplineParameters<S3, 3> q(knots, std::vector<S3>(static_cast<std::size_t>(knots.num_control_vertices()),
                                                          S3::identity()));
  const VectorParameter<3> b(Eigen::Vector3d::Zero(), "b");
  Problem problem;
  const ParameterBlockId by_hand = problem.add_parameter_block(b.data(), 3);
  add_residual(problem, Eigen::Vector3d(0.1, 0.0, 0.0) - q.angular_velocity_body(0.5) - b);
  add_residual(problem, Eigen::Vector3d(0.1, 0.0, 0.0) - q.angular_velocity_body(1.5) - b);
  // Vertices 0 … 3 (the two segments' three each), and b once: the block added by hand.
  EXPECT_EQ(problem.num_parameter_blocks(), 1 + 4);
  EXPECT_EQ(problem.find_parameter_block(b.data()).value(), by_hand);
  EXPECT_FALSE(problem.find_parameter_block(nullptr));
  const ResidualBlockId r = add_residual(problem, make_residual_block(b - Eigen::Vector3d::Ones()), "b prior");
  EXPECT_EQ(problem.residual_block_parameters(r)[0], by_hand);
  EXPECT_EQ(problem.residual_block_name(r), "b prior");
  // The registry, the former way, still works beside it.
  ParameterBlockRegistry registry;
  registry.add(problem, make_residual_block(b - Eigen::Vector3d::Zero()));
  EXPECT_EQ(problem.num_parameter_blocks(), 1 + 4);
}

TEST(RotationMeasurementError, AssociatesTheSignAndIsTwiceTheLog) {
  std::mt19937 rng(8);
  const GroupParameter<S3> q(S3::exp(Eigen::Vector3d(0.4, -0.3, 0.2)), "q");
  const S3 measured = S3::exp(1e-3 * random_vector<3>(rng)) * q.get();
  const S3 flipped = S3::from_coeffs(-measured.coeffs());
  const auto e = rotation_measurement_error(flipped, q, "q~");
  const Eigen::Vector3d expected = 2.0 * (measured * q.get().inverse()).log();
  EXPECT_TRUE(evaluate(e).isApprox(expected, 1e-12));
  EXPECT_LT(evaluate(e).norm(), 1e-2);
  EXPECT_EQ(to_string(e), "2 * log((q~ * inverse(q)))");
  expect_jacobians_match_fd(e);
  // On a spline leaf composed with a group variable (a mounting), and in SO3.
  const KnotSequence knots = KnotSequence::uniform(0.0, 3.0, 0.5, 4);
  const SplineParameters<S3, 4> spline(knots, random_vertices(rng, knots.num_control_vertices()));
  expect_jacobians_match_fd(rotation_measurement_error(S3::exp(Eigen::Vector3d(0.1, 0.0, 0.0)), q * spline.value(1.2)));
  const GroupParameter<SO3> r(SO3::exp(Eigen::Vector3d(0.3, 0.1, -0.2)), "R");
  const SO3 r_measured = SO3::exp(Eigen::Vector3d(0.01, 0.0, 0.02)) * r.get();
  EXPECT_TRUE(evaluate(rotation_measurement_error(r_measured, r)).isApprox(Eigen::Vector3d(0.01, 0.0, 0.02), 1e-12));
  expect_jacobians_match_fd(rotation_measurement_error(r_measured, r));
}

TEST(SplineParameters, SolveWithTheOwningObjectsOnly) {
  // Star-tracker readings of a rotation about z at 0.2 rad/s, the spline starting at identity.
  const KnotSequence knots = KnotSequence::uniform(0.0, 10.0, 1.0, 4);
  SplineParameters<S3, 4> q(knots, std::vector<S3>(static_cast<std::size_t>(knots.num_control_vertices()),
                                                    S3::identity()), "q");
  Problem problem;
  const auto truth = [](double t) { return S3::exp(Eigen::Vector3d(0.0, 0.0, 0.1 * t)); };
  for (int k = 0; k <= 20; ++k)
    add_residual(problem, rotation_measurement_error(truth(0.5 * k), q.value(0.5 * k)), Eigen::Matrix3d::Identity() / 1e-3);
  const Summary summary = solve(problem, SolverOptions{});
  ASSERT_TRUE(summary.converged()) << summary.brief_report();
  const LieSpline<S3, 4> estimate = q.to_spline();
  for (double t : {0.0, 3.3, 7.1, 10.0}) EXPECT_LT(rotation_angle_between(estimate.value(t), truth(t)), 1e-6) << t;
}

}  // namespace
}  // namespace ctopt::expr
