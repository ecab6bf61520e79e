// share(): evaluated once per evaluation, adjoints of all uses summed, nested sharing, thread-safe
// concurrent evaluation of one residual function, binding conflicts; SO3 and SE3 group nodes.
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "ctopt/expr.hpp"
#include "ctopt/expr/residual.hpp"
#include "ctopt/lie/se3.hpp"
#include "ctopt/lie/so3.hpp"
#include "expr_test_util.hpp"

namespace ctopt::expr {
namespace {

using testing::expect_jacobians_match_fd;
using testing::random_quaternion;
using testing::random_vector;

/// A leaf counting its forward evaluations (to prove share() evaluates once).
struct CountingLeaf : public ConstantLeafBase {
  using Value = Mat<3, 1>;
  static constexpr int kTangentDim = 3;
  struct Cache {};
  int* count;
  explicit CountingLeaf(int* c) : count(c) {}
  Value forward(const EvalContext&, Cache&) const {
    ++*count;
    return Value(1, 2, 3);
  }
  template <int R>
  void backward(const Cache&, const Adjoint<R, 3>&, const JacobianSink&) const {}
  void print(std::ostream& os) const { os << "counter"; }
};

TEST(ExprShared, EvaluatedOncePerEvaluation) {
  int count = 0;
  const auto s = share(CountingLeaf(&count), "c");
  const auto e = cross(s, s + Eigen::Vector3d(1, 0, 0)) + s;
  EXPECT_EQ(evaluate(e), Eigen::Vector3d(1, 2, 3).cross(Eigen::Vector3d(2, 2, 3)) + Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(count, 1);
  (void)evaluate(e);
  EXPECT_EQ(count, 2);
  int unshared = 0;
  const CountingLeaf c(&unshared);
  (void)evaluate(cross(c, c + Eigen::Vector3d(1, 0, 0)) + c);
  EXPECT_EQ(unshared, 3);
}

TEST(ExprShared, AdjointsOfAllUsesAreSummed) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::Vector4d q = random_quaternion(rng);
    Eigen::Vector3d x = random_vector<3>(rng);
    const auto qv = group_variable<S3>(q, "q");
    const auto xv = vector_variable(x, "x");
    const auto r = share(rotate(qv, xv), "r");
    const auto shared = cross(r, xv) + 2.0 * r + dot(r, r) * xv;
    const auto plain = cross(rotate(qv, xv), xv) + 2.0 * rotate(qv, xv) + dot(rotate(qv, xv), rotate(qv, xv)) * xv;
    const auto ls = linearize(shared);
    const auto lp = linearize(plain);
    EXPECT_LT((ls.value - lp.value).norm(), 1e-14);
    ASSERT_EQ(ls.jacobians.size(), 2u);
    for (int i = 0; i < 2; ++i) EXPECT_LT((ls.jacobians[i] - lp.jacobians[i]).norm(), 1e-13);
    expect_jacobians_match_fd(shared);
    // Nested: a shared node inside a shared node.
    const auto inner = share(qv * exp<S3>(0.5 * xv));
    const auto outer = share(log(inner * inner));
    expect_jacobians_match_fd(outer + log(inner) + outer, 1e-6);
  }
}

TEST(ExprShared, ConcurrentEvaluationOfOneResidualIsSafe) {
  Eigen::Vector4d q = S3::exp(Eigen::Vector3d(0.2, -0.4, 0.3)).coeffs();
  Eigen::Vector3d x(0.3, 0.1, -0.7);
  const auto r = share(rotate(group_variable<S3>(q, "q"), vector_variable(x, "x")));
  const auto e = cross(r, r + x) + r;
  const ExpressionResidual<std::remove_cvref_t<decltype(e)>> f(e);
  double r0[3], j0[9], j1[9];
  double* jac0[] = {j0, j1};
  const double* params[] = {q.data(), x.data()};
  ASSERT_TRUE(f.evaluate(params, r0, jac0));
  bool ok[2] = {true, true};
  auto work = [&](int id) {
    for (int it = 0; it < 2000; ++it) {
      double r1[3], a[9], b[9];
      double* jac[] = {a, b};
      if (!f.evaluate(params, r1, jac)) ok[id] = false;
      for (int i = 0; i < 3; ++i) ok[id] = ok[id] && r1[i] == r0[i];
      for (int i = 0; i < 9; ++i) ok[id] = ok[id] && a[i] == j0[i] && b[i] == j1[i];
    }
  };
  std::thread t1(work, 0), t2(work, 1);
  t1.join();
  t2.join();
  EXPECT_TRUE(ok[0]);
  EXPECT_TRUE(ok[1]);
}

TEST(ExprShared, BindingIntoExpressionsWithDifferentOrderThrows) {
  Eigen::Vector3d a(1, 2, 3), b(3, 2, 1);
  const auto s = share(vector_variable(a, "a") + vector_variable(b, "b"), "s");
  auto e1 = s * 2.0;
  (void)bind_variables(e1);  // a → 0, b → 1
  auto e2 = vector_variable(b, "b") + s;  // would bind b → 0, a → 1
  try {
    (void)bind_variables(e2);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& ex) {
    EXPECT_NE(std::string(ex.what()).find("shared subexpression 's' is already bound in another expression"),
              std::string::npos)
        << ex.what();
  }
}

TEST(ExprShared, PrintsNameOrBrackets) {
  Eigen::Vector3d a(1, 2, 3);
  EXPECT_EQ(to_string(share(vector_variable(a, "a") * 2.0, "w") + share(-vector_variable(a, "a"))), "(w + [-a])");
}

TEST(ExprGroupSO3, RotateAndComposeMatchFiniteDifferences) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 5; ++trial) {
    const SO3 r0 = SO3::exp(random_vector<3>(rng)), r1 = SO3::exp(random_vector<3>(rng));
    Eigen::Matrix<double, SO3::kAmbientDim, 1> ra = r0.coeffs(), rb = r1.coeffs();
    Eigen::Vector3d x = random_vector<3>(rng);
    const auto a = group_variable<SO3>(ra, "Ra");
    const auto b = group_variable<SO3>(rb, "Rb");
    expect_jacobians_match_fd(rotate(a * b, vector_variable(x, "x")));
    expect_jacobians_match_fd(log(between(a, b)));
    expect_jacobians_match_fd(rotation_matrix(a));
  }
}

TEST(ExprGroupSE3, ComposeInverseLogMatchFiniteDifferences) {
  std::mt19937 rng(43);
  for (int trial = 0; trial < 3; ++trial) {
    const SE3 g0 = SE3::exp(random_vector<6>(rng)), g1 = SE3::exp(random_vector<6>(rng));
    Eigen::Matrix<double, SE3::kAmbientDim, 1> ga = g0.coeffs(), gb = g1.coeffs();
    const auto a = group_variable<SE3>(ga, "Ta");
    const auto b = group_variable<SE3>(gb, "Tb");
    expect_jacobians_match_fd(a * b, 1e-6);
    expect_jacobians_match_fd(inverse(a), 1e-6);
    expect_jacobians_match_fd(log(between(a, b)), 1e-6);
  }
}

}  // namespace
}  // namespace ctopt::expr
