// The posterior attitude covariance of the estimators and its summaries
// (ctopt/spacecraft/attitude_covariance.hpp, uncertainty.hpp).
#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/core/error.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/sampled_trajectory.hpp"
#include "ctopt/spacecraft/simulation.hpp"
#include "ctopt/spacecraft/uncertainty.hpp"

namespace ctopt::spacecraft {
namespace {

using test_support::expect_invalid;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

TEST(UncertaintySampleTimes, BearingTimesInTheWindowThinnedEvenly) {
  SensorReadings r;
  r.duration = 10.0;
  for (int k = 0; k <= 10; ++k) {
    r.sun.push_back({static_cast<double>(k), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX()});
    if (k % 2 == 1) r.tam.push_back({k + 0.5, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY()});
  }
  EXPECT_EQ(uncertainty_sample_times(r, {false, true, false}, 10.0, 4.0, 16), (std::vector<double>{7, 8, 9, 10}));
  EXPECT_EQ(uncertainty_sample_times(r, {false, true, true}, 10.0, 3.0, 16),
            (std::vector<double>{7.5, 8, 9, 9.5, 10}));
  EXPECT_EQ(uncertainty_sample_times(r, {false, true, false}, 10.0, 10.5, 3), (std::vector<double>{0, 5, 10}));
  EXPECT_EQ(uncertainty_sample_times(r, {false, true, false}, 10.0, 4.0, 1), (std::vector<double>{10}));
  EXPECT_TRUE(uncertainty_sample_times(r, {false, true, false}, 9.7, 0.5, 4).empty());  // ]9.2, 9.7]
  expect_invalid([&] { uncertainty_sample_times(r, {false, true, false}, 10.0, 0.0, 4); },
                 "uncertainty window = 0 s, expected a finite value > 0");
  expect_invalid([&] { uncertainty_sample_times(r, {false, true, false}, 10.0, 1.0, 0); },
                 "uncertainty samples = 0, expected at least 1");
}

TEST(AttitudeUncertainty, SigmaWorstAxisInTheInertialFrameAndNees) {
  // A body frame turned 90 deg about z: the body x axis is the inertial y axis.
  const S3 q = S3::exp(Eigen::Vector3d(0.0, 0.0, -0.25 * 3.14159265358979323846));  // q_BI, 90 deg
  ASSERT_NEAR((q.rotation_matrix().transpose() * Eigen::Vector3d::UnitX()).cwiseAbs().y(), 1.0, 1e-12);
  const SampledTrajectory estimate({1.0, 2.0}, {q, q});
  const Eigen::Matrix3d body = Eigen::Vector3d(0.2 * 0.2, 0.01 * 0.01, 0.02 * 0.02).asDiagonal();
  const std::vector<AttitudeCovarianceSample> samples{{1.0, body}, {2.0, body}};
  const AttitudeUncertainty u = summarize_attitude_uncertainty(samples, estimate);
  EXPECT_NEAR(u.sigma_deg, std::sqrt(body.trace()) * kRadToDeg, 1e-9);
  EXPECT_NEAR(u.worst_axis_sigma_deg, 0.2 * kRadToDeg, 1e-9);
  EXPECT_NEAR(u.worst_axis.y(), 1.0, 1e-9);  // body x = inertial y, sign: largest component positive

  // The truth off by a known rotation vector e (body frame): NEES = eᵀ Σ⁻¹ e.
  const Eigen::Vector3d e(0.1, -0.02, 0.01);
  const S3 truth_q = S3::exp(0.5 * e) * q;
  const auto sample = [](double t, const S3& attitude) {
    TruthSample s;
    s.t = t;
    s.attitude = attitude;
    return s;
  };
  const std::vector<TruthSample> truth{sample(0.9, q), sample(1.0, truth_q), sample(2.0 + 5e-7, truth_q)};
  const double expected = e.dot(body.inverse() * e);
  ASSERT_TRUE(attitude_nees(truth, estimate, samples).has_value());
  EXPECT_NEAR(*attitude_nees(truth, estimate, samples), expected, 1e-6 * expected);
  // No sample at a truth time; a covariance that is not positive definite.
  EXPECT_FALSE(attitude_nees(std::vector<TruthSample>{sample(1.5, q)}, estimate, samples).has_value());
  const std::vector<AttitudeCovarianceSample> singular{{1.0, Eigen::Matrix3d::Zero()}};
  EXPECT_FALSE(attitude_nees(truth, estimate, singular).has_value());

  expect_invalid([&] { summarize_attitude_uncertainty({}, estimate); }, "no covariance sample");
  std::vector<AttitudeCovarianceSample> bad = samples;
  bad[1].covariance(0, 0) = std::nan("");
  expect_invalid([&] { summarize_attitude_uncertainty(bad, estimate); }, "the covariance at t = 2 s is not finite");
}

/// A simulated run of the default configuration shortened to T and the settings the experiments
/// make for it, with the covariance over the last `window` s.
struct SimRun {
  SimulatedData data;
  EstimatorSettings settings;
};

SimRun make_uncertainty_run(std::uint64_t seed, SensorSet sensors, double T, double window) {
  SimulationConfig config;
  config.duration = T;
  SimRun r{simulate(config, seed), {}};
  r.settings.sensors = sensors;
  r.settings.noise = r.data.noise;
  r.settings.model = r.data.config.model;
  r.settings.prior_attitude_mean = r.data.prior_attitude_mean;
  r.settings.uncertainty_window = window;
  return r;
}

/// Mean over the sun readings in the window of the inertial sun direction.
Eigen::Vector3d mean_sun(const SensorReadings& readings, double T, double window) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const BearingReading& b : readings.sun)
    if (b.t > T - window) s += b.reference.normalized();
  return s.normalized();
}

