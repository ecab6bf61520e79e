// Gauss–Newton / Levenberg–Marquardt behaviour: linear and nonlinear optima, constant blocks,
// GN vs LM, exact restoration of rejected steps, failure handling, reports, options.
#include "ctopt/solver/solver.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <sstream>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "test_residuals.hpp"

namespace ctopt {
namespace {

using test::expect_throw_with;
using test::LambdaResidual;
using test::LinearResidual;

/// A random sparse linear least-squares problem: blocks of size 2 or 3 in a chain, each residual
/// touching 1–3 consecutive blocks, with random sqrt-information.
struct LinearFixture {
  std::vector<std::vector<double>> values;
  Problem problem;
  std::vector<ParameterBlockId> ids;
  Eigen::MatrixXd a_dense;   // stacked weighted Jacobian
  Eigen::VectorXd b_dense;   // stacked weighted right-hand side
  std::vector<int> offset;

  explicit LinearFixture(int num_blocks, unsigned seed = 42) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    values.resize(static_cast<std::size_t>(num_blocks));
    offset.push_back(0);
    for (int i = 0; i < num_blocks; ++i) {
      const int size = 2 + i % 2;
      values[static_cast<std::size_t>(i)].resize(static_cast<std::size_t>(size));
      for (double& v : values[static_cast<std::size_t>(i)]) v = n01(rng);
      ids.push_back(problem.add_parameter_block(values[static_cast<std::size_t>(i)].data(), size));
      offset.push_back(offset.back() + size);
    }
    std::vector<Eigen::MatrixXd> rows_a;
    std::vector<Eigen::VectorXd> rows_b;
    for (int i = 0; i < num_blocks; ++i) {
      for (int k = 1; k <= 3; ++k) {
        if (i + k > num_blocks) break;
        const int m = 2 + (i + k) % 3;
        std::vector<Eigen::MatrixXd> a;
        std::vector<ParameterBlockId> blocks;
        Eigen::MatrixXd full = Eigen::MatrixXd::Zero(m, offset.back());
        for (int q = 0; q < k; ++q) {
          const int blk = i + q;
          const int size = offset[static_cast<std::size_t>(blk) + 1] - offset[static_cast<std::size_t>(blk)];
          Eigen::MatrixXd aq(m, size);
          for (Eigen::Index e = 0; e < aq.size(); ++e) aq.data()[e] = n01(rng);
          a.push_back(aq);
          blocks.push_back(ids[static_cast<std::size_t>(blk)]);
          full.block(0, offset[static_cast<std::size_t>(blk)], m, size) = aq;
        }
        Eigen::VectorXd b(m);
        for (Eigen::Index e = 0; e < m; ++e) b(e) = n01(rng);
        Eigen::MatrixXd s = Eigen::MatrixXd::Identity(m, m) * 2.0;
        for (int r = 0; r < m; ++r) {
          for (int c = r + 1; c < m; ++c) s(r, c) = 0.3 * n01(rng);
        }
        problem.add_residual_block(std::make_shared<LinearResidual>(a, b), blocks, s);
        rows_a.push_back(s * full);
        rows_b.push_back(s * b);
      }
    }
    int total = 0;
    for (const auto& r : rows_b) total += static_cast<int>(r.size());
    a_dense.resize(total, offset.back());
    b_dense.resize(total);
    int row = 0;
    for (std::size_t k = 0; k < rows_a.size(); ++k) {
      a_dense.middleRows(row, rows_a[k].rows()) = rows_a[k];
      b_dense.segment(row, rows_b[k].size()) = rows_b[k];
      row += static_cast<int>(rows_b[k].size());
    }
  }
  Eigen::VectorXd stacked() const {
    Eigen::VectorXd x(offset.back());
    for (std::size_t i = 0; i < values.size(); ++i) {
      for (std::size_t c = 0; c < values[i].size(); ++c) x(offset[i] + static_cast<int>(c)) = values[i][c];
    }
    return x;
  }
};

TEST(Solver, LinearProblemEqualsNormalEquationSolution) {
  for (const LinearSolverType type :
       {LinearSolverType::kCholmod, LinearSolverType::kEigenSimplicialLDLT, LinearSolverType::kCholmodSimplicial}) {
    if (type != LinearSolverType::kEigenSimplicialLDLT && !cholmod_available()) continue;
    LinearFixture f(30);
    const Eigen::MatrixXd h = f.a_dense.transpose() * f.a_dense;
    const Eigen::VectorXd expected = h.ldlt().solve(f.a_dense.transpose() * f.b_dense);
    SolverOptions o;
    o.algorithm = Algorithm::kGaussNewton;
    o.linear_solver = type;
    const Summary s = solve(f.problem, o);
    EXPECT_TRUE(s.converged()) << s.full_report();
    EXPECT_LE(s.successful_iterations, 2);
    EXPECT_NEAR((f.stacked() - expected).norm() / expected.norm(), 0.0, 1e-12) << to_string(type);
    const double expected_cost = 0.5 * (f.a_dense * expected - f.b_dense).squaredNorm();
    EXPECT_NEAR(s.final_cost, expected_cost, 1e-10 * expected_cost);
    EXPECT_EQ(s.linear_solver, to_string(type));
  }
}

TEST(Solver, CholmodAndEigenBackendsAgree) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  LinearFixture a(60, 7), b(60, 7);
  SolverOptions o;
  o.linear_solver = LinearSolverType::kCholmod;
  const Summary sa = solve(a.problem, o);
  o.linear_solver = LinearSolverType::kEigenSimplicialLDLT;
  const Summary sb = solve(b.problem, o);
  EXPECT_NEAR((a.stacked() - b.stacked()).norm() / a.stacked().norm(), 0.0, 1e-12);
  EXPECT_NEAR(sa.final_cost, sb.final_cost, 1e-12 * sa.final_cost);
}

