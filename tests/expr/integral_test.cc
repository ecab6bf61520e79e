// Integral error terms (Section III.H): the quadrature of residual blocks equals analytic integrals
// of polynomials (Simpson exact up to degree 3; trapezoid with its known h² error term), with
// time-varying weights; each block's Jacobian is the weighted Jacobian of f; error paths.
#include <gtest/gtest.h>

#include "ctopt/expr.hpp"
#include "ctopt/expr/integral.hpp"

namespace ctopt::expr {
namespace {

TEST(ExprIntegral, SimpsonIsExactForCubicIntegrand) {
  // f(t) = x t + c (x a design 2-vector), W(t) = (1 + t) 1  →  ∫_0^2 |x t + c|² (1 + t) dt.
  Eigen::Vector2d x(0.7, -1.3);
  const Eigen::Vector2d c(0.2, 0.5);
  const auto blocks = integral_residual_blocks([&](double t) { return vector_variable(x, "x") * t + c; }, 0.0, 2.0,
                                               5, QuadratureRule::kSimpson, [](double t) {
                                                 return Eigen::MatrixXd(std::sqrt(1.0 + t) * Eigen::MatrixXd::Identity(2, 2));
                                               });
  ASSERT_EQ(blocks.size(), 5u);
  // Analytic: ∫ (a t² + b t + d)(1 + t) with a = |x|², b = 2 xᵀc, d = |c|².
  const double a = x.squaredNorm(), b = 2 * x.dot(c), d = c.squaredNorm();
  const double T = 2.0;
  const double exact = a * (std::pow(T, 3) / 3 + std::pow(T, 4) / 4) + b * (T * T / 2 + std::pow(T, 3) / 3) +
                       d * (T + T * T / 2);
  EXPECT_NEAR(weighted_squared_norm(blocks), exact, 1e-12 * exact);
}

TEST(ExprIntegral, TrapezoidHasItsKnownErrorTerm) {
  // ∫_0^1 (s t)² dt = s²/3; the composite trapezoid rule gives s²/3 + s² h²/6.
  double s = 1.7;
  for (int n : {2, 3, 11}) {
    const auto blocks = integral_residual_blocks([&](double t) { return scalar_variable(&s, "s") * t; }, 0.0, 1.0, n,
                                                 QuadratureRule::kTrapezoid, Eigen::MatrixXd::Identity(1, 1));
    const double h = 1.0 / (n - 1);
    EXPECT_NEAR(weighted_squared_norm(blocks), s * s / 3 + s * s * h * h / 6, 1e-13) << n;
  }
}

TEST(ExprIntegral, WeightsAndNodes) {
  const auto p = quadrature_points(1.0, 3.0, 5, QuadratureRule::kSimpson);
  ASSERT_EQ(p.size(), 5u);
  const double w[] = {1.0 / 6, 4.0 / 6, 2.0 / 6, 4.0 / 6, 1.0 / 6};
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(p[i].t, 1.0 + 0.5 * i);
    EXPECT_DOUBLE_EQ(p[i].weight, w[i]);
  }
  const auto q = quadrature_points(0.0, 1.0, 3, QuadratureRule::kTrapezoid);
  EXPECT_DOUBLE_EQ(q[0].weight, 0.25);
  EXPECT_DOUBLE_EQ(q[1].weight, 0.5);
  EXPECT_DOUBLE_EQ(q[2].weight, 0.25);
}

TEST(ExprIntegral, BlockJacobianIsScaledByItsWeight) {
  Eigen::Vector2d x(0.3, 0.4);
  const auto blocks = integral_residual_blocks([&](double t) { return vector_variable(x, "x") * t; }, 0.0, 1.0, 3,
                                               QuadratureRule::kSimpson, Eigen::MatrixXd::Identity(2, 2));
  // Middle node: t = 0.5, w = 4/6 → S = sqrt(2/3) 1; the raw Jacobian is t 1.
  const ResidualBlock& b = blocks[1];
  EXPECT_NEAR(b.sqrt_information(0, 0), std::sqrt(4.0 / 6.0), 1e-15);
  const double* params[] = {x.data()};
  double r[2], j[4];
  double* jac[] = {j};
  ASSERT_TRUE(b.function->evaluate(params, r, jac));
  EXPECT_DOUBLE_EQ(j[0], 0.5);
  EXPECT_DOUBLE_EQ(j[3], 0.5);
  EXPECT_NE(b.description().find("0.5 * x"), std::string::npos) << b.description();
}

TEST(ExprIntegral, AQuadratureNodeNamerNamesTheNodesOfQuadraturePoints) {
  // The lazy names of integral blocks carry the times quadrature_points gives the nodes.
  const std::vector<QuadraturePoint> points = quadrature_points(0.5, 2.0, 7, QuadratureRule::kSimpson);
  const QuadratureNodeNamer namer("bias random-walk", 0.5, 2.0, 7);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(namer.name(i), "bias random-walk at t = " + format_double(points[static_cast<std::size_t>(i)].t) +
                                 " s (quadrature node " + std::to_string(i) + " of 7)");
  }
  EXPECT_EQ(namer.name(6), "bias random-walk at t = 2 s (quadrature node 6 of 7)");
}

TEST(ExprIntegral, ErrorPaths) {
  double s = 1.0;
  const auto f = [&](double t) { return scalar_variable(&s) * t; };
  const Eigen::MatrixXd one = Eigen::MatrixXd::Identity(1, 1);
  try {
    (void)integral_residual_blocks(f, 0.0, 1.0, 4, QuadratureRule::kSimpson, one);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("Simpson rule with 4 points, expected an odd number >= 3"), std::string::npos)
        << e.what();
  }
  try {
    (void)integral_residual_blocks(f, 0.0, 1.0, 1, QuadratureRule::kTrapezoid, one);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("trapezoid rule with 1 points, expected at least 2"), std::string::npos)
        << e.what();
  }
  try {
    (void)integral_residual_blocks(f, 1.0, 1.0, 3, QuadratureRule::kTrapezoid, one);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("interval [1, 1], expected finite t0 < t1"), std::string::npos) << e.what();
  }
  try {
    (void)integral_residual_blocks(f, 0.0, 1.0, 3, QuadratureRule::kTrapezoid, Eigen::MatrixXd::Identity(2, 2));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("sqrt weight at t = 0 is 2 x 2, expected 1 x 1"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ctopt::expr
