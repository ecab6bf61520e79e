// Tests of sweeps, shards and merging (ctopt/experiments/spacecraft/sweep.hpp, experiment.hpp, merge.hpp,
// presets.hpp): thinning, the points of a sweep, the seeds of a shard, the runner over (value,
// seed) with fake estimators whose MADE is known, the JSON of a sweep, merged shards equal to one
// run, every merge error, and every preset running shortened with the real spline estimators (the
// MEKF and splVan of the presets replaced by spl4 through the factory).
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "common/json_test_support.hpp"
#include "ctopt/core/error.hpp"
#include "ctopt/core/json.hpp"
#include "ctopt/experiments/spacecraft/experiment.hpp"
#include "ctopt/experiments/spacecraft/merge.hpp"
#include "ctopt/experiments/spacecraft/presets.hpp"
#include "ctopt/experiments/spacecraft/results.hpp"
#include "ctopt/experiments/spacecraft/sweep.hpp"
#include "ctopt/spacecraft/metric.hpp"

namespace ctopt::spacecraft {
namespace {

using test_support::expect_invalid;

// ---- fake estimators over the points of a sweep -----------------------------------------------

/// The simulated data of every (point, seed) of a configuration, found again from the readings.
class SweepBook {
 public:
  explicit SweepBook(const ExperimentConfig& config) {
    for (std::size_t p = 0; p < num_points(config); ++p)
      for (std::uint64_t seed : shard_seeds(config))
        runs_.push_back(simulate(simulation_config(point_config(config, p)), seed));
  }
  const SimulatedData& find(const SensorReadings& r) const {
    for (const SimulatedData& d : runs_)
      if (d.readings.tam.size() == r.tam.size() && d.readings.tam.front().measured == r.tam.front().measured &&
          d.readings.tam.back().measured == r.tam.back().measured)
        return d;
    throw std::logic_error("SweepBook: readings of an unknown run");
  }

 private:
  std::vector<SimulatedData> runs_;
};

/// The truth rotated by a fixed angle (at the nearest truth sample).
class RotatedTruth final : public AttitudeTrajectory {
 public:
  RotatedTruth(std::vector<TruthSample> truth, double angle_deg)
      : truth_(std::move(truth)),
        rotation_(S3::exp(Eigen::Vector3d(2.0, 1.0, -2.0).normalized() * (0.5 * angle_deg * kDegree))) {}
  double t_begin() const override { return truth_.front().t; }
  double t_end() const override { return truth_.back().t; }
  S3 attitude(double t) const override {
    const double period = truth_[1].t - truth_[0].t;
    const long k = std::clamp<long>(std::lround(t / period), 0, static_cast<long>(truth_.size()) - 1);
    return rotation_ * truth_[static_cast<std::size_t>(k)].attitude;
  }

 private:
  std::vector<TruthSample> truth_;
  S3 rotation_;
};

/// What the fakes saw: per (seed, estimator, knot spacing, noise factor) the readings and truth.
struct Seen {
  std::mutex mutex;
  std::map<std::uint64_t, std::vector<SensorReadings>> readings;  // per seed, in call order
  int calls = 0;
};

/// Fake estimators, each converged with 5 iterations in 0.25 s, estimating the truth rotated by:
///   rotA      A deg
///   spacing   the knot spacing in deg (so MADE = the knot spacing it was given)
///   noise     the noise factor in deg (its sun-sensor σ over the paper's)
///   prior     the angle of the prior mean from the true q(0) (= the prior error)
///   flaky     1 deg, but not converged on odd seeds
class FakeEstimator final : public Estimator {
 public:
  FakeEstimator(std::string name, const SweepBook& book, Seen& seen)
      : name_(std::move(name)), book_(book), seen_(seen) {}
  std::string name() const override { return name_; }
  std::optional<double> knot_spacing(const EstimatorSettings& settings, double sensor_period) const override {
    return settings.knot_spacing > 0.0 ? settings.knot_spacing : 2.0 * sensor_period;  // a spline's default
  }
  EstimateResult estimate(const SensorReadings& readings, const EstimatorSettings& settings) const override {
    const SimulatedData& data = book_.find(readings);
    {
      const std::lock_guard lock(seen_.mutex);
      if (name_ == "rot1") seen_.readings[data.seed].push_back(readings);
      ++seen_.calls;
    }
    double angle = 1.0;
    if (name_.rfind("rot", 0) == 0) angle = std::stod(name_.substr(3));
    if (name_ == "spacing") angle = settings.knot_spacing;
    if (name_ == "noise") angle = settings.noise.sun / SensorNoise::paper(1.0).sun;
    if (name_ == "prior") angle = angular_distance_deg(settings.prior_attitude_mean, data.truth.front().attitude);
    EstimateResult r;
    r.iterations = 5;
    r.solve_seconds = 0.25;
    r.converged = !(name_ == "flaky" && data.seed % 2 == 1);
    if (!r.converged) r.message = "fake: no convergence";
    r.trajectory = std::make_shared<RotatedTruth>(data.truth, angle);
    return r;
  }

