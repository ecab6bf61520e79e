// The spline estimators (ctopt/spacecraft/spline_estimator.hpp, spline_problem.hpp, residuals.hpp,
// initialization.hpp) on synthetic data made here in closed form, independent of the simulator:
// a rotation at a constant body rate, so that q(t) = exp(−½ ω t) q0 (q̇ = −½ (Vω) q, Eq. 36),
// with fixed inertial reference directions.
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "common/jacobian_check_support.hpp"
#include "ctopt/expr/jacobian_checker.hpp"
#include "ctopt/spacecraft/initialization.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/residuals.hpp"
#include "ctopt/spacecraft/spline_estimator.hpp"
#include "ctopt/spacecraft/spline_problem.hpp"

namespace ctopt::spacecraft {
namespace {

using test_support::expect_invalid;
constexpr double kPi = 3.14159265358979323846;

/// Closed-form scenario: constant body rate ω, constant gyro bias, fixed references.
struct Scenario {
  double T = 120.0;
  double period = 1.0;
  S3 q0 = S3::exp(Eigen::Vector3d(0.3, -0.5, 0.2));
  Eigen::Vector3d omega{0.004, -0.006, 0.0087};
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  // the prior mean: noise-free data agree with it
  Eigen::Vector3d sun{0.6, 0.64, 0.48};
  Eigen::Vector3d field{2.0e4, -1.2e4, 3.1e4};
  double noise_scale = 0.0;  // multiplies the paper's σ's for the readings (0: noise-free)
  unsigned seed = 1;

  S3 attitude(double t) const { return S3::exp(-0.5 * t * omega) * q0; }
  /// The inertial field turns slowly (as along an orbit), so that one bearing sensor and the gyro
  /// observe every axis.
  Eigen::Vector3d field_at(double t) const {
    return Eigen::AngleAxisd(0.005 * t, Eigen::Vector3d(0.2, 1.0, -0.3).normalized()) * field;
  }

