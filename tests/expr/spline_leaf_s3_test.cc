// Group-spline leaves of S3 splines at orders 2, 3, 4, 6, 9 (spline_leaf_property.hpp), SO3 angular
// rates against the S3 spline through C(q_k), and a jerk residual with a shared subexpression.
#include "spline_leaf_property.hpp"

#define CTOPT_LEAF_CASES                                                                                      \
  ::testing::Types<ctopt::test::SplineCase<ctopt::S3, 2>, ctopt::test::SplineCase<ctopt::S3, 3>,               \
                   ctopt::test::SplineCase<ctopt::S3, 4>, ctopt::test::SplineCase<ctopt::S3, 6>,               \
                   ctopt::test::SplineCase<ctopt::S3, 9>>
#include "spline_leaf_suite.hpp"

namespace ctopt::expr {
namespace {

using namespace ::ctopt::expr::testing;

TEST(GroupSplineLeaf, So3AngularRatesEqualS3) {
  // q ↦ C(q) is a homomorphism that commutes with exp and log here (steps well inside the injectivity
  // radius), so the SO3 spline through R_k = C(q_k) is C(q(t)) and its angular rates are those of q.
  constexpr int O = 5;
  std::mt19937 rng(6200);
  const KnotSequence knots = random_knots(rng, O, 3);
  const std::vector<S3> qs = random_vertices<S3>(rng, knots.num_control_vertices(), 0.3);
  std::vector<double> qd, rd;
  for (const S3& q : qs) {
    qd.insert(qd.end(), q.coeffs().data(), q.coeffs().data() + 4);
    const Eigen::Matrix3d C = q.rotation_matrix();
    rd.insert(rd.end(), C.data(), C.data() + 9);
  }
  const GroupSplineVariables<S3, O> q(knots, qd.data(), "q");
  const GroupSplineVariables<SO3, O> R(knots, rd.data(), "R");
  for (const double t : {knots.t_min() + 0.1, 0.5 * (knots.t_min() + knots.t_max()), knots.t_max() - 0.1}) {
    const Eigen::Matrix3d C = evaluate(q.value(t)).rotation_matrix();
    EXPECT_TRUE(near_rel(evaluate(R.value(t)).rotation_matrix(), C, 1e-13));
    EXPECT_TRUE(near_rel(evaluate(R.angular_velocity_body(t)), evaluate(q.angular_velocity_body(t)), 1e-12));
    EXPECT_TRUE(near_rel(evaluate(R.angular_velocity_inertial(t)), evaluate(q.angular_velocity_inertial(t)), 1e-12));
    EXPECT_TRUE(near_rel(evaluate(R.angular_acceleration_body(t)), evaluate(q.angular_acceleration_body(t)), 1e-11));
    EXPECT_TRUE(near_rel(evaluate(R.angular_jerk_body(t)), evaluate(q.angular_jerk_body(t)), 1e-10));
    // Ṙ = −ω_b^× R for R = C_BI.
    const Eigen::Matrix<double, 9, 1> R_dot = evaluate(R.template derivative<1>(t));
    const Eigen::Matrix3d expected = -skew(evaluate(q.angular_velocity_body(t))) * C;
    EXPECT_TRUE(near_rel(Eigen::Map<const Eigen::Matrix3d>(R_dot.data()), expected, 1e-12));
  }
}

TEST(GroupSplineLeaf, ThirdDerivativeInAResidual) {
  // A jerk prior in the spirit of Eq. (54): e = W (I jerk_b + ω × I α_b) with shared ω and α —
  // sharing must not change the Jacobian.
  constexpr int O = 5;
  std::mt19937 rng(6100);
  const KnotSequence knots = KnotSequence::uniform(0.0, 6.0, 0.75, O);
  std::vector<double> data;
  S3 g = S3::identity();
  for (int k = 0; k < knots.num_control_vertices(); ++k) {
    g = S3::exp(random_tangent<S3>(rng, 0.3)) * g;
    data.insert(data.end(), g.coeffs().data(), g.coeffs().data() + 4);
  }
  const GroupSplineVariables<S3, O> q(knots, data.data(), "q");
  const Eigen::Matrix3d I = Eigen::Vector3d(27, 17, 25).asDiagonal();
  const double t = 2.2;
  const auto w = share(q.angular_velocity_body(t), "w");
  const auto e = I * q.angular_jerk_body(t) + cross(w, I * q.angular_acceleration_body(t));
  const auto e2 = I * q.angular_jerk_body(t) + cross(q.angular_velocity_body(t), I * q.angular_acceleration_body(t));
  expect_fd(e, 1e-6, "jerk residual");
  const auto a = linearize(e);
  const auto b = linearize(e2);
  ASSERT_EQ(a.jacobians.size(), b.jacobians.size());
  for (std::size_t i = 0; i < a.jacobians.size(); ++i) EXPECT_TRUE(near_rel(a.jacobians[i], b.jacobians[i], 1e-13));
}

}  // namespace
}  // namespace ctopt::expr
