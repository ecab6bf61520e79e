// segment/head/tail (ctopt/expr/segment.hpp): values, Jacobians against finite differences, the
// printed form; the stacked rate leaf angular_velocity_and_acceleration_body equals the separate
// ω_b and α_b leaves (values bit for bit, Jacobians to round-off) and matches finite differences.
#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/expr.hpp"
#include "ctopt/expr/spline.hpp"
#include "expr_test_util.hpp"

namespace ctopt::expr {
namespace {

using testing::expect_jacobians_match_fd;
using testing::random_vector;

TEST(Segment, ValuesJacobiansAndPrint) {
  std::mt19937 rng(41);
  Eigen::Matrix<double, 6, 1> x = random_vector<6>(rng);
  const auto v = vector_variable<6>(x, "x");
  const Eigen::Vector3d h = evaluate(head<3>(v)), t = evaluate(tail<3>(v));
  const Eigen::Vector2d m = evaluate(segment<2, 2>(v));
  EXPECT_EQ(h, x.head<3>());
  EXPECT_EQ(t, x.tail<3>());
  EXPECT_EQ(m, x.segment<2>(2));
  // Nonlinear uses, so that every selected column carries a different weight.
  expect_jacobians_match_fd(cross(head<3>(v), tail<3>(v)), 1e-7);
  expect_jacobians_match_fd(squared_norm(segment<1, 4>(v)) * head<2>(v), 1e-7);
  EXPECT_EQ(to_string(head<3>(v)), "head<3>(x)");
  EXPECT_EQ(to_string(tail<2>(v)), "tail<2>(x)");
  EXPECT_EQ(to_string(segment<1, 4>(v)), "segment<1, 4>(x)");
}

TEST(Segment, StackedRatesEqualTheSeparateLeaves) {
  std::mt19937 rng(42);
  constexpr int O = 5;
  const KnotSequence knots = KnotSequence::uniform(0.0, 6.0, 1.0, O);
  std::vector<double> data;
  S3 q0 = S3::identity();
  for (int k = 0; k < knots.num_control_vertices(); ++k) {
    q0 = S3::exp(0.3 * random_vector<3>(rng)) * q0;
    data.insert(data.end(), q0.coeffs().data(), q0.coeffs().data() + 4);
  }
  const GroupSplineVariables<S3, O> q(knots, data.data(), "q");
  for (const double t : {0.0, 1.3, 4.99, 6.0}) {
    const Eigen::Matrix<double, 6, 1> stacked = evaluate(q.angular_velocity_and_acceleration_body(t));
    const Eigen::Vector3d w = evaluate(q.angular_velocity_body(t)), a = evaluate(q.angular_acceleration_body(t));
    EXPECT_EQ(std::memcmp(stacked.data(), w.data(), sizeof(double) * 3), 0) << "t = " << t;
    EXPECT_EQ(std::memcmp(stacked.data() + 3, a.data(), sizeof(double) * 3), 0) << "t = " << t;
    expect_jacobians_match_fd(q.angular_velocity_and_acceleration_body(t), 1e-6);
    // Through share + head/tail, as the Euler-dynamics residual uses it (Eq. 54).
    const Eigen::Matrix3d I = Eigen::Vector3d(2.0, 3.0, 4.0).asDiagonal();
    const auto rates = share(q.angular_velocity_and_acceleration_body(t), "rates");
    const auto ws = share(head<3>(rates), "w");
    const auto fused = I * tail<3>(rates) + cross(ws, I * ws);
    const auto wsep = share(q.angular_velocity_body(t), "w");
    const auto separate = I * q.angular_acceleration_body(t) + cross(wsep, I * wsep);
    const auto lf = linearize(fused);
    const auto ls = linearize(separate);
    EXPECT_EQ(lf.value, ls.value);
    ASSERT_EQ(lf.jacobians.size(), ls.jacobians.size());
    double scale = 0.0;
    for (const auto& j : ls.jacobians) scale = std::max(scale, j.norm());
    for (std::size_t k = 0; k < lf.jacobians.size(); ++k) {
      EXPECT_LE((lf.jacobians[k] - ls.jacobians[k]).norm(), 1e-13 * scale)
          << "block " << k << " t = " << t << "\n" << lf.jacobians[k] << "\n" << ls.jacobians[k];
    }
    expect_jacobians_match_fd(fused, 1e-6);
  }
  EXPECT_EQ(to_string(q.angular_velocity_and_acceleration_body(1.5)), "omega_alpha_body q(t=1.5)");
}

}  // namespace
}  // namespace ctopt::expr
