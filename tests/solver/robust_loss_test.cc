// Robust losses: the corrected residual/Jacobian reproduce the gradient and the Triggs Hessian of
// the robustified cost (checked by finite differences), and an outlier's influence is bounded.
#include <cmath>
#include <memory>
#include <random>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "ctopt/solver/loss_function.hpp"
#include "ctopt/solver/robust_correction.hpp"
#include "ctopt/solver/robust_loss_kind.hpp"
#include "ctopt/solver/solver.hpp"
#include "ctopt/core/error.hpp"
#include "test_residuals.hpp"

namespace ctopt {
namespace {

using test::RowMatrix;

/// For a linear residual r(x) = A x − b, checks J̃ᵀ r̃ = ∇(½ρ) and J̃ᵀ J̃ = ∇²(½ρ) (when the
/// curvature term applies) or ρ' AᵀA (when it is dropped) by central differences.
void check_correction(const LossFunction& loss, const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                      const Eigen::VectorXd& x, bool expect_curvature) {
  const auto cost = [&](const Eigen::VectorXd& v) {
    const double s = (a * v - b).squaredNorm();
    double rho[3];
    loss.evaluate(s, rho);
    return 0.5 * rho[0];
  };
  const auto gradient = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd g(v.size());
    const double h = 1e-6;
    for (Eigen::Index c = 0; c < v.size(); ++c) {
      Eigen::VectorXd p = v, m = v;
      p(c) += h;
      m(c) -= h;
      g(c) = (cost(p) - cost(m)) / (2 * h);
    }
    return g;
  };
  Eigen::VectorXd r = a * x - b;
  RowMatrix j = a;
  const double s = r.squaredNorm();
  double rho[3];
  loss.evaluate(s, rho);
  const RobustCorrection corr(s, rho);
  EXPECT_EQ(corr.alpha_sq_norm != 0.0, expect_curvature) << "s = " << s;
  corr.correct_jacobian(static_cast<int>(r.size()), static_cast<int>(x.size()), r.data(), j.data());
  corr.correct_residual(static_cast<int>(r.size()), r.data());
  const Eigen::VectorXd g = j.transpose() * r;
  EXPECT_NEAR((g - gradient(x)).norm(), 0.0, 1e-6 * (1 + g.norm()));
  const Eigen::MatrixXd h = j.transpose() * j;
  if (expect_curvature) {
    const Eigen::MatrixXd numeric = test::numeric_jacobian(gradient, x, 1e-4);
    EXPECT_NEAR((h - numeric).norm(), 0.0, 1e-4 * (1 + h.norm()));
  } else {
    EXPECT_NEAR((h - rho[1] * a.transpose() * a).norm(), 0.0, 1e-12 * (1 + h.norm()));
  }
}

TEST(RobustCorrection, GradientAndHessianMatchFiniteDifferencesOfTheRobustCost) {
  std::mt19937 rng(9);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::MatrixXd a(3, 2);
  for (Eigen::Index e = 0; e < a.size(); ++e) a.data()[e] = n01(rng);
  const Eigen::VectorXd x = Eigen::Vector2d(0.3, -0.2);
  const CauchyLoss cauchy(2.0);
  const HuberLoss huber(0.5);
  // Small residual: Cauchy inside its scale (D = (b² − s)/(b² + s) > 0) -> curvature used.
  check_correction(cauchy, a, a * x - Eigen::Vector3d(0.3, -0.4, 0.2), x, true);
  // Huber inlier: ρ'' = 0, plain least squares.
  check_correction(huber, a, a * x - Eigen::Vector3d(0.1, -0.2, 0.1), x, false);
  // Huber outlier: ρ' + 2sρ'' = 0 exactly, curvature dropped, J̃ᵀJ̃ = ρ' JᵀJ.
  check_correction(huber, a, a * x - Eigen::Vector3d(3.0, -2.0, 1.0), x, false);
  // Cauchy far outside its scale: D < 0, curvature dropped.
  check_correction(cauchy, a, a * x - Eigen::Vector3d(10.0, -8.0, 5.0), x, false);
}

TEST(RobustCorrection, ZeroResidualAndNonPositiveDerivative) {
  double rho[3] = {0.0, 1.0, -0.5};
  const RobustCorrection zero(0.0, rho);
  EXPECT_EQ(zero.alpha_sq_norm, 0.0);
  EXPECT_EQ(zero.residual_scaling, 1.0);
  double bad[3] = {1.0, 0.0, 0.0};
  const RobustCorrection off(1.0, bad);
  EXPECT_EQ(off.residual_scaling, 0.0);
  EXPECT_EQ(off.sqrt_rho1, 0.0);
}

/// Estimate a scalar location from y_i with residuals x − y_i.
Summary fit_location(const std::vector<double>& y, std::shared_ptr<const LossFunction> loss, double* x) {
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 1);
  for (const double yi : y) {
    p.add_residual_block(std::make_shared<test::LinearResidual>(std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Ones(1, 1)},
                                                                Eigen::VectorXd::Constant(1, yi)),
                         {id}, {}, loss);
  }
  SolverOptions o;
  o.function_tolerance = 1e-15;
  o.max_iterations = 200;
  return solve(p, o);
}