TEST(Solver, CholmodSimplicialAgreesWithCholmod) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  LinearFixture a(60, 7), b(60, 7);
  SolverOptions o;
  o.linear_solver = LinearSolverType::kCholmod;
  const Summary sa = solve(a.problem, o);
  o.linear_solver = LinearSolverType::kCholmodSimplicial;
  const Summary sb = solve(b.problem, o);
  EXPECT_NEAR((a.stacked() - b.stacked()).norm() / a.stacked().norm(), 0.0, 1e-12);
  EXPECT_NEAR(sa.final_cost, sb.final_cost, 1e-12 * sa.final_cost);
  EXPECT_EQ(sb.linear_solver, "CHOLMOD_SIMPLICIAL");
}

TEST(Solver, CholmodRequestedWithoutCholmodThrows) {
  if (cholmod_available()) GTEST_SKIP() << "built with CHOLMOD";
  expect_throw_with<InvalidArgument>([] { (void)make_linear_solver(LinearSolverType::kCholmod); },
                                     "CTOPT_WITH_CHOLMOD=OFF");
}

/// y_i = exp(a t_i) + b sin(t_i): nonlinear fit with known optimum (noise-free data).
std::shared_ptr<const ResidualFunction> curve_point(double t, double y) {
  return std::make_shared<LambdaResidual>(1, 2, [t, y](const double* x, double* r, double* j) {
    r[0] = std::exp(x[0] * t) + x[1] * std::sin(t) - y;
    if (j) {
      j[0] = t * std::exp(x[0] * t);
      j[1] = std::sin(t);
    }
    return true;
  });
}

TEST(Solver, NonlinearCurveFitReachesKnownOptimum) {
  for (const Algorithm alg : {Algorithm::kGaussNewton, Algorithm::kLevenbergMarquardt}) {
    double x[2] = {0.1, 0.0};
    Problem p;
    const ParameterBlockId id = p.add_parameter_block(x, 2);
    for (int i = 0; i < 40; ++i) {
      const double t = 0.05 * i;
      p.add_residual_block(curve_point(t, std::exp(0.7 * t) - 0.4 * std::sin(t)), {id});
    }
    SolverOptions o;
    o.algorithm = alg;
    const Summary s = solve(p, o);
    EXPECT_TRUE(s.converged()) << s.full_report();
    EXPECT_NEAR(x[0], 0.7, 1e-8);
    EXPECT_NEAR(x[1], -0.4, 1e-8);
    EXPECT_LT(s.final_cost, 1e-16);
    EXPECT_GT(s.initial_cost, 1.0);
  }
}

