// The solver adapter: an expression residual equals a hand-written ResidualFunction on the same
// problem (values, Jacobians, solve result); the Jacobian checker; error paths.
#include <random>

#include <gtest/gtest.h>

#include "ctopt/expr.hpp"
#include "ctopt/expr/jacobian_checker.hpp"
#include "ctopt/expr/residual.hpp"
#include "ctopt/solver/lie_group_manifold.hpp"
#include "ctopt/solver/solver.hpp"
#include "expr_test_util.hpp"

namespace ctopt::expr {
namespace {

using testing::random_quaternion;
using testing::random_vector;

/// Hand-written bearing residual e = y − normalize(C_SB Rot_q(b)) with q an S3 block.
class HandBearingResidual final : public ResidualFunction {
 public:
  HandBearingResidual(Eigen::Vector3d y, Eigen::Matrix3d c_sb, Eigen::Vector3d b) : y_(y), c_sb_(c_sb), b_(b) {}
  int residual_dim() const override { return 3; }
  bool evaluate(const double* const* p, double* r, double* const* j) const override {
    const S3 q = S3::from_coeffs(Eigen::Map<const Eigen::Vector4d>(p[0]));
    const Eigen::Vector3d rb = q.act(b_);
    const Eigen::Vector3d v = c_sb_ * rb;
    const double n = v.norm();
    const Eigen::Vector3d u = v / n;
    Eigen::Map<Eigen::Vector3d> out(r);
    out = y_ - u;
    if (j && j[0]) {
      const Eigen::Matrix3d du = (Eigen::Matrix3d::Identity() - u * u.transpose()) / n;
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> jq(j[0]);
      jq = -du * c_sb_ * (-2.0 * skew(rb));
    }
    return true;
  }

 private:
  Eigen::Vector3d y_;
  Eigen::Matrix3d c_sb_;
  Eigen::Vector3d b_;
};

TEST(ExprResidual, BearingEqualsHandWrittenResidual) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::Vector4d q = random_quaternion(rng);
    const Eigen::Vector3d y = random_vector<3>(rng).normalized();
    const Eigen::Vector3d b = random_vector<3>(rng);
    const Eigen::Matrix3d c_sb = S3::exp(0.3 * random_vector<3>(rng)).rotation_matrix();
    const auto e = y - normalize(c_sb * rotate(group_variable<S3>(q, "q"), b));
    const ExpressionResidual<std::remove_cvref_t<decltype(e)>> f(e);
    const HandBearingResidual hand(y, c_sb, b);
    ASSERT_EQ(f.residual_dim(), 3);
    ASSERT_EQ(f.parameter_block_sizes().size(), 1u);
    EXPECT_EQ(f.parameter_block_sizes()[0], (ParameterBlockSize{4, 3}));
    const double* params[] = {q.data()};
    double r1[3], r2[3], j1[9], j2[9];
    double* jac1[] = {j1};
    double* jac2[] = {j2};
    ASSERT_TRUE(f.evaluate(params, r1, jac1));
    ASSERT_TRUE(hand.evaluate(params, r2, jac2));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r1[i], r2[i], 1e-15);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(j1[i], j2[i], 1e-14);
  }
}

TEST(ExprResidual, ReadsSolverParameterPointersNotBoundMemory) {
  Eigen::Vector3d x(1, 2, 3), trial(4, 5, 6);
  const auto e = 2.0 * vector_variable(x, "x");
  const ExpressionResidual<std::remove_cvref_t<decltype(e)>> f(e);
  const double* params[] = {trial.data()};
  double r[3];
  ASSERT_TRUE(f.evaluate(params, r, nullptr));
  EXPECT_EQ(Eigen::Map<Eigen::Vector3d>(r), 2.0 * trial);
}

