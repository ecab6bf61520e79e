// Accuracy of the spline estimators on the simulated spacecraft, the paper's default configuration
// (Section IV.E: T = 0.2 h, gyro + sun + TAM at 1 s, prior 120° off, initial bias 0), 10 seeds.
//
// How accurate can an estimate be here? The Cramér–Rao bound of this very problem (the inverse
// Gauss–Newton Hessian at the solution, which is the posterior covariance for Gaussian noise) puts
// the RMS rotation error of the attitude in the middle of the interval at about 0.013° (sun 5 mrad
// and TAM 50 nT ≈ 1.7 mrad per reading, 721 readings each; the rotation about the slowly turning
// field direction is seen by the sun sensor only). MADE(100 s) is a mean of such errors, so a
// threshold of 0.01° on every seed cannot be met by any estimator on this data; the paper's
// "limiting accuracy near 5e-3°" is for T = 2 h (Fig. 3). We test instead that
//   * the estimator is efficient: its actual errors are distributed as its covariance says (the
//     mean normalized estimation error squared over 10 seeds is that of a χ²₃ variable, 3);
//   * spl2, spl4 and spl6 reach MADE(100 s) < 0.03° on every seed (about 2.4× the bound's RMS)
//     with a mean over the seeds below 0.015°;
//   * the dynamics-based spl6 on sun + TAM converges from the 120° prior to below 0.05° on every seed.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include <gtest/gtest.h>

#include "ctopt/solver/covariance.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/initialization.hpp"
#include "ctopt/spacecraft/spline_problem.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/simulation.hpp"

namespace ctopt::spacecraft {
namespace {

#if defined(CTOPT_SANITIZED)
// The sanitizer build checks memory and undefined behaviour on one seed, with the same bounds (each
// estimate takes about 7 s there; ten seeds would take minutes); the accuracy claims over seeds are
// made by the Release build's ten.
constexpr int kSeeds = 1;
#else
constexpr int kSeeds = 10;
#endif

/// MADE(100 s) of `estimator` with `sensors` on the default simulation of `seed`; fails the test
/// (and returns a large value) if the estimate does not converge.
double default_made(std::uint64_t seed, const std::string& estimator, SensorSet sensors) {
  const SimulationConfig config;  // the defaults are the paper's default configuration
  const SimulatedData data = simulate(config, seed);
  EstimatorSettings s;
  s.sensors = sensors;
  s.noise = data.noise;
  s.model = data.config.model;
  s.prior_attitude_mean = data.prior_attitude_mean;
  const EstimateResult r = make_estimator(estimator)->estimate(data.readings, s);
  EXPECT_TRUE(r.converged) << estimator << " seed " << seed << ": " << r.message;
  if (!r.converged) return 1e9;
  return made(data.truth, *r.trajectory, config.duration, 100.0);
}

TEST(SpacecraftAccuracy, DefaultConfigurationGyroBasedSplinesNearTheBound) {
  const SimulationConfig defaults;
  ASSERT_EQ(defaults.duration, 720.0);
  ASSERT_EQ(defaults.sensor_period, 1.0);
  ASSERT_NEAR(defaults.prior_error * 180.0 / 3.14159265358979323846, 120.0, 1e-12);
  ASSERT_EQ(defaults.initial_bias, 0.0);
  std::map<std::string, double> sum;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    for (const char* estimator : {"spl2", "spl4", "spl6"}) {
      const double error = default_made(seed, estimator, {true, true, true});
      EXPECT_LT(error, 0.03) << estimator << " seed " << seed;
      sum[estimator] += error / kSeeds;
      EXPECT_GT(error, 1e-4) << estimator << " seed " << seed << ": better than the sensors allow?";
    }
  }
  for (const auto& [estimator, mean] : sum) EXPECT_LT(mean, 0.015) << estimator;
}

TEST(SpacecraftAccuracy, ErrorsAreDistributedAsTheEstimatedCovariance) {
  // NEES = eᵀ P⁻¹ e at t = 360 s for spl4, e the left-chart error log(q_true q̂⁻¹) (S3 tangent
  // coordinates) and P = J C Jᵀ, C the joint covariance of the 4 active vertices, J the Jacobians of
  // q(t) with respect to them.
  double nees = 0.0;
  const int seeds = kSeeds;
  for (int seed = 0; seed < seeds; ++seed) {
    const SimulationConfig config;
    const SimulatedData data = simulate(config, static_cast<std::uint64_t>(seed));
    EstimatorSettings s;
    s.noise = data.noise;
    s.model = data.config.model;
    s.prior_attitude_mean = data.prior_attitude_mean;
    const AttitudeSequence init = qmethod_sequence(data.readings, data.noise, config.duration);
    SplineAttitudeProblem<4> p(data.readings, s, {config.duration, 2.0}, init.times, init.attitudes);
    SolverOptions options;
    options.damping = Damping::kIdentity;  // as SplineEstimator solves
    ASSERT_TRUE(p.solve(options).converged());
    const double t = 360.0;
    const auto lin = expr::linearize(p.attitude_variables().value(t));
    std::vector<ParameterBlockId> ids;
    for (const expr::VariableSlot& v : lin.variables) ids.push_back(p.registry().block_for(p.problem(), v));
    const Covariance c = compute_covariance(p.problem(), ids);
    Eigen::MatrixXd J(3, 3 * static_cast<Eigen::Index>(ids.size()));
    for (std::size_t i = 0; i < ids.size(); ++i) J.middleCols(3 * static_cast<Eigen::Index>(i), 3) = lin.jacobians[i];
    const Eigen::Matrix3d P = J * c.joint() * J.transpose();
    const TruthSample& truth = data.truth[3600];
    ASSERT_EQ(truth.t, t);
    S3 d = truth.attitude * lin.value.inverse();
    if (d.w() < 0.0) d = S3::from_coeffs(-d.coeffs());  // q and −q are the same rotation
    const Eigen::Vector3d e = d.log();
    nees += e.dot(P.ldlt().solve(e)) / seeds;
  }
  // 10 samples of χ²₃: mean 3, standard deviation of the mean √(6/10) ≈ 0.77.
  if (seeds == 10) {
    EXPECT_GT(nees, 0.9);
    EXPECT_LT(nees, 6.5);
  }
}

TEST(SpacecraftAccuracy, DynamicsBasedSpl6OnSunAndTamBelowFiveHundredthsDegree) {
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    const double error = default_made(seed, "spl6", {false, true, true});
    EXPECT_LT(error, 0.05) << "seed " << seed;
  }
}

}  // namespace
}  // namespace ctopt::spacecraft
