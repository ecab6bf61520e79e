// Property check of every group-spline leaf (value, d^K g/dt^K for K = 1 … 3, body rate w and its
// derivatives ẇ, ẅ; angular rates for S3 and SO3), instantiated in spline_leaf_*_test.cc
// (S3 at orders 2, 3, 4, 6, 9; SO3, SE3, R3, S1 at 2, 4, 7 — the leaves only map seeds, the
// order-dependent kernel is tested at every order in tests/spline): values equal ctopt::LieSpline (Eq. 12,
// 15–17), ambient-derivative Jacobians equal LieSpline's J_derivative (Eq. 25–26 and their k = 3
// extension), rate derivatives equal finite differences in time, and every leaf's Jacobian equals
// central finite differences through the expression in the left chart. S3 and SO3 add the angular
// rates; an SO3 spline through C(q_k) has the angular rates of the S3 spline through q_k.
// Fixed seeds.
#pragma once

/// The leaf suite's cases of one group G other than S3 (orders 2, 4, 7), for the CTOPT_LEAF_CASES
/// list of a file (spline_leaf_suite.hpp).
#define CTOPT_LEAF_ORDERS(G) \
  ::ctopt::test::SplineCase<G, 2>, ::ctopt::test::SplineCase<G, 4>, ::ctopt::test::SplineCase<G, 7>

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/expr.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/s1.hpp"
#include "ctopt/lie/se3.hpp"
#include "ctopt/lie/skew.hpp"
#include "ctopt/lie/so3.hpp"
#include "ctopt/spline/lie_spline_impl.hpp"
#include "expr_test_util.hpp"
#include "spline/lie_spline_property.hpp"