 private:
  std::string name_;
  const SweepBook& book_;
  Seen& seen_;
};

struct Fakes {
  explicit Fakes(const ExperimentConfig& config) : book(config) {}
  EstimatorFactory factory() {
    return [this](std::string_view name) -> std::unique_ptr<Estimator> {
      return std::make_unique<FakeEstimator>(std::string(name), book, seen);
    };
  }
  SweepBook book;
  Seen seen;
};

/// A factory accepting any name (for the configuration checks; its estimators are never run).
EstimatorFactory any_name() {
  return [](std::string_view) -> std::unique_ptr<Estimator> {
    struct Null final : Estimator {
      std::string name() const override { return "null"; }
    std::optional<double> knot_spacing(const EstimatorSettings& settings, double sensor_period) const override {
      return settings.knot_spacing > 0.0 ? settings.knot_spacing : 2.0 * sensor_period;  // a spline's default
    }
      EstimateResult estimate(const SensorReadings&, const EstimatorSettings&) const override { return {}; }
    };
    return std::make_unique<Null>();
  };
}

/// T = 20 s, 1 s sensors, MADE(10 s), 3 seeds from 2, a sweep.
ExperimentConfig sweep_config(SweepParameter parameter, std::vector<double> values,
                              std::vector<std::string> estimators) {
  ExperimentConfig c;
  c.duration = 20.0;
  c.made_window = 10.0;
  c.seeds = 3;
  c.first_seed = 2;
  c.estimators = std::move(estimators);
  c.sweep = Sweep{parameter, std::move(values), false};
  return c;
}

// ---- the sweep itself ---------------------------------------------------------------------------

TEST(SweepParameters, NamesLabelsUnitsAndFlags) {
  std::vector<std::string> names;
  for (SweepParameter p : sweep_parameters()) {
    const SweepParameterInfo& info = sweep_parameter_info(p);
    EXPECT_FALSE(info.label.empty());
    EXPECT_FALSE(info.column.empty());
    EXPECT_EQ(info.flag.substr(0, 2), "--");
    EXPECT_EQ(std::count(names.begin(), names.end(), std::string(info.name)), 0);
    names.emplace_back(info.name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"duration_h", "prior_error_deg", "noise_factor", "thruster_factor",
                                             "sensor_period_s", "knot_spacing_s"}));
  EXPECT_EQ(sweep_parameter_info(SweepParameter::kDuration).label, "observation time T [h]");
  EXPECT_EQ(sweep_parameter_info(SweepParameter::kDuration).unit, "h");
  EXPECT_EQ(sweep_parameter_info(SweepParameter::kNoiseFactor).unit, "");
  EXPECT_EQ(sweep_parameter_info(SweepParameter::kSensorPeriod).flag, "--sensor-period");
  EXPECT_EQ(sweep_parameter_info(SweepParameter::kKnotSpacing).flag, "--knot-spacing");
}

TEST(SweepThinning, EvenlySpreadKeepingFirstAndLast) {
  const Sweep seven{SweepParameter::kNoiseFactor, {1, 2, 5, 10, 20, 50, 100}, true};
  EXPECT_EQ(thin_sweep(seven, 2).values, (std::vector<double>{1, 100}));
  EXPECT_EQ(thin_sweep(seven, 3).values, (std::vector<double>{1, 10, 100}));
  EXPECT_EQ(thin_sweep(seven, 4).values, (std::vector<double>{1, 5, 20, 100}));  // indices 0 2 4 6
  EXPECT_EQ(thin_sweep(seven, 7).values, seven.values);
  EXPECT_TRUE(thin_sweep(seven, 3).log_scale);
  EXPECT_EQ(thin_sweep(seven, 3).parameter, SweepParameter::kNoiseFactor);
  std::vector<double> fourteen;
  for (int i = 0; i < 14; ++i) fourteen.push_back(i);
  // round(i * 13 / 4) = 0, 3.25, 6.5, 9.75, 13 -> 0, 3, 7 (halves up), 10, 13
  EXPECT_EQ(thin_sweep(Sweep{SweepParameter::kKnotSpacing, fourteen, false}, 5).values,
            (std::vector<double>{0, 3, 7, 10, 13}));
  expect_invalid([&] { thin_sweep(seven, 1); },
                 "--sweep-points 1: out of range, expected an integer in 2 ... 7 (the sweep over noise_factor has 7 "
                 "values)");
  expect_invalid([&] { thin_sweep(seven, 8); }, "--sweep-points 8: out of range, expected an integer in 2 ... 7");
  expect_invalid([&] { thin_sweep(seven, 0); }, "--sweep-points 0: out of range");
  expect_invalid([&] { thin_sweep(seven, -3); }, "--sweep-points -3: out of range");
}

TEST(SweepPoints, EachParameterSetsItsSettingAndTheDerivedOnesFollow) {
  const struct {
    SweepParameter parameter;
    double value;
    double ExperimentConfig::*member;
    double expected;
  } cases[] = {
      {SweepParameter::kDuration, 0.5, &ExperimentConfig::duration, 1800.0},
      {SweepParameter::kPriorError, 30.0, &ExperimentConfig::prior_error_deg, 30.0},
      {SweepParameter::kNoiseFactor, 5.0, &ExperimentConfig::noise_factor, 5.0},
      {SweepParameter::kThrusterFactor, 0.25, &ExperimentConfig::thruster_factor, 0.25},
      {SweepParameter::kSensorPeriod, 4.0, &ExperimentConfig::sensor_period, 4.0},
      {SweepParameter::kKnotSpacing, 7.5, &ExperimentConfig::knot_spacing, 7.5},
  };
  for (const auto& c : cases) {
    ExperimentConfig config;
    config.sweep = Sweep{c.parameter, {c.value, c.value + 1.0}, false};
    EXPECT_EQ(num_points(config), 2u);
    const ExperimentConfig point = point_config(config, 0);
    EXPECT_EQ(point.*c.member, c.expected) << sweep_parameter_info(c.parameter).name;
    EXPECT_FALSE(point.sweep.has_value());
    EXPECT_EQ(point_value(config, 1), std::optional<double>(c.value + 1.0));
    expect_invalid([&] { point_config(config, 2); }, "point 2 of an experiment with 2 points");
  }
  // Fig. 7: T = 64 x period, MADE(T/8); the cap first bounds T, then the window at T/2.
  ExperimentConfig fig7 = preset_config("fig7");
  EXPECT_EQ(fig7.readings_per_sensor, std::optional<int>(64));
  EXPECT_EQ(fig7.made_window_fraction, std::optional<double>(0.125));
  const ExperimentConfig at4 = point_config(fig7, 2);  // 4 s
  EXPECT_EQ(at4.sensor_period, 4.0);
  EXPECT_EQ(at4.duration, 256.0);
  EXPECT_EQ(at4.made_window, 32.0);
  EXPECT_FALSE(at4.readings_per_sensor.has_value());
  EXPECT_FALSE(at4.made_window_fraction.has_value());
  fig7.test_max_duration = 100.0;
  const ExperimentConfig capped = point_config(fig7, 2);
  EXPECT_EQ(capped.duration, 100.0);
  EXPECT_EQ(capped.made_window, 12.5);  // T/8 < T/2
  EXPECT_EQ(point_config(capped, 0).duration, 100.0);  // applying it again changes nothing
  ExperimentConfig one;  // without a sweep: one point, MADE(100 s) capped at T/2
  one.test_max_duration = 72.0;
  EXPECT_EQ(num_points(one), 1u);
  EXPECT_FALSE(point_value(one, 0).has_value());
  EXPECT_EQ(point_config(one, 0).duration, 72.0);
  EXPECT_EQ(point_config(one, 0).made_window, 36.0);
  // Fig. 12: MADE(T).
  const ExperimentConfig fig12 = preset_config("fig12");
  EXPECT_EQ(point_config(fig12, 0).made_window, 720.0);
  EXPECT_EQ(point_config(fig12, 0).knot_spacing, 720.0 / 115.0);
}

TEST(SweepValidation, BadSweepsShardsAndCapsNameTheSettingAndTheValue) {
  const auto rejects = [](auto change, const std::string& message) {
    ExperimentConfig c = sweep_config(SweepParameter::kNoiseFactor, {1, 2, 4}, {"rot1"});
    change(c);
    expect_invalid([&] { validate_experiment(c, any_name()); }, message);
  };
  rejects([](auto& c) { c.sweep->values.clear(); }, "sweep over noise_factor: no values, expected at least one");
  rejects([](auto& c) { c.sweep->values = {1, 3, 3}; },
          "sweep over noise_factor: value 3 after 3: expected strictly increasing values");
  rejects([](auto& c) { c.sweep->values = {2, 1}; }, "sweep over noise_factor: value 1 after 2");
  rejects([](auto& c) { c.sweep->values = {1, NAN}; }, "sweep over noise_factor: value nan: expected a finite number");
  rejects([](auto& c) { c.sweep->values = {0, 1}; },
          "sweep value noise_factor = 0: --noise-factor 0: out of range, expected a finite number > 0");
  rejects([](auto& c) { c.sweep = Sweep{SweepParameter::kSensorPeriod, {1, 30}, false}; },
          "sweep value sensor_period_s = 30: --sensor-period 30 s: longer than the duration T = 20 s");
  rejects([](auto& c) { c.sweep = Sweep{SweepParameter::kKnotSpacing, {1, 25}, false}; },
          "sweep value knot_spacing_s = 25: --knot-spacing 25 s: longer than the duration T = 20 s");
  rejects([](auto& c) { c.sweep = Sweep{SweepParameter::kPriorError, {0, 190}, false}; },
          "sweep value prior_error_deg = 190: --prior-error 190 deg: out of range");
  rejects([](auto& c) { c.sweep = Sweep{SweepParameter::kDuration, {0.001, 0.002}, false}; },
          "sweep value duration_h = 0.001: --made-window 10 s: longer than the duration T = 3.6 s");
  rejects([](auto& c) { c.shard = Shard{3, 3}; }, "--shard 3/3: out of range, expected K/N with integers 0 <= K < N");
  rejects([](auto& c) { c.shard = Shard{0, 0}; }, "--shard 0/0: out of range");
  rejects([](auto& c) { c.shard = Shard{-1, 2}; }, "--shard -1/2: out of range");
  rejects([](auto& c) { c.shard = Shard{0, 4}; },
          "--shard 0/4: 4 shards of --seeds 3, expected at most one shard per seed (N <= 3)");
  rejects([](auto& c) { c.test_max_duration = 0.0; },
          "--test-max-duration 0 h: out of range, expected a finite number of hours > 0");
  rejects([](auto& c) { c.test_max_duration = INFINITY; }, "--test-max-duration inf h: out of range");
  rejects([](auto& c) { c.readings_per_sensor = 0; }, "readings_per_sensor 0: out of range, expected an integer >= 1");
  rejects([](auto& c) { c.made_window_fraction = 1.5; },
          "made_window_fraction 1.5: out of range, expected a fraction of T in ]0, 1]");
  rejects([](auto& c) { c.made_window_fraction = 0.0; }, "made_window_fraction 0: out of range");
  // A cap that makes a point impossible says so.
  rejects(
      [](auto& c) {
        c.sweep = Sweep{SweepParameter::kKnotSpacing, {1, 15}, false};
        c.test_max_duration = 10.0;
      },
      "sweep value knot_spacing_s = 15: --knot-spacing 15 s: longer than the duration T = 10 s (capped by "
      "--test-max-duration 0.00277778 h)");
}

TEST(SweepShards, SeedSelectionAndParsing) {
  ExperimentConfig c;
  c.seeds = 10;
  c.first_seed = 5;
  EXPECT_EQ(shard_seeds(c), (std::vector<std::uint64_t>{5, 6, 7, 8, 9, 10, 11, 12, 13, 14}));
  c.shard = Shard{0, 3};
  EXPECT_EQ(shard_seeds(c), (std::vector<std::uint64_t>{5, 8, 11, 14}));
  c.shard = Shard{2, 3};
  EXPECT_EQ(shard_seeds(c), (std::vector<std::uint64_t>{7, 10, 13}));
  c.shard = Shard{9, 10};
  EXPECT_EQ(shard_seeds(c), (std::vector<std::uint64_t>{14}));
  // The shards of any count partition the seeds.
  for (int n = 1; n <= 10; ++n) {
    std::vector<std::uint64_t> all;
    for (int k = 0; k < n; ++k) {
      c.shard = Shard{k, n};
      const auto part = shard_seeds(c);
      all.insert(all.end(), part.begin(), part.end());
    }
    std::sort(all.begin(), all.end());
    c.shard.reset();
    EXPECT_EQ(all, shard_seeds(c)) << n;
  }
  EXPECT_EQ(parse_shard("3/8"), (Shard{3, 8}));
  EXPECT_EQ(parse_shard("0/1"), (Shard{0, 1}));
  expect_invalid([] { parse_shard("8/8"); }, "--shard 8/8: out of range, expected K/N with integers 0 <= K < N");
  expect_invalid([] { parse_shard("0/0"); }, "--shard 0/0: out of range");
  expect_invalid([] { parse_shard("3"); }, "--shard '3': not of the form K/N, expected K/N with integers 0 <= K < N");
  for (const char* bad : {"-1/4", "1/-4", "a/4", "1/", "/4", "1/4/2", "1.5/4", " 1/4", ""})
    expect_invalid([&] { parse_shard(bad); }, "--shard '" + std::string(bad) + "': not of the form K/N");
}

// ---- the runner over a sweep ------------------------------------------------------------------

TEST(SweepRunner, ResultsOrderedByValueThenEstimatorWithTheValueApplied) {
  ExperimentConfig c = sweep_config(SweepParameter::kKnotSpacing, {0.5, 2.0, 8.0}, {"spacing", "rot3"});
  Fakes fakes(c);
  std::vector<int> done;
  std::vector<std::pair<std::size_t, std::uint64_t>> order;
  RunHooks hooks;
  hooks.progress = [&](const ExperimentProgress& p) {
    EXPECT_EQ(p.runs_total, 9);  // 3 values x 3 seeds
    done.push_back(p.runs_done);
  };
  hooks.seed_finished = [&](const SeedOutcome& s) {
    order.emplace_back(s.point, s.seed);
    EXPECT_EQ(s.value, c.sweep->values[s.point]);
  };
  c.threads = 3;
  const ExperimentResults r = run_experiment(c, hooks, fakes.factory());
  EXPECT_EQ(r.seeds, (std::vector<std::uint64_t>{2, 3, 4}));
  ASSERT_EQ(r.estimators.size(), 6u);
  const double values[] = {0.5, 2.0, 8.0};
  for (std::size_t p = 0; p < 3; ++p) {
    for (std::size_t k = 0; k < 2; ++k) {
      const EstimatorResults& e = r.estimators[2 * p + k];
      EXPECT_EQ(&e, &r.at(p, k));
      EXPECT_EQ(e.value, std::optional<double>(values[p]));
      EXPECT_EQ(e.estimator, c.estimators[k]);
      EXPECT_EQ(e.knot_spacing, values[p]);
      ASSERT_EQ(e.made_deg.size(), 3u);
      const double expected = k == 0 ? values[p] : 3.0;  // "spacing" estimates the spacing it got
      for (const auto& m : e.made_deg) EXPECT_NEAR(*m, expected, 1e-9);
    }
  }
  expect_invalid([&] { r.at(3, 0); }, "ExperimentResults::at(3, 0): out of range");
  expect_invalid([&] { r.at(0, 2); }, "ExperimentResults::at(0, 2): out of range");
  EXPECT_EQ(done, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(order, (std::vector<std::pair<std::size_t, std::uint64_t>>{
                       {0, 2}, {0, 3}, {0, 4}, {1, 2}, {1, 3}, {1, 4}, {2, 2}, {2, 3}, {2, 4}}));
  EXPECT_EQ(fakes.seen.calls, 18);
}

TEST(SweepRunner, TheSameSeedsGiveTheSameDataWhereTheValueDoesNotChangeTheSimulation) {
  // Prior error: the readings of a seed are identical at every value; the estimate sees the value.
  ExperimentConfig prior = sweep_config(SweepParameter::kPriorError, {0.0, 60.0, 150.0}, {"prior", "rot1"});
  Fakes fakes(prior);
  const ExperimentResults r = run_experiment(prior, {}, fakes.factory());
  for (std::size_t p = 0; p < 3; ++p)
    for (const auto& m : r.at(p, 0).made_deg) EXPECT_NEAR(*m, prior.sweep->values[p], 1e-6);
  for (const auto& [seed, seen] : fakes.seen.readings) {
    ASSERT_EQ(seen.size(), 3u) << seed;
    for (const SensorReadings& x : seen) {
      ASSERT_EQ(x.tam.size(), seen[0].tam.size());
      for (std::size_t i = 0; i < x.tam.size(); ++i) EXPECT_EQ(x.tam[i].measured, seen[0].tam[i].measured);
      for (std::size_t i = 0; i < x.gyro.size(); ++i) EXPECT_EQ(x.gyro[i].rate, seen[0].gyro[i].rate);
    }
  }
  // Noise factor: the same seed's truth at every value, the readings' noise scaled.
  ExperimentConfig noise = sweep_config(SweepParameter::kNoiseFactor, {1.0, 10.0}, {"noise"});
  const SimulatedData a = simulate(simulation_config(point_config(noise, 0)), 3);
  const SimulatedData b = simulate(simulation_config(point_config(noise, 1)), 3);
  ASSERT_EQ(a.truth.size(), b.truth.size());
  for (std::size_t i = 0; i < a.truth.size(); i += 50)
    EXPECT_EQ(a.truth[i].attitude.coeffs(), b.truth[i].attitude.coeffs());
  EXPECT_NE(a.readings.tam[5].measured, b.readings.tam[5].measured);
  Fakes noise_fakes(noise);
  const ExperimentResults rn = run_experiment(noise, {}, noise_fakes.factory());
  EXPECT_NEAR(*rn.at(1, 0).mean_deg, 10.0, 1e-9);  // the estimator saw F = 10
}

TEST(SweepRunner, ResultsAreIdenticalForAnyThreadCountAlsoInAShard) {
  ExperimentConfig c = sweep_config(SweepParameter::kThrusterFactor, {0.0, 0.5}, {"rot2", "flaky"});
  c.seeds = 5;
  c.shard = Shard{1, 2};
  Fakes fakes(c);
  std::vector<std::string> documents;
  for (int threads : {1, 2, 5}) {
    c.threads = threads;
    ExperimentResults r = run_experiment(c, {}, fakes.factory());
    EXPECT_EQ(r.seeds, (std::vector<std::uint64_t>{3, 5}));
    r.config.threads = 1;
    documents.push_back(write_json(experiment_results_json(r)));
  }
  EXPECT_EQ(documents[1], documents[0]);
  EXPECT_EQ(documents[2], documents[0]);
}

TEST(SweepRunner, SeriesHookAddsPerSeedMembers) {
  ExperimentConfig c = sweep_config(SweepParameter::kNoiseFactor, {1.0, 2.0}, {"rot1", "flaky"});
  Fakes fakes(c);
  RunHooks hooks;
  hooks.series = [](const SimulatedData& data, std::string_view name, const EstimateResult& r) {
    SeedSeries s{{"seed_id", JsonValue(static_cast<double>(data.seed))}};
    if (name == "flaky" && !r.converged) s.emplace_back("only_failed", JsonValue("no"));
    return s;
  };
  const ExperimentResults r = run_experiment(c, hooks, fakes.factory());
  const EstimatorResults& flaky = r.at(1, 1);
  ASSERT_EQ(flaky.series.size(), 2u);
  EXPECT_EQ(flaky.series[0].first, "seed_id");
  EXPECT_EQ(write_json(JsonValue(JsonValue::Array(flaky.series[0].second)), -1), "[2,3,4]");
  EXPECT_EQ(flaky.series[1].first, "only_failed");  // seed 3 only: null elsewhere
  EXPECT_EQ(write_json(JsonValue(JsonValue::Array(flaky.series[1].second)), -1), "[null,\"no\",null]");
  const JsonValue doc = experiment_results_json(r);
  const JsonValue& entry = doc.find("results")->as_array()[3];
  EXPECT_EQ(write_json(*entry.find("seed_id"), -1), "[2,3,4]");
  EXPECT_EQ(entry.as_object().back().first, "only_failed");
  // A reserved or repeated name stops the run.
  hooks.series = [](const SimulatedData&, std::string_view, const EstimateResult&) {
    return SeedSeries{{"made_deg", JsonValue(1.0)}};
  };
  expect_invalid([&] { run_experiment(c, hooks, fakes.factory()); },
                 "RunHooks::series: the name 'made_deg' is a member of every results entry, expected another name");
  hooks.series = [](const SimulatedData&, std::string_view, const EstimateResult&) {
    return SeedSeries{{"x", JsonValue(1.0)}, {"x", JsonValue(2.0)}};
  };
  expect_invalid([&] { run_experiment(c, hooks, fakes.factory()); }, "RunHooks::series: the name 'x' is given twice");
}

// ---- JSON and table of a sweep ------------------------------------------------------------------

std::vector<std::string> keys(const JsonValue& object) {
  std::vector<std::string> out;
  for (const auto& [k, v] : object.as_object()) out.push_back(k);
  return out;
}

TEST(SweepResultsJson, ParameterValuesShardAndTheSweptConfigMembersNull) {
  ExperimentConfig c = sweep_config(SweepParameter::kSensorPeriod, {1.0, 2.0}, {"rot1", "rot2"});
  c.preset = "fig7";
  c.readings_per_sensor = 8;  // T = 8 s and 16 s
  c.made_window_fraction = 0.5;
  c.sweep->log_scale = true;
  c.shard = Shard{0, 2};
  Fakes fakes(c);
  const ExperimentResults r = run_experiment(c, {}, fakes.factory());
  const JsonValue doc = parse_json(write_json(experiment_results_json(r)), "sweep.json");
  EXPECT_EQ(keys(doc), (std::vector<std::string>{"preset", "parameter", "config", "shard", "seed_numbers", "results"}));
  EXPECT_EQ(write_json(*doc.find("parameter"), -1),
            "{\"name\":\"sensor_period_s\",\"label\":\"sensor period [s]\",\"unit\":\"s\",\"log_scale\":true,"
            "\"values\":[1,2]}");
  EXPECT_EQ(write_json(*doc.find("shard"), -1), "{\"index\":0,\"count\":2}");
  EXPECT_EQ(write_json(*doc.find("seed_numbers"), -1), "[2,4]");
  const JsonValue& config = *doc.find("config");
  for (const char* key : {"sensor_period_s", "duration_s", "duration_h", "made_window_s", "knot_spacing_s"})
    EXPECT_TRUE(config.find(key)->is_null()) << key;  // differ between the points
  EXPECT_EQ(config.find("readings_per_sensor")->as_number(), 8.0);
  EXPECT_EQ(config.find("made_window_fraction")->as_number(), 0.5);
  EXPECT_EQ(config.find("noise_factor")->as_number(), 1.0);  // the same at every point
  EXPECT_EQ(config.find("seeds")->as_number(), 3.0);          // the whole ensemble
  const JsonValue::Array& results = doc.find("results")->as_array();
  ASSERT_EQ(results.size(), 4u);
  const double values[] = {1, 1, 2, 2};
  const char* names[] = {"rot1", "rot2", "rot1", "rot2"};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(results[i].find("value")->as_number(), values[i]);
    EXPECT_EQ(results[i].find("estimator")->as_string(), names[i]);
    EXPECT_EQ(results[i].find("made_deg")->as_array().size(), 2u);
  }
  // The duration sweep: duration null in config, the values in hours.
  ExperimentConfig t = sweep_config(SweepParameter::kDuration, {0.005, 0.01}, {"rot1"});
  const JsonValue tc = experiment_config_json(t, any_name());
  EXPECT_TRUE(tc.find("duration_h")->is_null());
  EXPECT_EQ(tc.find("made_window_s")->as_number(), 10.0);
}

TEST(SweepResultsTable, AValueColumnAndATitleNamingSweepShardAndCap) {
  ExperimentConfig c = sweep_config(SweepParameter::kNoiseFactor, {1.0, 20.0}, {"rot10", "flaky"});
  c.preset = "fig5";
  c.seeds = 4;
  c.shard = Shard{1, 2};
  c.test_max_duration = 18.0;
  Fakes fakes(c);
  const std::string table = format_results_table(run_experiment(c, {}, fakes.factory()));
  std::vector<std::string> lines;
  for (std::size_t start = 0, end; (end = table.find('\n', start)) != std::string::npos; start = end + 1)
    lines.push_back(table.substr(start, end - start));
  ASSERT_EQ(lines.size(), 6u) << table;
  EXPECT_EQ(lines[0],
            "MADE(9 s) in deg over 2 seeds (shard 1/2 of the seeds 2 ... 5); T = 0.005 h, sensors gyro,sun,tam every "
            "1 s, preset fig5; sweep over noise factor F on every sensor sigma, 2 values; T capped at 0.005 h and the "
            "MADE window at T/2 (--test-max-duration)");
  EXPECT_EQ(lines[1].rfind("noise factor  estimator  MADE mean deg", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("           1  rot10 ", 0), 0u) << lines[2];
  EXPECT_EQ(lines[5].rfind("          20  flaky ", 0), 0u) << lines[5];
  EXPECT_NE(lines[5].find("2 (seeds 3, 5)"), std::string::npos) << lines[5];
  for (std::size_t i = 2; i < lines.size(); ++i) EXPECT_EQ(lines[i].size(), lines[1].size()) << lines[i];
  // Derived settings in the title: T = readings x period, MADE(T/8), the period swept.
  ExperimentConfig p = sweep_config(SweepParameter::kSensorPeriod, {1.0, 2.0}, {"rot1"});
  p.readings_per_sensor = 8;
  p.made_window_fraction = 0.125;
  p.seeds = 1;
  Fakes pf(p);
  const std::string derived = format_results_table(run_experiment(p, {}, pf.factory()));
  EXPECT_EQ(derived.substr(0, derived.find('\n')),
            "MADE(T/8) in deg over 1 seed (2); T = 8 x sensor period, sensors gyro,sun,tam, period swept; sweep over "
            "sensor period [s], 2 values");
}

// ---- merge ------------------------------------------------------------------------------------

using test_support::without_timing;

/// A small sweep with failures and a series: 3 values x 2 estimators x 7 seeds, T = 10 s.
ExperimentConfig merge_config() {
  ExperimentConfig c = sweep_config(SweepParameter::kNoiseFactor, {1.0, 3.0, 9.0}, {"noise", "flaky"});
  c.seeds = 7;
  c.preset = "fig5";
  c.duration = 10.0;  // short simulations: every split below runs its shards
  c.made_window = 5.0;
  return c;
}

RunHooks series_hooks() {
  RunHooks hooks;
  hooks.series = [](const SimulatedData& data, std::string_view, const EstimateResult&) {
    return SeedSeries{{"seed_id", JsonValue(static_cast<double>(data.seed))}};
  };
  return hooks;
}

/// The results documents of the given shards of merge_config (threads = index + 1), each run once.
std::vector<ResultsFile> shard_files(const std::vector<Shard>& shards) {
  static std::map<std::pair<int, int>, ResultsFile> cache;
  std::vector<ResultsFile> files;
  for (const Shard& s : shards) {
    auto it = cache.find({s.index, s.count});
    if (it == cache.end()) {
      ExperimentConfig c = merge_config();
      c.shard = s;
      c.threads = s.index + 1;
      Fakes fakes(c);
      const JsonValue doc = experiment_results_json(run_experiment(c, series_hooks(), fakes.factory()));
      it = cache
               .emplace(std::pair{s.index, s.count},
                        ResultsFile{"shard" + std::to_string(s.index) + "of" + std::to_string(s.count) + ".json",
                                    parse_json(write_json(doc), "shard")})  // as read back from a file
               .first;
    }
    files.push_back(it->second);
  }
  return files;
}

TEST(Merge, ShardsMergeIntoTheDocumentOfOneRun) {
  ExperimentConfig c = merge_config();
  Fakes fakes(c);
  const ExperimentResults run = run_experiment(c, series_hooks(), fakes.factory());
  const JsonValue one = parse_json(write_json(experiment_results_json(run)), "one");
  const std::vector<std::vector<Shard>> splits{
      {{0, 2}, {1, 2}}, {{2, 3}, {0, 3}, {1, 3}}, {{0, 2}, {1, 4}, {3, 4}}, {{0, 1}}};
  for (const auto& split : splits) {
    const JsonValue merged = merge_results(shard_files(split));
    EXPECT_EQ(without_timing(merged), without_timing(one)) << write_json(merged);
    // Here (fake estimators, 0.25 s each) even the timing agrees; threads is the first file's.
    EXPECT_EQ(merged.find("config")->find("threads")->as_number(), split[0].index + 1);
    EXPECT_TRUE(merged.find("shard")->is_null());
    EXPECT_EQ(write_json(*merged.find("seed_numbers"), -1), "[2,3,4,5,6,7,8]");
    EXPECT_EQ(write_json(*merged.find("results")->as_array()[1].find("failed"), -1), "[3,5,7]");
  }
}

/// The files of shards 0/2 and 1/2, the second changed by `change`.
std::vector<ResultsFile> changed_pair(const std::function<void(JsonValue::Object&)>& change) {
  std::vector<ResultsFile> files = shard_files({{0, 2}, {1, 2}});
  JsonValue::Object second = files[1].document.as_object();
  change(second);
  files[1].document = JsonValue(std::move(second));
  return files;
}

JsonValue& member(JsonValue::Object& o, const std::string& key) {
  for (auto& [k, v] : o)
    if (k == key) return v;
  throw std::logic_error("no member " + key);
}

/// `object` with `key` set to `value`.
JsonValue with_member(const JsonValue& object, const std::string& key, JsonValue value) {
  JsonValue::Object o = object.as_object();
  member(o, key) = std::move(value);
  return JsonValue(std::move(o));
}

TEST(Merge, EveryErrorNamesTheFileAndWhatWasExpected) {
  const std::string layout = ", expected the layout of ctopt attitude --json (ctopt/experiments/spacecraft/results.hpp)";
  expect_invalid([] { merge_results({}); }, "merge: no results files given, expected at least one");
  expect_invalid([] { merge_results({{"a.json", JsonValue(JsonValue::Array{})}}); },
                 "a.json: not a ctopt attitude results file: the document is array, not an object" + layout);
  const auto second_rejected = [&](const std::function<void(JsonValue::Object&)>& change, const std::string& message) {
    expect_invalid([&] { merge_results(changed_pair(change)); }, message);
  };
  const std::string not_results = "shard1of2.json: not a ctopt attitude results file: ";
  second_rejected([](auto& o) { o.erase(o.begin() + 4); },
                  not_results + "the document has no member 'seed_numbers'" + layout);
  second_rejected([](auto& o) { member(o, "config") = JsonValue(3.0); },
                  not_results + "\"config\" is number, not an object");
  second_rejected([](auto& o) { member(o, "config") = with_member(member(o, "config"), "seeds", JsonValue(2.5)); },
                  not_results + "\"config\".\"seeds\" is 2.5, not an integer in [1, 2147483647]");
  second_rejected([](auto& o) { member(o, "seed_numbers") = JsonValue(JsonValue::Array{3.0, 5.0}); },
                  not_results + "\"seed_numbers\" [3,5] are not the seeds of shard 1/2 of 7 seeds from 2");
  second_rejected([](auto& o) { member(o, "seed_numbers") = JsonValue("3"); },
                  not_results + "\"seed_numbers\" is string, not an array");
  second_rejected([](auto& o) { member(o, "shard") = with_member(member(o, "shard"), "index", JsonValue(2.0)); },
                  not_results + "\"shard\".\"index\" is 2, not an integer in [0, 1]");
  second_rejected([](auto& o) { member(o, "shard") = JsonValue(); },
                  not_results + "\"seed_numbers\" [3,5,7] are not the seeds of an unsharded run of 7 seeds from 2");
  second_rejected(
      [](auto& o) {
        JsonValue::Array results = member(o, "results").as_array();
        results[2] = with_member(results[2], "iterations", JsonValue(JsonValue::Array{JsonValue(1.0)}));
        member(o, "results") = JsonValue(std::move(results));
      },
      not_results + "\"results\"[2].\"iterations\" has 1 values, expected one per seed (3)");
  second_rejected(
      [](auto& o) {
        JsonValue::Array results = member(o, "results").as_array();
        results[0] = with_member(results[0], "made_deg", JsonValue(JsonValue::Array{1.0, "x", 2.0}));
        member(o, "results") = JsonValue(std::move(results));
      },
      not_results + "\"results\"[0].\"made_deg\" holds \"x\", expected numbers and null");
  second_rejected(
      [](auto& o) {
        JsonValue::Array results = member(o, "results").as_array();
        JsonValue::Object entry = results[1].as_object();
        entry.erase(entry.begin() + 1);  // estimator
        results[1] = JsonValue(std::move(entry));
        member(o, "results") = JsonValue(std::move(results));
      },
      not_results + "\"results\"[1] has no member 'estimator'");
  // Another experiment.
  const std::string other = "shard1of2.json: not a shard of the experiment of shard0of2.json: ";
  second_rejected([](auto& o) { member(o, "preset") = JsonValue("fig9"); },
                  other + "\"preset\" is \"fig9\", expected \"fig5\" as in shard0of2.json");
  second_rejected([](auto& o) { member(o, "parameter") = JsonValue(); },
                  other + "\"parameter\" is null, expected {\"name\":\"noise_factor\"");
  second_rejected(
      [](auto& o) { member(o, "config") = with_member(member(o, "config"), "prior_error_deg", JsonValue(90.0)); },
      other + "\"config\".\"prior_error_deg\" is 90, expected 120 as in shard0of2.json");
  second_rejected(
      [](auto& o) {
        JsonValue::Object config = member(o, "config").as_object();
        config.pop_back();
        member(o, "config") = JsonValue(std::move(config));
      },
      other + "\"config\" has the members sensors, sensor_period_s");
  second_rejected(
      [](auto& o) {
        JsonValue::Array results = member(o, "results").as_array();
        results.pop_back();
        member(o, "results") = JsonValue(std::move(results));
      },
      other + "5 results entries, expected 6 as in shard0of2.json");
  second_rejected(
      [](auto& o) {
        JsonValue::Array results = member(o, "results").as_array();
        results[3] = with_member(results[3], "estimator", JsonValue("spl4"));
        member(o, "results") = JsonValue(std::move(results));
      },
      other + "\"results\"[3].\"estimator\" is \"spl4\", expected \"flaky\" as in shard0of2.json");
  second_rejected(
      [](auto& o) {
        JsonValue::Array results = member(o, "results").as_array();
        results[4] = with_member(results[4], "value", JsonValue(8.0));
        member(o, "results") = JsonValue(std::move(results));
      },
      other + "\"results\"[4].\"value\" is 8, expected 9 as in shard0of2.json");
  second_rejected(
      [](auto& o) {
        JsonValue::Array results = member(o, "results").as_array();
        JsonValue::Object entry = results[0].as_object();
        entry.pop_back();  // seed_id
        results[0] = JsonValue(std::move(entry));
        member(o, "results") = JsonValue(std::move(results));
      },
      other + "\"results\"[0] has the members value, estimator, made_deg, mean_deg, std_deg, failed, iterations, "
              "solve_seconds, sigma_deg, nees, worst_axis_sigma_deg, worst_axis_inertial, expected value, estimator, "
              "made_deg, mean_deg, std_deg, failed, iterations, solve_seconds, sigma_deg, nees, "
              "worst_axis_sigma_deg, worst_axis_inertial, seed_id as in shard0of2.json");
  // A different thread count is not a different experiment.
  EXPECT_NO_THROW(merge_results(changed_pair(
      [](auto& o) { member(o, "config") = with_member(member(o, "config"), "threads", JsonValue(64.0)); })));
  // Overlapping and missing seeds.
  const std::vector<ResultsFile> halves = shard_files({{0, 2}, {1, 2}});
  expect_invalid([&] { merge_results({halves[0], halves[1], halves[0]}); },
                 "shard0of2.json: seed 2 is also in shard0of2.json, expected shards with disjoint seeds");
  const std::vector<ResultsFile> thirds = shard_files({{0, 3}, {1, 3}, {2, 3}});
  expect_invalid([&] { merge_results({halves[1], thirds[1]}); },
                 "shard1of3.json: seed 3 is also in shard1of2.json, expected shards with disjoint seeds");
  expect_invalid([&] { merge_results({halves[0]}); },
                 "merge: the 1 file holds 4 of the 7 seeds 2 ... 8 of the experiment; missing 3 seeds: 3, 5, 7, "
                 "expected every shard of the experiment");
  expect_invalid([&] { merge_results({thirds[0], thirds[2]}); },
                 "merge: the 2 files hold 5 of the 7 seeds 2 ... 8 of the experiment; missing 2 seeds: 3, 6");
}

// ---- the presets ------------------------------------------------------------------------------

TEST(SweepPresets, TheFiguresOfSectionV) {
  std::vector<std::string> names;
  for (const ExperimentPreset& p : experiment_presets()) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"default", "gyro-tam", "sun-tam", "tam", "fig3", "fig4", "fig5", "fig6",
                                             "fig7", "fig8", "fig9", "fig10", "fig11", "fig12", "fig12-gyro", "fig15",
                                             "fig15-gyro", "fig13", "fig14", "fig14-dynamics",
                                             "fig3-bias-prior", "fig3-dynamics", "fig3-dynamics-sun-tam"}));
  const std::vector<std::string> gyro{"spl2", "spl4", "spl6", "splVan", "MEKF"};
  const std::vector<std::string> dynamics{"spl4", "spl6", "spl9", "MEKF"};
  const struct {
    const char* name;
    SensorSet sensors;
    std::vector<std::string> estimators;
    SweepParameter parameter;
    double first, last;
    bool log_scale;
  } figures[] = {
      {"fig3", {true, false, true}, gyro, SweepParameter::kDuration, 0.1, 2.0, false},
      {"fig4", {true, false, true}, gyro, SweepParameter::kPriorError, 0.0, 180.0, false},
      {"fig5", {true, true, true}, gyro, SweepParameter::kNoiseFactor, 1.0, 100.0, true},
      {"fig6", {true, true, true}, gyro, SweepParameter::kThrusterFactor, 0.0, 1.0, false},
      {"fig7", {true, true, true}, gyro, SweepParameter::kSensorPeriod, 1.0, 32.0, true},
      {"fig8", {false, false, true}, dynamics, SweepParameter::kPriorError, 0.0, 180.0, false},
      {"fig9", {false, true, true}, dynamics, SweepParameter::kNoiseFactor, 1.0, 100.0, true},
      {"fig10", {false, true, true}, dynamics, SweepParameter::kThrusterFactor, 0.0, 1.0, false},
      {"fig11", {false, true, true}, dynamics, SweepParameter::kSensorPeriod, 1.0, 32.0, true},
      {"fig12", {false, true, true}, {"spl3", "spl4", "spl5", "spl6", "spl8", "spl10", "spl12", "spl13"},
       SweepParameter::kKnotSpacing, 720.0 / 115.0, 90.0, false},
      {"fig12-gyro", {true, true, true}, {"spl2", "spl3", "spl4", "spl5", "spl6", "spl8", "spl10", "spl12", "spl13"},
       SweepParameter::kKnotSpacing, 720.0 / 115.0, 90.0, false},
      {"fig15", {false, true, true}, {"spl4", "spl6", "spl9"}, SweepParameter::kKnotSpacing, 0.25, 32.0, true},
      {"fig15-gyro", {true, true, true}, {"spl4", "spl6", "spl9"}, SweepParameter::kKnotSpacing, 0.25, 32.0, true},
  };
  for (const auto& f : figures) {
    const ExperimentPreset& p = find_preset(f.name);
    const ExperimentConfig& c = p.config;
    EXPECT_EQ(p.caption.rfind("Fig. " + std::string(f.name).substr(3, 2), 0), 0u) << p.caption;
    EXPECT_TRUE(c.sensors.gyro == f.sensors.gyro && c.sensors.sun == f.sensors.sun && c.sensors.tam == f.sensors.tam)
        << f.name;
    EXPECT_EQ(c.estimators, f.estimators) << f.name;
    ASSERT_TRUE(c.sweep.has_value()) << f.name;
    EXPECT_EQ(c.sweep->parameter, f.parameter) << f.name;
    EXPECT_EQ(c.sweep->values.front(), f.first) << f.name;
    EXPECT_EQ(c.sweep->values.back(), f.last) << f.name;
    EXPECT_GE(c.sweep->values.size(), 6u) << f.name;
    EXPECT_EQ(c.sweep->log_scale, f.log_scale) << f.name;
    EXPECT_EQ(c.seeds, 100) << f.name;
    EXPECT_EQ(c.duration, 720.0) << f.name;  // T = 0.2 h unless swept or derived
    EXPECT_FALSE(p.series) << f.name;
  }
  EXPECT_EQ(preset_config("fig3").initial_bias_deg_per_h, 1000.0);
  // Beyond the paper: Fig. 3's sweep over T for the dynamics model, TAM only and sun + TAM.
  for (const auto& [name, sun] : {std::pair{"fig3-dynamics", false}, std::pair{"fig3-dynamics-sun-tam", true}}) {
    const ExperimentConfig c = preset_config(name);
    EXPECT_TRUE(!c.sensors.gyro && c.sensors.sun == sun && c.sensors.tam) << name;
    EXPECT_EQ(c.estimators, dynamics) << name;
    ASSERT_TRUE(c.sweep.has_value()) << name;
    EXPECT_EQ(c.sweep->parameter, SweepParameter::kDuration) << name;
    EXPECT_EQ(c.sweep->values, preset_config("fig3").sweep->values) << name;
    EXPECT_EQ(c.prior_error_deg, 120.0) << name;
    EXPECT_EQ(c.initial_guess, InitialGuess::kInitialStateSearch) << name;
  }
  EXPECT_EQ(preset_config("fig4").initial_bias_deg_per_h, 0.0);
  for (const char* name : {"fig7", "fig11"}) {
    EXPECT_EQ(preset_config(name).readings_per_sensor, std::optional<int>(64)) << name;
    EXPECT_EQ(preset_config(name).made_window_fraction, std::optional<double>(0.125)) << name;
  }
  for (const char* name : {"fig12", "fig12-gyro", "fig15", "fig15-gyro"})
    EXPECT_EQ(preset_config(name).made_window_fraction, std::optional<double>(1.0)) << name;
  EXPECT_EQ(preset_config("fig12").accel_penalty, 1e6);
  EXPECT_EQ(preset_config("fig12-gyro").accel_penalty, 1e4);
  // Fig. 12: N = ceil(720 s / spacing) from 115 down to 8 segments.
  std::vector<int> segments;
  const ExperimentConfig fig12 = preset_config("fig12");
  for (double s : fig12.sweep->values) segments.push_back(static_cast<int>(std::ceil(720.0 / s - 1e-9)));
  EXPECT_EQ(segments, (std::vector<int>{115, 90, 72, 60, 48, 40, 30, 24, 20, 16, 12, 10, 9, 8}));
  EXPECT_EQ(preset_config("fig5").sweep->values, (std::vector<double>{1, 2, 5, 10, 20, 50, 100}));
  EXPECT_EQ(preset_config("default").estimators, gyro);
  EXPECT_EQ(preset_config("sun-tam").estimators, dynamics);
}

