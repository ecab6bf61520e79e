// The splVan baseline (ctopt/spacecraft/vandersteen_estimator.hpp): the Vandersteen step residual
// (vandersteen_step_error, residuals.hpp) against its closed form on known rotations, its Jacobians
// against finite differences, the problem's knots and terms, noise-free recovery, the default and
// error paths (the default and thruster configurations against spl2: tests/experiments/baselines_test.cc).
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <algorithm>

#include "common/expect_error.hpp"
#include "ctopt/expr/jacobian_checker.hpp"
#include "ctopt/expr/linearize.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/initialization.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/residuals.hpp"
#include "ctopt/spacecraft/simulation.hpp"
#include "ctopt/spacecraft/spline_problem.hpp"
#include "ctopt/spacecraft/vandersteen_estimator.hpp"

namespace ctopt::spacecraft {
namespace {

using test_support::expect_invalid;

/// A linear S3 spline and an R³ bias spline on knots at t_k = k h, k = 0 … n, with given vertices.
struct StepSplines {
  StepSplines(double h, int n)
      : knots(KnotSequence::uniform(0.0, n * h, h, 2)),
        q_data(static_cast<std::size_t>(4 * knots.num_control_vertices())),
        b_data(static_cast<std::size_t>(3 * knots.num_control_vertices()), 0.0),
        q(knots, q_data.data(), "q"),
        b(knots, b_data.data(), "b") {}
  /// Vertex k (the attitude at t_k when the knots are at the readings).
  void set_vertex(int k, const S3& value) {
    Eigen::Map<Eigen::Vector4d>(q_data.data() + 4 * k) = value.coeffs();
  }
  KnotSequence knots;
  std::vector<double> q_data, b_data;
  expr::GroupSplineVariables<S3, 2> q;
  expr::VectorSplineVariables<3, 2> b;
};

/// Rotation about a fixed axis n by θ(t): q(t) = exp(−½ θ(t) n) q0, so ω_b(t) = θ̇(t) n (Eq. 36).
struct AxisRotation {
  Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.8, 0.5).normalized();
  S3 q0 = S3::exp(Eigen::Vector3d(0.2, 0.4, -0.1));
  double a = 1e-3;  // θ = a t³
  S3 attitude(double t) const { return S3::exp(-0.5 * a * t * t * t * n) * q0; }
  Eigen::Vector3d rate(double t) const { return 3.0 * a * t * t * n; }
  double angle(double t) const { return a * t * t * t; }
};

TEST(VandersteenStep, CubicAngleGivesTheTrapezoidalRuleErrorInClosedForm) {
  for (const double h : {1.0, 0.5, 2.0}) {
    const int n = 8;
    const AxisRotation rot;
    StepSplines s(h, n);
    for (int k = 0; k <= n; ++k) s.set_vertex(k, rot.attitude(k * h));
    for (int k = 0; k < n; ++k) {
      const double t0 = k * h, t1 = (k + 1) * h;
      // Vertex k is the attitude at t_k: the spline passes through it.
      EXPECT_LT((expr::evaluate(s.q.value(t0)).coeffs() - rot.attitude(t0).coeffs()).norm(), 1e-15);
      // The step rate is the mean rate over the step, (θ(t_{k+1}) − θ(t_k)) / h · n.
      const Eigen::Vector3d step = expr::evaluate(step_angular_velocity_body(s.q, t0, t1));
      const Eigen::Vector3d expected_step = (rot.angle(t1) - rot.angle(t0)) / h * rot.n;
      EXPECT_LT((step - expected_step).norm(), 1e-13) << "h " << h << " k " << k;
      // Noise-free readings, zero bias: ½(3a t_k² + 3a t_{k+1}²) − a(t_k² + t_k t_{k+1} + t_{k+1}²) = a h²/2.
      const Eigen::Vector3d e =
          expr::evaluate(vandersteen_step_error(s.q, s.b, {t0, rot.rate(t0)}, {t1, rot.rate(t1)}));
      const Eigen::Vector3d expected = 0.5 * rot.a * h * h * rot.n;
      EXPECT_LT((e - expected).norm(), 1e-13) << "h " << h << " k " << k << ": " << e.transpose();
    }
  }
}

TEST(VandersteenStep, ConstantRateIsExactAndTheSignIsEq36s) {
  // q(t) = exp(−½ ω t) q0 is the body rate +ω (q̇ = −½ (Vω) q): the step rate must be +ω.
  const Eigen::Vector3d omega(0.004, -0.006, 0.0087);
  const Eigen::Vector3d bias(1e-5, 2e-5, -3e-5);
  const S3 q0 = S3::exp(Eigen::Vector3d(0.3, -0.5, 0.2));
  const double h = 1.0;
  const int n = 5;
  StepSplines s(h, n);
  for (int k = 0; k <= n; ++k) s.set_vertex(k, S3::exp(-0.5 * k * h * omega) * q0);
  for (int k = 0; k <= n; ++k) Eigen::Map<Eigen::Vector3d>(s.b_data.data() + 3 * k) = bias;
  for (int k = 0; k < n; ++k) {
    const double t0 = k * h, t1 = t0 + h;
    EXPECT_LT((expr::evaluate(step_angular_velocity_body(s.q, t0, t1)) - omega).norm(), 1e-15);
    const Eigen::Vector3d e =
        expr::evaluate(vandersteen_step_error(s.q, s.b, {t0, omega + bias}, {t1, omega + bias}));
    EXPECT_LT(e.norm(), 1e-15) << e.transpose();
  }
  // The opposite sign convention would give −ω: make sure the test could fail.
  const Eigen::Vector3d wrong =
      expr::evaluate(vandersteen_step_error(s.q, s.b, {0.0, -omega + bias}, {h, -omega + bias}));
  EXPECT_GT(wrong.norm(), 1.9 * omega.norm());
}

TEST(VandersteenStep, JacobiansMatchFiniteDifferences) {
  const double h = 1.0;
  const int n = 6;
  const AxisRotation rot;
  StepSplines s(h, n);
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.05);
  const auto random = [&] { return Eigen::Vector3d(g(rng), g(rng), g(rng)); };
  for (int k = 0; k <= n; ++k) s.set_vertex(k, S3::exp(random()) * rot.attitude(k * h));
  for (int k = 0; k <= n; ++k) Eigen::Map<Eigen::Vector3d>(s.b_data.data() + 3 * k) = 1e-2 * random();
  for (int k = 0; k < n; ++k) {
    const GyroReading r0{k * h, rot.rate(k * h) + random()}, r1{(k + 1) * h, rot.rate((k + 1) * h) + random()};
    const expr::ResidualBlock block = expr::make_residual_block(vandersteen_step_error(s.q, s.b, r0, r1));
    std::vector<const double*> params;
    std::vector<std::shared_ptr<const Manifold>> charts;
    int attitude_blocks = 0, bias_blocks = 0;
    for (const expr::VariableSlot& v : block.variables) {
      params.push_back(v.data);
      charts.push_back(std::make_shared<expr::ChartManifold>(v));
      (v.ambient_size == 4 ? attitude_blocks : bias_blocks) += 1;
    }
    // Both neighbouring attitude vertices (and, through the interval q(t_{k+1}) is evaluated in, the
    // next one with a zero block, except at the last knot), both bias vertices.
    EXPECT_EQ(attitude_blocks, k + 1 < n ? 3 : 2) << k;
    EXPECT_EQ(bias_blocks, 2) << k;
    expr::JacobianCheckOptions o;
    o.relative_tolerance = 1e-6;
    o.absolute_tolerance = 1e-8;
    const expr::JacobianCheckResult res = expr::check_jacobians(*block.function, params, charts, o);
    EXPECT_TRUE(res.ok) << "step " << k << ": " << res.report();
  }
}