TEST(Solver, ConstantBlocksStayFixedBitForBit) {
  LinearFixture f(12);
  f.problem.set_parameter_block_constant(f.ids[3]);
  f.problem.set_parameter_block_constant(f.ids[7]);
  const std::vector<double> c3 = f.values[3], c7 = f.values[7];
  const Summary s = solve(f.problem);
  EXPECT_TRUE(s.converged()) << s.full_report();
  EXPECT_EQ(std::memcmp(c3.data(), f.values[3].data(), sizeof(double) * c3.size()), 0);
  EXPECT_EQ(std::memcmp(c7.data(), f.values[7].data(), sizeof(double) * c7.size()), 0);
  EXPECT_EQ(s.num_variable_blocks, 10);
  // The result is the normal-equation solution of the reduced problem.
  std::vector<int> free_cols;
  for (int i = 0; i < 12; ++i) {
    if (i == 3 || i == 7) continue;
    for (int c = f.offset[static_cast<std::size_t>(i)]; c < f.offset[static_cast<std::size_t>(i) + 1]; ++c) free_cols.push_back(c);
  }
  const Eigen::VectorXd x = f.stacked();
  Eigen::VectorXd rhs = f.b_dense;
  Eigen::MatrixXd af(f.a_dense.rows(), static_cast<Eigen::Index>(free_cols.size()));
  for (int i : {3, 7}) {
    for (int c = f.offset[static_cast<std::size_t>(i)]; c < f.offset[static_cast<std::size_t>(i) + 1]; ++c) rhs -= f.a_dense.col(c) * x(c);
  }
  for (std::size_t k = 0; k < free_cols.size(); ++k) af.col(static_cast<Eigen::Index>(k)) = f.a_dense.col(free_cols[k]);
  const Eigen::VectorXd expected = (af.transpose() * af).ldlt().solve(af.transpose() * rhs);
  for (std::size_t k = 0; k < free_cols.size(); ++k) EXPECT_NEAR(x(free_cols[k]), expected(static_cast<Eigen::Index>(k)), 1e-10);
}

TEST(Solver, UntouchedBlockIsLeftAlone) {
  double x[1] = {5.0}, unused[2] = {1.0, 2.0};
  Problem p;
  const ParameterBlockId a = p.add_parameter_block(x, 1);
  p.add_parameter_block(unused, 2);
  p.add_residual_block(std::make_shared<LinearResidual>(std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Ones(1, 1)},
                                                        Eigen::VectorXd::Constant(1, 2.0)),
                       {a});
  const Summary s = solve(p);
  EXPECT_TRUE(s.converged());
  EXPECT_NEAR(x[0], 2.0, 1e-12);
  EXPECT_EQ(unused[0], 1.0);
  EXPECT_EQ(unused[1], 2.0);
}

/// r(x) = [x + 1, λx² + x − 1] with λ = −2 (Madsen, Nielsen & Tingleff 2004, Example 3.2):
/// x* = 0 is a minimum but GN maps x ↦ ≈ λx near it and never converges; LM does.
Problem madsen_problem(double* x) {
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 1);
  p.add_residual_block(std::make_shared<LambdaResidual>(2, 1, [](const double* v, double* r, double* j) {
                         constexpr double lambda = -2.0;
                         r[0] = v[0] + 1.0;
                         r[1] = lambda * v[0] * v[0] + v[0] - 1.0;
                         if (j) {
                           j[0] = 1.0;
                           j[1] = 2.0 * lambda * v[0] + 1.0;
                         }
                         return true;
                       }),
                       {id});
  return p;
}

