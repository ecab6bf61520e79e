// ctopt/solver/covariance.hpp: the covariance of selected blocks = the matching blocks of H⁻¹, and of linear maps of them (A H⁻¹ Aᵀ).
#include "ctopt/solver/covariance.hpp"

#include <cmath>
#include <memory>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "ctopt/solver/linear_solver.hpp"
#include "ctopt/solver/solver.hpp"
#include "test_residuals.hpp"

namespace ctopt {
namespace {

using test::expect_throw_with;

struct Chain {
  std::vector<Eigen::Vector2d> x;
  Problem problem;
  std::vector<ParameterBlockId> ids;
  Eigen::MatrixXd h;  // dense weighted JᵀJ
  explicit Chain(int n) : x(static_cast<std::size_t>(n)), h(Eigen::MatrixXd::Zero(2 * n, 2 * n)) {
    std::mt19937 rng(17);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (int i = 0; i < n; ++i) {
      x[static_cast<std::size_t>(i)] = Eigen::Vector2d(n01(rng), n01(rng));
      ids.push_back(problem.add_parameter_block(x[static_cast<std::size_t>(i)].data(), 2));
    }
    auto add = [&](std::vector<int> blocks) {
      const int m = 3;
      std::vector<Eigen::MatrixXd> a;
      Eigen::MatrixXd full = Eigen::MatrixXd::Zero(m, 2 * n);
      std::vector<ParameterBlockId> b;
      for (int k : blocks) {
        Eigen::MatrixXd ak(m, 2);
        for (Eigen::Index e = 0; e < ak.size(); ++e) ak.data()[e] = n01(rng);
        full.middleCols(2 * k, 2) = ak;
        a.push_back(ak);
        b.push_back(ids[static_cast<std::size_t>(k)]);
      }
      Eigen::MatrixXd s = Eigen::MatrixXd::Identity(m, m) * 3.0;
      s(0, 2) = 0.5;
      problem.add_residual_block(std::make_shared<test::LinearResidual>(a, Eigen::VectorXd::Ones(m)), b, s);
      h += (s * full).transpose() * (s * full);
    };
    for (int i = 0; i < n; ++i) add({i});
    for (int i = 0; i + 1 < n; ++i) add({i, i + 1});
  }
};

TEST(Covariance, EqualsInverseHessianOnALinearProblem) {
  for (const LinearSolverType type : {LinearSolverType::kCholmod, LinearSolverType::kEigenSimplicialLDLT}) {
    if (type == LinearSolverType::kCholmod && !cholmod_available()) continue;
    Chain c(10);
    solve(c.problem);
    const Eigen::MatrixXd inv = c.h.inverse();
    CovarianceOptions o;
    o.linear_solver = type;
    const Covariance cov = compute_covariance(c.problem, {c.ids[7], c.ids[2]}, o);
    EXPECT_NEAR((cov.block(c.ids[2]) - inv.block(4, 4, 2, 2)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((cov.block(c.ids[7]) - inv.block(14, 14, 2, 2)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((cov.block(c.ids[2], c.ids[7]) - inv.block(4, 14, 2, 2)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((cov.block(c.ids[7], c.ids[2]) - inv.block(14, 4, 2, 2)).norm(), 0.0, 1e-12);
    EXPECT_EQ(cov.joint().rows(), 4);
    EXPECT_NEAR((cov.joint().topLeftCorner(2, 2) - inv.block(14, 14, 2, 2)).norm(), 0.0, 1e-12);
  }
}

TEST(Covariance, ConstantBlocksAreExcludedFromTheHessian) {
  Chain c(6);
  c.problem.set_parameter_block_constant(c.ids[0]);
  const Eigen::MatrixXd reduced = c.h.bottomRightCorner(10, 10).inverse();
  const Covariance cov = compute_covariance(c.problem, {c.ids[1]});
  EXPECT_NEAR((cov.block(c.ids[1]) - reduced.topLeftCorner(2, 2)).norm(), 0.0, 1e-12);
}

TEST(Covariance, ErrorPaths) {
  Chain c(4);
  expect_throw_with<InvalidArgument>([&] { compute_covariance(c.problem, {ParameterBlockId{9}}); },
                                     "unknown parameter block id 9");
  expect_throw_with<InvalidArgument>([&] { compute_covariance(c.problem, {c.ids[1], c.ids[1]}); },
                                     "parameter block 1 is listed twice");
  c.problem.set_parameter_block_constant(c.ids[3]);
  expect_throw_with<InvalidArgument>([&] { compute_covariance(c.problem, {c.ids[3]}); },
                                     "parameter block 3 is constant");
  const Covariance cov = compute_covariance(c.problem, {c.ids[0]});
  expect_throw_with<InvalidArgument>([&] { (void)cov.block(c.ids[1]); }, "parameter block 1 was not among");
  CovarianceOptions o;
  o.num_threads = 0;
  expect_throw_with<InvalidArgument>([&] { compute_covariance(c.problem, {c.ids[0]}, o); }, "num_threads = 0");

  // Unobserved direction: only x0 + x1 is measured.
  double a[1] = {1.0}, b[1] = {2.0}, lonely[1] = {0.0};
  Problem p;
  const ParameterBlockId ia = p.add_parameter_block(a, 1), ib = p.add_parameter_block(b, 1);
  const ParameterBlockId il = p.add_parameter_block(lonely, 1);
  p.add_residual_block(std::make_shared<test::LinearResidual>(
                           std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1)},
                           Eigen::VectorXd::Zero(1)),
                       {ia, ib});
  expect_throw_with<DomainError>([&] { compute_covariance(p, {ia}); }, "the Hessian is not positive definite");
  expect_throw_with<InvalidArgument>([&] { compute_covariance(p, {il}); }, "not touched by any residual block");
}

TEST(LinearMapCovariance, EqualsAHinvATOnALinearProblem) {
  Chain c(10);
  solve(c.problem);
  const Eigen::MatrixXd inv = c.h.inverse();
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto random = [&](int r, int k) {
    Eigen::MatrixXd m(r, k);
    for (Eigen::Index e = 0; e < m.size(); ++e) m.data()[e] = n01(rng);
    return m;
  };
  // y0 = A3 δx3 + A4 δx4 + A8 δx8 (3 rows), y1 = A0 δx0 (1 row).
  TangentLinearMap y0{3, {{c.ids[3], random(3, 2)}, {c.ids[4], random(3, 2)}, {c.ids[8], random(3, 2)}}};
  TangentLinearMap y1{1, {{c.ids[0], random(1, 2)}}};
  Eigen::MatrixXd a0 = Eigen::MatrixXd::Zero(3, 20), a1 = Eigen::MatrixXd::Zero(1, 20);
  for (const auto& [id, a] : y0.terms) a0.middleCols(2 * static_cast<int>(id.index), 2) = a;
  a1.leftCols(2) = y1.terms[0].second;
  const std::vector<Eigen::MatrixXd> cov = compute_linear_map_covariances(c.problem, {y0, y1});
  ASSERT_EQ(cov.size(), 2u);
  EXPECT_NEAR((cov[0] - a0 * inv * a0.transpose()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((cov[1] - a1 * inv * a1.transpose()).norm(), 0.0, 1e-12);
}

TEST(LinearMapCovariance, ErrorPaths) {
  Chain c(4);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Ones(2, 2);
  expect_throw_with<InvalidArgument>([&] { compute_linear_map_covariances(c.problem, {TangentLinearMap{0, {}}}); },
                                     "map 0: rows = 0, expected at least 1");
  expect_throw_with<InvalidArgument>([&] { compute_linear_map_covariances(c.problem, {TangentLinearMap{2, {}}}); },
                                     "map 0: no terms");
  expect_throw_with<InvalidArgument>(
      [&] { compute_linear_map_covariances(c.problem, {TangentLinearMap{3, {{c.ids[1], a}}}}); },
      "the matrix of parameter block 1 is 2 x 2, expected 3 x 2");
  Eigen::MatrixXd nan = a;
  nan(0, 1) = std::nan("");
  expect_throw_with<InvalidArgument>(
      [&] { compute_linear_map_covariances(c.problem, {TangentLinearMap{2, {{c.ids[1], nan}}}}); },
      "the matrix of parameter block 1 is not finite");
  expect_throw_with<InvalidArgument>(
      [&] { compute_linear_map_covariances(c.problem, {TangentLinearMap{2, {{c.ids[1], a}, {c.ids[1], a}}}}); },
      "parameter block 1 is listed twice");
  expect_throw_with<InvalidArgument>(
      [&] { compute_linear_map_covariances(c.problem, {TangentLinearMap{2, {{ParameterBlockId{9}, a}}}}); },
      "unknown parameter block id 9");
  c.problem.set_parameter_block_constant(c.ids[3]);
  expect_throw_with<InvalidArgument>(
      [&] { compute_linear_map_covariances(c.problem, {TangentLinearMap{2, {{c.ids[3], a}}}}); },
      "parameter block 3 is constant");
}

}  // namespace
}  // namespace ctopt
