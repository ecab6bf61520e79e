// Every node's Jacobian equals central finite differences through the expression, in the local
// charts (left chart for group-valued nodes), over random inputs with fixed seeds.
#include <random>

#include <gtest/gtest.h>

#include "ctopt/expr.hpp"
#include "expr_test_util.hpp"

namespace ctopt::expr {
namespace {

using testing::expect_jacobians_match_fd;
using testing::random_quaternion;
using testing::random_vector;

constexpr int kTrials = 10;

TEST(ExprNodes, VectorArithmetic) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < kTrials; ++trial) {
    Eigen::Vector3d a = random_vector<3>(rng), b = random_vector<3>(rng);
    double s = 0.5 + trial * 0.1;
    const Eigen::Vector3d c = random_vector<3>(rng);
    const auto x = vector_variable(a, "a");
    const auto y = vector_variable(b, "b");
    const auto k = scalar_variable(&s, "s");
    expect_jacobians_match_fd(x + y);
    expect_jacobians_match_fd(x - c);
    expect_jacobians_match_fd(c - x);
    expect_jacobians_match_fd(-x + y);
    expect_jacobians_match_fd(k * x);
    expect_jacobians_match_fd(x * k - 2.0 * y);
    expect_jacobians_match_fd(x / k);
    expect_jacobians_match_fd(k * k + k);
  }
}

TEST(ExprNodes, ValuesOfArithmetic) {
  Eigen::Vector3d a(1, 2, 3), b(-1, 0.5, 2);
  double s = 2.0;
  const auto x = vector_variable(a, "a");
  const auto y = vector_variable(b, "b");
  const auto k = scalar_variable(&s, "s");
  EXPECT_EQ(evaluate(x + y), a + b);
  EXPECT_EQ(evaluate(x - y), a - b);
  EXPECT_EQ(evaluate(-x), -a);
  EXPECT_EQ(evaluate(k * x), s * a);
  EXPECT_EQ(evaluate(cross(x, y)), a.cross(b));
  EXPECT_DOUBLE_EQ(evaluate(dot(x, y)), a.dot(b));
  EXPECT_DOUBLE_EQ(evaluate(norm(x)), a.norm());
  EXPECT_DOUBLE_EQ(evaluate(squared_norm(x)), a.squaredNorm());
  EXPECT_TRUE(evaluate(normalize(x)).isApprox(a.normalized(), 1e-15));
  const Eigen::Matrix3d m = (Eigen::Matrix3d() << 1, 2, 3, 4, 5, 6, 7, 8, 10).finished();
  EXPECT_TRUE(evaluate(m * x).isApprox(m * a, 1e-15));
  EXPECT_EQ(evaluate(cwise_product(x, y)), a.cwiseProduct(b));
  EXPECT_DOUBLE_EQ(evaluate(sin(k)), std::sin(2.0));
}

TEST(ExprNodes, VectorFunctions) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < kTrials; ++trial) {
    Eigen::Vector3d a = random_vector<3>(rng), b = random_vector<3>(rng);
    Eigen::Vector4d v4 = random_vector<4>(rng) + Eigen::Vector4d::Constant(2.0);
    const Eigen::Matrix3d m = Eigen::Matrix3d::Random();
    const auto x = vector_variable(a, "a");
    const auto y = vector_variable(b, "b");
    const auto z = vector_variable(v4, "v");
    expect_jacobians_match_fd(cross(x, y));
    expect_jacobians_match_fd(dot(x, y));
    expect_jacobians_match_fd(norm(x));
    expect_jacobians_match_fd(squared_norm(z));
    expect_jacobians_match_fd(normalize(x));
    expect_jacobians_match_fd(normalize(z));
    expect_jacobians_match_fd(m * x);
    expect_jacobians_match_fd(cwise_product(x, y));
    expect_jacobians_match_fd(sin(x) + cos(y));
    expect_jacobians_match_fd(cwise_exp(x));
    expect_jacobians_match_fd(sqrt(z) + square(z));
    expect_jacobians_match_fd(reciprocal(z));
  }
}