// ---- the problem ------------------------------------------------------------------------------

/// The default simulation (Section IV.E) with the given changes, and the settings splVan runs with.
struct Case {
  explicit Case(std::uint64_t seed, double duration = 720.0, double noise_factor = 1.0, double thruster = 0.0) {
    SimulationConfig c;
    c.duration = duration;
    c.noise_factor = noise_factor;
    c.model.thruster_factor = thruster;
    data = simulate(c, seed);
    settings.noise = data.noise;
    settings.model = data.config.model;
    settings.prior_attitude_mean = data.prior_attitude_mean;
  }
  SimulatedData data;
  EstimatorSettings settings;
};

TEST(VandersteenProblem, KnotsAtTheReadingsOneStepPerIntervalNoRateTerm) {
  const Case c(0, 60.0);
  const SensorReadings& r = c.data.readings;
  const AttitudeSequence init = qmethod_sequence(r, c.data.noise, 60.0);
  const SplineAttitudeProblem<2> van(r, c.settings, {60.0, 1.0, GyroTerm::kVandersteenStep}, init.times,
                                     init.attitudes);
  EXPECT_EQ(van.gyro_term(), GyroTerm::kVandersteenStep);
  EXPECT_EQ(van.knots().t_min(), 0.0);
  EXPECT_EQ(van.knots().t_max(), 60.0);
  EXPECT_EQ(van.knots().num_control_vertices(), 61);  // one vertex per reading
  for (int k = 0; k <= 60; ++k) EXPECT_NEAR(van.knots().knots()[static_cast<std::size_t>(k + 1)], r.gyro[k].t, 1e-12);
  EXPECT_EQ(van.terms().gyro_steps, 60);
  EXPECT_EQ(van.terms().gyro, 0);
  EXPECT_EQ(van.terms().bearing, 2 * 61);
  EXPECT_EQ(van.terms().priors, 2);
  // spl2 for comparison: knots offset by −h/2, one rate residual per reading.
  const SplineAttitudeProblem<2> spl2(r, c.settings, {60.0, 1.0}, init.times, init.attitudes);
  EXPECT_EQ(spl2.knots().t_min(), -0.5);
  EXPECT_EQ(spl2.terms().gyro, 61);
  EXPECT_EQ(spl2.terms().gyro_steps, 0);
}