TEST(SweepPresets, Fig13And14RecordTheirPerIterationSeries) {
  // Fig. 13: the knot-spacing sweep of Fig. 12 (sun + TAM), time per iteration per order.
  const ExperimentPreset& fig13 = find_preset("fig13");
  EXPECT_EQ(fig13.config.sweep->parameter, SweepParameter::kKnotSpacing);
  EXPECT_EQ(fig13.config.sweep->values, preset_config("fig12").sweep->values);
  EXPECT_TRUE(fig13.config.sensors.sun && fig13.config.sensors.tam && !fig13.config.sensors.gyro);
  ASSERT_TRUE(fig13.series);
  // Fig. 14: no sweep; a constant start at the prior mean, MADE(T) after every iteration.
  for (const char* name : {"fig14", "fig14-dynamics"}) {
    const ExperimentPreset& p = find_preset(name);
    EXPECT_FALSE(p.config.sweep.has_value()) << name;
    EXPECT_EQ(p.config.initial_guess, InitialGuess::kConstantAtPrior) << name;
    EXPECT_TRUE(p.config.record_iterates) << name;
    EXPECT_EQ(p.config.made_window_fraction, std::optional<double>(1.0)) << name;
    EXPECT_TRUE(p.config.sensors.tam && !p.config.sensors.sun) << name;
    ASSERT_TRUE(p.series) << name;
  }
  EXPECT_TRUE(find_preset("fig14").config.sensors.gyro);
  EXPECT_FALSE(find_preset("fig14-dynamics").config.sensors.gyro);

  ExperimentConfig c = find_preset("fig14").config;
  c.seeds = 1;
  c.duration = 180.0;
  c.estimators = {"spl4"};
  RunHooks hooks;
  hooks.series = find_preset("fig14").series;
  const ExperimentResults r = run_experiment(c, hooks);
  ASSERT_EQ(r.estimators.size(), 1u);
  const EstimatorResults& e = r.estimators[0];
  ASSERT_EQ(e.series.size(), 1u);
  EXPECT_EQ(e.series[0].first, "made_per_iteration_deg");
  const JsonValue::Array& made_series = e.series[0].second.at(0).as_array();
  ASSERT_EQ(made_series.size(), static_cast<std::size_t>(e.iterations[0]) + 1);
  // Iteration 0 is the constant start, 120° off at t = 0; the last iterate is the estimate.
  EXPECT_GT(made_series.front().as_number(), 10.0);
  ASSERT_TRUE(e.made_deg[0].has_value());
  EXPECT_DOUBLE_EQ(made_series.back().as_number(), *e.made_deg[0]);

  c = find_preset("fig13").config;
  c.seeds = 1;
  c.sweep = thin_sweep(*c.sweep, 2);
  c.estimators = {"spl4", "MEKF"};
  hooks.series = find_preset("fig13").series;
  const ExperimentResults t = run_experiment(c, hooks);
  ASSERT_EQ(t.estimators.size(), 4u);
  for (const EstimatorResults& x : t.estimators) {
    ASSERT_EQ(x.series.size(), 1u) << x.estimator;
    EXPECT_EQ(x.series[0].first, "seconds_per_iteration");
    if (x.estimator == "MEKF") {
      EXPECT_TRUE(x.series[0].second.at(0).is_null());  // a filter has no iterations
    } else {
      EXPECT_GT(x.series[0].second.at(0).as_number(), 0.0);
    }
  }
}

