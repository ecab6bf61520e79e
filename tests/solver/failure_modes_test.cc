// The solver under bad conditions (issue 13): residual-block names in failure messages, non-finite
// residuals/Jacobians at the start and during the iterations (LM rejects and damps, GN stops),
// overflow of the normal equations, the rank report at the returned point (both backends), and
// linear-solver backend failures (CHOLMOD errors provoked for real, through the backend and
// through solve() via the test-only factory seam of linear_solver_backends.hpp).
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/solver/lie_group_manifold.hpp"
#include "ctopt/solver/solver.hpp"
#include "linear_solver_backends.hpp"  // lib/solver/src: detail:: backends and the test seam
#include "test_residuals.hpp"

#ifdef CTOPT_HAVE_CHOLMOD
#include <SuiteSparse_config.h>
#endif

namespace ctopt {
namespace {

using test::expect_throw_with;
using test::LambdaResidual;
using test::LinearResidual;
using testing::HasSubstr;

std::vector<LinearSolverType> backends() {
  std::vector<LinearSolverType> t{LinearSolverType::kEigenSimplicialLDLT};
  if (cholmod_available()) t.push_back(LinearSolverType::kCholmod);
  return t;
}

// ---- residual-block names -------------------------------------------------------------------

TEST(ResidualBlockNames, StoredOnceAndUsedInDescriptions) {
  double x[1] = {1.0};
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 1);
  const auto f = std::make_shared<LinearResidual>(std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Ones(1, 1)},
                                                  Eigen::VectorXd::Zero(1));
  const ResidualBlockId a = p.add_residual_block(f, {id});
  const ResidualBlockId b = p.add_residual_block(f, {id}, {}, nullptr, "gyro reading at t = 12 s");
  EXPECT_EQ(p.residual_block_name(a), "");
  EXPECT_EQ(p.residual_block_name(b), "gyro reading at t = 12 s");
  EXPECT_EQ(p.describe_residual_block(a), "residual block 0");
  EXPECT_EQ(p.describe_residual_block(b), "residual block 1 ('gyro reading at t = 12 s')");
  p.set_residual_block_name(a, "attitude prior");
  EXPECT_EQ(p.describe_residual_block(a), "residual block 0 ('attitude prior')");
  p.set_residual_block_name(a, "");
  EXPECT_EQ(p.describe_residual_block(a), "residual block 0");
  expect_throw_with<InvalidArgument>([&] { p.set_residual_block_name(ResidualBlockId{2}, "x"); },
                                     {"unknown residual block id 2", "has 2 residual blocks"});
  expect_throw_with<InvalidArgument>([&] { (void)p.residual_block_name(ResidualBlockId{-1}); },
                                     "unknown residual block id -1");
}

/// A namer that counts its calls: "reading k".
struct CountingNamer final : ResidualBlockNamer {
  mutable int calls = 0;
  std::string name(std::int64_t key) const override {
    ++calls;
    return "reading " + std::to_string(key);
  }
};

TEST(ResidualBlockNames, LazyNamesAreMadeOnlyWhenAMessageNeedsThem) {
  // 1000 blocks named by one namer and their keys: adding them and solving formats no name; the
  // failure message of the one block that goes wrong formats that block's name once. A text name
  // and a lazy one replace each other; the Problem keeps one namer for the run of blocks.
  std::vector<double> x(1000, 1.0);
  Problem p;
  const auto namer = std::make_shared<CountingNamer>();
  for (int k = 0; k < 1000; ++k) {
    const ParameterBlockId id = p.add_parameter_block(&x[static_cast<std::size_t>(k)], 1);
    p.add_residual_block(std::make_shared<LambdaResidual>(1, 1,
                                                          [k](const double* v, double* r, double* j) {
                                                            r[0] = k == 617 && v[0] < 0.5 ? std::nan("") : v[0] - 0.4;
                                                            if (j) j[0] = 1.0;
                                                            return true;
                                                          }),
                         {id}, {}, nullptr, ResidualBlockName::lazy(namer, 2 * k));
  }
  EXPECT_EQ(namer->calls, 0);
  EXPECT_EQ(p.name_storage_bytes(), 0);
  SolverOptions o;
  o.algorithm = Algorithm::kGaussNewton;
  const Summary s = solve(p, o);
  EXPECT_EQ(s.termination_reason, TerminationReason::kNonFiniteStep);
  EXPECT_THAT(s.message, HasSubstr("residual block 617 ('reading 1234'): residual[0] = nan is not finite at iteration 1"));
  EXPECT_EQ(namer->calls, 1);
  EXPECT_EQ(p.residual_block_name(ResidualBlockId{5}), "reading 10");
  p.set_residual_block_name(ResidualBlockId{5}, "the fifth");
  EXPECT_EQ(p.describe_residual_block(ResidualBlockId{5}), "residual block 5 ('the fifth')");
  EXPECT_GT(p.name_storage_bytes(), 0);
  p.set_residual_block_name(ResidualBlockId{5}, ResidualBlockName::lazy(namer, 7));
  EXPECT_EQ(p.describe_residual_block(ResidualBlockId{5}), "residual block 5 ('reading 7')");
  p.set_residual_block_name(ResidualBlockId{5}, ResidualBlockName::lazy(nullptr, 7));  // a null namer: no name
  EXPECT_EQ(p.describe_residual_block(ResidualBlockId{5}), "residual block 5");
}

