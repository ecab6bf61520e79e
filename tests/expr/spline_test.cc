// Spline leaves: values and Jacobians equal ctopt::LieSpline (Eq. 12, 36, 37, 41, 42 in lib/spline)
// and central finite differences through the expression, for several orders; Rⁿ splines equal a
// direct basis sum; error paths.
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/expr.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/lie/so3.hpp"
#include "ctopt/spline/angular_velocity.hpp"
#include "ctopt/spline/lie_spline.hpp"
#include "common/expect_error.hpp"
#include "expr_test_util.hpp"

namespace ctopt::expr {
namespace {

using testing::expect_jacobians_match_fd;
using testing::random_vector;

KnotSequence random_knots(std::mt19937& rng, int order, int segments) {
  std::uniform_real_distribution<double> u(0.5, 1.5);
  std::vector<double> knots{0.0};
  for (int i = 1; i < segments + 2 * order - 1; ++i) knots.push_back(knots.back() + u(rng));
  return KnotSequence(knots, order);
}

/// K S3 vertices with moderate steps, stored contiguously.
std::vector<double> random_s3_vertices(std::mt19937& rng, int K) {
  std::vector<double> data;
  S3 q = S3::exp(random_vector<3>(rng));
  for (int k = 0; k < K; ++k) {
    q = S3::exp(0.4 * random_vector<3>(rng)) * q;
    data.insert(data.end(), q.coeffs().data(), q.coeffs().data() + 4);
  }
  return data;
}

template <int O>
LieSpline<S3, O> reference_spline(const KnotSequence& knots, const std::vector<double>& data) {
  std::vector<S3> v;
  for (int k = 0; k < knots.num_control_vertices(); ++k) {
    v.push_back(S3::from_coeffs(Eigen::Map<const Eigen::Vector4d>(data.data() + 4 * k)));
  }
  return LieSpline<S3, O>(knots, v);
}

/// Jacobian blocks of a linearization, placed by vertex: blocks[j] for vertex first + j.
template <class Lin>
Eigen::MatrixXd block_for(const Lin& lin, const double* vertex) {
  for (std::size_t i = 0; i < lin.variables.size(); ++i) {
    if (lin.variables[i].data == vertex) return lin.jacobians[i];
  }
  return {};
}

template <int O>
void check_against_lie_spline(std::uint32_t seed) {
  std::mt19937 rng(seed);
  const KnotSequence knots = random_knots(rng, O, 3);
  std::vector<double> data = random_s3_vertices(rng, knots.num_control_vertices());
  const GroupSplineVariables<S3, O> q(knots, data.data(), "q");
  const LieSpline<S3, O> ref = reference_spline<O>(knots, data);
  std::uniform_real_distribution<double> ut(knots.t_min(), knots.t_max());
  for (int trial = 0; trial < 4; ++trial) {
    const double t = ut(rng);
    const auto e = ref.evaluate(t, SplineRequest{2, 2});
    const int s = e.first_vertex;
    // Values.
    EXPECT_LT((evaluate(q.value(t)).coeffs() - e.value.coeffs()).norm(), 1e-13);
    EXPECT_LT((evaluate(q.template derivative<1>(t)) - e.derivatives[1]).norm(), 1e-12);
    EXPECT_LT((evaluate(q.template derivative<2>(t)) - e.derivatives[2]).norm(), 1e-11);
    EXPECT_LT((evaluate(q.angular_velocity_body(t)) - ref.angular_velocity_body(t)).norm(), 1e-12);
    EXPECT_LT((evaluate(q.angular_velocity_inertial(t)) - ref.angular_velocity_inertial(t)).norm(), 1e-12);
    EXPECT_LT((evaluate(q.angular_acceleration_body(t)) - ref.angular_acceleration_body(t)).norm(), 1e-11);
    // Jacobians vs lib/spline (Eq. 18–26, 41, 42).
    const auto J_value = ref.J_value_phi(t);
    const auto J_wb = ref.J_omega_body_phi(t);
    const auto J_wa = ref.J_omega_inertial_phi(t);
    const auto J_ab = ref.J_alpha_body_phi(t);
    const auto lv = linearize(q.value(t));
    const auto lwb = linearize(q.angular_velocity_body(t));
    const auto lwa = linearize(q.angular_velocity_inertial(t));
    const auto lab = linearize(q.angular_acceleration_body(t));
    const auto ld1 = linearize(q.template derivative<1>(t));
    const auto ld2 = linearize(q.template derivative<2>(t));
    ASSERT_EQ(lv.variables.size(), static_cast<std::size_t>(O));
    for (int j = 0; j < O; ++j) {
      const double* v = data.data() + 4 * (s + j);
      EXPECT_LT((block_for(lv, v) - J_value.blocks[j]).norm(), 1e-12) << "value, O=" << O << " j=" << j;
      EXPECT_LT((block_for(lwb, v) - J_wb.blocks[j]).norm(), 1e-11) << "omega_body, O=" << O << " j=" << j;
      EXPECT_LT((block_for(lwa, v) - J_wa.blocks[j]).norm(), 1e-11) << "omega_inertial, O=" << O << " j=" << j;
      EXPECT_LT((block_for(lab, v) - J_ab.blocks[j]).norm(), 1e-10) << "alpha_body, O=" << O << " j=" << j;
      EXPECT_LT((block_for(ld1, v) - e.J_derivative[1].blocks[j]).norm(), 1e-11) << "d1, O=" << O << " j=" << j;
      EXPECT_LT((block_for(ld2, v) - e.J_derivative[2].blocks[j]).norm(), 1e-10) << "d2, O=" << O << " j=" << j;
    }
    // And vs finite differences through the expressions.
    expect_jacobians_match_fd(q.value(t), 1e-7);
    expect_jacobians_match_fd(q.angular_velocity_body(t), 1e-6);
    expect_jacobians_match_fd(q.angular_acceleration_body(t), 1e-5);
  }
}

TEST(ExprSpline, S3MatchesLieSplineOrder2) { check_against_lie_spline<2>(31); }
TEST(ExprSpline, S3MatchesLieSplineOrder3) { check_against_lie_spline<3>(32); }
TEST(ExprSpline, S3MatchesLieSplineOrder4) { check_against_lie_spline<4>(33); }
TEST(ExprSpline, S3MatchesLieSplineOrder6) { check_against_lie_spline<6>(34); }

TEST(ExprSpline, So3SplineValueAndRateMatchFiniteDifferences) {
  std::mt19937 rng(35);
  constexpr int O = 4;
  const KnotSequence knots = random_knots(rng, O, 3);
  std::vector<double> data;
  SO3 r = SO3::exp(random_vector<3>(rng));
  for (int k = 0; k < knots.num_control_vertices(); ++k) {
    r = SO3::exp(0.5 * random_vector<3>(rng)) * r;
    data.insert(data.end(), r.coeffs().data(), r.coeffs().data() + SO3::kAmbientDim);
  }
  const GroupSplineVariables<SO3, O> g(knots, data.data(), "R");
  for (double t : {knots.t_min() + 0.1, 0.5 * (knots.t_min() + knots.t_max())}) {
    expect_jacobians_match_fd(g.value(t), 1e-7);
    expect_jacobians_match_fd(g.body_rate(t), 1e-6);
  }
}

TEST(ExprSpline, DynamicsResidualMatchesFiniteDifferences) {
  // e_d = I α + ω × I ω − u (Eq. 54) with a shared ω.
  std::mt19937 rng(36);
  constexpr int O = 4;
  const KnotSequence knots = random_knots(rng, O, 2);
  std::vector<double> data = random_s3_vertices(rng, knots.num_control_vertices());
  const GroupSplineVariables<S3, O> q(knots, data.data(), "q");
  const Eigen::Matrix3d I = Eigen::Vector3d(27, 17, 25).asDiagonal();
  const Eigen::Vector3d u(0.01, -0.02, 0.005);
  const double t = 0.5 * (knots.t_min() + knots.t_max());
  const auto w = share(q.angular_velocity_body(t), "w");
  const auto e = I * q.angular_acceleration_body(t) + cross(w, I * w) - u;
  expect_jacobians_match_fd(e, 1e-4);
  // Same Jacobian without sharing.
  const auto e2 = I * q.angular_acceleration_body(t) + cross(q.angular_velocity_body(t), I * q.angular_velocity_body(t)) - u;
  const auto l1 = linearize(e);
  const auto l2 = linearize(e2);
  EXPECT_LT((l1.value - l2.value).norm(), 1e-12);
  ASSERT_EQ(l1.jacobians.size(), l2.jacobians.size());
  for (std::size_t i = 0; i < l1.jacobians.size(); ++i) EXPECT_LT((l1.jacobians[i] - l2.jacobians[i]).norm(), 1e-10);
  const std::string text = to_string(e);
  EXPECT_NE(text.find("alpha_body q(t=" + format_double(t) + ")"), std::string::npos) << text;
  EXPECT_NE(text.find("cross(w, "), std::string::npos) << text;
}

TEST(ExprSpline, VectorSplineEqualsBasisSum) {
  std::mt19937 rng(37);
  constexpr int O = 4;
  const KnotSequence knots = random_knots(rng, O, 3);
  const int K = knots.num_control_vertices();
  std::vector<double> data(static_cast<std::size_t>(3 * K));
  for (double& x : data) x = std::uniform_real_distribution<double>(-1, 1)(rng);
  const VectorSplineVariables<3, O> b(knots, data.data(), "b");
  const double t = knots.t_min() + 0.37 * (knots.t_max() - knots.t_min());
  const BasisValues<O> basis = basis_values<O>(knots, t);
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), d1 = Eigen::Vector3d::Zero(), d3 = Eigen::Vector3d::Zero();
  for (int j = 0; j < O; ++j) {
    const Eigen::Map<const Eigen::Vector3d> c(data.data() + 3 * (basis.first_vertex + j));
    v += basis.b(j, 0) * c;
    d1 += basis.b(j, 1) * c;
    d3 += basis.b(j, 3) * c;
  }
  EXPECT_LT((evaluate(b.value(t)) - v).norm(), 1e-14);
  EXPECT_LT((evaluate(b.derivative<1>(t)) - d1).norm(), 1e-13);
  EXPECT_LT((evaluate(b.derivative<3>(t)) - d3).norm(), 1e-12);
  const auto lin = linearize(b.derivative<1>(t));
  ASSERT_EQ(lin.jacobians.size(), static_cast<std::size_t>(O));
  for (int j = 0; j < O; ++j) {
    EXPECT_LT((lin.jacobians[j] - basis.b(j, 1) * Eigen::Matrix3d::Identity()).norm(), 1e-14);
  }
  // Time derivative vs finite differences in t.
  const double h = 1e-5;
  const Eigen::Vector3d fd = (evaluate(b.value(t + h)) - evaluate(b.value(t - h))) / (2 * h);
  EXPECT_LT((fd - evaluate(b.derivative<1>(t))).norm(), 1e-8);
}

TEST(ExprSpline, GyroResidualMatchesFiniteDifferences) {
  // e_ω = ϖ − (ω_b(t) + b(t)) (Eq. 47).
  std::mt19937 rng(38);
  constexpr int O = 3;
  const KnotSequence knots = random_knots(rng, O, 3);
  std::vector<double> qd = random_s3_vertices(rng, knots.num_control_vertices());
  std::vector<double> bd(static_cast<std::size_t>(3 * knots.num_control_vertices()), 0.01);
  const GroupSplineVariables<S3, O> q(knots, qd.data(), "q");
  const VectorSplineVariables<3, O> b(knots, bd.data(), "b");
  const double t = knots.t_min() + 0.2;
  const Eigen::Vector3d w_meas(0.01, 0.02, -0.03);
  const auto e = w_meas - (q.angular_velocity_body(t) + b.value(t));
  const auto lin = linearize(e);
  EXPECT_EQ(lin.variables.size(), static_cast<std::size_t>(2 * O));
  expect_jacobians_match_fd(e, 1e-6);
}

TEST(ExprSpline, ErrorPaths) {
  std::mt19937 rng(39);
  const KnotSequence knots = random_knots(rng, 4, 2);
  std::vector<double> data = random_s3_vertices(rng, knots.num_control_vertices());
  try {
    GroupSplineVariables<S3, 3> wrong(knots, data.data());
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("knot sequence of order 4, expected order 3"), std::string::npos) << e.what();
  }
  try {
    GroupSplineVariables<S3, 4> wrong(knots, std::vector<double*>{data.data()});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("1 control vertices, expected " + std::to_string(knots.num_control_vertices())),
              std::string::npos)
        << e.what();
  }
  try {
    VectorSplineVariables<3, 4> wrong(knots, static_cast<double*>(nullptr));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("control vertex 0 is a null pointer"), std::string::npos) << e.what();
  }
  const GroupSplineVariables<S3, 4> q(knots, data.data());
  EXPECT_THROW((void)q.value(knots.t_max() + 1.0), InvalidArgument);
  // Antipodal consecutive vertices: log undefined → DomainError.
  std::vector<double> bad = data;
  for (int i = 0; i < 4; ++i) bad[4 + i] = -bad[i];
  const GroupSplineVariables<S3, 4> qb(knots, bad.data());
  EXPECT_THROW((void)evaluate(qb.value(knots.t_min())), DomainError);
}