TEST(ExprNodes, GroupOperations) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < kTrials; ++trial) {
    Eigen::Vector4d qa = random_quaternion(rng), qb = random_quaternion(rng);
    Eigen::Vector3d phi = 0.8 * random_vector<3>(rng), x = random_vector<3>(rng);
    const S3 fixed = S3::from_coeffs(random_quaternion(rng));
    const auto a = group_variable<S3>(qa, "qa");
    const auto b = group_variable<S3>(qb, "qb");
    const auto p = vector_variable(phi, "phi");
    const auto v = vector_variable(x, "x");
    expect_jacobians_match_fd(a * b);
    expect_jacobians_match_fd(compose(fixed, a));
    expect_jacobians_match_fd(a * fixed);
    expect_jacobians_match_fd(inverse(a));
    expect_jacobians_match_fd(between(a, b));
    expect_jacobians_match_fd(log(a));
    expect_jacobians_match_fd(log(between(a, b)));
    expect_jacobians_match_fd(exp<S3>(p));
    expect_jacobians_match_fd(exp<S3>(p) * a);
    expect_jacobians_match_fd(rotate(a, v));
    expect_jacobians_match_fd(rotate(a, x));
    expect_jacobians_match_fd(rotate(a * b, v));
    expect_jacobians_match_fd(rotation_matrix(a));
    expect_jacobians_match_fd(rotation_matrix(a) * v);
    expect_jacobians_match_fd(rotation_matrix(a) * rotation_matrix(b));
    expect_jacobians_match_fd(rotation_matrix(a) * Eigen::Matrix3d(Eigen::Matrix3d::Random()));
  }
}

TEST(ExprNodes, GroupValuesMatchLieLibrary) {
  std::mt19937 rng(14);
  Eigen::Vector4d qa = random_quaternion(rng), qb = random_quaternion(rng);
  Eigen::Vector3d x = random_vector<3>(rng);
  const auto a = group_variable<S3>(qa, "qa");
  const auto b = group_variable<S3>(qb, "qb");
  const S3 A = S3::from_coeffs(qa), B = S3::from_coeffs(qb);
  EXPECT_TRUE(evaluate(a * b).coeffs().isApprox((A * B).coeffs(), 1e-15));
  EXPECT_TRUE(evaluate(between(a, b)).coeffs().isApprox(A.between(B).coeffs(), 1e-15));
  EXPECT_TRUE(evaluate(log(a)).isApprox(A.log(), 1e-15));
  EXPECT_TRUE(evaluate(rotate(a, x)).isApprox(A.act(x), 1e-15));
  EXPECT_TRUE(evaluate(rotation_matrix(a)).isApprox(A.rotation_matrix(), 1e-15));
}

TEST(ExprNodes, RotateJacobianIsMinusTwoSkew) {
  // d rotate(q, x)/dq = -2 (C x)^× (the factor 2 of S3 coordinates).
  Eigen::Vector4d q = S3::exp(Eigen::Vector3d(0.3, -0.1, 0.7)).coeffs();
  const Eigen::Vector3d x(0.2, 1.5, -0.4);
  const auto lin = linearize(rotate(group_variable<S3>(q, "q"), x));
  const Eigen::Vector3d y = S3::from_coeffs(q).act(x);
  EXPECT_LT((lin.jacobians[0] - (-2.0 * skew(y))).norm(), 1e-14);
}

TEST(ExprNodes, VariableUsedTwiceGetsOneSummedBlock) {
  Eigen::Vector3d a(0.3, -0.2, 0.9);
  const auto x = vector_variable(a, "a");
  const auto lin = linearize(cross(x, 2.0 * x) + 3.0 * x);
  ASSERT_EQ(lin.jacobians.size(), 1u);
  EXPECT_LT((lin.jacobians[0] - 3.0 * Eigen::Matrix3d::Identity()).norm(), 1e-15);
  expect_jacobians_match_fd(dot(x, x) * x);
}

TEST(ExprNodes, ConstantsHaveNoVariables) {
  const auto c = constant(Eigen::Vector3d(1, 2, 3), "c");
  const auto lin = linearize(c + Eigen::Vector3d(1, 1, 1));
  EXPECT_TRUE(lin.variables.empty());
  EXPECT_EQ(lin.value, Eigen::Vector3d(2, 3, 4));
  static_assert(!decltype(c + c)::kDependsOnVariables);
}

TEST(ExprNodes, StoredByValueSoAutoIsSafe) {
  Eigen::Vector3d a(1, 0, 0);
  auto make = [&a] {
    auto x = vector_variable(a, "a");
    auto e = x * 2.0 + Eigen::Vector3d(0, 1, 0);  // temporaries captured by value
    return e;
  };
  const auto e = make();
  EXPECT_EQ(evaluate(e), Eigen::Vector3d(2, 1, 0));
}