TEST(ResidualBlockNames, AReadingTimeNamerPrintsTheTimeItsKeyCarries) {
  const ReadingTimeNamer namer("sun reading at t = ", " s");
  EXPECT_EQ(namer.name(ResidualBlockName::key_of(17.25)), "sun reading at t = 17.25 s");
  EXPECT_EQ(ResidualBlockName::key_as_double(ResidualBlockName::key_of(1e-300)), 1e-300);
  const ResidualBlockName n = ResidualBlockName::at_time(std::make_shared<const ReadingTimeNamer>(namer), 3.5);
  EXPECT_EQ(n.str(), "sun reading at t = 3.5 s");
  EXPECT_EQ(ResidualBlockName("text").str(), "text");
  EXPECT_EQ(ResidualBlockName(static_cast<const char*>(nullptr)).str(), "");
}

TEST(ResidualBlockNames, InitialPointFailureNamesIndexNameAndIteration) {
  double x[1] = {-1.0}, y[1] = {1.0};
  Problem p;
  const ParameterBlockId b0 = p.add_parameter_block(y, 1);
  const ParameterBlockId b1 = p.add_parameter_block(x, 1);
  p.add_residual_block(std::make_shared<LinearResidual>(std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Ones(1, 1)},
                                                        Eigen::VectorXd::Zero(1)),
                       {b0}, {}, nullptr, "prior on y");
  p.add_residual_block(std::make_shared<LambdaResidual>(1, 1,
                                                        [](const double* v, double* r, double* j) {
                                                          r[0] = std::log(v[0]);
                                                          if (j) j[0] = 1.0 / v[0];
                                                          return true;
                                                        }),
                       {b1}, {}, nullptr, "log reading at t = 17 s");
  const Summary s = solve(p);
  EXPECT_EQ(s.termination_reason, TerminationReason::kInvalidInitialPoint);
  EXPECT_THAT(s.message, HasSubstr("residual block 1 ('log reading at t = 17 s'): residual[0] = nan is not finite "
                                   "at the initial point (iteration 0)"));
  EXPECT_EQ(x[0], -1.0);
}

// ---- non-finite values during the iterations --------------------------------------------------

/// r = sqrt(x) − 1 + 0.2 x: NaN for x < 0 (only at some states); the root is x ≈ 0.698.
Problem sqrt_problem(double* x) {
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 1);
  p.add_residual_block(std::make_shared<LambdaResidual>(1, 1,
                                                        [](const double* v, double* r, double* j) {
                                                          r[0] = std::sqrt(v[0]) - 1.0 + 0.2 * v[0];
                                                          if (j) j[0] = 0.5 / std::sqrt(v[0]) + 0.2;
                                                          return true;
                                                        }),
                       {id}, {}, nullptr, "sqrt reading at t = 3 s");
  return p;
}

