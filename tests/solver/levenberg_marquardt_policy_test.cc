// The Levenberg–Marquardt policy (lib/solver/src/levenberg_marquardt_policy.hpp) on its own,
// against a fake linear solver that records what it is given and returns what the test says:
//  * the step solves (H + λD) δ = −g: the fake sees diag(H) + λ·clamp(diag(H)) on H's diagonal
//    (Damping::kScaledDiagonal, both clamps active), diag(H) + λ (kIdentity), diag(H) (Gauss–Newton)
//    and −g as the right-hand side; the model decrease is ½ δᵀ(λDδ − g);
//  * a factorization that is not positive definite, a backend failure (in the factorization or
//    the solve) and a non-finite δ are reported as such, with the backend's message;
//  * acceptance: the model and the cost must decrease and ρ exceed min_relative_decrease;
//  * λ: Nielsen's update on acceptance (shrinks by up to 3, grows for 0 < ρ < ½), ×ν with ν
//    doubling on each rejection in a row and reset by an acceptance; the damping limit is reached
//    only when λ exceeds max_lambda, and its termination says λ, the limit and the last failure.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "ctopt/solver/problem.hpp"
#include "levenberg_marquardt_policy.hpp"  // lib/solver/src
#include "normal_equations.hpp"
#include "program.hpp"
#include "termination.hpp"
#include "test_residuals.hpp"
#include "thread_pool.hpp"

namespace ctopt {
namespace {

using detail::LevenbergMarquardtPolicy;
using detail::StepStatus;

/// A linear solver that records the diagonal of the matrix it factorizes and the right-hand side
/// it solves with, and returns the status, message and step it was told to.
class FakeLinearSolver final : public LinearSolver {
 public:
  const char* name() const override { return "FAKE"; }
  FactorizationStatus analyze(const SymmetricCscMatrix&, std::string*) override { return FactorizationStatus::kSuccess; }
  FactorizationStatus factorize(const SymmetricCscMatrix& m, std::string* message) override {
    ++factorizations;
    factorized_diagonal.clear();
    for (int c = 0; c < m.n; ++c) factorized_diagonal.push_back(m.values[static_cast<std::size_t>(m.col_ptr[c + 1] - 1)]);
    if (factorize_status != FactorizationStatus::kSuccess && message) *message = failure_message;
    return factorize_status;
  }
  bool solve(const double* b, double* x, std::string* message) override {
    rhs.assign(b, b + step.size());
    for (std::size_t c = 0; c < step.size(); ++c) x[c] = step[c];
    if (!solve_ok && message) *message = failure_message;
    return solve_ok;
  }
  void pivots(double* d) const override {
    for (std::size_t c = 0; c < step.size(); ++c) d[c] = 1.0;
  }

  // What the test sets.
  FactorizationStatus factorize_status = FactorizationStatus::kSuccess;
  bool solve_ok = true;
  std::string failure_message;
  std::vector<double> step;
  // What the fake saw.
  int factorizations = 0;
  std::vector<double> factorized_diagonal;
  std::vector<double> rhs;
};

/// The normal equations of r = A x − b with x = (x0 ∈ R², x1 ∈ R), A = diag(2⁻¹⁴, 2, 2⁷⁰) and
/// b = (1, 3, 1), at x = 0: diag(H) = (2⁻²⁸, 4, 2¹⁴⁰) — below min_diagonal = 1e-6, between the
/// clamps, above max_diagonal = 1e32 — and g = Aᵀ(Ax − b) = −(2⁻¹⁴, 6, 2⁷⁰), all exact.
class DampedSystem : public testing::Test {
 protected:
  DampedSystem() {
    const auto x0 = problem_.add_parameter_block(x0_, 2);
    const auto x1 = problem_.add_parameter_block(x1_, 1);
    Eigen::MatrixXd a0 = Eigen::MatrixXd::Zero(2, 2);
    a0(0, 0) = kSmall;
    a0(1, 1) = 2.0;
    problem_.add_residual_block(std::make_shared<test::LinearResidual>(std::vector<Eigen::MatrixXd>{a0},
                                                                       Eigen::Vector2d(1.0, 3.0)),
                                {x0});
    problem_.add_residual_block(std::make_shared<test::LinearResidual>(
                                    std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Constant(1, 1, kLarge)},
                                    Eigen::VectorXd::Constant(1, 1.0)),
                                {x1});
    program_ = std::make_unique<detail::Program>(problem_);
    normal_ = std::make_unique<detail::NormalEquations>(*program_);
    detail::ThreadPool pool(1);
    EXPECT_TRUE(program_->evaluate(normal_.get(), pool, 0).ok);
    normal_->reduce(pool);
    // Two variable blocks: no reordering, so column c is coordinate c of (x0, x1).
    EXPECT_EQ(program_->param_of_var(0), 0);
    EXPECT_EQ(normal_->diagonal(), (std::vector<double>{kSmall * kSmall, 4.0, kLarge * kLarge}));
    EXPECT_EQ(normal_->gradient(), (std::vector<double>{-kSmall, -6.0, -kLarge}));
    solver_.step = {0.5, -0.25, 1e-3};
  }