TEST(VandersteenEstimator, NoiseFreeDataRecoveredFromThe120DegreePrior) {
  const Case c(1, 300.0, 1e-4);
  const EstimateResult r = make_estimator("splVan")->estimate(c.data.readings, c.settings);
  ASSERT_TRUE(r.converged) << r.message;
  const double error = made(c.data.truth, *r.trajectory, 300.0, 100.0);
  std::printf("  noise factor 1e-4: MADE(100 s) splVan %.3g deg\n", error);
  // Sensor noise at F = 1 gives about 1e-2 deg; here F = 1e-4 and the scheme's own error is tiny at
  // the default motion (0.5 deg/s, no thruster).
  EXPECT_LT(error, 1e-4) << r.message;
  // The vertices are the attitudes at the readings.
  for (double t : {0.0, 150.0, 300.0}) {
    EXPECT_LT(angular_distance_deg(r.trajectory->attitude(t), c.data.truth[static_cast<std::size_t>(10 * t)].attitude),
              1e-3)
        << t;
  }
}

TEST(VandersteenEstimator, GyroAndOneBearingSensorInitializeLikeSpl2InSubBatches) {
  // Gyro + TAM with the paper's initialization: gyro integration in three 100 s sub-batches, two
  // intermediate splVan solves.
  Case c(2, 300.0);
  c.settings.sensors = {true, false, true};
  c.settings.init_subbatch = 100.0;
  c.settings.initial_guess = InitialGuess::kSectionIVE;
  std::ostringstream log;
  c.settings.log = &log;
  const EstimateResult r = make_estimator("splVan")->estimate(c.data.readings, c.settings);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(made(c.data.truth, *r.trajectory, 300.0, 100.0), 0.05);
  std::size_t solves = 0;
  for (std::size_t pos = log.str().find("iter"); pos != std::string::npos; pos = log.str().find("iter", pos + 1))
    if (pos == 0 || log.str()[pos - 1] == '\n') ++solves;
  EXPECT_EQ(solves, 3u);
  // By default the initial-state search gives the start: one solve, the same estimate.
  c.settings.initial_guess = InitialGuess::kInitialStateSearch;
  log.str("");
  const EstimateResult searched = make_estimator("splVan")->estimate(c.data.readings, c.settings);
  ASSERT_TRUE(searched.converged) << searched.message;
  EXPECT_NEAR(made(c.data.truth, *searched.trajectory, 300.0, 100.0), made(c.data.truth, *r.trajectory, 300.0, 100.0),
              1e-6);
  solves = 0;
  for (std::size_t pos = log.str().find("iter"); pos != std::string::npos; pos = log.str().find("iter", pos + 1))
    if (pos == 0 || log.str()[pos - 1] == '\n') ++solves;
  EXPECT_EQ(solves, 1u);
}