TEST(NonFiniteDuringIterations, LmRejectsDampsAndCountsABlockThatIsNanAtSomeStates) {
  double x[1] = {9.0};
  Problem p = sqrt_problem(x);
  SolverOptions o;
  o.initial_lambda = 1e-8;  // the first full step goes to x < 0
  // The state after every accepted iteration (iteration 0 = the start).
  std::vector<double> accepted_states{x[0]};
  o.callbacks.push_back([&](const IterationSummary& it) {
    if (it.iteration > 0 && it.step_is_successful) accepted_states.push_back(x[0]);
    return CallbackReturn::kContinue;
  });
  const Summary s = solve(p, o);
  ASSERT_TRUE(s.converged()) << s.full_report();
  int flagged = 0;
  for (const IterationSummary& it : s.iteration_log) flagged += it.step_is_non_finite ? 1 : 0;
  EXPECT_GE(s.num_non_finite_steps, 1);
  EXPECT_EQ(s.num_non_finite_steps, flagged);
  EXPECT_THAT(s.last_non_finite_message, HasSubstr("residual block 0 ('sqrt reading at t = 3 s'): residual[0] = nan "
                                                   "is not finite at iteration "));
  EXPECT_THAT(s.full_report(), HasSubstr("Non-finite candidates " + std::to_string(s.num_non_finite_steps) +
                                         " rejected (last: residual block 0 ('sqrt reading at t = 3 s')"));
  // λ was raised after the rejected candidate.
  ASSERT_GE(s.iteration_log.size(), 3u);
  EXPECT_TRUE(s.iteration_log[1].step_is_non_finite);
  EXPECT_GT(s.iteration_log[2].lambda, s.iteration_log[1].lambda);
  // The returned state is finite and bit-for-bit the last accepted one.
  EXPECT_TRUE(std::isfinite(x[0]));
  EXPECT_EQ(std::memcmp(&x[0], &accepted_states.back(), sizeof(double)), 0);
  EXPECT_NEAR(std::sqrt(x[0]) - 1.0 + 0.2 * x[0], 0.0, 1e-9);
}

TEST(NonFiniteDuringIterations, ReturnedStateIsTheLastAcceptedOneWhenTheSolveEndsOnARejection) {
  // LM with a tiny iteration budget ends right after a rejected non-finite candidate.
  double x[1] = {9.0};
  Problem p = sqrt_problem(x);
  SolverOptions o;
  o.initial_lambda = 1e-8;
  o.max_iterations = 1;
  const Summary s = solve(p, o);
  EXPECT_EQ(s.termination_reason, TerminationReason::kMaxIterations);
  EXPECT_EQ(s.num_non_finite_steps, 1);
  EXPECT_EQ(x[0], 9.0);  // bit for bit the initial (= last accepted) state
  EXPECT_EQ(s.final_cost, s.initial_cost);
}

TEST(NonFiniteDuringIterations, GaussNewtonStopsNamingBlockNameAndIteration) {
  // r = x² − 2 with a sensor domain x ≥ 3 (NaN below): GN from 10 goes 10 → 5.1 → 2.75, i.e. the
  // second step leaves the domain.
  double x[1] = {10.0};
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 1);
  p.add_residual_block(std::make_shared<LambdaResidual>(1, 1,
                                                        [](const double* v, double* r, double* j) {
                                                          const double nan = std::numeric_limits<double>::quiet_NaN();
                                                          r[0] = v[0] >= 3.0 ? v[0] * v[0] - 2.0 : nan;
                                                          if (j) j[0] = 2.0 * v[0];
                                                          return true;
                                                        }),
                       {id}, {}, nullptr, "range reading at t = 5 s");
  SolverOptions o;
  o.algorithm = Algorithm::kGaussNewton;
  const Summary s = solve(p, o);
  ASSERT_EQ(s.termination_reason, TerminationReason::kNonFiniteStep) << s.full_report();
  EXPECT_THAT(s.message, HasSubstr("Gauss-Newton step 2 led to a point where residual block 0 ('range reading at t = "
                                   "5 s'): residual[0] = nan is not finite at iteration 2"));
  EXPECT_EQ(s.num_non_finite_steps, 1);
  EXPECT_EQ(x[0], 5.1);  // the state after iteration 1 (10 − 98/20), restored
}

