// EvaluationCallback: called once before every pass over all residual blocks (solve at the initial
// point and at every candidate, evaluate_cost, compute_covariance), in registration order, with the
// parameters at the point being evaluated; what it prepares is what the residuals read; errors.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/core/error.hpp"
#include "ctopt/solver/covariance.hpp"
#include "ctopt/solver/solver.hpp"
#include "test_residuals.hpp"

namespace ctopt {
namespace {

using ::ctopt::test_support::expect_throw_with;

/// Records every call, and the parameter value it saw, into a shared log; `prepared` is what the
/// residual below reads (x² computed once per pass).
struct Recorder final : EvaluationCallback {
  Recorder(std::string name, const double* x, std::vector<std::string>* log) : name_(std::move(name)), x_(x), log_(log) {}
  void prepare_for_evaluation(bool jacobians) override {
    log_->push_back(name_ + (jacobians ? " J" : " r"));
    prepared = *x_ * *x_;
    seen.push_back(*x_);
  }
  double prepared = -1.0;
  std::vector<double> seen;

 private:
  std::string name_;
  const double* x_;
  std::vector<std::string>* log_;
};

/// r = x² − 4 with x² taken from the callback (so a missing or late prepare gives a wrong answer).
struct Fixture {
  double x = 3.0;
  std::vector<std::string> log;
  std::shared_ptr<Recorder> first = std::make_shared<Recorder>("first", &x, &log);
  std::shared_ptr<Recorder> second = std::make_shared<Recorder>("second", &x, &log);
  Problem problem;
  Fixture() {
    const ParameterBlockId id = problem.add_parameter_block(&x, 1);
    const Recorder* rec = first.get();
    const double* xp = &x;
    problem.add_residual_block(std::make_shared<test::LambdaResidual>(1, 1,
                                                                       [rec, xp](const double* p, double* r, double* j) {
                                                                         if (p != xp || rec->prepared != *p * *p) {
                                                                           return false;  // not prepared for this point
                                                                         }
                                                                         r[0] = rec->prepared - 4.0;
                                                                         if (j) j[0] = 2.0 * p[0];
                                                                         return true;
                                                                       }),
                               {id});
    problem.add_evaluation_callback(first);
    problem.add_evaluation_callback(second);
  }
};

TEST(EvaluationCallback, RunsBeforeEveryEvaluationPassInRegistrationOrder) {
  Fixture f;
  EXPECT_EQ(f.problem.evaluation_callbacks().size(), 2u);
  SolverOptions o;
  o.check_rank = false;
  const Summary s = solve(f.problem, o);
  ASSERT_TRUE(s.converged()) << s.message;
  EXPECT_EQ(s.num_non_finite_steps, 0) << "a candidate was evaluated without its prepare";
  EXPECT_NEAR(f.x, 2.0, 1e-9);
  // One pass at the initial point and at most one per iteration (its candidate), each preparing
  // both callbacks; the residual refuses a point it was not prepared for.
  const std::size_t passes = f.first->seen.size();
  EXPECT_GE(passes, 2u);
  EXPECT_LE(passes, static_cast<std::size_t>(s.iterations) + 1);
  ASSERT_EQ(f.log.size(), 2 * passes);
  for (std::size_t k = 0; k < passes; ++k) {
    EXPECT_EQ(f.log[2 * k], "first J");
    EXPECT_EQ(f.log[2 * k + 1], "second J");
  }
  EXPECT_EQ(f.first->seen.front(), 3.0);
}

TEST(EvaluationCallback, EvaluateCostAndCovariancePrepareToo) {
  Fixture f;
  const std::optional<double> cost = f.problem.evaluate_cost();
  ASSERT_TRUE(cost.has_value());
  EXPECT_DOUBLE_EQ(*cost, 0.5 * 25.0);
  ASSERT_EQ(f.log.size(), 2u);
  EXPECT_EQ(f.log[0], "first r");
  f.log.clear();
  const Covariance c = compute_covariance(f.problem, {ParameterBlockId{0}});
  EXPECT_FALSE(f.log.empty());
  EXPECT_EQ(f.log[0], "first J");
  EXPECT_NEAR(c.block(ParameterBlockId{0}, ParameterBlockId{0})(0, 0), 1.0 / 36.0, 1e-12);
}

TEST(EvaluationCallback, Errors) {
  Problem p;
  expect_throw_with<InvalidArgument>([&] { p.add_evaluation_callback(nullptr); },
                                     "Problem::add_evaluation_callback: null callback");
  // An exception in prepare_for_evaluation propagates out of solve().
  struct Throwing final : EvaluationCallback {
    void prepare_for_evaluation(bool) override { throw std::runtime_error("cache refresh failed"); }
  };
  Fixture f;
  f.problem.add_evaluation_callback(std::make_shared<Throwing>());
  expect_throw_with<std::runtime_error>([&] { solve(f.problem, SolverOptions{}); }, "cache refresh failed");
}

}  // namespace
}  // namespace ctopt