namespace ctopt::expr::testing {

using ::ctopt::test::near_rel;
using ::ctopt::test::random_knots;
using ::ctopt::test::random_tangent;
using ::ctopt::test::random_vertices;

/// Analytic Jacobians of `e` vs central differences (relative tolerance per block).
template <Expression E>
void expect_fd(const E& e, double tol, const char* what) {
  const auto lin = linearize(e);
  const auto num = numeric_jacobians(e, 1e-6);
  ASSERT_EQ(lin.jacobians.size(), num.size()) << what;
  for (std::size_t i = 0; i < num.size(); ++i) {
    EXPECT_TRUE(near_rel(lin.jacobians[i], num[i], tol)) << what << ", variable " << i << " of " << to_string(e);
  }
}

/// Every leaf of a G-valued spline of order O vs LieSpline and finite differences (see header).
template <class G, int O>
void check_group_spline_leaves() {
  constexpr int A = G::kAmbientDim;
  std::mt19937 rng(6000 + O + 100 * G::kDof + 1000 * A);
  const KnotSequence knots = random_knots(rng, O, 3);
  const std::vector<G> vertices = random_vertices<G>(rng, knots.num_control_vertices(), 0.35);
  std::vector<double> data;
  for (const G& g : vertices) data.insert(data.end(), g.coeffs().data(), g.coeffs().data() + A);
  const LieSpline<G, O> ref(knots, vertices);
  const GroupSplineVariables<G, O> q(knots, data.data(), "g");

  std::uniform_real_distribution<double> ut(knots.t_min() + 0.05, knots.t_max() - 0.05);
  for (int trial = 0; trial < 2; ++trial) {
    const double t = ut(rng);
    const auto e = ref.evaluate(t, SplineRequest{3, 3});
    EXPECT_TRUE(near_rel(evaluate(q.value(t)).coeffs(), e.value.coeffs(), 1e-13));
    EXPECT_TRUE(near_rel(evaluate(q.template derivative<1>(t)), e.derivatives[1], 1e-12));
    EXPECT_TRUE(near_rel(evaluate(q.template derivative<2>(t)), e.derivatives[2], 1e-11));
    EXPECT_TRUE(near_rel(evaluate(q.template derivative<3>(t)), e.derivatives[3], 1e-10));
    // ġ = hat(w) g.
    const typename G::Tangent w = evaluate(q.body_rate(t));
    EXPECT_TRUE(near_rel(G::algebra_product(G::hat(w), e.value.coeffs()), e.derivatives[1], 1e-12));
    EXPECT_TRUE(near_rel(evaluate(q.template body_rate_derivative<0>(t)), w, 0.0));
    // ẇ, ẅ vs finite differences in time.
    const double h = 1e-5;
    const Eigen::VectorXd fd1 = (evaluate(q.body_rate(t + h)) - evaluate(q.body_rate(t - h))) / (2 * h);
    const Eigen::VectorXd fd2 = (evaluate(q.template body_rate_derivative<1>(t + h)) -
                                 evaluate(q.template body_rate_derivative<1>(t - h))) / (2 * h);
    EXPECT_TRUE(near_rel(evaluate(q.template body_rate_derivative<1>(t)), fd1, 1e-6));
    EXPECT_TRUE(near_rel(evaluate(q.template body_rate_derivative<2>(t)), fd2, 1e-6));

    // Ambient-derivative Jacobians equal LieSpline's, vertex by vertex.
    const auto l1 = linearize(q.template derivative<1>(t));
    const auto l2 = linearize(q.template derivative<2>(t));
    const auto l3 = linearize(q.template derivative<3>(t));
    ASSERT_EQ(l3.variables.size(), static_cast<std::size_t>(O));
    for (int j = 0; j < O; ++j) {
      // The leaf lists its variables in vertex order first_vertex … first_vertex + O − 1.
      EXPECT_EQ(l3.variables[j].data, data.data() + A * (e.first_vertex + j));
      EXPECT_TRUE(near_rel(l1.jacobians[j], e.J_derivative[1].blocks[j], 1e-11)) << "d1 block " << j;
      EXPECT_TRUE(near_rel(l2.jacobians[j], e.J_derivative[2].blocks[j], 1e-10)) << "d2 block " << j;
      EXPECT_TRUE(near_rel(l3.jacobians[j], e.J_derivative[3].blocks[j], 1e-10)) << "d3 block " << j;
    }

    // Every leaf vs finite differences through the expression.
    expect_fd(q.value(t), 1e-7, "value");
    expect_fd(q.template derivative<1>(t), 1e-6, "d1");
    expect_fd(q.template derivative<2>(t), 1e-6, "d2");
    expect_fd(q.template derivative<3>(t), 1e-6, "d3");
    expect_fd(q.body_rate(t), 1e-6, "w");
    expect_fd(q.template body_rate_derivative<1>(t), 1e-6, "d1 w");
    expect_fd(q.template body_rate_derivative<2>(t), 1e-6, "d2 w");
    if constexpr (std::is_same_v<G, S3> || std::is_same_v<G, SO3>) {
      const Eigen::Vector3d fd_jerk = (evaluate(q.angular_acceleration_body(t + h)) -
                                       evaluate(q.angular_acceleration_body(t - h))) / (2 * h);
      EXPECT_TRUE(near_rel(evaluate(q.angular_jerk_body(t)), fd_jerk, 1e-6));
      expect_fd(q.angular_jerk_body(t), 1e-6, "jerk_body");
      expect_fd(q.angular_velocity_inertial(t), 1e-6, "omega_inertial");
      expect_fd(q.angular_velocity_body(t), 1e-6, "omega_body");
      expect_fd(q.angular_acceleration_body(t), 1e-6, "alpha_body");
      EXPECT_EQ(to_string(q.angular_jerk_body(t)), "jerk_body g(t=" + format_double(t) + ")");
    }
    EXPECT_EQ(to_string(q.template derivative<3>(t)), "d3 g(t=" + format_double(t) + ")");
    EXPECT_EQ(to_string(q.template body_rate_derivative<2>(t)), "d2 w g(t=" + format_double(t) + ")");
  }
}

}  // namespace ctopt::expr::testing