TEST(NonFiniteDuringIterations, OverflowOfTheNormalEquationsIsRejectedLikeANonFiniteCandidate) {
  // r = x − 10 with a (finite) Jacobian of 1e200 beyond x = 5: H = J² overflows there.
  const auto make = [](double* x) {
    Problem p;
    const ParameterBlockId id = p.add_parameter_block(x, 1);
    p.add_residual_block(std::make_shared<LambdaResidual>(1, 1,
                                                          [](const double* v, double* r, double* j) {
                                                            r[0] = v[0] - 10.0;
                                                            if (j) j[0] = v[0] > 5.0 ? 1e200 : 1.0;
                                                            return true;
                                                          }),
                         {id}, {}, nullptr, "steep reading");
    return p;
  };
  double xg[1] = {0.0};
  Problem gn = make(xg);
  SolverOptions o;
  o.algorithm = Algorithm::kGaussNewton;
  const Summary sg = solve(gn, o);
  ASSERT_EQ(sg.termination_reason, TerminationReason::kNonFiniteStep) << sg.full_report();
  EXPECT_THAT(sg.message, HasSubstr("the normal equations overflow (gradient"));
  EXPECT_THAT(sg.message, HasSubstr("at tangent coordinate 0 of parameter block 0) although every residual and "
                                    "Jacobian is finite at iteration 1"));
  EXPECT_EQ(xg[0], 0.0);
  double xl[1] = {0.0};
  Problem lm = make(xl);
  o.algorithm = Algorithm::kLevenbergMarquardt;
  o.max_iterations = 30;
  const Summary sl = solve(lm, o);
  EXPECT_GE(sl.num_non_finite_steps, 1) << sl.full_report();
  EXPECT_THAT(sl.last_non_finite_message, HasSubstr("the normal equations overflow"));
  EXPECT_TRUE(std::isfinite(xl[0]));
  EXPECT_LE(xl[0], 5.0);  // never accepted a state whose H overflows
  EXPECT_TRUE(std::isfinite(sl.final_cost));
}

TEST(NonFiniteDuringIterations, OverflowOfTheNormalEquationsAtTheStartIsAnInvalidInitialPoint) {
  double x[1] = {1.0};
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 1);
  p.add_residual_block(std::make_shared<LambdaResidual>(1, 1,
                                                        [](const double* v, double* r, double* j) {
                                                          r[0] = v[0];
                                                          if (j) j[0] = 1e200;
                                                          return true;
                                                        }),
                       {id}, {}, nullptr, "steep reading");
  const Summary s = solve(p);
  EXPECT_EQ(s.termination_reason, TerminationReason::kInvalidInitialPoint);
  EXPECT_THAT(s.message, HasSubstr("Cannot start: the normal equations overflow (gradient 1e+200, diagonal of H inf "
                                   "at tangent coordinate 0 of parameter block 0) although every residual and "
                                   "Jacobian is finite at the initial point (iteration 0)"));
  EXPECT_EQ(x[0], 1.0);
  EXPECT_FALSE(s.rank_checked);
}

// ---- rank deficiency --------------------------------------------------------------------------

using RowMatrix3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0, -w(2), w(1), w(2), 0, -w(0), -w(1), w(0), 0;
  return s;
}

/// r = q.act(v) − b for one S3 block (left chart): ∂/∂φ (exp(φ) q).act(v) = −2 [q.act(v)]×, checked
/// against finite differences below. Rotation about q.act(v) is unobservable.
class Bearing final : public ResidualFunction {
 public:
  Bearing(const Eigen::Vector3d& v, const Eigen::Vector3d& b) : v_(v), b_(b) {}
  int residual_dim() const override { return 3; }
  std::vector<ParameterBlockSize> parameter_block_sizes() const override { return {{4, 3}}; }
  bool evaluate(const double* const* p, double* r, double* const* j) const override {
    const S3 q = S3::project(Eigen::Map<const S3::Ambient>(p[0]));
    const Eigen::Vector3d w = q.act(v_);
    Eigen::Map<Eigen::Vector3d>{r} = w - b_;
    if (j && j[0]) Eigen::Map<RowMatrix3>{j[0]} = -2.0 * skew(w);
    return true;
  }

 private:
  Eigen::Vector3d v_, b_;
};

TEST(RankDeficiency, BearingJacobianMatchesFiniteDifferences) {
  const S3 q = S3::exp(Eigen::Vector3d(0.3, -0.2, 0.5));
  const Bearing f(Eigen::Vector3d(0.2, 0.7, -0.4), Eigen::Vector3d(0.1, 0.2, 0.3));
  S3::Ambient a = q.coeffs();
  double r[3];
  RowMatrix3 jac;
  double* jp[1] = {jac.data()};
  const double* pp[1] = {a.data()};
  ASSERT_TRUE(f.evaluate(pp, r, jp));
  const auto residual_at = [&](const Eigen::VectorXd& phi) {
    const S3::Ambient b = (S3::exp(Eigen::Vector3d(phi)) * q).coeffs();
    const double* bp[1] = {b.data()};
    Eigen::Vector3d out;
    f.evaluate(bp, out.data(), nullptr);
    return Eigen::VectorXd(out);
  };
  EXPECT_LT((test::numeric_jacobian(residual_at, Eigen::VectorXd::Zero(3)) - Eigen::MatrixXd(jac)).norm(), 1e-8);
}