  SensorReadings readings() const {
    SensorReadings r;
    r.duration = T;
    r.sensor_period = period;
    const SensorNoise n = SensorNoise::paper(1.0);
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    const auto noise = [&](double sigma) {
      Eigen::Vector3d v;
      for (int i = 0; i < 3; ++i) v(i) = g(rng) * sigma * noise_scale;
      return v;
    };
    for (int k = 0; k * period <= T + 1e-9; ++k) {
      const double t = k * period;
      const S3 q = attitude(t);
      r.gyro.push_back({t, omega + bias + noise(n.gyro_rate)});
      r.sun.push_back({t, q.act(sun) + noise(n.sun), sun});
      r.tam.push_back({t, q.act(field_at(t)) + noise(n.tam), field_at(t)});
    }
    return r;
  }
  std::vector<TruthSample> truth() const {
    std::vector<TruthSample> out;
    for (int k = 0; k * 0.1 <= T + 1e-9; ++k) out.push_back({0.1 * k, attitude(0.1 * k), omega, bias});
    return out;
  }
  /// μ_A `deg` degrees off the true q(0).
  EstimatorSettings settings(SensorSet sensors, double prior_deg = 120.0) const {
    EstimatorSettings s;
    s.sensors = sensors;
    s.prior_attitude_mean = S3::exp(0.5 * prior_deg * kPi / 180.0 * Eigen::Vector3d(1, -1, 2).normalized()) * q0;
    return s;
  }
};

/// Constant-rate rotation about the z principal axis: torque-free Euler motion (ω × I ω = 0).
Scenario principal_axis_scenario() {
  Scenario s;
  s.omega = Eigen::Vector3d(0, 0, 0.0087);
  return s;
}

double made_of(const Scenario& sc, const EstimateResult& r, double window = 100.0) {
  return made(sc.truth(), *r.trajectory, sc.T, window);
}

// ---- the estimator on noise-free data -------------------------------------------------------

class NoiseFreeGyroBased : public ::testing::TestWithParam<int> {};

TEST_P(NoiseFreeGyroBased, RecoversTheTrajectoryFromA120DegreePrior) {
  const Scenario sc;
  const SplineEstimator est(GetParam());
  const EstimateResult r = est.estimate(sc.readings(), sc.settings({true, true, true}));
  ASSERT_TRUE(r.converged) << r.message;
  // Not exact: the prior (σ = 180°) and the bias prior pull a little, the spline approximates.
  EXPECT_LT(made_of(sc, r), 1e-4) << r.message;
  EXPECT_GT(r.iterations, 0);
  EXPECT_GT(r.solve_seconds, 0.0);
  EXPECT_TRUE(std::isfinite(r.final_cost));
}

INSTANTIATE_TEST_SUITE_P(Orders, NoiseFreeGyroBased, ::testing::Values(2, 3, 4, 6, 9, 13, 16));

TEST(SplineEstimator, DynamicsBasedRecoversTorqueFreeMotion) {
  const Scenario sc = principal_axis_scenario();
  for (int order : {4, 6}) {
    const SplineEstimator est(order);
    const EstimateResult r = est.estimate(sc.readings(), sc.settings({false, true, true}));
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_LT(made_of(sc, r), 1e-4) << "order " << order;
  }
}

TEST(SplineEstimator, GyroAndOneBearingSensorInitializesByIntegrationInSubBatches) {
  // TAM only with the gyro: strategy 2; 300 s with 100 s sub-batches = three sub-batches, two
  // intermediate solves. A constant bias of 20 deg/h is estimated (with a prior wide enough for it).
  Scenario sc;
  sc.T = 300.0;
  sc.bias = Eigen::Vector3d(5e-5, -8e-5, 6e-5);
  EstimatorSettings s = sc.settings({true, false, true}, 60.0);
  s.prior_bias_sigma = 1e-3;
  s.init_subbatch = 100.0;
  s.initial_guess = InitialGuess::kSectionIVE;  // the paper's initialization (the default searches)
  std::ostringstream log;
  s.log = &log;
  const EstimateResult r = SplineEstimator(4).estimate(sc.readings(), s);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(made_of(sc, r), 1e-3);
  // Three solves wrote an iteration log each.
  std::size_t solves = 0;
  for (std::size_t pos = log.str().find("iter"); pos != std::string::npos; pos = log.str().find("iter", pos + 1)) {
    if (pos == 0 || log.str()[pos - 1] == '\n') ++solves;
  }
  EXPECT_EQ(solves, 3u) << log.str().substr(0, 2000);
}

TEST(SplineEstimator, OneBearingSensorWithoutGyroStartsFromAConstantSequence) {
  // Strategy 3 (constant at the prior mean) with the dynamics model and the sun only; a prior close
  // enough that one bearing sensor and the dynamics can pull it in.
  const Scenario sc = principal_axis_scenario();
  const EstimateResult r = SplineEstimator(6).estimate(sc.readings(), sc.settings({false, true, true}, 20.0));
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(made_of(sc, r), 1e-4);
}

TEST(SplineEstimator, NoisyDataGivesAnAccuracyOfTheSensorLevel) {
  Scenario sc;
  sc.T = 300.0;
  sc.noise_scale = 1.0;
  const EstimateResult r = SplineEstimator(4).estimate(sc.readings(), sc.settings({true, true, true}));
  ASSERT_TRUE(r.converged) << r.message;
  const double error = made_of(sc, r);
  EXPECT_LT(error, 0.02);  // TAM 50 nT of ~4e4 nT and sun 5 mrad per reading, 300 readings each
  EXPECT_GT(error, 1e-5);  // and not better than the data allow
}

TEST(SplineEstimator, DefaultKnotSpacingFollowsSectionIVE) {
  const EstimatorSettings s;
  EXPECT_EQ(SplineEstimator(2).knot_spacing(s, 0.5), 0.5);
  EXPECT_EQ(SplineEstimator(4).knot_spacing(s, 0.5), 1.0);
  EstimatorSettings given;
  given.knot_spacing = 3.0;
  EXPECT_EQ(SplineEstimator(4).knot_spacing(given, 0.5), 3.0);
}

// ---- the problem builder --------------------------------------------------------------------

TEST(SplineAttitudeProblem, HasOneBlockPerReadingQuadratureNodeAndPrior) {
  const Scenario sc;
  const SensorReadings r = sc.readings();
  const AttitudeSequence init = qmethod_sequence(r, SensorNoise::paper(1.0), sc.T);
  const SplineAttitudeProblem<4> gyro(r, sc.settings({true, true, true}), {sc.T, 2.0}, init.times, init.attitudes);
  const int n = static_cast<int>(r.gyro.size());  // 121
  const int knots = gyro.knots().num_knots();     // 60 segments + 2·4 − 1 = 67
  EXPECT_EQ(knots, 67);
  EXPECT_TRUE(gyro.gyro_based());
  EXPECT_EQ(gyro.terms().bearing, 2 * n);
  EXPECT_EQ(gyro.terms().gyro, n);
  EXPECT_EQ(gyro.terms().bias_rate, 2 * knots + 1);
  EXPECT_EQ(gyro.terms().dynamics, 0);
  EXPECT_EQ(gyro.terms().priors, 2);

  const SplineAttitudeProblem<6> dyn(r, sc.settings({false, false, true}), {60.0, 2.0}, init.times, init.attitudes);
  EXPECT_FALSE(dyn.gyro_based());
  EXPECT_EQ(dyn.terms().bearing, 61);  // TAM readings in [0, 60]
  EXPECT_EQ(dyn.terms().gyro, 0);
  EXPECT_EQ(dyn.terms().bias_rate, 0);
  EXPECT_EQ(dyn.terms().dynamics, 2 * dyn.knots().num_knots() + 1);
  EXPECT_EQ(dyn.terms().priors, 1);
}

TEST(SplineAttitudeProblem, EveryResidualBlockIsNamedBySensorAndTime) {
  const Scenario sc;
  const SensorReadings r = sc.readings();
  const AttitudeSequence init = qmethod_sequence(r, SensorNoise::paper(1.0), sc.T);
  SplineAttitudeProblem<4> p(r, sc.settings({true, true, true}), {sc.T, 2.0}, init.times, init.attitudes);
  const Problem& problem = p.problem();
  std::map<std::string, int> kinds;  // name up to " at t = " / " from t = "
  for (int k = 0; k < problem.num_residual_blocks(); ++k) {
    const std::string& name = problem.residual_block_name(ResidualBlockId{k});
    ASSERT_FALSE(name.empty()) << "residual block " << k;
    ++kinds[name.substr(0, name.find(" t = "))];
  }
  const int n = static_cast<int>(r.gyro.size());
  EXPECT_EQ(kinds["sun reading at"], n);
  EXPECT_EQ(kinds["TAM reading at"], n);
  EXPECT_EQ(kinds["gyro reading at"], n);
  EXPECT_EQ(kinds["bias random-walk at"], p.terms().bias_rate);
  EXPECT_EQ(kinds["attitude prior at"], 1);
  EXPECT_EQ(kinds["bias prior at"], 1);
  EXPECT_EQ(problem.describe_residual_block(ResidualBlockId{1}), "residual block 1 ('sun reading at t = 1 s')");
  const int nodes = p.terms().bias_rate;
  EXPECT_EQ(problem.residual_block_name(ResidualBlockId{problem.num_residual_blocks() - 2}),
            "bias random-walk at t = 120 s (quadrature node " + std::to_string(nodes - 1) + " of " +
                std::to_string(nodes) + ")");
}

TEST(SplineAttitudeProblem, InitialFitFollowsTheSequence) {
  const Scenario sc;
  const SensorReadings r = sc.readings();
  const AttitudeSequence init = qmethod_sequence(r, SensorNoise::paper(1.0), sc.T);
  const SplineAttitudeProblem<5> p(r, sc.settings({true, true, true}), {sc.T, 2.0}, init.times, init.attitudes);
  const LieSpline<S3, 5> q = p.attitude();
  // A rough fit: the acceleration penalty (1e4) bends the ends a little.
  for (double t : {0.0, 33.3, 77.0, 120.0}) EXPECT_LT(angular_distance_deg(q.value(t), sc.attitude(t)), 0.05) << t;
  EXPECT_EQ(p.bias(50.0), Eigen::Vector3d::Zero());  // the prior mean
}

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

// ---- initialization ------------------------------------------------------------------------

TEST(Initialization, StrategyFollowsTheSensorSet) {
  EXPECT_EQ(initialization_strategy({true, true, true}), InitializationStrategy::kQMethod);
  EXPECT_EQ(initialization_strategy({false, true, true}), InitializationStrategy::kQMethod);
  EXPECT_EQ(initialization_strategy({true, false, true}), InitializationStrategy::kGyroIntegration);
  EXPECT_EQ(initialization_strategy({true, true, false}), InitializationStrategy::kGyroIntegration);
  EXPECT_EQ(initialization_strategy({false, true, false}), InitializationStrategy::kConstant);
  EXPECT_STREQ(to_string(InitializationStrategy::kGyroIntegration), "gyro integration");
}

TEST(Initialization, GyroIntegrationIsExactForAConstantRate) {
  const Scenario sc;
  const SensorReadings r = sc.readings();
  const AttitudeSequence seq = integrate_gyro(r.gyro, 10.0, 50.0, sc.attitude(10.0), sc.bias);
  ASSERT_EQ(seq.times.size(), 41u);
  for (std::size_t k = 0; k < seq.times.size(); ++k) {
    EXPECT_EQ(seq.times[k], 10.0 + static_cast<double>(k));
    EXPECT_LT(angular_distance_deg(seq.attitudes[k], sc.attitude(seq.times[k])), 1e-10);
  }
  // A start between readings: the first element is the start itself.
  const AttitudeSequence mid = integrate_gyro(r.gyro, 10.5, 12.0, sc.attitude(10.5), sc.bias);
  ASSERT_EQ(mid.times.size(), 3u);
  EXPECT_EQ(mid.times[0], 10.5);
  EXPECT_LT(angular_distance_deg(mid.attitudes[2], sc.attitude(12.0)), 1e-10);
  expect_invalid([&] { (void)integrate_gyro(r.gyro, 500.0, 600.0, S3::identity(), sc.bias); },
                 "integrate_gyro: no gyro reading in [500, 600] s");
}

TEST(Initialization, QMethodSequenceAndBearingTimes) {
  const Scenario sc;
  SensorReadings r = sc.readings();
  const AttitudeSequence seq = qmethod_sequence(r, SensorNoise::paper(1.0), 30.0);
  ASSERT_EQ(seq.times.size(), 31u);
  for (std::size_t k = 0; k < seq.times.size(); ++k) {
    EXPECT_LT(angular_distance_deg(seq.attitudes[k], sc.attitude(seq.times[k])), 1e-9);
  }
  EXPECT_EQ(bearing_times(r, {false, true, true}, 5.0), (std::vector<double>{0, 1, 2, 3, 4, 5}));
  const AttitudeSequence c = constant_sequence({1.0, 2.0}, sc.q0);
  EXPECT_EQ(c.attitudes.size(), 2u);
  r.tam.clear();
  expect_invalid([&] { (void)qmethod_sequence(r, SensorNoise::paper(1.0), 30.0); },
                 "qmethod_sequence: no time in [0, 30] s with both a sun and a TAM reading");
}

// ---- configuration errors ------------------------------------------------------------------

TEST(SplineEstimator, RejectsImpossibleConfigurations) {
  const Scenario sc;
  const SensorReadings r = sc.readings();
  const SplineEstimator est(4);
  expect_invalid([&] { (void)est.estimate(r, sc.settings({true, false, false})); },
                 "no bearing sensor, expected sun or tam among the sensors");
  EstimatorSettings wide = sc.settings({true, true, true});
  wide.knot_spacing = 500.0;
  expect_invalid([&] { (void)est.estimate(r, wide); },
                 "knot spacing 500 s is longer than the estimation interval [0, 120] s, expected a spacing <= 120 s");
  EstimatorSettings negative = wide;
  negative.knot_spacing = -1.0;
  expect_invalid([&] { (void)est.estimate(r, negative); }, "knot spacing = -1 s, expected a finite value > 0");
  EstimatorSettings quiet = sc.settings({true, true, true});
  quiet.noise.sun = 0.0;
  expect_invalid([&] { (void)est.estimate(r, quiet); }, "noise.sun = 0, expected a finite value > 0");
  EstimatorSettings penalty = sc.settings({true, true, true});
  penalty.accel_penalty = -1.0;
  expect_invalid([&] { (void)est.estimate(r, penalty); }, "accel_penalty = -1, expected a finite value >= 0");
  SensorReadings no_sun = r;
  no_sun.sun.clear();
  expect_invalid([&] { (void)est.estimate(no_sun, sc.settings({true, true, true})); },
                 "sensor sun is used but has no reading in [0, 120] s");
  SensorReadings empty = r;
  empty.duration = 0.0;
  expect_invalid([&] { (void)est.estimate(empty, sc.settings({true, true, true})); },
                 "duration = 0 s, expected a finite value > 0");
  expect_invalid([] { SplineEstimator bad(17); }, "spline order 17 is not supported, expected 2..16");
}

TEST(SplineEstimator, LinearSplineWithTheDynamicsModelIsAConfigurationError) {
  // spl2's angular acceleration is zero inside a segment: Euler's equation cannot constrain it.
  // Before any work, from estimate() and from the data-free check alike; with the gyro it is fine.
  const Scenario sc = principal_axis_scenario();
  const SplineEstimator spl2(2);
  const std::string message =
      "spl2 cannot use the dynamics model (the model of the estimators without the gyro): a linear spline's "
      "angular acceleration is zero inside a segment and undefined at the knots";
  for (const SensorSet sensors : {SensorSet{false, false, true}, SensorSet{false, true, true}}) {
    expect_invalid([&] { (void)spl2.estimate(sc.readings(), sc.settings(sensors)); }, message);
    expect_invalid([&] { spl2.check_configuration(sc.settings(sensors), 1.0); },
                   "expected gyro among the sensors, or a spline order >= 3");
  }
  EXPECT_NO_THROW(spl2.check_configuration(sc.settings({true, false, true}), 1.0));
  EXPECT_NO_THROW(SplineEstimator(3).check_configuration(sc.settings({false, false, true}), 1.0));
}

TEST(EstimatorRegistry, KnowsEveryOrderTheMekfAndNothingElse) {
  EXPECT_EQ(make_estimator("spl2")->name(), "spl2");
  EXPECT_EQ(make_estimator("spl16")->name(), "spl16");
  EXPECT_EQ(known_estimator_names().size(), 17u);  // spl2 … spl16, splVan, MEKF
  for (const char* bad : {"spl04", "spl", "spl4x", "SPL4", "mekf", ""}) {
    expect_invalid([&] { (void)make_estimator(bad); },
                   std::string("unknown estimator '") + bad + "', expected one of spl2, spl3");
  }
  // A well-formed order outside the range says so.
  for (const char* bad : {"spl1", "spl17"}) {
    expect_invalid([&] { (void)make_estimator(bad); },
                   std::string("spline order ") + (bad + 3) + " is outside 2 ... 16, expected splO with O = 2 ... 16 "
                   "(unknown estimator '" + bad + "', expected one of spl2, spl3");
  }
}

TEST(SplineEstimator, NumericalFailureIsReportedNotThrown) {
  // Readings that contradict each other wildly and a single iteration: the solve cannot converge.
  Scenario sc;
  sc.T = 20.0;
  SensorReadings r = sc.readings();
  for (BearingReading& x : r.tam) x.measured = -x.measured;
  EstimatorSettings s = sc.settings({true, true, true});
  s.max_iterations = 1;
  const EstimateResult res = SplineEstimator(4).estimate(r, s);
  EXPECT_FALSE(res.converged);
  EXPECT_NE(res.message.find("MAX_ITERATIONS"), std::string::npos) << res.message;
  ASSERT_NE(res.trajectory, nullptr);  // the last iterate is still returned
}

}  // namespace
}  // namespace ctopt::spacecraft
