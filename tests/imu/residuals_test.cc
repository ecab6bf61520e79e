// Finite-difference checks of every IMU residual's Jacobians (ctopt/imu/residuals.hpp) for every
// supported spline order, and the residuals' values at a known attitude.
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/expr/jacobian_checker.hpp"
#include "ctopt/expr/residual.hpp"
#include "ctopt/imu/residuals.hpp"
#include "ctopt/spline/knot_sequence.hpp"

namespace ctopt::imu {
namespace {

/// Checks the analytic Jacobians of the expression e against central differences in the charts.
template <class E>
void expect_matches_fd(const E& e, const char* what) {
  const expr::ResidualBlock block = expr::make_residual_block(e);
  std::vector<const double*> params;
  std::vector<std::shared_ptr<const Manifold>> charts;
  for (const expr::VariableSlot& v : block.variables) {
    params.push_back(v.data);
    charts.push_back(std::make_shared<expr::ChartManifold>(v));
  }
  expr::JacobianCheckOptions o;
  o.relative_tolerance = 1e-5;
  o.absolute_tolerance = 1e-7;
  const expr::JacobianCheckResult res = expr::check_jacobians(*block.function, params, charts, o);
  EXPECT_TRUE(res.ok) << what << ": " << res.report();
}

template <int O>
void check_order() {
  SCOPED_TRACE(O);
  const KnotSequence qk = KnotSequence::uniform(0.0, 1.0, 0.1, O);
  const KnotSequence bk = KnotSequence::uniform(0.0, 1.0, 0.5, O);
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.4);
  std::vector<double> q_data, b_data;
  for (int k = 0; k < qk.num_control_vertices(); ++k) {
    const S3 q = S3::exp(Eigen::Vector3d(g(rng), g(rng), g(rng)));
    for (int i = 0; i < 4; ++i) q_data.push_back(q.coeffs()(i));
  }
  for (int k = 0; k < 3 * bk.num_control_vertices(); ++k) b_data.push_back(0.01 * g(rng));
  double dip = 1.1;
  const expr::GroupSplineVariables<S3, O> q(qk, q_data.data(), "q");
  const expr::VectorSplineVariables<3, O> b(bk, b_data.data(), "b");
  const Eigen::Vector3d meas = Eigen::Vector3d(0.3, -0.2, 0.9).normalized();
  for (double t : {0.0, 0.23, 0.5, 0.77, 1.0}) {
    expect_matches_fd(gyro_error(q, b, t, Eigen::Vector3d(0.5, -1.0, 2.0)), "gyro");
    expect_matches_fd(accel_error(q, t, meas), "accel");
    expect_matches_fd(mag_error(q, &dip, t, meas), "mag");
    expect_matches_fd(bias_rate_error(b, t), "bias rate");
    expect_matches_fd(bias_prior_error(b, t, Eigen::Vector3d(1e-3, 0.0, -2e-3)), "bias prior");
    expect_matches_fd(attitude_prior_error(q, t, S3::exp(Eigen::Vector3d(0.1, 0.2, -0.1))), "attitude prior");
  }
  expect_matches_fd(dip_prior_error(&dip, 1.0), "dip prior");
}

TEST(ImuResiduals, JacobiansMatchFiniteDifferencesForEverySupportedOrder) {
  check_order<3>();
  check_order<4>();
  check_order<5>();
  check_order<6>();
}

TEST(ImuResiduals, BearingErrorsVanishAtTheTrueAttitude) {
  // A spline with all vertices equal to q is q everywhere; its bearings are C(q) u_E and C(q) m̂_E.
  const KnotSequence qk = KnotSequence::uniform(0.0, 1.0, 0.25, 4);
  const S3 truth = S3::exp(Eigen::Vector3d(0.3, -0.4, 0.2));
  std::vector<double> q_data;
  for (int k = 0; k < qk.num_control_vertices(); ++k)
    for (int i = 0; i < 4; ++i) q_data.push_back(truth.coeffs()(i));
  double dip = 0.9;
  const expr::GroupSplineVariables<S3, 4> q(qk, q_data.data(), "q");
  const Eigen::Matrix3d c = truth.rotation_matrix();
  const auto ea = expr::make_residual_block(accel_error(q, 0.4, c * earth_up()));
  const auto em = expr::make_residual_block(mag_error(q, &dip, 0.4, c * earth_field_direction(0.9)));
  for (const auto* block : {&ea, &em}) {
    std::vector<const double*> params;
    for (const expr::VariableSlot& v : block->variables) params.push_back(v.data);
    Eigen::Vector3d r;
    ASSERT_TRUE(block->function->evaluate(params.data(), r.data(), nullptr));
    EXPECT_LT(r.norm(), 1e-12) << r.transpose();
  }
  // The earth field direction: north and down components for δ > 0.
  EXPECT_NEAR(earth_field_direction(0.5)(1), std::cos(0.5), 1e-15);
  EXPECT_NEAR(earth_field_direction(0.5)(2), -std::sin(0.5), 1e-15);
}

}  // namespace
}  // namespace ctopt::imu