TEST(RankDeficiency, OneBearingAndNoPriorIsHandledByLmAndReported) {
  for (const LinearSolverType type : backends()) {
    // Reference direction e_z, measured direction b; the start q = 1 makes column 2 of J exactly 0.
    const Eigen::Vector3d b = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
    const auto make = [&](double* q) {
      Problem p;
      const ParameterBlockId id = p.add_parameter_block(q, 4, std::make_shared<LieGroupManifold<S3>>());
      p.add_residual_block(std::make_shared<Bearing>(Eigen::Vector3d::UnitZ(), b), {id}, {}, nullptr,
                           "sun reading at t = 0 s");
      return p;
    };
    SolverOptions o;
    o.linear_solver = type;
    // Gauss–Newton: H singular at the first iteration.
    double qg[4] = {0, 0, 0, 1};
    Problem gn = make(qg);
    o.algorithm = Algorithm::kGaussNewton;
    const Summary sg = solve(gn, o);
    EXPECT_EQ(sg.termination_reason, TerminationReason::kLinearSolverFailure) << to_string(type) << sg.full_report();
    EXPECT_THAT(sg.message, HasSubstr("first failing pivot at tangent coordinate 2 of parameter block 0"));
    EXPECT_TRUE(sg.rank_deficient);
    EXPECT_THAT(sg.rank_message, HasSubstr("tangent coordinate 2 of parameter block 0"));
    // Levenberg–Marquardt: converges on the observable part, reports the deficiency.
    double ql[4] = {0, 0, 0, 1};
    Problem lm = make(ql);
    o.algorithm = Algorithm::kLevenbergMarquardt;
    const Summary sl = solve(lm, o);
    ASSERT_TRUE(sl.converged()) << to_string(type) << sl.full_report();
    const S3 q = S3::project(Eigen::Map<const S3::Ambient>(ql));
    EXPECT_LT((q.act(Eigen::Vector3d::UnitZ()) - b).norm(), 1e-6) << to_string(type);
    EXPECT_TRUE(sl.rank_checked);
    EXPECT_TRUE(sl.rank_deficient) << to_string(type) << sl.rank_message;
    EXPECT_LT(sl.reciprocal_condition_estimate, o.rank_deficiency_threshold);
    EXPECT_THAT(sl.rank_message, HasSubstr("of parameter block 0"));
    EXPECT_THAT(sl.rank_message, HasSubstr("tangent coordinate"));
    EXPECT_THAT(sl.brief_report(), HasSubstr("RANK DEFICIENT: H = J^T J at the returned point"));
    EXPECT_THAT(sl.full_report(), HasSubstr("Rank check            RANK DEFICIENT: H = J^T J"));
  }
}

/// r = A x − b with A = [[1, 1], [1, 1 + ε]] (Euclidean block of size 2): H nearly singular for
/// small ε; the reciprocal condition estimate D_22 / H_22 is (ε²/2) / (1 + (1 + ε)²) ≈ ε² / 4.
Problem near_singular(double* x, double eps) {
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(x, 2);
  Eigen::MatrixXd a(2, 2);
  a << 1.0, 1.0, 1.0, 1.0 + eps;
  p.add_residual_block(std::make_shared<LinearResidual>(std::vector<Eigen::MatrixXd>{a}, Eigen::Vector2d(1.0, 2.0)),
                       {id});
  return p;
}