// ---- configuration errors -------------------------------------------------------------------

TEST(VandersteenEstimator, IsRegisteredAsSplVan) {
  EXPECT_EQ(make_estimator("splVan")->name(), "splVan");
  const std::vector<std::string> names = known_estimator_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "splVan"), names.end());
  expect_invalid([] { (void)make_estimator("splvan"); }, "unknown estimator 'splvan', expected one of spl2");
  expect_invalid([] { (void)make_estimator("splvan"); }, ", spl16, splVan, MEKF");
}

TEST(VandersteenEstimator, NeedsTheGyroscope) {
  Case c(0, 60.0);
  c.settings.sensors = {false, true, true};
  const VandersteenEstimator est;
  expect_invalid([&] { (void)est.estimate(c.data.readings, c.settings); },
                 "splVan needs the gyroscope, expected gyro among the sensors");
}

TEST(VandersteenEstimator, KnotsAreTheSensorTimes) {
  Case c(0, 60.0);
  const VandersteenEstimator est;
  EXPECT_EQ(est.knot_spacing(c.settings, c.data.readings.sensor_period), 1.0);
  c.settings.knot_spacing = 1.0;  // the sensor period itself is accepted
  EXPECT_NO_THROW(est.check_configuration(c.settings, c.data.readings.sensor_period));
  EXPECT_EQ(est.knot_spacing(c.settings, c.data.readings.sensor_period), 1.0);
  c.settings.knot_spacing = 2.0;
  expect_invalid([&] { (void)est.estimate(c.data.readings, c.settings); },
                 "splVan: knot spacing 2 s, expected the sensor period 1 s (splVan's knots are the sensor times");
}

TEST(VandersteenProblem, RejectsWhatTheSchemeCannotUse) {
  const Case c(0, 20.0);
  SensorReadings r = c.data.readings;
  const AttitudeSequence init = qmethod_sequence(r, c.data.noise, 20.0);
  const SplineGrid grid{20.0, 1.0, GyroTerm::kVandersteenStep};
  expect_invalid([&] { SplineAttitudeProblem<4> p(r, c.settings, grid, init.times, init.attitudes); },
                 "the Vandersteen step form (splVan) is a linear spline, got order 4, expected order 2");
  EstimatorSettings no_gyro = c.settings;
  no_gyro.sensors.gyro = false;
  expect_invalid([&] { validate_spline_problem(r, no_gyro, grid); },
                 "the Vandersteen step form (splVan) needs the gyroscope");
  SensorReadings twice = r;
  twice.gyro[4].t = twice.gyro[3].t;
  expect_invalid([&] { validate_spline_problem(twice, c.settings, grid); },
                 "gyro readings 3 and 4 at t = 3 s and 3 s, expected increasing times");
  SensorReadings one = r;
  one.gyro.resize(1);
  expect_invalid([&] { validate_spline_problem(one, c.settings, grid); },
                 "1 gyro reading(s) in [0, 20] s, expected at least two for a Vandersteen step");
}

}  // namespace
}  // namespace ctopt::spacecraft