TEST(ExprNodes, NormalizeOfZeroThrowsDomainError) {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  try {
    (void)evaluate(normalize(vector_variable(a, "a")));
    FAIL() << "expected DomainError";
  } catch (const DomainError& e) {
    EXPECT_NE(std::string(e.what()).find("vector [0, 0, 0] has norm 0"), std::string::npos) << e.what();
  }
  double s = -1.0;
  try {
    (void)evaluate(sqrt(scalar_variable(&s)));
    FAIL() << "expected DomainError";
  } catch (const DomainError& e) {
    EXPECT_NE(std::string(e.what()).find("argument -1 is not positive"), std::string::npos) << e.what();
  }
  double zero = 0.0;
  try {
    (void)evaluate(reciprocal(scalar_variable(&zero)));
    FAIL() << "expected DomainError";
  } catch (const DomainError& e) {
    EXPECT_NE(std::string(e.what()).find("argument 0 is not a nonzero number"), std::string::npos) << e.what();
  }
}

TEST(ExprNodes, LogAtMinusOneThrows) {
  Eigen::Vector4d q(0, 0, 0, -1);
  EXPECT_THROW((void)evaluate(log(group_variable<S3>(q, "q"))), DomainError);
}

TEST(ExprNodes, NonUnitGroupVariableThrowsNamingValue) {
  Eigen::Vector4d q(0, 0, 0, 2);
  try {
    (void)evaluate(group_variable<S3>(q, "q"));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("has norm 2"), std::string::npos) << e.what();
  }
}

TEST(ExprBinding, SameMemoryDifferentShapeThrows) {
  double mem[4] = {0, 0, 0, 1};
  auto e = vector_variable<3>(mem, "x") + log(group_variable<S3>(mem, "q"));
  try {
    (void)bind_variables(e);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& ex) {
    EXPECT_NE(std::string(ex.what()).find("used both as R3 (ambient size 3) and as S3 (ambient size 4)"),
              std::string::npos)
        << ex.what();
  }
}

TEST(ExprBinding, OverlappingMemoryThrows) {
  double mem[4] = {0, 0, 0, 1};
  auto e = vector_variable<3>(mem, "x") + vector_variable<3>(mem + 1, "y");
  try {
    (void)bind_variables(e);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& ex) {
    EXPECT_NE(std::string(ex.what()).find("overlap in memory"), std::string::npos) << ex.what();
  }
}

TEST(ExprBinding, NullPointerThrows) {
  auto e = vector_variable<3>(static_cast<double*>(nullptr), "x") * 2.0;
  try {
    (void)bind_variables(e);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& ex) {
    EXPECT_NE(std::string(ex.what()).find("R3 design variable is bound to a null pointer"), std::string::npos)
        << ex.what();
  }
}

TEST(ExprBinding, SlotsInFirstUseOrder) {
  Eigen::Vector3d a, b;
  Eigen::Vector4d q(0, 0, 0, 1);
  auto e = rotate(group_variable<S3>(q, "q"), vector_variable(b, "b")) + vector_variable(a, "a") +
           vector_variable(b, "b");
  const auto vars = bind_variables(e);
  ASSERT_EQ(vars.size(), 3u);
  EXPECT_EQ(vars[0].data, q.data());
  EXPECT_EQ(vars[1].data, b.data());
  EXPECT_EQ(vars[2].data, a.data());
  EXPECT_EQ(vars[0].tangent_size, 3);
  EXPECT_EQ(vars[0].ambient_size, 4);
}

TEST(ExprPrint, InfixText) {
  Eigen::Vector4d q(0, 0, 0, 1);
  Eigen::Vector3d b(1, 0, 0);
  const Eigen::Vector3d y(0.5, 0.25, 1);
  const auto e = constant(y, "y") - normalize(constant(Eigen::Matrix3d::Identity().eval(), "C_SB") *
                                              rotate(group_variable<S3>(q, "q"), vector_variable(b, "b_I")));
  EXPECT_EQ(to_string(e), "(y - normalize(C_SB * rotate(q, b_I)))");
  EXPECT_EQ(to_string(vector_variable(b, "x") + y), "(x + [0.5, 0.25, 1])");
  std::ostringstream os;
  os << inverse(group_variable<S3>(q, "q")) * group_variable<S3>(q, "p");
  EXPECT_EQ(os.str(), "(inverse(q) * p)");
}

}  // namespace
}  // namespace ctopt::expr
