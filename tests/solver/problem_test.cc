// Problem construction and validation (ctopt/solver/problem.hpp); the manifolds and the loss functions
// have their own files (manifold_test.cc, loss_function_test.cc).
#include "ctopt/solver/problem.hpp"

#include <cmath>
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/solver/lie_group_manifold.hpp"
#include "ctopt/solver/loss_function.hpp"
#include "ctopt/solver/manifold.hpp"
#include "test_residuals.hpp"

namespace ctopt {
namespace {

using test::expect_throw_with;

std::shared_ptr<const ResidualFunction> linear(int m, std::vector<int> sizes) {
  std::vector<Eigen::MatrixXd> a;
  for (int s : sizes) a.push_back(Eigen::MatrixXd::Ones(m, s));
  return std::make_shared<test::LinearResidual>(a, Eigen::VectorXd::Zero(m));
}

/// A residual that declares no sizes (unchecked).
class Unchecked final : public ResidualFunction {
 public:
  explicit Unchecked(int m) : m_(m) {}
  int residual_dim() const override { return m_; }
  bool evaluate(const double* const*, double* r, double* const*) const override {
    for (int i = 0; i < m_; ++i) r[i] = 0;
    return true;
  }

 private:
  int m_;
};

TEST(Problem, DenseIdsAndAccessors) {
  Problem p;
  double x[2] = {1, 2}, q[4] = {0, 0, 0, 1};
  const ParameterBlockId a = p.add_parameter_block(x, 2);
  const ParameterBlockId b = p.add_parameter_block(q, 4, std::make_shared<LieGroupManifold<S3>>());
  EXPECT_EQ(a.index, 0);
  EXPECT_EQ(b.index, 1);
  EXPECT_EQ(p.parameter_block_tangent_size(a), 2);
  EXPECT_EQ(p.parameter_block_tangent_size(b), 3);
  EXPECT_EQ(p.parameter_block_ambient_size(b), 4);
  EXPECT_EQ(p.parameter_block_values(b), q);
  EXPECT_EQ(p.parameter_block_manifold(a), nullptr);
  const ResidualBlockId r = p.add_residual_block(linear(3, {2}), {a});
  EXPECT_EQ(r.index, 0);
  EXPECT_EQ(p.num_residuals(), 3);
  EXPECT_EQ(p.residual_block_parameters(r).size(), 1u);
  EXPECT_EQ(p.parameter_block_num_residuals(a), 1);
  EXPECT_FALSE(p.is_parameter_block_constant(a));
  p.set_parameter_block_constant(a);
  EXPECT_TRUE(p.is_parameter_block_constant(a));
  p.set_parameter_block_variable(a);
  EXPECT_FALSE(p.is_parameter_block_constant(a));
}

TEST(Problem, BlocksWithEqualSqrtInformationShareOneCopyWithinTheLastFewRuns) {
  // A sensor's readings usually have the same S, a quadrature rule's alternate: the Problem stores
  // S once for blocks whose S equals that of one of the last 4 runs, a new copy otherwise, and an
  // empty matrix (identity) when none is given; a different loss with an equal S shares the S.
  Problem p;
  double x[2] = {1, 2};
  const ParameterBlockId a = p.add_parameter_block(x, 2);
  const Eigen::Matrix3d s1 = 2.0 * Eigen::Matrix3d::Identity();
  Eigen::Matrix3d s2 = s1;
  s2(0, 1) = 0.5;
  const auto huber = std::make_shared<HuberLoss>(1.0);
  const ResidualBlockId r0 = p.add_residual_block(linear(3, {2}), {a}, s1);
  const ResidualBlockId r1 = p.add_residual_block(linear(3, {2}), {a}, s1);
  const ResidualBlockId r2 = p.add_residual_block(linear(3, {2}), {a}, s2);
  const ResidualBlockId r3 = p.add_residual_block(linear(3, {2}), {a}, s1);  // as r0, 2 runs back
  const ResidualBlockId r4 = p.add_residual_block(linear(3, {2}), {a});
  const ResidualBlockId r5 = p.add_residual_block(linear(2, {2}), {a}, Eigen::Matrix2d::Identity());
  const ResidualBlockId r6 = p.add_residual_block(linear(3, {2}), {a}, s1, huber);  // S of r0, another ρ
  EXPECT_EQ(&p.residual_block_sqrt_information(r0), &p.residual_block_sqrt_information(r1));
  EXPECT_NE(&p.residual_block_sqrt_information(r1), &p.residual_block_sqrt_information(r2));
  EXPECT_EQ(&p.residual_block_sqrt_information(r3), &p.residual_block_sqrt_information(r0));
  EXPECT_EQ(&p.residual_block_sqrt_information(r6), &p.residual_block_sqrt_information(r0));
  EXPECT_EQ(p.residual_block_loss(r6), huber.get());
  EXPECT_EQ(p.residual_block_loss(r3), nullptr);
  EXPECT_EQ(p.residual_block_sqrt_information(r0), Eigen::MatrixXd(s1));
  EXPECT_EQ(p.residual_block_sqrt_information(r2), Eigen::MatrixXd(s2));
  EXPECT_EQ(p.residual_block_sqrt_information(r4).size(), 0);
  EXPECT_EQ(p.residual_block_sqrt_information(r5), Eigen::MatrixXd(Eigen::Matrix2d::Identity()));
  // More than 4 other runs after it: S is stored again.
  for (int k = 3; k <= 6; ++k) p.add_residual_block(linear(3, {2}), {a}, double(k) * Eigen::Matrix3d::Identity());
  const ResidualBlockId r11 = p.add_residual_block(linear(3, {2}), {a}, s1, huber);
  EXPECT_NE(&p.residual_block_sqrt_information(r11), &p.residual_block_sqrt_information(r0));
  EXPECT_EQ(p.residual_block_sqrt_information(r11), Eigen::MatrixXd(s1));
  EXPECT_EQ(p.residual_block_loss(r11), huber.get());
  // The cost uses each block's own S and ρ. r = A x with A = ones and x = (1, 2) is (3, 3, 3) or
  // (3, 3): |S1 r|² = 108, |S2 r|² = 7.5² + 6² + 6² = 128.25, identity 27 and 18, k · 1: 27 k²;
  // Huber(1) of 108: 2 √108 − 1.
  const double huber_108 = 2.0 * std::sqrt(108.0) - 1.0;
  const double expected = 0.5 * (108.0 + 108.0 + 128.25 + 108.0 + 27.0 + 18.0 + huber_108 +
                                 27.0 * (9.0 + 16.0 + 25.0 + 36.0) + huber_108);
  ASSERT_TRUE(p.evaluate_cost().has_value());
  EXPECT_NEAR(*p.evaluate_cost(), expected, 1e-12 * expected);
}

TEST(Problem, StorageBytesCountTheRecordsTheIdListsAndTheTextNames) {
  // 1000 residual blocks on 2 parameter blocks each, with one S: a 48-byte record and two 4-byte ids
  // per block (the vectors' growth slack at most doubles that), one S; text names add their strings.
  std::vector<double> x(1001, 1.0);
  Problem lazy, text;
  const auto namer = std::make_shared<const ReadingTimeNamer>("reading at t = ", " s");
  for (Problem* p : {&lazy, &text}) {
    for (double& v : x) p->add_parameter_block(&v, 1);
  }
  const Eigen::MatrixXd s = 3.0 * Eigen::MatrixXd::Identity(3, 3);
  for (int k = 0; k < 1000; ++k) {
    const std::vector<ParameterBlockId> ids{ParameterBlockId{k}, ParameterBlockId{k + 1}};
    lazy.add_residual_block(linear(3, {1, 1}), ids, s, nullptr, ResidualBlockName::at_time(namer, 0.5 * k));
    text.add_residual_block(linear(3, {1, 1}), ids, s, nullptr, "a reading at t = " + std::to_string(0.1 * k) + " s");
  }
  EXPECT_EQ(lazy.name_storage_bytes(), 0);
  EXPECT_GE(text.name_storage_bytes(), 1000 * 25);
  const std::int64_t per_block = 48 + 2 * 4;
  EXPECT_GE(lazy.storage_bytes(), 1000 * per_block);
  EXPECT_LE(lazy.storage_bytes(), 2 * 1000 * per_block + 1001 * 100);  // + the parameter blocks
  EXPECT_LE(std::abs(text.storage_bytes() - text.name_storage_bytes() - lazy.storage_bytes()), 64);  // the namer
  EXPECT_EQ(lazy.residual_block_name(ResidualBlockId{3}), "reading at t = 1.5 s");
}

TEST(Problem, ParameterBlockValidation) {
  Problem p;
  double x[3] = {1, 2, 3};
  expect_throw_with<InvalidArgument>([&] { p.add_parameter_block(nullptr, 3); }, "values pointer is null");
  expect_throw_with<InvalidArgument>([&] { p.add_parameter_block(x, 0); }, "ambient_size 0 is not >= 1");
  expect_throw_with<InvalidArgument>(
      [&] { p.add_parameter_block(x, 3, std::make_shared<LieGroupManifold<S3>>()); },
      "ambient_size 3 differs from the manifold's ambient size 4");
  double bad[2] = {1, std::numeric_limits<double>::quiet_NaN()};
  expect_throw_with<InvalidArgument>([&] { p.add_parameter_block(bad, 2); }, "value[1] = nan is not finite");
  p.add_parameter_block(x, 3);
  expect_throw_with<InvalidArgument>([&] { p.add_parameter_block(x, 3); }, "already added as parameter block 0");
  expect_throw_with<InvalidArgument>([&] { p.set_parameter_block_constant(ParameterBlockId{5}); },
                                     "unknown parameter block id 5");
  expect_throw_with<InvalidArgument>([&] { (void)p.is_parameter_block_constant(ParameterBlockId{-1}); },
                                     "unknown parameter block id -1");
  expect_throw_with<InvalidArgument>([&] { (void)p.residual_block_dim(ResidualBlockId{0}); },
                                     "unknown residual block id 0");
  expect_throw_with<InvalidArgument>([] { EuclideanManifold m(0); }, "size 0 is not >= 1");
}

TEST(Problem, ResidualBlockValidation) {
  Problem p;
  double x[2] = {1, 2}, y[3] = {1, 2, 3};
  const ParameterBlockId a = p.add_parameter_block(x, 2);
  const ParameterBlockId b = p.add_parameter_block(y, 3);
  expect_throw_with<InvalidArgument>([&] { p.add_residual_block(nullptr, {a}); }, "residual function is null");
  expect_throw_with<InvalidArgument>([&] { p.add_residual_block(std::make_shared<Unchecked>(0), {a}); },
                                     "residual_dim() = 0 is not >= 1");
  expect_throw_with<InvalidArgument>([&] { p.add_residual_block(linear(2, {2}), {}); }, "no parameter blocks");
  expect_throw_with<InvalidArgument>([&] { p.add_residual_block(linear(2, {2}), {ParameterBlockId{7}}); },
                                     "blocks[0] = 7 is not a parameter block id");
  expect_throw_with<InvalidArgument>([&] { p.add_residual_block(linear(2, {2, 2}), {a, a}); },
                                     "parameter block 0 appears more than once");
  expect_throw_with<InvalidArgument>([&] { p.add_residual_block(linear(2, {2}), {a, b}); },
                                     "expects 1 parameter blocks, got 2");
  expect_throw_with<InvalidArgument>([&] { p.add_residual_block(linear(2, {2}), {b}); },
                                     "has ambient/tangent size 3/3 but the residual function expects 2/2");
  expect_throw_with<InvalidArgument>([&] { p.add_residual_block(linear(2, {2}), {a}, Eigen::MatrixXd::Identity(2, 3)); },
                                     "sqrt_information is 2x3, expected square 2x2");
  expect_throw_with<InvalidArgument>([&] { p.add_residual_block(linear(2, {2}), {a}, Eigen::MatrixXd::Identity(3, 3)); },
                                     "sqrt_information is 3x3 but residual_dim() is 2");
  Eigen::MatrixXd s = Eigen::MatrixXd::Identity(2, 2);
  s(1, 0) = std::numeric_limits<double>::infinity();
  expect_throw_with<InvalidArgument>([&] { p.add_residual_block(linear(2, {2}), {a}, s); },
                                     "sqrt_information has non-finite entries: [[1, 0], [inf, 1]]");
  // Nothing was added by the failed calls.
  EXPECT_EQ(p.num_residual_blocks(), 0);
  EXPECT_EQ(p.parameter_block_num_residuals(a), 0);
  // An unchecked function accepts any sizes.
  EXPECT_EQ(p.add_residual_block(std::make_shared<Unchecked>(1), {a, b}).index, 0);
}

TEST(Problem, CheckParametersFiniteNamesBlockAndCoordinate) {
  Problem p;
  double x[2] = {1, 2};
  p.add_parameter_block(x, 2);
  x[1] = -std::numeric_limits<double>::infinity();
  expect_throw_with<InvalidArgument>([&] { p.check_parameters_finite(); },
                                     "parameter block 0 value[1] = -inf is not finite");
}

TEST(Problem, EvaluateCostAppliesWeightAndLoss) {
  Problem p;
  double x[1] = {3};
  const ParameterBlockId a = p.add_parameter_block(x, 1);
  p.add_residual_block(linear(1, {1}), {a}, Eigen::MatrixXd::Constant(1, 1, 2.0));  // r = 6
  EXPECT_DOUBLE_EQ(*p.evaluate_cost(), 18.0);
  p.add_residual_block(linear(1, {1}), {a}, {}, std::make_shared<HuberLoss>(1.0));  // s = 9: 2*3-1 = 5
  EXPECT_DOUBLE_EQ(*p.evaluate_cost(), 18.0 + 2.5);
}

TEST(Problem, ManyBlocksAreCheap) {
  // 200k blocks and residuals: construction must be linear (this would time out if O(N^2)).
  const int n = 200000;
  std::vector<double> x(static_cast<std::size_t>(n), 1.0);
  Problem p;
  const auto f = linear(1, {1, 1});
  std::vector<ParameterBlockId> ids;
  for (int i = 0; i < n; ++i) ids.push_back(p.add_parameter_block(&x[static_cast<std::size_t>(i)], 1));
  for (int i = 0; i + 1 < n; ++i) p.add_residual_block(f, {ids[static_cast<std::size_t>(i)], ids[static_cast<std::size_t>(i) + 1]});
  EXPECT_EQ(p.num_parameter_blocks(), n);
  EXPECT_EQ(p.num_residual_blocks(), n - 1);
}

}  // namespace
}  // namespace ctopt
