// Property checks of LieSpline<G, O> shared by the typed tests (lie_spline_property_*_test.cc):
// analytic Jacobians (tangent and ambient value, first and second derivative, S3 angular rates)
// against central finite differences in the left chart g_k ← exp(h e_c) g_k, time derivatives
// against finite differences in time, and biequivariance (Section III.E). Fixed seeds.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/lie/s3.hpp"
#include "ctopt/spline/angular_velocity.hpp"
#include "ctopt/spline/lie_spline.hpp"

/// The property suite's cases of one group G, orders 2 … 13, for the CTOPT_SPLINE_CASES list of a
/// file (lie_spline_property_suite.hpp).
#define CTOPT_SPLINE_ORDERS_2_13(G)                                                                       \
  ::ctopt::test::SplineCase<G, 2>, ::ctopt::test::SplineCase<G, 3>, ::ctopt::test::SplineCase<G, 4>,      \
      ::ctopt::test::SplineCase<G, 5>, ::ctopt::test::SplineCase<G, 6>, ::ctopt::test::SplineCase<G, 7>,  \
      ::ctopt::test::SplineCase<G, 8>, ::ctopt::test::SplineCase<G, 9>, ::ctopt::test::SplineCase<G, 10>, \
      ::ctopt::test::SplineCase<G, 11>, ::ctopt::test::SplineCase<G, 12>, ::ctopt::test::SplineCase<G, 13>