TEST(ExprResidual, DistinctBlocksDeduplicatedAndSummed) {
  Eigen::Vector3d a(0.1, 0.2, 0.3), b(-0.4, 0.5, 0.6);
  const auto x = vector_variable(a, "a");
  const auto y = vector_variable(b, "b");
  const auto e = cross(x, y) + 3.0 * x - y + x;
  const ExpressionResidual<std::remove_cvref_t<decltype(e)>> f(e);
  ASSERT_EQ(f.variables().size(), 2u);
  const double* params[] = {a.data(), b.data()};
  double r[3], ja[9], jb[9];
  double* jac[] = {ja, jb};
  ASSERT_TRUE(f.evaluate(params, r, jac));
  const Eigen::Matrix3d JA = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(ja);
  const Eigen::Matrix3d JB = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jb);
  EXPECT_LT((JA - (-skew(b) + 4.0 * Eigen::Matrix3d::Identity())).norm(), 1e-15);
  EXPECT_LT((JB - (skew(a) - Eigen::Matrix3d::Identity())).norm(), 1e-15);
  // A null Jacobian pointer skips that block.
  double* only_b[] = {nullptr, jb};
  ASSERT_TRUE(f.evaluate(params, r, only_b));
  EXPECT_LT((Eigen::Matrix3d(Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jb)) - JB).norm(), 1e-15);
}

TEST(ExprResidual, DomainErrorMakesEvaluateReturnFalse) {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  const auto e = normalize(vector_variable(a, "a"));
  const ExpressionResidual<std::remove_cvref_t<decltype(e)>> f(e);
  const double* params[] = {a.data()};
  double r[3];
  EXPECT_FALSE(f.evaluate(params, r, nullptr));
}

TEST(ExprResidual, SqrtInformationSizeChecked) {
  Eigen::Vector3d a(1, 2, 3);
  try {
    (void)make_residual_block(vector_variable(a, "a") * 1.0, Eigen::MatrixXd::Identity(2, 2));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("sqrt_information is 2 x 2, expected 3 x 3"), std::string::npos) << e.what();
  }
  Eigen::MatrixXd s = Eigen::MatrixXd::Identity(3, 3);
  s(1, 1) = std::numeric_limits<double>::quiet_NaN();
  try {
    (void)make_residual_block(vector_variable(a, "a") * 1.0, s);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite entry"), std::string::npos) << e.what();
  }
}

// Rotation estimation from bearings: the expression residuals and hand-written residuals give the
// same solution (and the known truth for noise-free data).
TEST(ExprResidual, SolveMatchesHandWrittenProblem) {
  std::mt19937 rng(22);
  const S3 truth = S3::from_coeffs(random_quaternion(rng));
  const Eigen::Matrix3d c_sb = S3::exp(Eigen::Vector3d(0.1, -0.2, 0.05)).rotation_matrix();
  std::vector<Eigen::Vector3d> bs, ys;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d b = random_vector<3>(rng).normalized();
    bs.push_back(b);
    ys.push_back((c_sb * truth.act(b)).normalized());
  }
  const Eigen::Vector4d start = (S3::exp(Eigen::Vector3d(0.2, 0.1, -0.15)) * truth).coeffs();
  Eigen::Vector4d q_expr = start, q_hand = start;

  Problem pe, ph;
  ParameterBlockRegistry registry;
  const auto qv = group_variable<S3>(q_expr, "q");
  for (int i = 0; i < 6; ++i) {
    const ResidualBlock block = make_residual_block(ys[i], normalize(c_sb * rotate(qv, bs[i])),
                                                    Eigen::MatrixXd::Identity(3, 3) * 10.0);
    EXPECT_EQ(block.description(), "([" + format_values(ys[i]).substr(1) + " - normalize(" +
                                     format_values(c_sb).insert(0, "") + " * rotate(q, " + format_values(bs[i]) + ")))");
    registry.add(pe, block);
  }
  EXPECT_EQ(registry.size(), 1u);
  EXPECT_EQ(pe.num_parameter_blocks(), 1);
  const ParameterBlockId id = ph.add_parameter_block(q_hand.data(), 4, std::make_shared<LieGroupManifold<S3>>());
  for (int i = 0; i < 6; ++i) {
    ph.add_residual_block(std::make_shared<HandBearingResidual>(ys[i], c_sb, bs[i]), {id},
                          Eigen::MatrixXd::Identity(3, 3) * 10.0);
  }
  SolverOptions options;
  options.max_iterations = 30;
  const Summary se = solve(pe, options);
  const Summary sh = solve(ph, options);
  EXPECT_EQ(se.iterations, sh.iterations);
  EXPECT_NEAR(se.initial_cost, sh.initial_cost, 1e-12 * (1.0 + sh.initial_cost));
  EXPECT_LT((q_expr - q_hand).norm(), 1e-12);
  EXPECT_LT(rotation_angle_between(S3::from_coeffs(q_expr), truth), 1e-8);
}

