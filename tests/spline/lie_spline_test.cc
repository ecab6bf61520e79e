// Specific LieSpline tests: O = 2 is slerp, Rⁿ splines equal an independent de Boor evaluation,
// a constant-rate S3 spline has the expected ω_b (sign convention of Eq. 36), closed end t_max,
// repeated knots, set_control_vertex, and every error path.
#include "ctopt/spline/lie_spline.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"

#include "ctopt/core/error.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/spline/angular_velocity.hpp"
#include "lie_spline_property.hpp"

namespace ctopt {
namespace {

using test::near_rel;
using test::random_knots;
using test::random_times;
using test::random_vertices;

using test_support::expect_throw_with;

TEST(LieSpline, OrderTwoIsSlerp) {
  std::mt19937 rng(11);
  const KnotSequence k = random_knots(rng, 2, 6);
  const std::vector<S3> g = random_vertices<S3>(rng, k.num_control_vertices(), 0.8);
  const LieSpline<S3, 2> spline(k, g);
  for (double t : random_times(rng, k, 20)) {
    const int i = k.knot_interval(t);
    const int s = k.segment(t);
    const double lambda = (t - k.knots()[i]) / (k.knots()[i + 1] - k.knots()[i]);
    const S3 slerp = g[s] * S3::exp(lambda * g[s].between(g[s + 1]).log());
    EXPECT_TRUE(near_rel(spline.value(t).coeffs(), slerp.coeffs(), 1e-14));
  }
  // It interpolates the control vertices at the knots.
  for (int v = 0; v + 1 < k.num_control_vertices(); ++v) {
    EXPECT_TRUE(near_rel(spline.value(k.knots()[v + 1]).coeffs(), g[v].coeffs(), 1e-14));
  }
}

// Independent de Boor point evaluation of a vector-valued spline (0-based knots and points).
Eigen::Vector3d de_boor(const std::vector<double>& u, const std::vector<Eigen::Vector3d>& c,
                        int order, double t, int interval) {
  const int p = order - 1;
  std::vector<Eigen::Vector3d> d(c.begin() + (interval - p), c.begin() + interval + 1);
  for (int r = 1; r <= p; ++r) {
    for (int j = p; j >= r; --j) {
      const int idx = j + interval - p;
      const double alpha = (t - u[idx]) / (u[idx + 1 + p - r] - u[idx]);
      d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
    }
  }
  return d[p];
}

template <int O>
void check_de_boor(unsigned seed) {
  std::mt19937 rng(seed);
  const KnotSequence k = random_knots(rng, O, 5);
  std::vector<R3> g;
  std::vector<Eigen::Vector3d> c;
  std::normal_distribution<double> n(0.0, 2.0);
  for (int v = 0; v < k.num_control_vertices(); ++v) {
    c.emplace_back(n(rng), n(rng), n(rng));
    g.emplace_back(c.back());
  }
  const LieSpline<R3, O> spline(k, g);
  for (double t : random_times(rng, k, 10)) {
    const Eigen::Vector3d ref = de_boor(k.knots(), c, O, t, k.knot_interval(t));
    EXPECT_TRUE(near_rel(spline.value(t).translation(), ref, 1e-12)) << "order " << O;
    EXPECT_NEAR(spline.value(t).coeffs()(3), 1.0, 0.0);
    // Derivatives of the ambient [x; 1] have a zero scalar part.
    for (int d = 1; d <= 3; ++d) EXPECT_EQ(spline.derivative(t, d)(3), 0.0);
  }
}

TEST(LieSpline, RnEqualsDeBoor) {
  check_de_boor<2>(1);
  check_de_boor<3>(2);
  check_de_boor<4>(3);
  check_de_boor<5>(4);
  check_de_boor<7>(5);
  check_de_boor<10>(6);
  check_de_boor<13>(7);
  check_de_boor<16>(8);
}

TEST(LieSpline, ConstantRateRotation) {
  // g_k = exp(k c) on uniform knots: g(t) = exp(c u(t)) with u linear, u' = 1/spacing, so
  // q̇ = u' c q and ω_b = −2 W(q̇ q⁻¹) = −2 c / spacing (Eq. 36), α_b = 0.
  const double spacing = 0.5;
  const KnotSequence k = KnotSequence::uniform(0.0, 3.0, spacing, 4);
  const Eigen::Vector3d c(0.1, -0.2, 0.15);
  std::vector<S3> g;
  for (int v = 0; v < k.num_control_vertices(); ++v) g.push_back(S3::exp(v * c));
  const LieSpline<S3, 4> spline(k, g);
  for (double t : {0.0, 0.3, 1.234, 2.5, 3.0}) {
    EXPECT_TRUE(near_rel(spline.angular_velocity_body(t), Eigen::Vector3d(-2.0 * c / spacing), 1e-13));
    EXPECT_TRUE(near_rel(spline.angular_velocity_inertial(t), Eigen::Vector3d(-2.0 * c / spacing), 1e-13));
    EXPECT_TRUE(near_rel(spline.angular_acceleration_body(t), Eigen::Vector3d::Zero(), 1e-13));
    // g(t) = exp(c u(t)) with u = Σ_v v b_v(t) = t / spacing + O/2 − 1 (Greville abscissae
    // ξ_v = spacing (v − O/2 + 1) reproduce t).
    const double u = t / spacing + 1.0;
    EXPECT_TRUE(near_rel(spline.value(t).coeffs(), S3::exp(u * c).coeffs(), 1e-13));
  }
}

TEST(LieSpline, ClosedEndAndContinuityAtRepeatedKnot) {
  std::mt19937 rng(3);
  const KnotSequence k({0, 1, 2, 3, 3, 4, 5, 6, 7}, 4);  // valid [knots[3], knots[5]] = [3, 4]
  const LieSpline<S3, 4> spline(k, random_vertices<S3>(rng, k.num_control_vertices(), 0.4));
  EXPECT_DOUBLE_EQ(spline.t_min(), 3.0);
  EXPECT_DOUBLE_EQ(spline.t_max(), 4.0);
  // t_max is accepted and equals the left limit.
  EXPECT_TRUE(near_rel(spline.value(4.0).coeffs(), spline.value(4.0 - 1e-10).coeffs(), 1e-9));
  // Order 4 with a double interior knot at 4: value and first derivative stay continuous (C^1).
  const KnotSequence m({0, 1, 2, 3, 4, 4, 5, 6, 7, 8}, 4);  // valid [3, 5], double knot at 4
  const LieSpline<S3, 4> sm(m, random_vertices<S3>(rng, m.num_control_vertices(), 0.4));
  const double eps = 1e-9;
  EXPECT_TRUE(near_rel(sm.value(4.0 - eps).coeffs(), sm.value(4.0).coeffs(), 1e-8));
  EXPECT_TRUE(near_rel(sm.derivative(4.0 - eps, 1), sm.derivative(4.0, 1), 1e-7));
  // The second derivative jumps at a double knot of a cubic (C^1 only).
  EXPECT_GT((sm.derivative(4.0 - eps, 2) - sm.derivative(4.0, 2)).norm(), 1e-3);
}

TEST(LieSpline, SetControlVertexEqualsRebuilt) {
  std::mt19937 rng(4);
  const KnotSequence k = random_knots(rng, 5, 4);
  std::vector<S3> g = random_vertices<S3>(rng, k.num_control_vertices(), 0.4);
  LieSpline<S3, 5> spline(k, g);
  g[3] = S3::exp(Eigen::Vector3d(0.05, 0.1, -0.1)) * g[3];
  spline.set_control_vertex(3, g[3]);
  const LieSpline<S3, 5> rebuilt(k, g);
  for (int v = 1; v < k.num_control_vertices(); ++v) {
    EXPECT_EQ(spline.log_difference(v), rebuilt.log_difference(v));
  }
  for (double t : random_times(rng, k, 5)) {
    EXPECT_EQ(spline.value(t).coeffs(), rebuilt.value(t).coeffs());
  }
  EXPECT_EQ(spline.control_vertex(3).coeffs(), g[3].coeffs());
}

TEST(LieSplineErrors, EvaluationOutsideRange) {
  std::mt19937 rng(5);
  const KnotSequence k = KnotSequence::uniform(1.0, 2.0, 0.25, 4);
  const LieSpline<S3, 4> spline(k, random_vertices<S3>(rng, k.num_control_vertices(), 0.3));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_throw_with<InvalidArgument>([&] { spline.value(0.5); }, "t = 0.5 is outside the valid range [1, 2]");
  expect_throw_with<InvalidArgument>([&] { spline.value(2.5); }, "t = 2.5 is outside the valid range [1, 2]");
  expect_throw_with<InvalidArgument>([&] { spline.value(nan); }, "t = nan is outside the valid range");
  expect_throw_with<InvalidArgument>([&] { spline.derivative(0.0, 1); }, "t = 0 is outside");
  expect_throw_with<InvalidArgument>([&] { spline.evaluate(3.0, SplineRequest{2, 2}); }, "t = 3 is outside");
  expect_throw_with<InvalidArgument>([&] { spline.angular_velocity_body(nan); }, "t = nan is outside");
  expect_throw_with<InvalidArgument>([&] { spline.J_omega_body_phi(-1.0); }, "t = -1 is outside");
}

TEST(LieSplineErrors, Construction) {
  std::mt19937 rng(6);
  const KnotSequence k = KnotSequence::uniform(0.0, 1.0, 0.5, 4);  // K = 5
  std::vector<S3> g = random_vertices<S3>(rng, 5, 0.3);
  expect_throw_with<InvalidArgument>([&] { LieSpline<S3, 4>(k, std::vector<S3>(g.begin(), g.end() - 1)); },
                                "4 control vertices given, expected K = I - O = 5 for 9 knots of order 4");
  expect_throw_with<InvalidArgument>([&] { LieSpline<S3, 3>(k, g); },
                                "LieSpline: knot sequence of order 4, expected order 3");
  // A control vertex that is not in the group cannot be made with from_coeffs.
  expect_throw_with<InvalidArgument>([] { S3::from_coeffs(Eigen::Vector4d(0, 0, 0, 1.5)); }, "has norm 1.5");
  // Non-finite coefficients (S3 cannot hold them; the unchecked Rn constructor can).
  std::vector<R3> bad(5);
  bad[2] = R3(Eigen::Vector3d(std::nan(""), 0, 0));
  expect_throw_with<InvalidArgument>([&] { LieSpline<R3, 4>(k, bad); },
                                "LieSpline: control vertex 2 [nan, 0, 0, 1] has a non-finite coefficient");
  LieSpline<R3, 4> rn(k, std::vector<R3>(5));
  expect_throw_with<InvalidArgument>([&] { rn.set_control_vertex(1, bad[2]); },
                                "set_control_vertex: control vertex 1 [nan, 0, 0, 1] has a non-finite");
  // g_1⁻¹ g_2 = −1 has no logarithm.
  std::vector<S3> flip = g;
  flip[2] = S3::from_coeffs(-g[1].coeffs());
  expect_throw_with<InvalidArgument>([&] { LieSpline<S3, 4>(k, flip); },
                                "log(g_{k-1}^-1 g_k) is undefined for control vertices 1 and 2");
}

TEST(LieSplineErrors, Accessors) {
  std::mt19937 rng(7);
  const KnotSequence k = KnotSequence::uniform(0.0, 1.0, 0.5, 3);  // K = 4
  const std::vector<S3> g = random_vertices<S3>(rng, 4, 0.3);
  LieSpline<S3, 3> spline(k, g);
  expect_throw_with<InvalidArgument>([&] { spline.control_vertex(4); }, "index 4 is out of range, expected 0..3");
  expect_throw_with<InvalidArgument>([&] { spline.control_vertex(-1); }, "index -1 is out of range");
  expect_throw_with<InvalidArgument>([&] { spline.set_control_vertex(7, g[0]); }, "index 7 is out of range");
  expect_throw_with<InvalidArgument>([&] { spline.log_difference(0); }, "index 0 is out of range, expected 1..3");
  // A vertex that makes a neighbouring pair log-undefined is rejected, leaving the spline unchanged.
  const S3 minus = S3::from_coeffs(-g[1].coeffs());
  expect_throw_with<InvalidArgument>([&] { spline.set_control_vertex(2, minus); },
                                "undefined for control vertices 1 and 2");
  EXPECT_EQ(spline.control_vertex(2).coeffs(), g[2].coeffs());
  const LieSpline<S3, 3> original(k, g);
  EXPECT_EQ(spline.value(0.75).coeffs(), original.value(0.75).coeffs());
  expect_throw_with<InvalidArgument>([&] { spline.derivative(0.5, 4); },
                                "derivative order 4 is not supported, expected 0..3");
  expect_throw_with<InvalidArgument>([&] { spline.J_derivative_phi(0.5, 4); },
                                "derivative order 4 is not supported, expected 0..3");
  expect_throw_with<InvalidArgument>([&] { spline.J_derivative_phi(0.5, -1); },
                                "derivative order -1 is not supported, expected 0..3");
  expect_throw_with<InvalidArgument>([&] { spline.evaluate(0.5, SplineRequest{4, -1}); },
                                "request derivatives = 4, jacobians = -1, expected derivatives in 0..3");
  expect_throw_with<InvalidArgument>([&] { spline.evaluate(0.5, SplineRequest{0, 4}); },
                                "jacobians = 4, expected derivatives in 0..3 and jacobians in -1..3");
  // The S3 functions of an evaluation need the matching request.
  const auto e = spline.evaluate(0.5, SplineRequest{1, 0});
  EXPECT_NO_THROW(angular_velocity_body(e));
  expect_throw_with<InvalidArgument>([&] { angular_acceleration_body(e); },
                                "angular_acceleration_body: the spline evaluation has derivatives = 1");
  expect_throw_with<InvalidArgument>([&] { J_omega_body_phi(e); },
                                "J_omega_body_phi: the spline evaluation has derivatives = 1, jacobians = 0, "
                                "expected derivatives >= 1 and jacobians >= 1");
}

TEST(LieSpline, EvaluateSharesWork) {
  // One evaluate() call gives the same numbers as the separate functions.
  std::mt19937 rng(8);
  const KnotSequence k = random_knots(rng, 6, 3);
  const LieSpline<S3, 6> spline(k, random_vertices<S3>(rng, k.num_control_vertices(), 0.3));
  for (double t : random_times(rng, k, 3)) {
    const auto e = spline.evaluate(t, SplineRequest{3, 2});
    EXPECT_EQ(e.num_derivatives, 3);
    EXPECT_EQ(e.num_jacobians, 2);
    EXPECT_EQ(e.t, t);
    EXPECT_TRUE(near_rel(angular_velocity_body(e), spline.angular_velocity_body(t), 1e-15));
    EXPECT_TRUE(near_rel(angular_velocity_inertial(e), spline.angular_velocity_inertial(t), 1e-15));
    EXPECT_TRUE(near_rel(angular_acceleration_body(e), spline.angular_acceleration_body(t), 1e-15));
    EXPECT_TRUE(near_rel(e.derivatives[3], spline.derivative(t, 3), 1e-15));
  }
}

}  // namespace
}  // namespace ctopt