namespace ctopt::test {

template <class G_, int O_>
struct SplineCase {
  using G = G_;
  static constexpr int O = O_;
};

/// Random non-uniform knots (gaps in [0.4, 1.2]) with `segments` segments in the valid range.
inline KnotSequence random_knots(std::mt19937& rng, int order, int segments) {
  std::uniform_real_distribution<double> gap(0.4, 1.2);
  std::vector<double> u;
  double t = 1.0;
  for (int k = 0; k < segments + 2 * order - 1; ++k) {
    u.push_back(t);
    t += gap(rng);
  }
  return KnotSequence(u, order);
}

/// Random tangent vector with entries uniform in [−scale, scale].
template <class G>
typename G::Tangent random_tangent(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  typename G::Tangent v;
  for (int i = 0; i < G::kDof; ++i) v(i) = u(rng);
  return v;
}

/// K random control vertices with consecutive steps exp(v), |v_i| ≤ step.
template <class G>
std::vector<G> random_vertices(std::mt19937& rng, int count, double step) {
  std::vector<G> g;
  g.push_back(G::exp(random_tangent<G>(rng, 1.0)));
  while (static_cast<int>(g.size()) < count) g.push_back(G::exp(random_tangent<G>(rng, step)) * g.back());
  return g;
}

template <class G, int O>
LieSpline<G, O> random_spline(std::mt19937& rng, int segments = 3, double step = 0.35) {
  KnotSequence k = random_knots(rng, O, segments);
  const int K = k.num_control_vertices();
  return LieSpline<G, O>(std::move(k), random_vertices<G>(rng, K, step));
}

/// Random times inside the valid range, at least 10 % of an interval away from every knot.
inline std::vector<double> random_times(std::mt19937& rng, const KnotSequence& k, int count) {
  std::uniform_real_distribution<double> unit(0.1, 0.9);
  std::vector<double> times;
  for (int n = 0; n < count; ++n) {
    const int i = std::uniform_int_distribution<int>(k.order() - 1, k.num_knots() - k.order() - 1)(rng);
    times.push_back(k.knots()[i] + unit(rng) * (k.knots()[i + 1] - k.knots()[i]));
  }
  return times;
}

/// max |a − b| ≤ tol · (1 + max |b|)
template <class A, class B>
::testing::AssertionResult near_rel(const A& a, const B& b, double tol) {
  const double scale = 1.0 + b.cwiseAbs().maxCoeff();
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "error " << err << " > " << tol << " * " << scale
                                       << "\nanalytic:\n" << a << "\nreference:\n" << b;
}

/// A quantity of a spline at time t as a vector (for finite differences).
template <class G, int O, class F>
auto perturbed(const LieSpline<G, O>& spline, int vertex, int component, double h, F&& f) {
  LieSpline<G, O> copy = spline;
  typename G::Tangent e = G::Tangent::Zero();
  e(component) = h;
  copy.set_control_vertex(vertex, G::exp(e) * spline.control_vertex(vertex));
  return f(copy);
}

/// Central finite-difference Jacobian blocks (Rows × Dof per active vertex) of f(spline).
template <int Rows, class G, int O, class F>
ControlVertexJacobian<Rows, G::kDof, O> fd_jacobian(const LieSpline<G, O>& spline, int first,
                                                    F&& f, double h = 1e-6) {
  ControlVertexJacobian<Rows, G::kDof, O> J;
  J.first_vertex = first;
  for (int j = 0; j < O; ++j) {
    for (int c = 0; c < G::kDof; ++c) {
      const Eigen::Matrix<double, Rows, 1> plus = perturbed(spline, first + j, c, h, f);
      const Eigen::Matrix<double, Rows, 1> minus = perturbed(spline, first + j, c, -h, f);
      J.blocks[j].col(c) = (plus - minus) / (2 * h);
    }
  }
  return J;
}

template <int Rows, int Dof, int O>
::testing::AssertionResult jacobians_near(const ControlVertexJacobian<Rows, Dof, O>& a,
                                          const ControlVertexJacobian<Rows, Dof, O>& b,
                                          double tol) {
  if (a.first_vertex != b.first_vertex) {
    return ::testing::AssertionFailure() << "first_vertex " << a.first_vertex << " vs " << b.first_vertex;
  }
  for (int j = 0; j < O; ++j) {
    ::testing::AssertionResult r = near_rel(a.blocks[j], b.blocks[j], tol);
    if (!r) return r << "\n(block " << j << ")";
  }
  return ::testing::AssertionSuccess();
}

/// Analytic Jacobians of the value (tangent + ambient) and of time derivatives 1 … 3 vs finite differences.
template <class G, int O>
void check_jacobians(unsigned seed) {
  std::mt19937 rng(seed);
  const LieSpline<G, O> spline = random_spline<G, O>(rng);
  for (double t : random_times(rng, spline.knots(), 3)) {
    const auto e = spline.evaluate(t, SplineRequest{3, 3});
    const int s = e.first_vertex;
    ASSERT_EQ(s, spline.knots().segment(t));
    // Tangent chart: log(g(φ) g⁻¹).
    const auto fd_tangent = fd_jacobian<G::kDof>(spline, s, [&](const LieSpline<G, O>& sp) {
      return typename G::Tangent((sp.value(t) * e.value.inverse()).log());
    });
    EXPECT_TRUE(jacobians_near(e.J_value_phi, fd_tangent, 1e-7)) << "J_value_phi t=" << t;
    for (int k = 0; k <= 3; ++k) {
      const auto fd = fd_jacobian<G::kAmbientDim>(spline, s, [&](const LieSpline<G, O>& sp) {
        return typename G::Ambient(sp.derivative(t, k));
      });
      EXPECT_TRUE(jacobians_near(e.J_derivative[k], fd, 1e-6)) << "J_derivative k=" << k << " t=" << t;
    }
    // Left equivariance (Section III.E): moving every vertex by the same exp(δ) on the left moves
    // the value by exp(δ) and d^k g/dt^k by hat(δ) d^k g, so the blocks sum to 1 and (d^k g)^R V.
    typename G::TangentMatrix sum = G::TangentMatrix::Zero();
    for (int j = 0; j < O; ++j) sum += e.J_value_phi.blocks[j];
    EXPECT_TRUE(near_rel(sum, G::TangentMatrix::Identity(), 1e-12));
    for (int k = 0; k <= 3; ++k) {
      Eigen::Matrix<double, G::kAmbientDim, G::kDof> ambient_sum;
      ambient_sum.setZero();
      for (int j = 0; j < O; ++j) ambient_sum += e.J_derivative[k].blocks[j];
      const Eigen::Matrix<double, G::kAmbientDim, G::kDof> expected =
          G::right_matrix(e.derivatives[k]) * G::V();
      EXPECT_TRUE(near_rel(ambient_sum, expected, 1e-10)) << "k=" << k;
    }
    // Convenience functions agree with evaluate().
    EXPECT_TRUE(jacobians_near(spline.J_value_phi(t), e.J_value_phi, 1e-15));
    EXPECT_TRUE(jacobians_near(spline.J_value_ambient_phi(t), e.J_derivative[0], 1e-15));
    EXPECT_TRUE(jacobians_near(spline.J_derivative_phi(t, 1), e.J_derivative[1], 1e-12));
    EXPECT_TRUE(jacobians_near(spline.J_derivative_phi(t, 2), e.J_derivative[2], 1e-12));
    EXPECT_TRUE(jacobians_near(spline.J_derivative_phi(t, 3), e.J_derivative[3], 1e-12));
    // A smaller request gives the same lower-order Jacobians (the recursion does not mix orders up).
    const auto e2 = spline.evaluate(t, SplineRequest{2, 2});
    for (int k = 0; k <= 2; ++k) EXPECT_TRUE(jacobians_near(e2.J_derivative[k], e.J_derivative[k], 1e-12));
    if constexpr (std::is_same_v<G, S3>) {
      const auto e3 = spline.evaluate(t, SplineRequest{2, 2});
      using V3 = Eigen::Vector3d;
      const auto fd_wb = fd_jacobian<3>(spline, s, [&](const LieSpline<G, O>& sp) {
        return V3(sp.angular_velocity_body(t));
      });
      const auto fd_wa = fd_jacobian<3>(spline, s, [&](const LieSpline<G, O>& sp) {
        return V3(sp.angular_velocity_inertial(t));
      });
      const auto fd_ab = fd_jacobian<3>(spline, s, [&](const LieSpline<G, O>& sp) {
        return V3(sp.angular_acceleration_body(t));
      });
      EXPECT_TRUE(jacobians_near(J_omega_body_phi(e3), fd_wb, 1e-6)) << "J_omega_body t=" << t;
      EXPECT_TRUE(jacobians_near(J_omega_inertial_phi(e3), fd_wa, 1e-6)) << "J_omega_inertial t=" << t;
      EXPECT_TRUE(jacobians_near(J_alpha_body_phi(e3), fd_ab, 1e-6)) << "J_alpha_body t=" << t;
      EXPECT_TRUE(jacobians_near(spline.J_omega_body_phi(t), J_omega_body_phi(e3), 1e-13));
      EXPECT_TRUE(jacobians_near(spline.J_omega_inertial_phi(t), J_omega_inertial_phi(e3), 1e-13));
      EXPECT_TRUE(jacobians_near(spline.J_alpha_body_phi(t), J_alpha_body_phi(e3), 1e-13));
    }
  }
}

/// Time derivatives vs central finite differences in time; value/derivative/evaluate agree.
template <class G, int O>
void check_time_derivatives(unsigned seed) {
  std::mt19937 rng(seed);
  const LieSpline<G, O> spline = random_spline<G, O>(rng);
  for (double t : random_times(rng, spline.knots(), 4)) {
    const auto e = spline.evaluate(t, SplineRequest{3, -1});
    EXPECT_TRUE(near_rel(e.value.coeffs(), spline.value(t).coeffs(), 1e-14));
    EXPECT_TRUE(near_rel(e.derivatives[0], spline.value(t).coeffs(), 1e-14));
    const double h = 1e-5;
    for (int k = 1; k <= 3; ++k) {
      EXPECT_TRUE(near_rel(spline.derivative(t, k), e.derivatives[k], 1e-13));
      const typename G::Ambient fd =
          (spline.derivative(t + h, k - 1) - spline.derivative(t - h, k - 1)) / (2 * h);
      EXPECT_TRUE(near_rel(e.derivatives[k], fd, 1e-6)) << "derivative " << k << " t=" << t;
    }
    if constexpr (std::is_same_v<G, S3>) {
      const Eigen::Vector3d wb = spline.angular_velocity_body(t);
      const Eigen::Vector3d wa = spline.angular_velocity_inertial(t);
      // ω_a = C(q)ᵀ ω_b (the same vector in the other frame, Eq. 34).
      EXPECT_TRUE(near_rel(wa, Eigen::Vector3d(e.value.rotation_matrix().transpose() * wb), 1e-12));
      const Eigen::Vector3d fd_alpha =
          (spline.angular_velocity_body(t + h) - spline.angular_velocity_body(t - h)) / (2 * h);
      EXPECT_TRUE(near_rel(spline.angular_acceleration_body(t), fd_alpha, 1e-6)) << "alpha t=" << t;
      // Body rate from the rotation matrix: Ċ Cᵀ = −ω_b^× for C = C(q_BI).
      const Eigen::Matrix3d C = e.value.rotation_matrix();
      const Eigen::Matrix3d C_dot =
          (spline.value(t + h).rotation_matrix() - spline.value(t - h).rotation_matrix()) / (2 * h);
      const Eigen::Matrix3d Omega = -C_dot * C.transpose();
      EXPECT_TRUE(near_rel(Eigen::Vector3d(Omega(2, 1), Omega(0, 2), Omega(1, 0)), wb, 1e-6));
    }
  }
}

/// Left and right multiplication of every control vertex by u transforms the curve alike (Sec. III.E).
template <class G, int O>
void check_biequivariance(unsigned seed) {
  std::mt19937 rng(seed);
  const LieSpline<G, O> spline = random_spline<G, O>(rng);
  const G u = G::exp(random_tangent<G>(rng, 1.0));
  std::vector<G> left, right;
  for (const G& g : spline.control_vertices()) {
    left.push_back(u * g);
    right.push_back(g * u);
  }
  const LieSpline<G, O> ls(spline.knots(), left), rs(spline.knots(), right);
  for (double t : random_times(rng, spline.knots(), 5)) {
    const G g = spline.value(t);
    EXPECT_TRUE(near_rel(ls.value(t).coeffs(), (u * g).coeffs(), 1e-12));
    EXPECT_TRUE(near_rel(rs.value(t).coeffs(), (g * u).coeffs(), 1e-12));
    // The derivatives transform linearly: d/dt (u g) = u ġ, d/dt (g u) = ġ u.
    for (int k = 1; k <= 3; ++k) {
      const typename G::Ambient d = spline.derivative(t, k);
      EXPECT_TRUE(near_rel(ls.derivative(t, k), G::algebra_product(u.coeffs(), d), 1e-10));
      EXPECT_TRUE(near_rel(rs.derivative(t, k), G::algebra_product(d, u.coeffs()), 1e-10));
    }
  }
}

}  // namespace ctopt::test