TEST(Solver, LevenbergMarquardtConvergesWhereGaussNewtonDoesNot) {
  double x_gn[1] = {0.1}, x_lm[1] = {0.1};
  Problem gn = madsen_problem(x_gn), lm = madsen_problem(x_lm);
  SolverOptions o;
  o.max_iterations = 100;
  o.algorithm = Algorithm::kGaussNewton;
  const Summary s_gn = solve(gn, o);
  EXPECT_EQ(s_gn.termination_reason, TerminationReason::kMaxIterations) << s_gn.full_report();
  EXPECT_GT(std::abs(x_gn[0]), 1e-3);
  o.algorithm = Algorithm::kLevenbergMarquardt;
  const Summary s_lm = solve(lm, o);
  EXPECT_TRUE(s_lm.converged()) << s_lm.full_report();
  EXPECT_LT(std::abs(x_lm[0]), 1e-5);
  EXPECT_NEAR(s_lm.final_cost, 1.0, 1e-10);
  // LM never increases the cost.
  for (std::size_t k = 1; k < s_lm.iteration_log.size(); ++k) {
    EXPECT_LE(s_lm.iteration_log[k].cost, s_lm.iteration_log[k - 1].cost);
  }
}

TEST(Solver, RejectedStepRestoresStateBitForBit) {
  // With a tiny initial λ the first LM steps are (nearly) the oscillating GN steps of the Madsen
  // problem; those that increase the cost are rejected and must restore x exactly.
  double x[1] = {0.1};
  Problem p = madsen_problem(x);
  std::vector<double> states;
  std::vector<bool> success;
  SolverOptions o;
  o.initial_lambda = 1e-12;
  o.max_iterations = 100;
  o.callbacks.push_back([&](const IterationSummary& it) {
    states.push_back(x[0]);
    success.push_back(it.step_is_successful || it.iteration == 0);
    return CallbackReturn::kContinue;
  });
  const Summary s = solve(p, o);
  EXPECT_TRUE(s.converged()) << s.full_report();
  int rejected = 0;
  for (std::size_t k = 1; k < states.size(); ++k) {
    if (!success[k]) {
      ++rejected;
      EXPECT_EQ(std::memcmp(&states[k], &states[k - 1], sizeof(double)), 0) << "iteration " << k;
    }
  }
  EXPECT_GT(rejected, 0) << s.full_report();
  EXPECT_LT(std::abs(x[0]), 1e-5);
}

/// r = sqrt(x) − 1 + 0.2x (undefined for x < 0); the GN step from x = 9 jumps to x ≈ −1.4.
Problem sqrt_problem(double* x, bool return_false) {
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 1);
  p.add_residual_block(std::make_shared<LambdaResidual>(1, 1, [return_false](const double* v, double* r, double* j) {
                         if (return_false && v[0] < 0) return false;
                         r[0] = std::sqrt(v[0]) - 1.0 + 0.2 * v[0];
                         if (j) j[0] = 0.5 / std::sqrt(v[0]) + 0.2;
                         return true;
                       }),
                       {id});
  return p;
}

TEST(Solver, NonFiniteCandidateRejectedByLmAndStopsGn) {
  for (const bool return_false : {false, true}) {
    // GN: the step from x = 9 goes negative -> stops with a message naming the block, state restored.
    double xg[1] = {9.0};
    Problem gn = sqrt_problem(xg, return_false);
    SolverOptions o;
    o.algorithm = Algorithm::kGaussNewton;
    const Summary sg = solve(gn, o);
    ASSERT_EQ(sg.termination_reason, TerminationReason::kNonFiniteStep) << sg.full_report();
    EXPECT_NE(sg.message.find("residual block 0"), std::string::npos) << sg.message;
    EXPECT_NE(sg.message.find(return_false ? "evaluate() returned false" : "residual[0] = nan"), std::string::npos)
        << sg.message;
    EXPECT_EQ(xg[0], 9.0);
    // LM from the same start rejects the step, raises λ and converges.
    double xl[1] = {9.0};
    Problem lm = sqrt_problem(xl, return_false);
    o.algorithm = Algorithm::kLevenbergMarquardt;
    o.initial_lambda = 1e-8;
    const Summary sl = solve(lm, o);
    EXPECT_TRUE(sl.converged()) << sl.full_report();
    bool saw_non_finite = false;
    for (const auto& it : sl.iteration_log) saw_non_finite |= it.step_is_non_finite;
    EXPECT_TRUE(saw_non_finite);
    EXPECT_TRUE(std::isfinite(xl[0]));
    EXPECT_NEAR(std::sqrt(xl[0]) - 1.0 + 0.2 * xl[0], 0.0, 1e-9);
  }
}