TEST(ExprSpline, LeavesShareTheirSplinesVertexTableAndBindOnlySlots) {
  // A leaf keeps a pointer to its spline's vertex table and one slot per active vertex: binding
  // gives it the same variables (memory, sizes, chart) as the spline's vertices, printing uses the
  // spline's name, and a leaf on a table that is null or too short for its active vertices throws.
  std::mt19937 rng(41);
  const KnotSequence knots = random_knots(rng, 4, 6);
  std::vector<double> data = random_s3_vertices(rng, knots.num_control_vertices());
  std::vector<double> bias(static_cast<std::size_t>(3 * knots.num_control_vertices()), 0.1);
  const GroupSplineVariables<S3, 4> q(knots, data.data(), "q_BI");
  const VectorSplineVariables<3, 4> b(knots, bias.data(), "b_g");
  const double t = 0.5 * (knots.t_min() + knots.t_max());
  auto e = q.angular_velocity_body(t) + b.value(t) + b.derivative<1>(t);
  const std::vector<VariableSlot> vars = bind_variables(e);
  ASSERT_EQ(vars.size(), 8u);
  const int first = q.value(t).first_vertex();
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(vars[static_cast<std::size_t>(j)].data, q.vertices()[static_cast<std::size_t>(first + j)]);
    EXPECT_EQ(vars[static_cast<std::size_t>(j)].ambient_size, 4);
    EXPECT_EQ(vars[static_cast<std::size_t>(j)].tangent_size, 3);
    EXPECT_EQ(vars[static_cast<std::size_t>(4 + j)].data, b.vertices()[static_cast<std::size_t>(first + j)]);
    EXPECT_EQ(vars[static_cast<std::size_t>(4 + j)].tangent_size, 3);
  }
  std::ostringstream os;
  e.print(os);
  EXPECT_NE(os.str().find("omega_body q_BI(t="), std::string::npos) << os.str();
  EXPECT_NE(os.str().find("d1 b_g(t="), std::string::npos) << os.str();
  expect_jacobians_match_fd(e, 1e-6);

  using Leaf = GroupSplineAt<S3, 4, SplineQuantity::kValue>;
  const auto table = std::make_shared<const detail::SplineVertexTable>(
      detail::SplineVertexTable{std::vector<double*>(q.vertices().begin(), q.vertices().end()), "q"});
  const int last_first = knots.num_control_vertices() - 4;
  EXPECT_NO_THROW((void)Leaf(table, Mat<4, 4>::Zero(), t, last_first));
  test_support::expect_throw_with<InvalidArgument>(
      [&] { (void)Leaf(table, Mat<4, 4>::Zero(), t, last_first + 1); },
      "GroupSplineAt: active vertices " + std::to_string(last_first + 1) + " … " + std::to_string(last_first + 4) +
          ", expected them within the spline's " + std::to_string(knots.num_control_vertices()) + " control vertices");
  test_support::expect_throw_with<InvalidArgument>([&] { (void)Leaf(nullptr, Mat<4, 4>::Zero(), t, 0); },
                                                   "GroupSplineAt: the vertex table is a null pointer");
  test_support::expect_throw_with<InvalidArgument>(
      [&] { (void)VectorSplineAt<3, 4, 0>(table, Mat<4, 1>::Zero(), t, -1); },
      "VectorSplineAt: active vertices -1 … 2, expected them within the spline's");
}

}  // namespace
}  // namespace ctopt::expr