TEST(PosteriorCovariance, SplineSigmaMatchesItsErrorOverSeeds) {
  // Default sensors, T = 240 s: the NEES over seeds is near 3 (chi-square with 3 dof per sample)
  // and sigma is the size of the MADE; the covariance is requested at the bearing times.
  const double T = 240.0, window = 60.0;
  double nees_sum = 0.0, sigma_sum = 0.0, made_sum = 0.0;
  const int seeds = 8;
  for (int seed = 0; seed < seeds; ++seed) {
    const SimRun r = make_uncertainty_run(static_cast<std::uint64_t>(seed), {true, true, true}, T, window);
    const EstimateResult e = make_estimator("spl4")->estimate(r.data.readings, r.settings);
    ASSERT_TRUE(e.converged) << e.message;
    ASSERT_EQ(e.attitude_covariance.size(), 16u) << e.covariance_message;
    EXPECT_TRUE(e.covariance_message.empty());
    EXPECT_EQ(e.attitude_covariance.back().t, T);
    for (const AttitudeCovarianceSample& s : e.attitude_covariance) {
      EXPECT_GT(s.t, T - window);
      EXPECT_TRUE(s.covariance.isApprox(s.covariance.transpose()));
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(s.covariance).eigenvalues().minCoeff(), 0.0);
    }
    nees_sum += *attitude_nees(r.data.truth, *e.trajectory, e.attitude_covariance);
    sigma_sum += summarize_attitude_uncertainty(e.attitude_covariance, *e.trajectory).sigma_deg;
    made_sum += made(r.data.truth, *e.trajectory, T, window);
  }
  EXPECT_GT(nees_sum / seeds, 1.5);
  EXPECT_LT(nees_sum / seeds, 6.0);
  // Mean angle of an isotropic Gaussian: 0.92 sqrt(tr); allow the spread of 8 seeds.
  EXPECT_NEAR(made_sum / sigma_sum, 0.92, 0.3);
}

TEST(PosteriorCovariance, GyroAndSunAloneLeaveTheRotationAboutTheSunUndetermined) {
  const double T = 240.0, window = 60.0;
  for (const char* name : {"spl4", "splVan"}) {
    const SimRun r = make_uncertainty_run(1, {true, true, false}, T, window);
    const EstimateResult e = make_estimator(name)->estimate(r.data.readings, r.settings);
    ASSERT_TRUE(e.converged) << e.message;
    ASSERT_FALSE(e.attitude_covariance.empty()) << e.covariance_message;
    const AttitudeUncertainty u = summarize_attitude_uncertainty(e.attitude_covariance, *e.trajectory);
    EXPECT_GT(u.worst_axis_sigma_deg, 10.0) << name;
    const double angle = std::acos(std::min(1.0, std::abs(u.worst_axis.dot(mean_sun(r.data.readings, T, window)))));
    EXPECT_LT(angle * kRadToDeg, 1.0) << name;
    // With the TAM too every axis is determined to well below a degree.
    const SimRun full = make_uncertainty_run(1, {true, true, true}, T, window);
    const EstimateResult f = make_estimator(name)->estimate(full.data.readings, full.settings);
    ASSERT_FALSE(f.attitude_covariance.empty()) << f.covariance_message;
    EXPECT_LT(summarize_attitude_uncertainty(f.attitude_covariance, *f.trajectory).worst_axis_sigma_deg, 0.1) << name;
  }
}

TEST(PosteriorCovariance, MekfReportsItsOwnCovarianceAtTheSampleTimes) {
  const double T = 240.0, window = 60.0;
  SimRun r = make_uncertainty_run(2, {true, true, true}, T, window);
  r.settings.uncertainty_samples = 5;
  const EstimateResult e = make_estimator("MEKF")->estimate(r.data.readings, r.settings);
  ASSERT_TRUE(e.converged) << e.message;
  ASSERT_EQ(e.attitude_covariance.size(), 5u) << e.covariance_message;
  EXPECT_EQ(e.attitude_covariance.front().t, 181.0);
  EXPECT_EQ(e.attitude_covariance.back().t, T);
  // The a-posteriori P_δθ after a sun and a TAM update is at the sensor level (σ about 0.01 deg),
  // not the prior's 180 deg.
  const AttitudeUncertainty u = summarize_attitude_uncertainty(e.attitude_covariance, *e.trajectory);
  EXPECT_LT(u.worst_axis_sigma_deg, 0.1);
  EXPECT_GT(u.sigma_deg, 1e-4);
  // Not requested: nothing; a bad window is a configuration error.
  r.settings.uncertainty_window = 0.0;
  EXPECT_TRUE(make_estimator("MEKF")->estimate(r.data.readings, r.settings).attitude_covariance.empty());
  r.settings.uncertainty_window = -1.0;
  expect_invalid([&] { make_estimator("MEKF")->estimate(r.data.readings, r.settings); },
                 "MEKF: uncertainty_window = -1 s");
  expect_invalid([&] { make_estimator("spl4")->estimate(r.data.readings, r.settings); },
                 "spline estimator: uncertainty_window = -1 s, expected a finite value >= 0");
}

}  // namespace
}  // namespace ctopt::spacecraft