TEST(RankDeficiency, NearSingularIsReportedWithTheConditionEstimate) {
  for (const LinearSolverType type : backends()) {
    SolverOptions o;
    o.linear_solver = type;
    const double eps = 1e-6;
    double x[2] = {0.0, 0.0};
    Problem p = near_singular(x, eps);
    const Summary s = solve(p, o);
    EXPECT_TRUE(s.converged()) << to_string(type) << s.full_report();
    EXPECT_TRUE(s.rank_checked);
    EXPECT_TRUE(s.rank_deficient) << to_string(type);
    EXPECT_NEAR(s.reciprocal_condition_estimate, eps * eps / 4.0, 0.05 * eps * eps / 4.0) << to_string(type);
    EXPECT_THAT(s.rank_message, HasSubstr("numerically rank deficient: reciprocal condition estimate"));
    EXPECT_THAT(s.rank_message, HasSubstr("< rank_deficiency_threshold = 1.00e-10 at tangent coordinate 1 of "
                                          "parameter block 0"));
    // Well conditioned (ε = 1): D_22 / H_22 = |(−½, ½)|² / |(1, 2)|² = 0.1.
    double y[2] = {0.0, 0.0};
    Problem q = near_singular(y, 1.0);
    const Summary sq = solve(q, o);
    EXPECT_TRUE(sq.rank_checked);
    EXPECT_FALSE(sq.rank_deficient) << sq.rank_message;
    EXPECT_NEAR(sq.reciprocal_condition_estimate, 0.1, 1e-12) << to_string(type);
    EXPECT_THAT(sq.rank_message, HasSubstr("full rank: reciprocal condition estimate 1.00e-01"));
    EXPECT_THAT(sq.full_report(), HasSubstr("Rank check            full rank"));
    EXPECT_THAT(sq.brief_report(), testing::Not(HasSubstr("RANK")));
    // A looser threshold flags it; check_rank = false skips the check.
    o.rank_deficiency_threshold = 0.5;
    double z[2] = {0.0, 0.0};
    Problem r = near_singular(z, 1.0);
    EXPECT_TRUE(solve(r, o).rank_deficient);
    o.check_rank = false;
    const Summary sn = solve(r, o);
    EXPECT_FALSE(sn.rank_checked);
    EXPECT_FALSE(sn.rank_deficient);
    EXPECT_THAT(sn.full_report(), HasSubstr("Rank check            not done"));
  }
}

TEST(RankDeficiency, ThresholdIsValidated) {
  double x[2] = {0.0, 0.0};
  Problem p = near_singular(x, 1.0);
  SolverOptions o;
  o.rank_deficiency_threshold = 1.0;
  expect_throw_with<InvalidArgument>([&] { (void)solve(p, o); },
                                     "SolverOptions: rank_deficiency_threshold = 1 is invalid, expected in [0, 1)");
}

/// A random dense SPD matrix (n × n, upper CSC): CHOLMOD factorizes it supernodally for n ≳ 60.
SymmetricCscMatrix dense_spd(int n, std::mt19937& rng) {
  std::normal_distribution<double> n01;
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index e = 0; e < a.size(); ++e) a.data()[e] = n01(rng);
  const Eigen::MatrixXd h = a.transpose() * a + Eigen::MatrixXd::Identity(n, n);
  SymmetricCscMatrix m;
  m.n = n;
  m.col_ptr.push_back(0);
  for (int c = 0; c < n; ++c) {
    for (int r = 0; r <= c; ++r) {
      m.row_index.push_back(r);
      m.values.push_back(h(r, c));
    }
    m.col_ptr.push_back(static_cast<int>(m.row_index.size()));
  }
  return m;
}

TEST(RankDeficiency, BackendPivotsAgreeForSimplicialAndSupernodalFactors) {
  std::mt19937 rng(5);
  for (const int n : {5, 120}) {  // 120: dense fill, CHOLMOD's supernodal L Lᵀ
    const SymmetricCscMatrix m = dense_spd(n, rng);
    std::vector<std::vector<double>> d;
    for (const LinearSolverType type : backends()) {
      const auto solver = make_linear_solver(type);
      ASSERT_EQ(solver->analyze(m, nullptr), FactorizationStatus::kSuccess);
      ASSERT_EQ(solver->factorize(m, nullptr), FactorizationStatus::kSuccess);
      d.emplace_back(static_cast<std::size_t>(n));
      solver->pivots(d.back().data());
      EXPECT_DOUBLE_EQ(d.back()[0], m.values[0]) << to_string(type);  // first pivot = H_00
    }
    for (std::size_t k = 1; k < d.size(); ++k) {
      for (int c = 0; c < n; ++c) {
        EXPECT_NEAR(d[k][static_cast<std::size_t>(c)], d[0][static_cast<std::size_t>(c)],
                    1e-9 * d[0][static_cast<std::size_t>(c)])
            << "n = " << n << " column " << c;
      }
    }
  }
}

// ---- linear-solver backend failures -----------------------------------------------------------

/// A 3 × 3 SPD tridiagonal matrix and a 2 × 2 one (upper CSC).
SymmetricCscMatrix tridiagonal(int n) {
  SymmetricCscMatrix m;
  m.n = n;
  m.col_ptr.push_back(0);
  for (int c = 0; c < n; ++c) {
    if (c > 0) {
      m.row_index.push_back(c - 1);
      m.values.push_back(-1.0);
    }
    m.row_index.push_back(c);
    m.values.push_back(4.0);
    m.col_ptr.push_back(static_cast<int>(m.row_index.size()));
  }
  return m;
}