TEST(Solver, NonFiniteInitialPointNamesTheResidualBlock) {
  double x[1] = {-1.0}, y[1] = {1.0};
  Problem p;
  const ParameterBlockId b0 = p.add_parameter_block(y, 1);
  const ParameterBlockId b1 = p.add_parameter_block(x, 1);
  p.add_residual_block(std::make_shared<LinearResidual>(std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Ones(1, 1)},
                                                        Eigen::VectorXd::Zero(1)),
                       {b0});
  p.add_residual_block(std::make_shared<LambdaResidual>(1, 1, [](const double* v, double* r, double* j) {
                         r[0] = std::log(v[0]);
                         if (j) j[0] = 1.0 / v[0];
                         return true;
                       }),
                       {b1});
  const Summary s = solve(p);
  EXPECT_EQ(s.termination_reason, TerminationReason::kInvalidInitialPoint);
  EXPECT_NE(s.message.find("residual block 1: residual[0] = nan is not finite at the initial point"), std::string::npos)
      << s.message;
  EXPECT_EQ(x[0], -1.0);
  EXPECT_FALSE(s.converged());
}

TEST(Solver, NonFiniteJacobianAtInitialPoint) {
  double x[1] = {0.0};
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 1);
  p.add_residual_block(std::make_shared<LambdaResidual>(1, 1, [](const double* v, double* r, double* j) {
                         r[0] = std::cbrt(v[0]) - 1.0;
                         if (j) j[0] = 1.0 / (3.0 * std::cbrt(v[0]) * std::cbrt(v[0]));
                         return true;
                       }),
                       {id});
  const Summary s = solve(p);
  EXPECT_EQ(s.termination_reason, TerminationReason::kInvalidInitialPoint);
  EXPECT_NE(s.message.find("residual block 0: non-finite Jacobian (block 0, entry 0 = inf)"), std::string::npos)
      << s.message;
}

TEST(Solver, SingularSystemStopsGaussNewtonAndIsDampedByLm) {
  for (const LinearSolverType type : {LinearSolverType::kCholmod, LinearSolverType::kEigenSimplicialLDLT}) {
    if (type == LinearSolverType::kCholmod && !cholmod_available()) continue;
    // r = x0 + x1 − 3: only the sum is observed, H = [[1, 1], [1, 1]] is singular.
    auto make = [](double* a, double* b) {
      Problem p;
      const ParameterBlockId i = p.add_parameter_block(a, 1);
      const ParameterBlockId j = p.add_parameter_block(b, 1);
      p.add_residual_block(std::make_shared<LinearResidual>(
                               std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1)},
                               Eigen::VectorXd::Constant(1, 3.0)),
                           {i, j});
      return p;
    };
    double a[1] = {0.0}, b[1] = {1.0};
    Problem gn = make(a, b);
    SolverOptions o;
    o.linear_solver = type;
    o.algorithm = Algorithm::kGaussNewton;
    const Summary sg = solve(gn, o);
    EXPECT_EQ(sg.termination_reason, TerminationReason::kLinearSolverFailure) << sg.full_report();
    EXPECT_NE(sg.message.find("not positive definite"), std::string::npos) << sg.message;
    EXPECT_NE(sg.message.find("of parameter block"), std::string::npos) << sg.message;
    EXPECT_EQ(a[0], 0.0);
    EXPECT_EQ(b[0], 1.0);
    o.algorithm = Algorithm::kLevenbergMarquardt;
    const Summary sl = solve(gn, o);
    EXPECT_TRUE(sl.converged()) << sl.full_report();
    EXPECT_NEAR(a[0] + b[0], 3.0, 1e-8);
  }
}

