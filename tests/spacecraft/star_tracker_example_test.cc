// The worked example of docs/SPACECRAFT.md: a third problem variant written from the same pieces —
// a star tracker that measures the whole attitude, added to the gyro-based problem.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/spacecraft/initialization.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/random.hpp"
#include "ctopt/spacecraft/residuals.hpp"
#include "ctopt/spacecraft/simulation.hpp"
#include "ctopt/spacecraft/spline_problem.hpp"
#include "ctopt/spacecraft/trajectory.hpp"

namespace ctopt::spacecraft {
namespace {

/// e = 2 log(q̃ q(t)⁻¹): the rotation vector between a star-tracker attitude q̃ (q_BI, C_SB = 1)
/// and the spline at its time, in the left chart like the attitude prior.
template <int O>
auto star_tracker_error(const expr::GroupSplineVariables<S3, O>& q, double t, const S3& measured) {
  return 2.0 * expr::log(expr::constant(measured, "q_st") * expr::inverse(q.value(t)));
}

/// MADE(100 s) of the gyro + TAM estimate of seed 3, with or without a star tracker every 10 s.
double estimate_with_star_tracker(bool use_star_tracker) {
  SimulationConfig config;
  config.duration = 300.0;
  const SimulatedData data = simulate(config, 3);
  EstimatorSettings s;
  s.sensors = {true, false, true};  // gyro + TAM
  s.noise = data.noise;
  s.prior_attitude_mean = data.prior_attitude_mean;

  // Initialization as the estimator does it for gyro + one bearing sensor (one sub-batch).
  const AttitudeSequence init = integrate_gyro(data.readings.gyro, 0.0, config.duration, s.prior_attitude_mean,
                                               s.prior_bias_mean);
  constexpr int O = 4;
  SplineAttitudeProblem<O> problem(data.readings, s, {config.duration, 2.0}, init.times, init.attitudes);
  SolverOptions options;
  options.max_iterations = 100;
  EXPECT_TRUE(problem.solve(options).converged());  // the gyro + TAM estimate

  if (use_star_tracker) {
    // Star tracker readings: the truth with 20 arcsec (1e-4 rad) of noise per axis, every 10 s.
    const double sigma = 1e-4;
    Random rng(3, RandomStream::kPriorMeanAxis);
    const LieSpline<S3, O> current = problem.attitude();
    for (const TruthSample& truth : data.truth) {
      if (std::fmod(truth.t, 10.0) > 1e-9) continue;
      S3 measured = S3::exp(0.5 * sigma * rng.normal3()) * truth.attitude;
      // q and −q are one rotation: take the sign that matches the current estimate (log is smooth there).
      if ((measured * current.value(truth.t).inverse()).w() < 0.0) measured = S3::from_coeffs(-measured.coeffs());
      problem.registry().add(problem.problem(),
                             expr::make_residual_block(star_tracker_error(problem.attitude_variables(), truth.t, measured),
                                                       Eigen::MatrixXd::Identity(3, 3) / sigma));
    }
    EXPECT_TRUE(problem.solve(options).converged());
  }
  const SplineTrajectory estimate(AnySpline<S3>(problem.attitude()));
  return made(data.truth, estimate, config.duration, 100.0);
}

TEST(StarTrackerExample, AThirdVariantFromTheSamePieces) {
  const double without = estimate_with_star_tracker(false);
  const double with = estimate_with_star_tracker(true);
  // A 20-arcsec star tracker every 10 s dominates the TAM (about 0.1° per reading).
  EXPECT_LT(with, 5e-3);
  EXPECT_LT(with, 0.5 * without) << "without " << without << ", with " << with;
}

}  // namespace
}  // namespace ctopt::spacecraft
