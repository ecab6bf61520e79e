// How the minimizer evaluates candidates (lib/solver/src/minimizer.hpp):
//  * after an accepted step a candidate is evaluated with its Jacobians in one pass; after a
//    rejected step it is evaluated for its cost first and its Jacobians only if it is accepted;
//  * a non-finite Jacobian found in that second pass rejects the candidate, names the block and
//    entry, and the state stays the last accepted one;
//  * every step after a rejection solves the normal equations of the accepted point (H is restored
//    before it is used again), and an accepted point that cannot be evaluated again stops the solve
//    and says why, as does a rank check that cannot restore H.
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ctopt/solver/solver.hpp"
#include "test_residuals.hpp"

namespace ctopt {
namespace {

using test::LambdaResidual;
using testing::HasSubstr;

/// r = sqrt(x) − 1 + 0.2 x (NaN for x < 0); the Jacobian is NaN where jacobian_nan(x). Every
/// evaluation is logged: the state and whether Jacobians were asked for.
struct LoggedSqrtProblem {
  double x[1] = {9.0};
  struct Call {
    double x;
    bool jacobians;
  };
  std::vector<Call> calls;
  Problem problem(std::function<bool(double)> jacobian_nan) {
    Problem p;
    const ParameterBlockId id = p.add_parameter_block(x, 1);
    p.add_residual_block(std::make_shared<LambdaResidual>(1, 1,
                                                          [this, jacobian_nan](const double* v, double* r, double* j) {
                                                            calls.push_back({v[0], j != nullptr});
                                                            r[0] = std::sqrt(v[0]) - 1.0 + 0.2 * v[0];
                                                            if (j) {
                                                              j[0] = jacobian_nan(v[0]) ? std::nan("")
                                                                                        : 0.5 / std::sqrt(v[0]) + 0.2;
                                                            }
                                                            return true;
                                                          }),
                         {id}, {}, nullptr, "sqrt reading at t = 3 s");
    return p;
  }
};

TEST(CandidateEvaluation, AfterARejectedStepTheCandidateIsEvaluatedForItsCostFirst) {
  LoggedSqrtProblem lp;
  Problem p = lp.problem([](double) { return false; });
  SolverOptions o;
  o.initial_lambda = 1e-8;  // the first full step goes to x < 0: rejected
  o.function_tolerance = o.gradient_tolerance = o.parameter_tolerance = 0.0;
  o.max_iterations = 40;    // on past the minimum, where steps are rejected too
  const Summary s = solve(p, o);
  ASSERT_GE(s.iteration_log.size(), 4u);
  int rejected = 0, accepted_after_rejection = 0, refreshed = 0;
  std::size_t call = 0;
  ASSERT_GE(lp.calls.size(), 1u);
  double accepted_x = lp.calls[call].x;
  EXPECT_TRUE(lp.calls[call++].jacobians);  // iteration 0
  for (std::size_t i = 1; i < s.iteration_log.size(); ++i) {
    const IterationSummary& it = s.iteration_log[i];
    const bool last = i + 1 == s.iteration_log.size();
    if (last && s.termination_reason == TerminationReason::kParameterTolerance) break;  // no evaluation
    const bool after_accepted = i == 1 || s.iteration_log[i - 1].step_is_successful;
    ASSERT_LT(call, lp.calls.size()) << "iteration " << i;
    if (after_accepted) {
      EXPECT_TRUE(lp.calls[call++].jacobians) << "iteration " << i;
      if (!it.step_is_successful) {
        // That pass wrote H: the accepted point is evaluated again, with Jacobians, before H is
        // used (the next factorization, or the rank check after the last iteration).
        ASSERT_LT(call, lp.calls.size()) << "iteration " << i;
        EXPECT_TRUE(lp.calls[call].jacobians) << "iteration " << i;
        EXPECT_EQ(lp.calls[call].x, accepted_x) << "iteration " << i;
        ++call;
        ++refreshed;
      }
    } else {
      EXPECT_FALSE(lp.calls[call++].jacobians) << "iteration " << i;
      if (it.step_is_successful) {
        ++accepted_after_rejection;
        ASSERT_LT(call, lp.calls.size());
        EXPECT_TRUE(lp.calls[call].jacobians) << "iteration " << i;
        EXPECT_EQ(lp.calls[call].x, lp.calls[call - 1].x);  // the same candidate
        ++call;
      }
    }
    rejected += it.step_is_successful ? 0 : 1;
    if (it.step_is_successful) accepted_x = lp.calls[call - 1].x;
  }
  EXPECT_EQ(call, lp.calls.size());
  EXPECT_GE(rejected, 2);
  EXPECT_GE(refreshed, 1);
  EXPECT_GE(accepted_after_rejection, 1);
  EXPECT_NEAR(std::sqrt(lp.x[0]) - 1.0 + 0.2 * lp.x[0], 0.0, 1e-12);
}

TEST(CandidateEvaluation, ANonFiniteJacobianAtACandidateAcceptedOnItsCostRejectsIt) {
  // The Jacobian is NaN below x = 3: every step towards the root (x ≈ 0.698) that lowers the cost
  // is found out only in the second pass.
  LoggedSqrtProblem lp;
  Problem p = lp.problem([](double x) { return x < 3.0; });
  SolverOptions o;
  o.initial_lambda = 1e-8;
  o.max_iterations = 12;
  std::vector<double> accepted_states{lp.x[0]};
  o.callbacks.push_back([&](const IterationSummary& it) {
    if (it.iteration > 0 && it.step_is_successful) accepted_states.push_back(lp.x[0]);
    return CallbackReturn::kContinue;
  });
  const Summary s = solve(p, o);
  EXPECT_GE(s.num_non_finite_steps, 2);
  EXPECT_THAT(s.last_non_finite_message,
              HasSubstr("residual block 0 ('sqrt reading at t = 3 s'): non-finite Jacobian (block 0, entry 0 = nan) "
                        "at iteration "));
  bool cost_then_jacobians_at_nan = false;
  for (std::size_t k = 1; k < lp.calls.size(); ++k) {
    cost_then_jacobians_at_nan = cost_then_jacobians_at_nan ||
                                 (!lp.calls[k - 1].jacobians && lp.calls[k].jacobians && lp.calls[k].x == lp.calls[k - 1].x &&
                                  lp.calls[k].x >= 0.0 && lp.calls[k].x < 3.0);
  }
  EXPECT_TRUE(cost_then_jacobians_at_nan);
  // Never accepted below 3; the returned state is bit for bit the last accepted one.
  EXPECT_GE(lp.x[0], 3.0);
  EXPECT_EQ(std::memcmp(&lp.x[0], &accepted_states.back(), sizeof(double)), 0);
  EXPECT_TRUE(std::isfinite(s.final_cost));
}

TEST(CandidateEvaluation, EveryStepSolvesTheNormalEquationsOfTheAcceptedPoint) {
  // One block x ∈ R², r = (atan(x0 + x1), ½ (x0 − x1), 0.3 + 0.1 x0) from x = (0.75, 0.75): the
  // Gauss–Newton step overshoots to x0 + x1 ≈ −1.7, where the cost is higher but finite, so LM
  // rejects a candidate it evaluated with its Jacobians (which wrote H) and must then solve with
  // H of the accepted point again. Every step is checked against (JᵀJ + λ D) δ = −Jᵀr with J, r at
  // the accepted point, D = clamp(diag(JᵀJ)). (The damped diagonal is written from diag(H), which a
  // pass does not change, so only the off-diagonal entry would show an H left from a rejected
  // candidate.) The residual does not vanish at the minimum, so the solve ends in steps whose
  // predicted decrease ½ δᵀ(λDδ − g) is below the cost's round-off: those are evaluated for
  // their cost only, also right after an accepted step.
  double x[2] = {0.75, 0.75};
  std::vector<std::pair<Eigen::Vector2d, bool>> calls;  // (x, with Jacobians)
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 2);
  auto residual = [](const Eigen::Vector2d& v) {
    return Eigen::Vector3d(std::atan(v(0) + v(1)), 0.5 * (v(0) - v(1)), 0.3 + 0.1 * v(0));
  };
  auto jacobian = [](const Eigen::Vector2d& v) {
    const double d = 1.0 / (1.0 + (v(0) + v(1)) * (v(0) + v(1)));
    Eigen::Matrix<double, 3, 2> j;
    j << d, d, 0.5, -0.5, 0.1, 0.0;
    return j;
  };
  p.add_residual_block(std::make_shared<LambdaResidual>(3, 2,
                                                        [&](const double* v, double* r, double* j) {
                                                          const Eigen::Vector2d xv(v[0], v[1]);
                                                          calls.emplace_back(xv, j != nullptr);
                                                          Eigen::Map<Eigen::Vector3d> r_out(r);
                                                          r_out = residual(xv);
                                                          if (j) {
                                                            Eigen::Map<Eigen::Matrix<double, 3, 2, Eigen::RowMajor>> j_out(j);
                                                            j_out = jacobian(xv);
                                                          }
                                                          return true;
                                                        }),
                       {id});
  SolverOptions o;
  o.initial_lambda = 1e-8;
  o.function_tolerance = o.gradient_tolerance = o.parameter_tolerance = 0.0;
  o.max_iterations = 30;
  std::vector<std::size_t> calls_after;  // calls.size() at the end of each iteration 1, 2, …
  o.callbacks.push_back([&](const IterationSummary& it) {
    if (it.iteration > 0) calls_after.push_back(calls.size());
    return CallbackReturn::kContinue;
  });
  const Summary s = solve(p, o);
  ASSERT_GE(s.iteration_log.size(), 4u);
  ASSERT_EQ(calls_after.size() + 1, s.iteration_log.size());
  ASSERT_FALSE(calls.empty());
  Eigen::Vector2d accepted_x = calls[0].first;
  std::size_t begin = 1;  // iteration 0 is one call
  int checked = 0, after_rejected_jacobian_pass = 0, cost_only_after_accepted = 0;
  bool last_rejected_wrote_h = false;
  for (std::size_t i = 1; i < s.iteration_log.size(); ++i) {
    const IterationSummary& it = s.iteration_log[i];
    std::size_t k = begin;
    if (last_rejected_wrote_h) {
      // H was stale: the accepted point again, with Jacobians, before this iteration's factorization.
      ASSERT_LT(k, calls_after[i - 1]) << "iteration " << i;
      EXPECT_TRUE(calls[k].second && calls[k].first == accepted_x) << "iteration " << i;
      ++k;
      ++after_rejected_jacobian_pass;
    }
    ASSERT_LT(k, calls_after[i - 1]) << "iteration " << i;  // its candidate
    const Eigen::Vector2d xc = calls[k].first;
    const Eigen::Matrix<double, 3, 2> j = jacobian(accepted_x);
    const Eigen::Vector3d r = residual(accepted_x);
    const Eigen::Matrix2d jtj = j.transpose() * j;
    const Eigen::Vector2d g = j.transpose() * r;
    Eigen::Vector2d damping;
    for (int c = 0; c < 2; ++c) damping(c) = it.lambda * std::clamp(jtj(c, c), o.min_diagonal, o.max_diagonal);
    const Eigen::Matrix2d h = jtj + Eigen::Matrix2d(damping.asDiagonal());
    const Eigen::Vector2d expected = h.ldlt().solve(-g);
    // x ⊞ δ rounds to the state's resolution, hence the second term.
    const double tolerance = 1e-10 * expected.norm() + 4.0 * std::numeric_limits<double>::epsilon() * accepted_x.norm();
    EXPECT_LE((xc - accepted_x - expected).norm(), tolerance) << "iteration " << i;
    // After an accepted step: Jacobians in the first pass unless the predicted decrease is within
    // 8 ε of the cost (checked away from that threshold, where the test's own round-off decides).
    const bool after_accepted = s.iteration_log[i - 1].step_is_successful || i == 1;
    const double model = 0.5 * expected.dot(damping.cwiseProduct(expected) - g);
    const double threshold = 8.0 * std::numeric_limits<double>::epsilon() * 0.5 * r.squaredNorm();
    if (after_accepted && (model > 2.0 * threshold || model < 0.5 * threshold)) {
      EXPECT_EQ(calls[k].second, model > threshold) << "iteration " << i << ", model " << model;
      cost_only_after_accepted += calls[k].second ? 0 : 1;
    }
    if (!after_accepted) {
      EXPECT_FALSE(calls[k].second) << "iteration " << i;
    }
    ++checked;
    last_rejected_wrote_h = !it.step_is_successful && calls[k].second;
    if (it.step_is_successful) accepted_x = calls[calls_after[i - 1] - 1].first;
    begin = calls_after[i - 1];
  }
  EXPECT_EQ(checked, static_cast<int>(s.iteration_log.size()) - 1);
  EXPECT_GE(after_rejected_jacobian_pass, 1);
  EXPECT_GE(cost_only_after_accepted, 1);
}

/// r = (atan(x0 + x1), ½ (x0 − x1)) from (0.75, 0.75) — the first LM candidate is evaluated with its
/// Jacobians and rejected — with a residual that is not deterministic: from its `fail_from`-th
/// evaluation on it returns false. The refresh of H at the accepted point is then the failing call.
Problem flaky_overshoot_problem(double* x, int fail_from, int& calls) {
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 2);
  p.add_residual_block(std::make_shared<LambdaResidual>(2, 2,
                                                        [fail_from, &calls](const double* v, double* r, double* j) {
                                                          if (++calls >= fail_from) return false;
                                                          const double u = v[0] + v[1], d = 1.0 / (1.0 + u * u);
                                                          r[0] = std::atan(u);
                                                          r[1] = 0.5 * (v[0] - v[1]);
                                                          if (j) {
                                                            j[0] = j[1] = d;
                                                            j[2] = 0.5;
                                                            j[3] = -0.5;
                                                          }
                                                          return true;
                                                        }),
                       {id}, {}, nullptr, "flaky reading at t = 4 s");
  return p;
}