TEST(Solver, ZeroJacobianColumnIsSingularForGaussNewton) {
  double x[2] = {1.0, 1.0};
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 2);
  Eigen::MatrixXd a(1, 2);
  a << 1.0, 0.0;
  p.add_residual_block(std::make_shared<LinearResidual>(std::vector<Eigen::MatrixXd>{a}, Eigen::VectorXd::Zero(1)), {id});
  SolverOptions o;
  o.algorithm = Algorithm::kGaussNewton;
  int calls = 0;
  o.callbacks.push_back([&](const IterationSummary&) {
    ++calls;
    return CallbackReturn::kContinue;
  });
  const Summary s = solve(p, o);
  EXPECT_EQ(s.termination_reason, TerminationReason::kLinearSolverFailure);
  EXPECT_NE(s.message.find("tangent coordinate 1 of parameter block 0"), std::string::npos) << s.message;
  EXPECT_EQ(calls, static_cast<int>(s.iteration_log.size()));
}

TEST(Solver, LogCallbacksAndReports) {
  LinearFixture f(5);
  std::ostringstream log;
  int calls = 0;
  SolverOptions o;
  o.log = &log;
  o.callbacks.push_back([&](const IterationSummary&) {
    ++calls;
    return CallbackReturn::kContinue;
  });
  const Summary s = solve(f.problem, o);
  EXPECT_NE(log.str().find("iter      cost      cost_change  |gradient|   |step|     lambda    iter_time  total_time"),
            std::string::npos)
      << log.str();
  EXPECT_EQ(calls, static_cast<int>(s.iteration_log.size()));
  EXPECT_EQ(s.iteration_log.size(), static_cast<std::size_t>(s.iterations + 1));
  EXPECT_NE(s.brief_report().find(to_string(s.termination_reason)), std::string::npos);
  const std::string full = s.full_report();
  for (const char* needle : {"Residual + Jacobian evaluation", "Linear solver", "Initial", "Final", "Termination:"}) {
    EXPECT_NE(full.find(needle), std::string::npos) << needle;
  }
  EXPECT_GE(s.total_time_seconds, s.linear_solver_time_seconds);
}