TEST(BackendFailures, EigenReportsAPatternThatDiffersFromTheAnalyzedOne) {
  const auto solver = make_linear_solver(LinearSolverType::kEigenSimplicialLDLT);
  std::string message;
  EXPECT_EQ(solver->factorize(tridiagonal(3), &message), FactorizationStatus::kFailure);
  EXPECT_THAT(message, HasSubstr("(no successful analyze())"));
  ASSERT_EQ(solver->analyze(tridiagonal(3), nullptr), FactorizationStatus::kSuccess);
  EXPECT_EQ(solver->factorize(tridiagonal(2), &message), FactorizationStatus::kFailure);
  EXPECT_THAT(message, HasSubstr("EIGEN_SIMPLICIAL_LDLT: invalid input factorizing a 2 x 2 matrix with 3 stored "
                                 "entries (the analyzed pattern is 3 x 3 with 5)"));
  EXPECT_EQ(solver->factorize(tridiagonal(3), &message), FactorizationStatus::kSuccess);
}

#ifdef CTOPT_HAVE_CHOLMOD

TEST(BackendFailures, CholmodErrorIsTranslatedIntoWords) {
  const auto solver = detail::make_cholmod_solver();
  const SymmetricCscMatrix m3 = tridiagonal(3);
  ASSERT_EQ(solver->analyze(m3, nullptr), FactorizationStatus::kSuccess);
  // CHOLMOD itself rejects a matrix whose dimension differs from the analyzed one.
  std::string message;
  EXPECT_EQ(solver->factorize(tridiagonal(2), &message), FactorizationStatus::kFailure);
  EXPECT_THAT(message, HasSubstr("CHOLMOD: invalid input factorizing a 2 x 2 matrix with 3 stored entries "
                                 "(cholmod_factorize: "));
  EXPECT_THAT(message, HasSubstr("status -4)"));
  EXPECT_THAT(message, testing::Not(HasSubstr("no message from CHOLMOD")));  // CHOLMOD's own text was captured
  // Same size, other pattern: caught before CHOLMOD would factorize it against the wrong pattern.
  SymmetricCscMatrix diag3;
  diag3.n = 3;
  diag3.col_ptr = {0, 1, 2, 3};
  diag3.row_index = {0, 1, 2};
  diag3.values = {1.0, 1.0, 1.0};
  EXPECT_EQ(solver->factorize(diag3, &message), FactorizationStatus::kFailure);
  EXPECT_THAT(message, HasSubstr("3 stored entries (the analyzed pattern has 5)"));
  // The backend still works afterwards.
  EXPECT_EQ(solver->factorize(m3, &message), FactorizationStatus::kSuccess);
  double b[3] = {1, 2, 3}, x[3];
  EXPECT_TRUE(solver->solve(b, x, &message));
}

/// Makes every SuiteSparse allocation fail while alive.
class FailingSuiteSparseMalloc {
 public:
  FailingSuiteSparseMalloc()
      : malloc_(SuiteSparse_config.malloc_func),
        calloc_(SuiteSparse_config.calloc_func),
        realloc_(SuiteSparse_config.realloc_func) {
    SuiteSparse_config.malloc_func = [](std::size_t) -> void* { return nullptr; };
    SuiteSparse_config.calloc_func = [](std::size_t, std::size_t) -> void* { return nullptr; };
    SuiteSparse_config.realloc_func = [](void*, std::size_t) -> void* { return nullptr; };
  }
  ~FailingSuiteSparseMalloc() {
    SuiteSparse_config.malloc_func = malloc_;
    SuiteSparse_config.calloc_func = calloc_;
    SuiteSparse_config.realloc_func = realloc_;
  }
  FailingSuiteSparseMalloc(const FailingSuiteSparseMalloc&) = delete;
  FailingSuiteSparseMalloc& operator=(const FailingSuiteSparseMalloc&) = delete;

 private:
  void* (*malloc_)(std::size_t);
  void* (*calloc_)(std::size_t, std::size_t);
  void* (*realloc_)(void*, std::size_t);
};