TEST(JacobianChecker, PassesOnExpressionResidualWithGroupBlock) {
  std::mt19937 rng(23);
  Eigen::Vector4d q = random_quaternion(rng);
  Eigen::Vector3d x = random_vector<3>(rng);
  const auto e = cross(rotate(group_variable<S3>(q, "q"), vector_variable(x, "x")), x) + log(group_variable<S3>(q, "q"));
  const ExpressionResidual<std::remove_cvref_t<decltype(e)>> f(e);
  const JacobianCheckResult r =
      check_jacobians(f, {q.data(), x.data()}, {std::make_shared<LieGroupManifold<S3>>(), nullptr});
  EXPECT_TRUE(r.ok) << r.report();
  ASSERT_EQ(r.analytic.size(), 2u);
  EXPECT_EQ(r.analytic[0].cols(), 3);
  EXPECT_NE(r.report().find("PASSED"), std::string::npos);
}

TEST(JacobianChecker, ReportsWrongJacobianEntry) {
  // r = [x0², x0 x1]; the analytic Jacobian has a wrong entry (row 1, col 1).
  const auto bad = [](const double* const* p, double* r, double* const* j) {
    const double* x = p[0];
    r[0] = x[0] * x[0];
    r[1] = x[0] * x[1];
    if (j && j[0]) {
      j[0][0] = 2 * x[0];
      j[0][1] = 0;
      j[0][2] = x[1];
      j[0][3] = 2 * x[0];  // should be x[0]
    }
    return true;
  };
  const double x[2] = {1.5, -0.5};
  const JacobianCheckResult r = check_jacobians(bad, 2, {x}, {2}, {nullptr});
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.worst.empty());
  EXPECT_EQ(r.worst[0].block, 0);
  EXPECT_EQ(r.worst[0].row, 1);
  EXPECT_EQ(r.worst[0].col, 1);
  EXPECT_NEAR(r.worst[0].analytic, 3.0, 1e-15);
  EXPECT_NEAR(r.worst[0].numeric, 1.5, 1e-8);
  EXPECT_NE(r.report().find("FAILED"), std::string::npos);
  EXPECT_NE(r.report().find("exceeds tolerance"), std::string::npos);
}

TEST(JacobianChecker, ErrorPaths) {
  const auto f = [](const double* const*, double* r, double* const*) {
    r[0] = 0;
    return true;
  };
  const double x[1] = {0};
  try {
    (void)check_jacobians(f, 1, {x}, {1, 2}, {nullptr});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("1 parameter blocks but 1 manifolds and 2 block sizes"), std::string::npos)
        << e.what();
  }
  try {
    (void)check_jacobians(f, 0, {x}, {1}, {nullptr});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("residual_dim 0"), std::string::npos) << e.what();
  }
  JacobianCheckOptions o;
  o.step = -1;
  try {
    (void)check_jacobians(f, 1, {x}, {1}, {nullptr}, o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("step -1"), std::string::npos) << e.what();
  }
  const auto fails = [](const double* const*, double*, double* const*) { return false; };
  const JacobianCheckResult r = check_jacobians(fails, 1, {x}, {1}, {nullptr});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.report().find("could not be evaluated"), std::string::npos);
}

}  // namespace
}  // namespace ctopt::expr