TEST(SweepPresets, Fig3WithAWideBiasPriorAndTheFlagsValidation) {
  const ExperimentConfig c = preset_config("fig3-bias-prior");
  EXPECT_EQ(c.initial_bias_deg_per_h, 1000.0);
  EXPECT_EQ(c.prior_bias_sigma_deg_per_h, 1000.0);
  EXPECT_EQ(c.sweep->values, preset_config("fig3").sweep->values);
  EXPECT_EQ(preset_config("fig3").prior_bias_sigma_deg_per_h, 0.2);  // the paper's P_b
  ExperimentConfig bad = preset_config("default");
  for (double sigma : {0.0, -1.0, std::nan("")}) {
    bad.prior_bias_sigma_deg_per_h = sigma;
    try {
      validate_experiment(bad);
      ADD_FAILURE() << "accepted " << sigma;
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--prior-bias-sigma ", 0), 0u) << e.what();
    }
  }
}

TEST(SweepValidation, AFiltersMadeWindowMustHoldASensorTime) {
  ExperimentConfig c = preset_config("default");
  c.sensor_period = 10.0;
  c.made_window = 5.0;  // ]715, 720] holds the sensor time 720
  EXPECT_NO_THROW(validate_experiment(c));
  c.duration = 725.0;  // ]720, 725] holds none
  expect_invalid([&] { validate_experiment(c); },
                 "--made-window 5 s: holds no sensor time (every 10 s up to the duration T = 725 s (--duration 0.201389 h)), expected a window of at least "
                 "the sensor period when MEKF is among the estimators (it estimates only at the sensor times)");
  c.estimators = {"spl4"};  // a continuous estimate is defined at every truth time
  EXPECT_NO_THROW(validate_experiment(c));
}

TEST(SweepPresets, EveryPresetRunsShortenedWithSplines) {
  for (const ExperimentPreset& p : experiment_presets()) {
    ExperimentConfig c = p.config;
    c.seeds = 1;
    c.test_max_duration = 90.0;  // 0.025 h: Fig. 12's widest spacing still fits
    if (c.sweep) c.sweep = thin_sweep(*c.sweep, 2);
#ifdef CTOPT_SANITIZED
    c.estimators.resize(1);  // one estimator per preset under the sanitizers
    if (!c.sensors.gyro && !c.sensors.sun) continue;  // TAM only (tam, fig8): slowest to converge
    if (c.sweep) c.sweep->values.erase(c.sweep->values.begin());  // and a sweep's last point only (the largest)
#endif
    SCOPED_TRACE(p.name);
    const ExperimentResults r = run_experiment(c);
    ASSERT_EQ(r.estimators.size(), num_points(c) * c.estimators.size());
    for (const EstimatorResults& e : r.estimators) EXPECT_EQ(e.made_deg.size(), 1u);
  }
}

}  // namespace
}  // namespace ctopt::spacecraft
