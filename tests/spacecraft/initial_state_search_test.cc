// The initial-state search of the batch estimators (ctopt/spacecraft/initial_state_search.hpp) on
// simulated data: TAM only with the dynamics model, where the constant start of Section IV.E ends
// in wrong minima, and gyro + TAM with a large unknown bias.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/spacecraft/initial_state_search.hpp"
#include "ctopt/spacecraft/mekf_model.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/simulation.hpp"
#include "ctopt/spacecraft/spline_estimator.hpp"

namespace ctopt::spacecraft {
namespace {

using test_support::expect_invalid;

struct SimulatedRun {
  SimulatedData data;
  EstimatorSettings settings;
};

/// A simulated run (T = 0.2 h, 1 s sensors, the prior 120 deg off) and the settings of an
/// estimator using `sensors`, as the experiments make them.
SimulatedRun make_run(std::uint64_t seed, SensorSet sensors, double initial_bias = 0.0, double bias_sigma = 0.2 * kDegreePerHour) {
  SimulationConfig config;
  config.initial_bias = initial_bias;
  SimulatedRun r{simulate(config, seed), {}};
  r.settings.sensors = sensors;
  r.settings.noise = r.data.noise;
  r.settings.model = r.data.config.model;
  r.settings.prior_attitude_mean = r.data.prior_attitude_mean;
  r.settings.prior_bias_sigma = bias_sigma;
  return r;
}

double angle_deg(const S3& a, const S3& b) { return angular_distance_deg(a, b); }

TEST(InitialStateSearch, FindsTheTruthWhereTheConstantStartEndsInAWrongMinimum) {
  // Seeds 3, 5 and 8 of the `tam` preset: from the constant start at the prior mean spl4 converged
  // 89, 77 and 128 deg off (cost 53103 ... 268963 against about 1050 at the right minimum).
#ifdef CTOPT_SANITIZED
  const std::uint64_t seeds[] = {3};  // one of them under the sanitizers (each search takes about 8 s there)
#else
  const std::uint64_t seeds[] = {3, 5, 8};
#endif
  for (std::uint64_t seed : seeds) {
    const SimulatedRun r = make_run(seed, {false, false, true});
    const double T = r.data.readings.duration;
    const InitialStateSearch s = search_initial_state(r.data.readings, r.settings, T, r.settings.search);
    ASSERT_FALSE(s.minima.empty());
    const RigidBodyState& best = s.minima.front().state;
    EXPECT_LT(angle_deg(best.attitude, r.data.truth.front().attitude), 1.0) << "seed " << seed;
    EXPECT_LT((best.rate - r.data.truth.front().omega).norm(), 1e-4) << "seed " << seed;
    for (std::size_t k = 1; k < s.minima.size(); ++k) EXPECT_LE(s.minima[k - 1].cost, s.minima[k].cost);
    // The minimum is at least as good as the truth's own initial state under J (no process noise).
    const RigidBodyState truth{r.data.truth.front().attitude, r.data.truth.front().omega};
    const double at_truth = rigid_body_cost(r.data.readings, r.settings, truth, T);
    EXPECT_LE(s.minima.front().cost, at_truth + 1e-6);
    // J at the truth is about half the chi-square of 3 x 721 bearing components.
    EXPECT_NEAR(at_truth, 0.5 * 3 * 721, 5.0 * std::sqrt(0.5 * 3 * 721)) << "seed " << seed;
    EXPECT_NEAR(s.minima.front().cost, rigid_body_cost(r.data.readings, r.settings, best, T), 1e-9);
    // Windows w1 = 30 s doubling up to T; 8 attitudes x 3 rates = 24 starts; survivors only fall.
    ASSERT_FALSE(s.windows.empty());
    EXPECT_EQ(s.windows.front(), 30.0);
    EXPECT_EQ(s.windows.back(), T);
    for (std::size_t k = 1; k + 1 < s.windows.size(); ++k) EXPECT_EQ(s.windows[k], 2.0 * s.windows[k - 1]);
    EXPECT_EQ(s.starts, 24);
    EXPECT_EQ(s.survivors.size(), s.windows.size());
    for (std::size_t k = 1; k < s.survivors.size(); ++k) EXPECT_LE(s.survivors[k], s.survivors[k - 1]);
    // The sequence: t = 0 and every TAM time, the best state's attitude.
    ASSERT_EQ(s.sequence.times.size(), r.data.readings.tam.size());
    EXPECT_EQ(s.sequence.times.front(), 0.0);
    EXPECT_LT(angle_deg(s.sequence.attitudes.back(), r.data.truth.back().attitude), 1.0);
  }
}

TEST(InitialStateSearch, GyroFormEstimatesALargeBias) {
  // Gyro + TAM with a 1000 deg/h bias on each axis and a prior that admits it: the state is
  // (q(0), b); the gyro integration from the prior mean (b = 0) drifts by 0.5 deg/s.
  const double bias = 1000.0 * kDegreePerHour;
  const SimulatedRun r = make_run(12, {true, false, true}, bias, bias);
  const double T = r.data.readings.duration;
  const InitialStateSearch s = search_initial_state(r.data.readings, r.settings, T, r.settings.search);
  EXPECT_EQ(s.starts, 8);  // 3 sigma_b = 0.83 deg/s < the grid spacing 1/30 rad/s: one rate per attitude
  const RigidBodyState& best = s.minima.front().state;
  EXPECT_LT(angle_deg(best.attitude, r.data.truth.front().attitude), 0.5);
  EXPECT_LT((best.rate - r.data.truth.front().bias).norm(), 2.0 * kDegreePerHour);
}

TEST(InitialStateSearch, IsDeterministic) {
  const SimulatedRun r = make_run(5, {false, false, true});
#ifdef CTOPT_SANITIZED
  const double T = 120.0;  // windows 30, 60, 120 s under the sanitizers
#else
  const double T = 300.0;
#endif
  const InitialStateSearch a = search_initial_state(r.data.readings, r.settings, T, r.settings.search);
  const InitialStateSearch b = search_initial_state(r.data.readings, r.settings, T, r.settings.search);
  ASSERT_EQ(a.minima.size(), b.minima.size());
  for (std::size_t k = 0; k < a.minima.size(); ++k) {
    EXPECT_EQ(a.minima[k].cost, b.minima[k].cost);
    EXPECT_EQ(a.minima[k].state.attitude.coeffs(), b.minima[k].state.attitude.coeffs());
  }
  EXPECT_EQ(a.survivors, b.survivors);
}

TEST(InitialStateSearch, BadInputIsRejectedNamingTheValue) {
  const SimulatedRun r = make_run(0, {false, false, true});
  expect_invalid([&] { (void)search_initial_state(r.data.readings, r.settings, 0.0, r.settings.search); },
                 "search_initial_state: t_end = 0 s, expected a finite value > 0");
  SensorReadings none = r.data.readings;
  none.tam.clear();
  expect_invalid([&] { (void)search_initial_state(none, r.settings, 100.0, r.settings.search); },
                 "search_initial_state: no reading of a used bearing sensor in [0, 100] s, expected at least one");
  // The estimators check the search's tuning before any work.
  const auto rejects = [&](auto change, const std::string& message) {
    EstimatorSettings s = r.settings;
    change(s);
    expect_invalid([&] { (void)SplineEstimator(4).estimate(r.data.readings, s); }, message);
  };
  rejects([](EstimatorSettings& s) { s.search.attitude_starts = 0; },
          "spline estimator: search.attitude_starts = 0, expected an integer >= 1");
  rejects([](EstimatorSettings& s) { s.search.first_window = -1.0; },
          "spline estimator: search.first_window = -1 s, expected a finite value > 0");
  rejects([](EstimatorSettings& s) { s.search.prune_threshold = NAN; },
          "spline estimator: search.prune_threshold = nan, expected a finite value >= 0");
  rejects([](EstimatorSettings& s) { s.search.rate_prior_sigmas = -1.0; },
          "spline estimator: search.rate_prior_sigmas = -1, expected a finite value >= 0");
  rejects([](EstimatorSettings& s) { s.search.final_iterations = 0; },
          "spline estimator: search.final_iterations = 0, expected an integer >= 1");
  rejects([](EstimatorSettings& s) { s.prior_rate_sigma = 0.0; },
          "spline estimator: prior_rate_sigma = 0 rad/s, expected a finite value > 0");
}

}  // namespace
}  // namespace ctopt::spacecraft