TEST(CandidateEvaluation, AnAcceptedPointThatCannotBeEvaluatedAgainStopsTheSolveAndSaysWhy) {
  // Calls: 1 the initial point, 2 the first candidate (with Jacobians, rejected), 3 the refresh of H
  // at the accepted point, which fails: the solve stops at the accepted point, naming the block.
  double x[2] = {0.75, 0.75};
  int calls = 0;
  Problem p = flaky_overshoot_problem(x, 3, calls);
  SolverOptions o;
  o.initial_lambda = 1e-8;
  const Summary s = solve(p, o);
  EXPECT_EQ(s.termination_reason, TerminationReason::kNonFiniteStep);
  EXPECT_THAT(s.message, HasSubstr("H and g at the accepted point of iteration 1 could not be evaluated again (its "
                                   "residuals are not deterministic?): residual block 0 ('flaky reading at t = 4 s'): "
                                   "evaluate() returned false"));
  EXPECT_EQ(x[0], 0.75);
  EXPECT_EQ(x[1], 0.75);
  ASSERT_EQ(s.iteration_log.size(), 2u);
  EXPECT_FALSE(s.iteration_log[1].step_is_successful);
}

TEST(CandidateEvaluation, ARankCheckAfterARejectedCandidateRestoresHOrSaysWhyItCannot) {
  // The solve ends right after the rejected candidate (max_iterations = 1): the rank check needs H
  // at the returned point, so it evaluates that point again; if that fails, it says so instead of
  // checking a stale H.
  for (const bool flaky : {false, true}) {
    double x[2] = {0.75, 0.75};
    int calls = 0;
    Problem p = flaky_overshoot_problem(x, flaky ? 3 : 1000, calls);
    SolverOptions o;
    o.initial_lambda = 1e-8;
    o.max_iterations = 1;
    const Summary s = solve(p, o);
    EXPECT_EQ(s.termination_reason, TerminationReason::kMaxIterations) << flaky;
    EXPECT_EQ(calls, 3) << flaky;  // initial point, candidate, the refresh for the rank check
    if (flaky) {
      EXPECT_THAT(s.rank_message, HasSubstr("not checked: H at the returned point could not be evaluated again: "
                                            "residual block 0 ('flaky reading at t = 4 s'): evaluate() returned false"));
    } else {
      EXPECT_THAT(s.rank_message, HasSubstr("full rank"));
      EXPECT_GT(s.reciprocal_condition_estimate, 0.01);
    }
  }
}

}  // namespace
}  // namespace ctopt