  static inline const double kSmall = std::ldexp(1.0, -14);
  static inline const double kLarge = std::ldexp(1.0, 70);

  static SolverOptions lm(double initial_lambda, Damping damping = Damping::kScaledDiagonal) {
    SolverOptions o;
    o.initial_lambda = initial_lambda;
    o.damping = damping;
    o.min_diagonal = 1e-6;
    o.max_diagonal = 1e32;
    return o;
  }

  StepStatus compute(LevenbergMarquardtPolicy& policy) {
    message_.clear();
    return policy.compute_step(*normal_, solver_, delta_, message_);
  }

  double x0_[2] = {0.0, 0.0};
  double x1_[1] = {0.0};
  Problem problem_;
  std::unique_ptr<detail::Program> program_;
  std::unique_ptr<detail::NormalEquations> normal_;
  FakeLinearSolver solver_;
  double delta_[3] = {0.0, 0.0, 0.0};
  std::string message_;
};

TEST_F(DampedSystem, TheStepSolvesHPlusLambdaTimesTheClampedDiagonal) {
  LevenbergMarquardtPolicy policy(lm(0.5), 3);
  ASSERT_EQ(compute(policy), StepStatus::kOk) << message_;
  EXPECT_EQ(policy.damping(), (std::vector<double>{0.5 * 1e-6, 0.5 * 4.0, 0.5 * 1e32}));
  EXPECT_EQ(solver_.factorized_diagonal,
            (std::vector<double>{kSmall * kSmall + 0.5 * 1e-6, 4.0 + 2.0, kLarge * kLarge + 0.5 * 1e32}));
  EXPECT_EQ(solver_.rhs, (std::vector<double>{kSmall, 6.0, kLarge}));  // −g
  EXPECT_EQ(std::vector<double>(delta_, delta_ + 3), solver_.step);
  // ½ Σ δ (λDδ − g)
  const double expected =
      0.5 * (0.5 * (0.5e-6 * 0.5 + kSmall) + -0.25 * (2.0 * -0.25 + 6.0) + 1e-3 * (0.5e32 * 1e-3 + kLarge));
  EXPECT_DOUBLE_EQ(policy.model_decrease(delta_, normal_->gradient()), expected);
}

TEST_F(DampedSystem, IdentityDampingAddsLambdaAndGaussNewtonNothing) {
  LevenbergMarquardtPolicy identity(lm(0.5, Damping::kIdentity), 3);
  ASSERT_EQ(compute(identity), StepStatus::kOk);
  EXPECT_EQ(solver_.factorized_diagonal, (std::vector<double>{kSmall * kSmall + 0.5, 4.5, kLarge * kLarge + 0.5}));

  SolverOptions gn = lm(0.5);
  gn.algorithm = Algorithm::kGaussNewton;
  LevenbergMarquardtPolicy gauss_newton(gn, 3);
  EXPECT_TRUE(gauss_newton.gauss_newton());
  EXPECT_EQ(gauss_newton.lambda(), 0.0);
  ASSERT_EQ(compute(gauss_newton), StepStatus::kOk);
  EXPECT_EQ(solver_.factorized_diagonal, normal_->diagonal());
  EXPECT_EQ(gauss_newton.damping(), (std::vector<double>{0.0, 0.0, 0.0}));
  // ½ δᵀ(−g): the Gauss–Newton model.
  EXPECT_DOUBLE_EQ(gauss_newton.model_decrease(delta_, normal_->gradient()), 0.5 * (0.5 * kSmall - 1.5 + 1e-3 * kLarge));
}

TEST_F(DampedSystem, FailuresOfTheLinearSolveAreReportedWithTheBackendsMessage) {
  LevenbergMarquardtPolicy policy(lm(1e-4), 3);
  solver_.factorize_status = FactorizationStatus::kNotPositiveDefinite;
  solver_.failure_message = "FAKE: pivot -1 at column 2 of 3";
  EXPECT_EQ(compute(policy), StepStatus::kNotPositiveDefinite);
  EXPECT_EQ(message_, "FAKE: pivot -1 at column 2 of 3");

  solver_.factorize_status = FactorizationStatus::kFailure;
  solver_.failure_message = "FAKE: out of memory";
  EXPECT_EQ(compute(policy), StepStatus::kBackendFailure);
  EXPECT_EQ(message_, "FAKE: out of memory");

  solver_.factorize_status = FactorizationStatus::kSuccess;
  solver_.solve_ok = false;
  solver_.failure_message = "FAKE: solve failed";
  EXPECT_EQ(compute(policy), StepStatus::kBackendFailure);
  EXPECT_EQ(message_, "FAKE: solve failed");

  solver_.solve_ok = true;
  solver_.step = {0.5, std::numeric_limits<double>::quiet_NaN(), 1.0};
  EXPECT_EQ(compute(policy), StepStatus::kNonFiniteStep);
  EXPECT_EQ(message_, "the linear solve produced a non-finite step");
  solver_.step = {0.5, 1.0, std::numeric_limits<double>::infinity()};
  EXPECT_EQ(compute(policy), StepStatus::kNonFiniteStep);
  EXPECT_EQ(solver_.factorizations, 5);
}

TEST(LevenbergMarquardtPolicy, AcceptanceNeedsTheModelAndTheCostToDecreaseAndTheGainRatioAboveTheMinimum) {
  SolverOptions o;
  o.min_relative_decrease = 0.25;
  const LevenbergMarquardtPolicy policy(o, 0);
  EXPECT_EQ(LevenbergMarquardtPolicy::gain_ratio(0.5, 2.0), 0.25);
  EXPECT_EQ(LevenbergMarquardtPolicy::gain_ratio(0.5, 0.0), 0.0);   // no model decrease: ρ = 0
  EXPECT_EQ(LevenbergMarquardtPolicy::gain_ratio(0.5, -1.0), 0.0);
  EXPECT_TRUE(policy.is_step_acceptable(1.0, 0.5, 0.5));
  EXPECT_FALSE(policy.is_step_acceptable(1.0, 0.25, 0.25));   // ρ must exceed the minimum
  EXPECT_FALSE(policy.is_step_acceptable(1.0, 0.2, 0.2));
  EXPECT_FALSE(policy.is_step_acceptable(0.0, 0.5, 0.5));     // no predicted decrease
  EXPECT_FALSE(policy.is_step_acceptable(1.0, -0.5, 0.5));    // the cost grew
  EXPECT_FALSE(policy.is_step_acceptable(1.0, 0.0, 0.5));

  o.algorithm = Algorithm::kGaussNewton;
  const LevenbergMarquardtPolicy gauss_newton(o, 0);
  EXPECT_TRUE(gauss_newton.is_step_acceptable(-1.0, -1.0, 0.0));  // every finite candidate
}

TEST(LevenbergMarquardtPolicy, AnAcceptedStepScalesLambdaByNielsensFactor) {
  SolverOptions o;
  o.initial_lambda = 1.0;
  LevenbergMarquardtPolicy policy(o, 0);
  EXPECT_EQ(policy.lambda(), 1.0);
  policy.step_accepted(1.0);  // a perfect model: the most shrinkage, 1/3
  EXPECT_DOUBLE_EQ(policy.lambda(), 1.0 / 3.0);
  policy.step_accepted(2.0);  // 1 − 3³ < 1/3: still 1/3
  EXPECT_DOUBLE_EQ(policy.lambda(), 1.0 / 9.0);
  policy.step_accepted(0.75);  // 1 − 0.5³ = 0.875
  EXPECT_DOUBLE_EQ(policy.lambda(), 0.875 / 9.0);
  policy.step_accepted(0.5);  // 1 − 0 = 1: unchanged
  EXPECT_DOUBLE_EQ(policy.lambda(), 0.875 / 9.0);
  policy.step_accepted(0.25);  // 1 + 0.5³ = 1.125: a poor model grows λ
  EXPECT_DOUBLE_EQ(policy.lambda(), 1.125 * 0.875 / 9.0);
  policy.step_accepted(0.0);  // 1 + 1: the most growth, 2
  EXPECT_DOUBLE_EQ(policy.lambda(), 2.0 * 1.125 * 0.875 / 9.0);
}

TEST(LevenbergMarquardtPolicy, RejectionsGrowLambdaGeometricallyUntilAnAcceptedStepResetsTheGrowth) {
  SolverOptions o;
  o.initial_lambda = 1.0;
  LevenbergMarquardtPolicy policy(o, 0);
  policy.step_rejected();
  EXPECT_EQ(policy.lambda(), 2.0);
  policy.step_rejected();
  EXPECT_EQ(policy.lambda(), 8.0);
  policy.step_rejected();
  EXPECT_EQ(policy.lambda(), 64.0);
  policy.step_accepted(0.5);  // factor 1: λ kept, ν back to 2
  EXPECT_EQ(policy.lambda(), 64.0);
  policy.step_rejected();
  EXPECT_EQ(policy.lambda(), 128.0);
  policy.step_rejected();
  EXPECT_EQ(policy.lambda(), 512.0);
}

TEST(LevenbergMarquardtPolicy, TheDampingLimitIsReachedOnlyWhenLambdaExceedsMaxLambda) {
  SolverOptions o;
  o.initial_lambda = 1.0;
  o.max_lambda = 8.0;
  LevenbergMarquardtPolicy policy(o, 0);
  EXPECT_FALSE(policy.damping_limit_exceeded());
  policy.step_rejected();  // 2
  policy.step_rejected();  // 8 = max_lambda: not beyond it
  EXPECT_EQ(policy.lambda(), 8.0);
  EXPECT_FALSE(policy.damping_limit_exceeded());
  EXPECT_FALSE(detail::damping_limit_reached(policy, o, "").has_value());
  policy.step_rejected();  // 64
  EXPECT_TRUE(policy.damping_limit_exceeded());
  const auto stop = detail::damping_limit_reached(policy, o, " (last: FAKE: pivot -1 at column 2 of 3)");
  ASSERT_TRUE(stop.has_value());
  EXPECT_EQ(stop->reason, TerminationReason::kDampingLimit);
  EXPECT_EQ(stop->message,
            "Levenberg-Marquardt: lambda = 6.40e+01 exceeded max_lambda = 8.00e+00 without an acceptable step"
            " (last: FAKE: pivot -1 at column 2 of 3)");
  policy.step_accepted(1.0);  // 64 / 3: still beyond
  EXPECT_TRUE(policy.damping_limit_exceeded());
  policy.step_accepted(1.0);  // 64 / 9: back under the limit
  EXPECT_FALSE(policy.damping_limit_exceeded());

  // Rejections without end: λ overflows to infinity, which is beyond every limit.
  o.max_lambda = std::numeric_limits<double>::max();
  LevenbergMarquardtPolicy unbounded(o, 0);
  int rejections = 0;
  while (!unbounded.damping_limit_exceeded() && rejections < 100) {
    unbounded.step_rejected();
    ++rejections;
  }
  EXPECT_TRUE(std::isinf(unbounded.lambda()));
  EXPECT_LT(rejections, 100);
}

TEST(LevenbergMarquardtPolicy, GaussNewtonNeverDampsOrReachesTheDampingLimit) {
  SolverOptions o;
  o.algorithm = Algorithm::kGaussNewton;
  o.initial_lambda = 1.0;
  o.max_lambda = 2.0;
  LevenbergMarquardtPolicy policy(o, 0);
  for (int k = 0; k < 4; ++k) policy.step_rejected();
  policy.step_accepted(0.1);
  EXPECT_EQ(policy.lambda(), 0.0);
  EXPECT_FALSE(policy.damping_limit_exceeded());
}

}  // namespace
}  // namespace ctopt
