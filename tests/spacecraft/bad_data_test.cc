// The spacecraft estimators under bad data (ctopt/spacecraft/screening.hpp, robust_loss.hpp): the
// default simulation (T = 0.2 h, gyro + sun + TAM at 1 s, prior 120° off) of one seed with injected
// NaN/inf readings, repeated times, unsorted readings, dropped samples, a silent sensor and 100×
// noise outliers on 1 % of the readings, for spl4 (the spline estimators), splVan and the MEKF.
// Each case either converges to a finite estimate within a stated MADE(100 s) bound and reports what
// it skipped, or is rejected with a message naming the reading.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/simulation.hpp"

namespace ctopt::spacecraft {
namespace {

constexpr std::uint64_t kSeed = 3;
#if defined(CTOPT_SANITIZED)
// The sanitizer build checks memory and undefined behaviour on the MEKF and splVan (the fastest); the
// claims for spl4 are made by the Release build.
const char* const kEstimators[] = {"splVan", "MEKF"};
const char* const kBatchEstimators[] = {"splVan"};
#else
const char* const kEstimators[] = {"spl4", "splVan", "MEKF"};
const char* const kBatchEstimators[] = {"spl4", "splVan"};
#endif

// --- injection helpers (fixed seeds) ---

/// Removes each reading of `list` with probability `fraction` (seeded).
template <class Reading>
void drop_random(std::vector<Reading>& list, double fraction, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution drop(fraction);
  std::vector<Reading> kept;
  for (const Reading& r : list)
    if (!drop(rng)) kept.push_back(r);
  list = kept;
}

/// Removes the readings of `list` with t in [t0, t1].
template <class Reading>
void silence(std::vector<Reading>& list, double t0, double t1) {
  std::erase_if(list, [&](const Reading& r) { return r.t >= t0 && r.t <= t1; });
}

/// Adds `factor` × σ Gaussian noise to a random `fraction` of `list`'s readings (seeded); returns how many.
int add_outliers(std::vector<BearingReading>& list, double sigma, double factor, double fraction, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution pick(fraction);
  std::normal_distribution<double> n(0.0, factor * sigma);
  int count = 0;
  for (BearingReading& r : list) {
    if (!pick(rng)) continue;
    r.measured += Eigen::Vector3d(n(rng), n(rng), n(rng));
    ++count;
  }
  return count;
}
int add_outliers(std::vector<GyroReading>& list, double sigma, double factor, double fraction, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution pick(fraction);
  std::normal_distribution<double> n(0.0, factor * sigma);
  int count = 0;
  for (GyroReading& r : list) {
    if (!pick(rng)) continue;
    r.rate += Eigen::Vector3d(n(rng), n(rng), n(rng));
    ++count;
  }
  return count;
}

/// Outliers (100× σ) on 1 % of every sensor's readings.
void add_all_outliers(SensorReadings& readings, const SensorNoise& noise) {
  add_outliers(readings.gyro, noise.gyro_rate, 100.0, 0.01, 11);
  add_outliers(readings.sun, noise.sun, 100.0, 0.01, 12);
  add_outliers(readings.tam, noise.tam, 100.0, 0.01, 13);
}

// --- running ---

const SimulatedData& data() {
  static const SimulatedData d = simulate(SimulationConfig{}, kSeed);
  return d;
}

EstimatorSettings settings_for(const SimulatedData& d) {
  EstimatorSettings s;
  s.noise = d.noise;
  s.model = d.config.model;
  s.prior_attitude_mean = d.prior_attitude_mean;
  return s;
}

/// The estimate must have converged to finite attitudes at every second; returns MADE(100 s), deg.
double checked_made(const EstimateResult& r, const std::string& what) {
  EXPECT_TRUE(r.converged) << what << ": " << r.message;
  if (!r.converged || r.trajectory == nullptr) return 1e9;
  const double T = data().config.duration;
  std::vector<double> times = r.trajectory->sample_times();  // the MEKF's; the splines' at every second
  if (times.empty())
    for (double t = 0.0; t <= T; t += 1.0) times.push_back(t);
  for (const double t : times) {
    const S3 q = r.trajectory->attitude(t);
    if (!q.coeffs().allFinite()) {
      ADD_FAILURE() << what << ": non-finite attitude at t = " << t;
      return 1e9;
    }
  }
  const double e = made(data().truth, *r.trajectory, T, 100.0);
  EXPECT_TRUE(std::isfinite(e)) << what;
  return e;
}

EstimateResult run(const std::string& estimator, const SensorReadings& readings, const EstimatorSettings& s) {
  return make_estimator(estimator)->estimate(readings, s);
}

double clean_made(const std::string& estimator) {
  return checked_made(run(estimator, data().readings, settings_for(data())), estimator + " clean");
}

/// The message of the InvalidArgument `f` throws ("" and a failure if none).
template <class F>
std::string thrown(F f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InvalidArgument";
  return "";
}

// --- non-finite readings ---

SensorReadings with_non_finite() {
  SensorReadings r = data().readings;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.gyro[17].rate.x() = nan;
  r.gyro[300].rate.z() = std::numeric_limits<double>::infinity();
  r.gyro[301].t = nan;
  r.sun[40].measured.y() = nan;
  r.sun[41].reference.x() = nan;
  r.tam[500].measured.z() = -std::numeric_limits<double>::infinity();
  return r;
}

TEST(SpacecraftBadData, NonFiniteReadingsAreSkippedAndReported) {
  const SensorReadings bad = with_non_finite();
  for (const char* e : kEstimators) {
    const EstimateResult r = run(e, bad, settings_for(data()));
    const double error = checked_made(r, e);
    EXPECT_LT(error, 1.1 * clean_made(e) + 1e-3) << e;
    EXPECT_EQ(r.data.gyro.non_finite, 3) << e;
    EXPECT_EQ(r.data.sun.non_finite, 2) << e;
    EXPECT_EQ(r.data.tam.non_finite, 1) << e;
    EXPECT_EQ(r.data.total(), 6) << e;
    const std::string expected =
        "skipped 3 gyro readings (3 non-finite; t = 17, 300, nan s), 2 sun readings (2 non-finite; t = 40, 41 s), "
        "1 tam reading (1 non-finite; t = 500 s)";
    EXPECT_EQ(r.data.summary(), expected) << e;
    EXPECT_NE(r.message.find("; " + expected), std::string::npos) << e << ": " << r.message;
  }
}

TEST(SpacecraftBadData, CleanDataReportsNothing) {
  const EstimateResult r = run("spl4", data().readings, settings_for(data()));
  EXPECT_EQ(r.data.total(), 0);
  EXPECT_EQ(r.data.summary(), "");
  EXPECT_EQ(r.message.find("skipped"), std::string::npos) << r.message;
}

TEST(SpacecraftBadData, NonFiniteReadingsRejectedOnRequest) {
  EstimatorSettings s = settings_for(data());
  s.bad_readings = BadDataPolicy::kReject;
  const SensorReadings bad = with_non_finite();
  const std::string rate = format_values(bad.gyro[17].rate);
  for (const char* e : kEstimators) {
    EXPECT_EQ(thrown([&] { run(e, bad, s); }), std::string(e) + ": gyro reading 17 (t = 17 s) has rate = " + rate +
                                                   " rad/s, expected finite values (bad readings = reject)")
        << e;
  }
  SensorReadings sun_only = data().readings;
  sun_only.sun[41].reference.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(thrown([&] { run("spl4", sun_only, s); }),
            "spl4: sun reading 41 (t = 41 s) has measured = " + format_values(sun_only.sun[41].measured) +
                ", reference = " + format_values(sun_only.sun[41].reference) +
                ", expected finite values (bad readings = reject)");
}

TEST(SpacecraftBadData, EverySunReadingNonFiniteIsRejected) {
  SensorReadings r = data().readings;
  for (BearingReading& b : r.sun) b.measured.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(thrown([&] { run("spl4", r, settings_for(data())); }),
            "SplineAttitudeProblem: sensor sun is used but has no reading in [0, 720] s");
  EXPECT_EQ(thrown([&] { run("MEKF", r, settings_for(data())); }), "MEKF: sensor sun is used but has no reading in [0, 720] s");
}

// --- repeated times and unsorted readings ---

SensorReadings with_repeats() {
  SensorReadings r = data().readings;
  r.gyro.insert(r.gyro.begin() + 101, r.gyro[100]);  // a repeated row
  GyroReading other = r.gyro[201];  // the reading at t = 200 s
  other.rate *= 1.01;               // two different readings at the same time
  r.gyro.insert(r.gyro.begin() + 202, other);
  r.sun.insert(r.sun.begin() + 51, r.sun[50]);
  r.tam.insert(r.tam.begin() + 61, r.tam[60]);
  return r;
}

TEST(SpacecraftBadData, RepeatedTimesKeepTheFirstReading) {
  const SensorReadings bad = with_repeats();
  for (const char* e : kEstimators) {
    const EstimateResult r = run(e, bad, settings_for(data()));
    const double error = checked_made(r, e);
    // The kept readings are exactly the clean ones but for one gyro reading 1 % off at t = 200 s.
    EXPECT_LT(error, 1.01 * clean_made(e) + 1e-4) << e;
    EXPECT_EQ(r.data.summary(),
              "skipped 2 gyro readings (2 repeated time; t = 100, 200 s), 1 sun reading (1 repeated time; t = 50 s), "
              "1 tam reading (1 repeated time; t = 60 s)")
        << e;
  }
}

TEST(SpacecraftBadData, RepeatedTimesRejectedOnRequest) {
  EstimatorSettings s = settings_for(data());
  s.bad_readings = BadDataPolicy::kReject;
  for (const char* e : kEstimators) {
    EXPECT_EQ(thrown([&] { run(e, with_repeats(), s); }),
              std::string(e) + ": gyro reading 101 (t = 100 s) repeats the time of gyro reading 100, expected strictly "
                               "increasing times (bad readings = reject)")
        << e;
  }
}

TEST(SpacecraftBadData, UnsortedReadingsAreRejected) {
  SensorReadings r = data().readings;
  std::swap(r.tam[10], r.tam[11]);
  for (const char* e : kEstimators) {
    EXPECT_EQ(thrown([&] { run(e, r, settings_for(data())); }),
              std::string(e) + ": tam readings 10 and 11 at t = 11 s and 10 s, expected times in increasing order")
        << e;
  }
}

// --- missing readings ---

TEST(SpacecraftBadData, DroppedSamples) {
  // 8 % of every sensor's readings missing at random: irregular spacing, gaps of several seconds.
  SensorReadings r = data().readings;
  drop_random(r.gyro, 0.08, 21);
  drop_random(r.sun, 0.08, 22);
  drop_random(r.tam, 0.08, 23);
  for (const char* e : kEstimators) {
    const double error = checked_made(run(e, r, settings_for(data())), e);
    const double clean = clean_made(e);
    // spl4 and the MEKF lose little (measured 1.15× and 1.09×); splVan more (2.1×): its knots are
    // the sensor times, and a state whose gyro step is missing is tied only by the bearings.
    EXPECT_LT(error, (std::string(e) == "splVan" ? 2.5 : 1.3) * clean) << e;
  }
}

TEST(SpacecraftBadData, SunSilentFor300s) {
  SensorReadings r = data().readings;
  silence(r.sun, 200.0, 500.0);
  for (const char* e : kEstimators) {
    const double error = checked_made(run(e, r, settings_for(data())), e);
    const double clean = clean_made(e);
    // Measured: spl4, splVan 0.74× (this seed's sun readings there were unlucky), MEKF 1.22×.
    EXPECT_LT(error, 1.5 * clean) << e;
  }
}

TEST(SpacecraftBadData, GyroSilentForManyKnotSpacings) {
  // 30 s without gyro: 15 segments of spl4 (2 s knots) and 30 of splVan have no gyro term; the
  // bearings and the bias random walk keep the problem well posed.
  SensorReadings r = data().readings;
  silence(r.gyro, 300.0, 330.0);
  for (const char* e : kEstimators) {
    const double error = checked_made(run(e, r, settings_for(data())), e);
    const double clean = clean_made(e);
    EXPECT_LT(error, 1.1 * clean) << e;  // measured 1.02×, 1.02×, 1.004×
  }
}

TEST(SpacecraftBadData, EverySensorSilentForManyKnotSpacings) {
  // 30 s without any reading: spline segments with no data at all (only the bias random walk and the
  // continuity of the spline tie them); LM's damping keeps the normal equations solvable.
  SensorReadings r = data().readings;
  silence(r.gyro, 300.0, 330.0);
  silence(r.sun, 300.0, 330.0);
  silence(r.tam, 300.0, 330.0);
  for (const char* e : kEstimators) {
    const EstimateResult res = run(e, r, settings_for(data()));
    const double error = checked_made(res, e);
    const double clean = clean_made(e);
    EXPECT_LT(error, 1.1 * clean) << e;  // measured 1.02×, 1.02×, 1.01× (the gap is 4 % of T)
  }
}

// --- outliers ---

TEST(SpacecraftBadData, OutliersNeedTheRobustLoss) {
  // 100× σ noise on 1 % of the gyro, sun and TAM readings. Least squares follows the outliers (MADE
  // ≈ 8× the clean run's); Huber and Cauchy at 5 σ bring it back to the clean run's (measured spl4
  // 0.93×, 1.00×; splVan 1.03×, 1.47×: with splVan's 1 s knots a Cauchy-downweighted gyro step
  // leaves a state with less to hold it).
  SensorReadings r = data().readings;
  add_all_outliers(r, data().noise);
  for (const char* e : kBatchEstimators) {
    const double clean = clean_made(e);
    const double plain = checked_made(run(e, r, settings_for(data())), e);
    EXPECT_GT(plain, 4.0 * clean) << e;
    for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
      EstimatorSettings s = settings_for(data());
      s.loss = loss;
      const double robust = checked_made(run(e, r, s), e + std::string(" ") + to_string(loss));
      EXPECT_LT(robust, (loss == RobustLoss::kHuber ? 1.2 : 1.6) * clean) << e << " " << to_string(loss);
      // On clean data the loss all but never acts.
      const double robust_clean = checked_made(run(e, data().readings, s), e + std::string(" clean"));
      EXPECT_NEAR(robust_clean, clean, 0.01 * clean) << e << " " << to_string(loss);
    }
  }
}

TEST(SpacecraftBadData, MekfIgnoresTheLossAndOutliersDoNotHurtIt) {
  SensorReadings r = data().readings;
  add_all_outliers(r, data().noise);
  const double clean = clean_made("MEKF");
  const double plain = checked_made(run("MEKF", r, settings_for(data())), "MEKF");
  EXPECT_LT(plain, 1.2 * clean);  // measured 0.81×: the error is the start transient from 120° off
  EstimatorSettings s = settings_for(data());
  s.loss = RobustLoss::kCauchy;
  EXPECT_EQ(checked_made(run("MEKF", r, s), "MEKF cauchy"), plain);
}

TEST(SpacecraftBadData, LossScaleAndNamesAreChecked) {
  EstimatorSettings s = settings_for(data());
  s.loss = RobustLoss::kHuber;
  s.loss_scale = 0.0;
  EXPECT_EQ(thrown([&] { run("spl4", data().readings, s); }),
            "spline estimator: loss_scale = 0 (sigma), expected a finite value > 0");
  s.loss_scale = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(thrown([&] { run("splVan", data().readings, s); }),
            "spline estimator: loss_scale = nan (sigma), expected a finite value > 0");
  s.loss = RobustLoss::kNone;  // the scale is not used
  EXPECT_TRUE(run("spl4", data().readings, s).converged);
  EXPECT_EQ(parse_robust_loss("huber"), RobustLoss::kHuber);
  EXPECT_EQ(parse_robust_loss("cauchy"), RobustLoss::kCauchy);
  EXPECT_EQ(parse_robust_loss("none"), RobustLoss::kNone);
  EXPECT_EQ(thrown([] { parse_robust_loss("tukey"); }), "robust loss 'tukey', expected none, huber or cauchy");
}

}  // namespace
}  // namespace ctopt::spacecraft
