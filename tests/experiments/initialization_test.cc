// The batch estimators' initialization (ctopt/spacecraft/initial_state_search.hpp) through the
// experiment harness, on configurations that no preset uses: one bearing sensor, where the
// attitude about the bearing is carried by the dynamics model or by the gyro with an unknown large
// bias. Each ensemble counts the seeds whose estimate converged more than 1 deg off the truth ("wrong
// minima"): with the initialization of Section IV.E (the constant start at the prior mean, the gyro
// integration from the prior) these configurations had 4 of 12 and 5 of 10 such seeds.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/experiments/spacecraft/experiment.hpp"
#include "ctopt/experiments/spacecraft/presets.hpp"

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
#ifdef CTOPT_SANITIZED
  c.seeds = 4;  // seeds 100-103 under the sanitizers, the same bounds; the claim "every seed" is the Release build's
#else
  c.seeds = 12;
#endif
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
#ifdef CTOPT_SANITIZED
  c.seeds = 4;  // seeds 200-203 under the sanitizers, the same bounds; the claim "every seed" is the Release build's
#else
  c.seeds = 10;
#endif
  c.first_seed = 200;
  c.threads = 2;
  const ExperimentResults r = run_experiment(c);
  EXPECT_TRUE(r.at(0, 0).failed.empty());
  EXPECT_EQ(wrong_seeds(r.at(0, 0)), 0) << "max " << r.at(0, 0).max_deg().value_or(-1.0) << " deg";
}

TEST(Initialization, Fig3BiasPriorSeedsThatDidNotConvergeFromOneHour) {
  // fig3-bias-prior (gyro + TAM, 1000 deg/h bias, bias prior 1000 deg/h): seeds 3 and 18 ended on
  // the iteration limit at every T >= 1 h with the gyro integration of Section IV.E (issue 24); from
  // the search both converge, within 0.01 deg at T = 1 h.
  for (const std::uint64_t seed : {3u, 18u}) {
    ExperimentConfig c = preset_config("fig3-bias-prior");
    c.sweep.reset();
    c.duration = 3600.0;
    c.estimators = {"spl4"};
    c.seeds = 1;
    c.first_seed = seed;
    const ExperimentResults r = run_experiment(c);
    EXPECT_TRUE(r.at(0, 0).failed.empty()) << "seed " << seed << ": " << r.at(0, 0).failures[0];
    EXPECT_EQ(wrong_seeds(r.at(0, 0), 0.05), 0) << "seed " << seed;
  }
}

TEST(Initialization, Fig3DynamicsConvergesOnEverySeedFromHalfAnHour) {
  // fig3-dynamics (TAM only, dynamics model, prior 120 deg off) at T = 0.5 h, the bound for
  // "every seed converged"; measured at 0.75 and 2 h on 10 seeds: max 0.032 and 0.049 deg.
  ExperimentConfig c = preset_config("fig3-dynamics");
  c.sweep.reset();
  c.duration = 1800.0;
  c.estimators = {"spl4", "MEKF"};
#ifdef CTOPT_SANITIZED
  c.seeds = 1;  // seed 0 under the sanitizers, the same bounds; the claim "every seed" is the Release build's
#else
  c.seeds = 3;
#endif
  c.threads = 2;
  const ExperimentResults r = run_experiment(c);
  EXPECT_TRUE(r.at(0, 0).failed.empty());
  EXPECT_EQ(wrong_seeds(r.at(0, 0), 0.05), 0) << "max " << r.at(0, 0).max_deg().value_or(-1.0) << " deg";
  ASSERT_TRUE(r.at(0, 0).mean_deg && r.at(0, 1).mean_deg);
  EXPECT_LT(*r.at(0, 0).mean_deg, *r.at(0, 1).mean_deg);
}

TEST(Convergence, ASlowTailFromAConstantStartIsNotAFailedSeed) {
  // fig14 (gyro + TAM, constant start at the prior 120 deg off), spl10, seed 4: with 100 iterations
  // the solve ended on MAX_ITERATIONS already at spl8's accuracy and the seed counted as failed
  // (issue 24); it converges on FUNCTION_TOLERANCE after about 120 iterations with the same MADE.
  ExperimentConfig c = preset_config("fig14");
#ifdef CTOPT_SANITIZED
  // spl10 only under the sanitizers (the solve that used to hit the iteration limit); its MADE
  // against spl8's is checked in the Release build.
  c.estimators = {"spl10"};
#else
  c.estimators = {"spl8", "spl10"};
#endif
  c.seeds = 1;
  c.first_seed = 4;
  c.threads = 2;
  const ExperimentResults r = run_experiment(c);
  const EstimatorResults& spl10 = r.at(0, c.estimators.size() - 1);
  ASSERT_TRUE(spl10.failed.empty()) << spl10.failures[0];
  EXPECT_GT(spl10.iterations[0], 100);
  ASSERT_TRUE(spl10.made_deg[0]);
  if (c.estimators.size() == 2) {
    ASSERT_TRUE(r.at(0, 0).made_deg[0]);
    EXPECT_NEAR(*spl10.made_deg[0], *r.at(0, 0).made_deg[0], 1e-3);
  }
}

TEST(Convergence, ASlowTailOnKnotsAtTheSensorPeriodIsNotAFailedSeed) {
  // fig15-gyro's spl9 on 1 s knots (the sensor period; gyro + sun + TAM, 0.2 h), seed 15: the weakly
  // determined end segments crawl (docs/SPACECRAFT.md, "The fig15-gyro tail at 1 s knots"), and
  // the solve meets the function tolerance after about 220 iterations; with the former cap of 200
  // the seed counted as failed (issue 24: 10 of 20 seeds of this row).
  ExperimentConfig c = preset_config("fig15-gyro");
  c.sweep.reset();
  c.knot_spacing = 1.0;
  c.estimators = {"spl9"};
  c.seeds = 1;
  c.first_seed = 15;
  const ExperimentResults r = run_experiment(c);
  const EstimatorResults& spl9 = r.at(0, 0);
  ASSERT_TRUE(spl9.failed.empty()) << spl9.failures[0];
  EXPECT_GT(spl9.iterations[0], 200);
  ASSERT_TRUE(spl9.made_deg[0]);
  EXPECT_LT(*spl9.made_deg[0], 0.05);
}

}  // namespace
}  // namespace ctopt::spacecraft