TEST(BackendFailures, CholmodOutOfMemoryEndsTheSolveWithAClearMessage) {
  const auto solver = detail::make_cholmod_solver();
  std::string message;
  {
    const FailingSuiteSparseMalloc oom;
    EXPECT_EQ(solver->analyze(tridiagonal(3), &message), FactorizationStatus::kFailure);
  }
  EXPECT_THAT(message, HasSubstr("CHOLMOD: out of memory analyzing a 3 x 3 matrix with 5 stored entries "
                                 "(cholmod_analyze: "));
  EXPECT_THAT(message, HasSubstr("status -2)"));
  // Through solve(): no exception, kLinearSolverFailure, the state untouched.
  double x[2] = {0.0, 0.0};
  Problem p = near_singular(x, 1.0);
  SolverOptions o;
  o.linear_solver = LinearSolverType::kCholmod;
  Summary s;
  {
    const FailingSuiteSparseMalloc oom;
    s = solve(p, o);
  }
  EXPECT_EQ(s.termination_reason, TerminationReason::kLinearSolverFailure);
  EXPECT_THAT(s.message, HasSubstr("The linear solver failed in the symbolic analysis before iteration 1: CHOLMOD: "
                                   "out of memory analyzing a 2 x 2 matrix with 3 stored entries"));
  EXPECT_EQ(x[0], 0.0);
  EXPECT_EQ(x[1], 0.0);
  EXPECT_FALSE(s.converged());
}

/// Wraps the real CHOLMOD backend; from the `fail_at`-th factorize() on it hands CHOLMOD a matrix
/// of the wrong dimension, so CHOLMOD fails with CHOLMOD_INVALID inside solve().
class MismatchAt final : public LinearSolver {
 public:
  explicit MismatchAt(int fail_at) : real_(detail::make_cholmod_solver()), fail_at_(fail_at), bad_(tridiagonal(2)) {}
  const char* name() const override { return "CHOLMOD (fault injection)"; }
  FactorizationStatus analyze(const SymmetricCscMatrix& m, std::string* message) override {
    return real_->analyze(m, message);
  }
  FactorizationStatus factorize(const SymmetricCscMatrix& m, std::string* message) override {
    return real_->factorize(++calls_ >= fail_at_ ? bad_ : m, message);
  }
  bool solve(const double* b, double* x, std::string* message) override { return real_->solve(b, x, message); }
  void pivots(double* d) const override { real_->pivots(d); }

 private:
  std::unique_ptr<LinearSolver> real_;
  int fail_at_;
  int calls_ = 0;
  SymmetricCscMatrix bad_;
};

TEST(BackendFailures, CholmodFailureInsideSolveEndsLmAndGnAtTheLastAcceptedState) {
  for (const Algorithm algorithm : {Algorithm::kLevenbergMarquardt, Algorithm::kGaussNewton}) {
    // The nonlinear sqrt problem from x = 0.5 needs several iterations; fail at the 2nd factorization.
    double x[1] = {0.5};
    Problem p = sqrt_problem(x);
    SolverOptions o;
    o.algorithm = algorithm;
    o.linear_solver = LinearSolverType::kCholmod;
    double after_first = 0.0;
    o.callbacks.push_back([&](const IterationSummary& it) {
      if (it.iteration == 1) after_first = x[0];
      return CallbackReturn::kContinue;
    });
    detail::set_linear_solver_factory_for_testing([](LinearSolverType) { return std::make_unique<MismatchAt>(2); });
    Summary s;
    EXPECT_NO_THROW(s = solve(p, o));
    detail::set_linear_solver_factory_for_testing(nullptr);
    ASSERT_EQ(s.termination_reason, TerminationReason::kLinearSolverFailure) << s.full_report();
    EXPECT_THAT(s.message, HasSubstr(std::string(algorithm == Algorithm::kGaussNewton ? "Gauss-Newton"
                                                                                       : "Levenberg-Marquardt") +
                                     ": the linear solver failed at iteration 2: CHOLMOD: invalid input factorizing "
                                     "a 2 x 2 matrix with 3 stored entries (cholmod_factorize: "));
    EXPECT_THAT(s.message, HasSubstr("the state of the last accepted iteration is kept"));
    EXPECT_EQ(s.iterations, 2);
    EXPECT_TRUE(s.iteration_log.back().linear_solver_failed);
    EXPECT_EQ(x[0], after_first);
    EXPECT_TRUE(std::isfinite(x[0]));
    EXPECT_FALSE(s.rank_checked);  // not attempted after a backend failure
  }
  // The seam is reset: a normal solve works again.
  double y[1] = {0.5};
  Problem q = sqrt_problem(y);
  EXPECT_TRUE(solve(q).converged());
}

#endif  // CTOPT_HAVE_CHOLMOD

}  // namespace
}  // namespace ctopt