TEST(RobustLoss, OutlierInfluenceIsBounded) {
  const std::vector<double> y = {0.9, 1.1, 1.0, 0.95, 1.05, 100.0};  // one gross outlier
  double x_ls = 0.0, x_huber = 0.0, x_cauchy = 0.0;
  fit_location(y, nullptr, &x_ls);
  EXPECT_NEAR(x_ls, (0.9 + 1.1 + 1.0 + 0.95 + 1.05 + 100.0) / 6.0, 1e-10);
  // Huber(a): inliers within a of x, outlier clamped: Σ_in (x − y_i) − a = 0  ⇒  x = (Σ_in y + a) / 5.
  const double a = 0.2;
  const Summary sh = fit_location(y, std::make_shared<HuberLoss>(a), &x_huber);
  EXPECT_TRUE(sh.converged()) << sh.full_report();
  EXPECT_NEAR(x_huber, (5.0 + a) / 5.0, 1e-9);
  const Summary sc = fit_location(y, std::make_shared<CauchyLoss>(0.2), &x_cauchy);
  EXPECT_TRUE(sc.converged()) << sc.full_report();
  EXPECT_LT(std::abs(x_cauchy - 1.0), 0.01);
  EXPECT_GT(std::abs(x_ls - 1.0), 10.0);
}

/// The message of the InvalidArgument `f` throws ("" if it throws nothing).
template <class F>
std::string invalid_argument_message(F f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(RobustLossKind, NamesRoundTripAndUnknownNamesAreRejected) {
  for (RobustLoss l : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy})
    EXPECT_EQ(parse_robust_loss(to_string(l)), l);
  EXPECT_EQ(to_string(RobustLoss::kHuber), "huber");
  EXPECT_EQ(invalid_argument_message([] { parse_robust_loss("tukey"); }),
            "robust loss 'tukey', expected none, huber or cauchy");
  EXPECT_EQ(invalid_argument_message([] { parse_robust_loss(""); }), "robust loss '', expected none, huber or cauchy");
}

TEST(RobustLossKind, MakesTheNamedLossAtItsScale) {
  EXPECT_EQ(make_robust_loss(RobustLoss::kNone, 5.0), nullptr);
  EXPECT_EQ(make_robust_loss(RobustLoss::kNone, std::nan("")), nullptr);  // the scale is unused then
  const double s = 100.0;  // |r| = 10 > c = 2: both losses are beyond their quadratic part
  double got[3], want[3];
  make_robust_loss(RobustLoss::kHuber, 2.0)->evaluate(s, got);
  HuberLoss(2.0).evaluate(s, want);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(got[k], want[k]);
  make_robust_loss(RobustLoss::kCauchy, 2.0)->evaluate(s, got);
  CauchyLoss(2.0).evaluate(s, want);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(got[k], want[k]);
  EXPECT_EQ(invalid_argument_message([] { make_robust_loss(RobustLoss::kHuber, 0.0); }),
            "robust loss huber: scale 0, expected a finite number > 0");
  EXPECT_EQ(invalid_argument_message([] { make_robust_loss(RobustLoss::kCauchy, INFINITY); }),
            "robust loss cauchy: scale inf, expected a finite number > 0");
}

}  // namespace
}  // namespace ctopt