TEST(Solver, TerminationCriteriaNameTheirThreshold) {
  {
    LinearFixture f(5);
    SolverOptions o;
    o.callbacks.push_back([](const IterationSummary& it) {
      return it.iteration >= 1 ? CallbackReturn::kStop : CallbackReturn::kContinue;
    });
    const Summary s = solve(f.problem, o);
    EXPECT_EQ(s.termination_reason, TerminationReason::kUserRequested);
    EXPECT_NE(s.message.find("after iteration 1"), std::string::npos) << s.message;
  }
  {
    double x[2] = {3.0, 5.0};
    Problem p;
    const ParameterBlockId id = p.add_parameter_block(x, 2);
    for (int i = 0; i < 40; ++i) p.add_residual_block(curve_point(0.05 * i, std::exp(0.035 * i)), {id});
    SolverOptions o;
    o.max_iterations = 2;
    const Summary s = solve(p, o);
    EXPECT_EQ(s.termination_reason, TerminationReason::kMaxIterations);
    EXPECT_NE(s.message.find("(max_iterations = 2)"), std::string::npos) << s.message;
    x[0] = 3.0;
    x[1] = 5.0;
    o.max_iterations = 100;
    o.max_wall_time_seconds = 1e-12;  // any iteration exceeds it
    const Summary w = solve(p, o);
    EXPECT_EQ(w.termination_reason, TerminationReason::kMaxWallTime);
    EXPECT_NE(w.message.find("max_wall_time_seconds = 1.00e-12"), std::string::npos) << w.message;
    EXPECT_EQ(w.iterations, 1);
  }
  {
    LinearFixture f(5);
    solve(f.problem);
    SolverOptions o;
    o.gradient_tolerance = 1e-6;
    const Summary s = solve(f.problem, o);  // already at the optimum
    EXPECT_EQ(s.termination_reason, TerminationReason::kGradientTolerance);
    EXPECT_NE(s.message.find("gradient_tolerance = 1.00e-06"), std::string::npos) << s.message;
    EXPECT_EQ(s.iterations, 0);
  }
  {
    LinearFixture f(5);
    SolverOptions o;
    o.gradient_tolerance = 0.0;
    o.function_tolerance = 0.0;
    o.parameter_tolerance = 1e-6;
    int calls = 0;
    o.callbacks.push_back([&](const IterationSummary&) {
      ++calls;
      return CallbackReturn::kContinue;
    });
    const Summary s = solve(f.problem, o);
    EXPECT_EQ(s.termination_reason, TerminationReason::kParameterTolerance) << s.full_report();
    // The terminating iteration is reported to the callbacks too: one call per log entry.
    EXPECT_EQ(calls, static_cast<int>(s.iteration_log.size()));
    EXPECT_NE(s.message.find("parameter_tolerance = 1.00e-06"), std::string::npos) << s.message;
  }
  {
    LinearFixture f(5);
    SolverOptions o;
    o.gradient_tolerance = 0.0;
    o.function_tolerance = 1e-3;
    const Summary s = solve(f.problem, o);
    EXPECT_EQ(s.termination_reason, TerminationReason::kFunctionTolerance) << s.full_report();
    EXPECT_NE(s.message.find("function_tolerance = 1.00e-03"), std::string::npos) << s.message;
  }
  {
    double x[1] = {1.0};
    Problem p;
    const ParameterBlockId id = p.add_parameter_block(x, 1);
    p.add_residual_block(std::make_shared<LinearResidual>(std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Ones(1, 1)},
                                                          Eigen::VectorXd::Zero(1)),
                         {id});
    p.set_parameter_block_constant(id);
    int calls = 0;
    SolverOptions o;
    o.callbacks.push_back([&](const IterationSummary&) {
      ++calls;
      return CallbackReturn::kContinue;
    });
    const Summary s = solve(p, o);
    EXPECT_EQ(s.termination_reason, TerminationReason::kNoVariables);
    EXPECT_EQ(calls, 1);
    EXPECT_DOUBLE_EQ(s.final_cost, 0.5);
  }
}

TEST(Solver, InvalidOptionsAndParametersThrow) {
  LinearFixture f(3);
  SolverOptions o;
  o.num_threads = 0;
  expect_throw_with<InvalidArgument>([&] { solve(f.problem, o); }, "num_threads = 0 is invalid, expected >= 1");
  o = SolverOptions{};
  o.function_tolerance = -1;
  expect_throw_with<InvalidArgument>([&] { solve(f.problem, o); }, "function_tolerance = -1 is invalid");
  o = SolverOptions{};
  o.initial_lambda = 0;
  expect_throw_with<InvalidArgument>([&] { solve(f.problem, o); }, "initial_lambda = 0 is invalid");
  o = SolverOptions{};
  o.max_wall_time_seconds = -2.0;
  expect_throw_with<InvalidArgument>([&] { solve(f.problem, o); }, "max_wall_time_seconds = -2 is invalid");
  o = SolverOptions{};
  o.max_iterations = -1;
  expect_throw_with<InvalidArgument>([&] { solve(f.problem, o); }, "max_iterations = -1 is invalid");
  f.values[1][0] = std::numeric_limits<double>::quiet_NaN();
  expect_throw_with<InvalidArgument>([&] { solve(f.problem); }, "parameter block 1 value[0] = nan is not finite");
}

TEST(Solver, IdentityDampingAlsoConverges) {
  double x[1] = {0.1};
  Problem p = madsen_problem(x);
  SolverOptions o;
  o.damping = Damping::kIdentity;
  o.max_iterations = 200;
  const Summary s = solve(p, o);
  EXPECT_TRUE(s.converged()) << s.full_report();
  EXPECT_LT(std::abs(x[0]), 1e-5);
}

}  // namespace
}  // namespace ctopt
