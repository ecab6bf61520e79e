// The spline estimators (ctopt/spacecraft/spline_estimator.hpp) on the closed-form scenario of
// scenario_fixture.hpp; the problem builder, the residuals and the initialization have their own
// files (spline_problem_test.cc, residuals_test.cc, initialization_test.cc).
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
#include "ctopt/spacecraft/initialization.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/residuals.hpp"
#include "ctopt/spacecraft/spline_estimator.hpp"
#include "ctopt/spacecraft/spline_problem.hpp"
#include "spacecraft/scenario_fixture.hpp"

namespace ctopt::spacecraft {
namespace {

using test_support::expect_invalid;
using test::made_of;
using test::principal_axis_scenario;
using test::Scenario;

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

// ---- initialization ------------------------------------------------------------------------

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
