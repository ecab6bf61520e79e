// The baselines (splVan: ctopt/spacecraft/vandersteen_estimator.hpp; MEKF: ctopt/spacecraft/mekf.hpp)
// run through the experiment harness (ctopt/experiments/spacecraft/experiment.hpp):
//   * the paper's default configuration: splVan as good as spl2 on every seed; the MEKF converges on
//     every seed and every spline is at least as accurate (Fig. 5 at noise factor 1);
//   * the thruster at full power hurts splVan more than spl2 (Fig. 6);
//   * the experiment's checks of a baseline's needs before any work (splVan's gyro and knots, the
//     MEKF's knot-free configuration).
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/experiments/spacecraft/experiment.hpp"
#include "ctopt/experiments/spacecraft/presets.hpp"

namespace ctopt::spacecraft {
namespace {

using test_support::expect_invalid;

#if defined(CTOPT_SANITIZED)
constexpr int kSplVanSeeds = 1;  // the sanitizer build checks memory on one seed; Release makes the claims
constexpr int kMekfSeeds = 2;
#else
constexpr int kSplVanSeeds = 3;
constexpr int kMekfSeeds = 10;
#endif

/// MADE(100 s) per seed (kSplVanSeeds seeds from 0) of each of `names` on `config`; every seed must converge.
std::vector<std::vector<double>> made_per_seed(ExperimentConfig config, const std::vector<std::string>& names) {
  config.estimators = names;
  config.seeds = kSplVanSeeds;
  const ExperimentResults res = run_experiment(config);
  std::vector<std::vector<double>> out;
  for (const EstimatorResults& e : res.estimators) {
    EXPECT_TRUE(e.failed.empty()) << e.estimator << " failed on " << e.failed.size() << " seeds";
    std::vector<double>& v = out.emplace_back();
    for (const std::optional<double>& m : e.made_deg) v.push_back(m.value_or(1e9));
  }
  return out;
}

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

TEST(SplVanExperiment, DefaultConfigurationAsGoodAsSpl2) {
  // Paper, Section V: at the default settings splVan and the linear B-spline are about equal. Here
  // they agree within 1 % on every one of seeds 0-19 (mean MADE(100 s) 0.0128 deg for both).
  const std::vector<std::vector<double>> m = made_per_seed(preset_config("default"), {"splVan", "spl2"});
  for (std::size_t k = 0; k < m[0].size(); ++k) {
    std::printf("  default seed %zu: MADE splVan %.5f deg, spl2 %.5f deg\n", k, m[0][k], m[1][k]);
    EXPECT_LT(m[0][k], 0.03) << "seed " << k;
    EXPECT_NEAR(m[0][k] / m[1][k], 1.0, 0.05) << "seed " << k;
  }
}

TEST(SplVanExperiment, ThrusterHurtsSplVanMoreThanSpl2) {
  // Fig. 6: with the thruster at 100 % power only the MEKF and splVan are noticeably affected. Over
  // seeds 0-19 the mean MADE(100 s) is 0.0169 deg for splVan and 0.0118 deg for spl2 (1.44 x; per
  // seed 0.85 ... 2.3 x); over seeds 0-2, 1.65 x.
  ExperimentConfig config = preset_config("default");
  config.thruster_factor = 1.0;
  const std::vector<std::vector<double>> m = made_per_seed(config, {"splVan", "spl2"});
  for (std::size_t k = 0; k < m[0].size(); ++k)
    std::printf("  thruster seed %zu: MADE splVan %.5f deg, spl2 %.5f deg\n", k, m[0][k], m[1][k]);
  if (kSplVanSeeds >= 3) {  // one seed (the sanitizer build) is too few: seed 0 alone gives 1.07 x
    EXPECT_GT(mean(m[0]), 1.25 * mean(m[1])) << "splVan " << mean(m[0]) << " spl2 " << mean(m[1]);
  }
}

TEST(SplVanExperiment, WithoutTheGyroscopeIsRejectedBeforeAnyWork) {
  // ctopt attitude --sensors sun,tam --estimators splVan
  ExperimentConfig config = preset_config("default");
  config.sensors = {false, true, true};
  config.estimators = {"spl4", "splVan"};
  expect_invalid([&] { validate_experiment(config); }, "--estimators 'splVan': splVan needs the gyroscope");
  config.estimators = {"spl4"};
  EXPECT_NO_THROW(validate_experiment(config));
}

TEST(SplVanExperiment, KnotsAreTheSensorTimes) {
  ExperimentConfig config = preset_config("default");
  config.estimators = {"splVan"};
  EXPECT_EQ(effective_knot_spacing(config, *make_estimator("splVan")), config.sensor_period);
  EXPECT_NO_THROW(validate_experiment(config));
  config.knot_spacing = 0.5;
  expect_invalid([&] { validate_experiment(config); },
                 "--estimators 'splVan': splVan: knot spacing 0.5 s, expected the sensor period 1 s");
}

TEST(MekfExperiment, DefaultConfigurationEverySplineIsAtLeastAsAccurate) {
  // The paper's default configuration (prior 120 deg off, gyro + sun + TAM at 1 s, T = 0.2 h): the
  // MEKF converges on every seed but recovers slowly from the prior (its error falls roughly as
  // 1/t after the first updates collapse P while the error is still large); the splines reach the
  // sensors' limit (tests/spacecraft/accuracy_test.cc). Measured over seeds 0-9: MEKF 0.716 deg
  // (std 0.715), spl2/spl4/spl6 0.0115 deg.
  ExperimentConfig config = preset_config("default");
  config.estimators = {"MEKF", "spl2", "spl4", "spl6"};
  config.seeds = kMekfSeeds;
  config.threads = 2;  // the results do not depend on it
  const ExperimentResults r = run_experiment(config);
  ASSERT_EQ(r.estimators.size(), 4u);
  const EstimatorResults& mekf = r.estimators[0];
  EXPECT_TRUE(mekf.failed.empty()) << mekf.failures.front();
  ASSERT_TRUE(mekf.mean_deg);
  for (std::size_t k = 1; k < r.estimators.size(); ++k) {
    const EstimatorResults& spline = r.estimators[k];
    ASSERT_TRUE(spline.mean_deg) << spline.estimator;
    EXPECT_LE(*spline.mean_deg, *mekf.mean_deg) << spline.estimator;
  }
}

TEST(MekfExperiment, NeedsNoKnots) {
  ExperimentConfig config;
  config.duration = 10.0;
  config.sensor_period = 10.0;  // the splines' default knot spacing would be 20 s > T
  config.made_window = 10.0;
  config.estimators = {"MEKF"};
  EXPECT_NO_THROW(validate_experiment(config));
  config.estimators = {"MEKF", "spl4"};
  expect_invalid([&] { validate_experiment(config); }, "--knot-spacing (default for spl4: 20 s");
}

}  // namespace
}  // namespace ctopt::spacecraft
