// ctopt/spacecraft/residuals.hpp: every residual of the spline problems against finite differences in
// the left chart (orders 2, 4, 7, on a problem's own variables), and the expressions read like the
// equations. The terms shared with the IMU problem are also checked in tests/attitude.
#include "ctopt/spacecraft/residuals.hpp"

#include <random>
#include <string>

#include <gtest/gtest.h>

#include "common/jacobian_check_support.hpp"
#include "ctopt/spacecraft/initialization.hpp"
#include "ctopt/spacecraft/spline_problem.hpp"
#include "spacecraft/scenario_fixture.hpp"

namespace ctopt::spacecraft {
namespace {

using test::principal_axis_scenario;
using test::Scenario;

/// Every residual block's Jacobians against finite differences in the left chart.
template <int O>
void expect_all_blocks_match_fd(const SensorSet& sensors) {
  Scenario sc = principal_axis_scenario();
  sc.T = 20.0;
  sc.noise_scale = 1.0;
  SensorReadings r = sc.readings();
  AttitudeSequence init = qmethod_sequence(r, SensorNoise::paper(1.0), sc.T);
  // Perturb the sequence so that residuals and rates are far from zero.
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.05);
  for (S3& q : init.attitudes) q = S3::exp(Eigen::Vector3d(g(rng), g(rng), g(rng))) * q;
  EstimatorSettings s = sc.settings(sensors);
  s.model.thruster_factor = 1.0;
  SplineAttitudeProblem<O> p(r, s, {sc.T, 2.0}, init.times, init.attitudes);
  const auto& q = p.attitude_variables();
  const auto& b = p.bias_variables();
  // Tolerances relative to the residual's scale (the TAM residual is in nT, |B| ≈ 4e4).
  const auto check = [](const auto& e, const char* what, double scale = 1.0) {
    test_support::expect_jacobians_match_fd(e, what, 1e-6 * scale);
  };
  for (double t : {0.0, 3.3, 10.0, 19.1}) {
    check(bearing_error(q, r.sun[static_cast<std::size_t>(t)]), "sun");
    check(bearing_error(q, r.tam[static_cast<std::size_t>(t)]), "tam", r.tam[0].reference.norm());
    check(gyro_error(q, b, {t, Eigen::Vector3d(0.01, 0.02, -0.03)}), "gyro");
    check(bias_rate_error(b, t), "bias rate");
    check(dynamics_error(q, s.model, t), "dynamics");
    check(bias_prior_error(b, t, Eigen::Vector3d(1e-4, 0, -2e-4)), "bias prior");
  }
  check(attitude_prior_error(q, 0.0, s.prior_attitude_mean), "attitude prior");
}

TEST(Residuals, JacobiansMatchFiniteDifferences) {
  expect_all_blocks_match_fd<2>({true, true, true});
  expect_all_blocks_match_fd<4>({true, true, true});
  expect_all_blocks_match_fd<7>({true, true, true});
}

TEST(Residuals, ReadLikeTheEquations) {
  Scenario sc;
  sc.T = 10.0;
  const SensorReadings r = sc.readings();
  const AttitudeSequence init = qmethod_sequence(r, SensorNoise::paper(1.0), sc.T);
  const SplineAttitudeProblem<4> p(r, sc.settings({true, true, true}), {sc.T, 2.0}, init.times, init.attitudes);
  EXPECT_NE(expr::to_string(gyro_error(p.attitude_variables(), p.bias_variables(), r.gyro[3])).find("omega_body q(t=3)"),
            std::string::npos);
  const std::string d = expr::to_string(dynamics_error(p.attitude_variables(), SpacecraftModel{}, 2.5));
  EXPECT_NE(d.find("tail<3>(rates)"), std::string::npos) << d;
  EXPECT_NE(d.find("cross(w, "), std::string::npos) << d;
  EXPECT_NE(expr::to_string(attitude_prior_error(p.attitude_variables(), 0.0, S3::identity())).find("mu_A^-1"),
            std::string::npos);
}

}  // namespace
}  // namespace ctopt::spacecraft
