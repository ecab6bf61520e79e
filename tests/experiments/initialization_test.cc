// The batch estimators' initialization (ctopt/spacecraft/initial_state_search.hpp) through the
// experiment harness, on configurations that no preset uses: one bearing sensor, where the
// attitude about the bearing is carried by the dynamics model or by the gyro with an unknown large
// bias. Each ensemble counts the seeds whose estimate converged more than 1 deg off the truth ("wrong
// minima"): with the initialization of Section IV.E (the constant start at the prior mean, the gyro
// integration from the prior) these configurations had 4 of 12 and 5 of 10 such seeds.
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/experiments/spacecraft/experiment.hpp"

namespace ctopt::spacecraft {
namespace {

/// Seeds that failed or converged more than `limit_deg` off (MADE).
int wrong_seeds(const EstimatorResults& e, double limit_deg = 1.0) {
  int n = 0;
  for (const std::optional<double>& m : e.made_deg) n += !m || *m > limit_deg;
  return n;
}

TEST(Initialization, TamOnlyDynamicsModelFindsTheRightMinimumOnEverySeed) {
  // TAM only (dynamics model), spl5, prior 75 deg off, T = 0.15 h, seeds 100-111: none of these
  // settings is a preset's. Measured before the search: 4 of 12 seeds 58-121 deg off (mean 32.7
  // deg against the MEKF's 23.5); with it every seed within 0.25 deg (mean 0.068 deg).
  ExperimentConfig c;
  c.sensors = SensorSet{false, false, true};
  c.estimators = {"spl5", "MEKF"};
  c.prior_error_deg = 75.0;
  c.duration = 0.15 * 3600.0;
  c.seeds = 12;
  c.first_seed = 100;
  c.threads = 2;
  const ExperimentResults r = run_experiment(c);
  const EstimatorResults& spline = r.at(0, 0);
  const EstimatorResults& mekf = r.at(0, 1);
  EXPECT_TRUE(spline.failed.empty());
  EXPECT_EQ(wrong_seeds(spline), 0) << "max " << spline.max_deg().value_or(-1.0) << " deg";
  ASSERT_TRUE(spline.mean_deg && mekf.mean_deg);
  EXPECT_LT(*spline.mean_deg, *mekf.mean_deg);
  EXPECT_LT(*spline.mean_deg, 0.2);
}

TEST(Initialization, GyroWithAnUnknownLargeBiasFindsTheRightMinimumOnEverySeed) {
  // Gyro + TAM, a 700 deg/h bias on each axis with a prior that admits it (sigma 700 deg/h), spl3,
  // T = 0.12 h, seeds 200-209. Measured with the gyro integration from the prior mean of Section
  // IV.E: 2 seeds failed and 3 converged 64-130 deg off; with the search every seed within 0.11 deg.
  ExperimentConfig c;
  c.sensors = SensorSet{true, false, true};
  c.estimators = {"spl3"};
  c.initial_bias_deg_per_h = 700.0;
  c.prior_bias_sigma_deg_per_h = 700.0;
  c.duration = 0.12 * 3600.0;
  c.seeds = 10;
  c.first_seed = 200;
  c.threads = 2;
  const ExperimentResults r = run_experiment(c);
  EXPECT_TRUE(r.at(0, 0).failed.empty());
  EXPECT_EQ(wrong_seeds(r.at(0, 0)), 0) << "max " << r.at(0, 0).max_deg().value_or(-1.0) << " deg";
}

}  // namespace
}  // namespace ctopt::spacecraft
