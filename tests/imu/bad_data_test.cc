// The IMU module under bad data (ctopt/imu/screening.hpp): a simulated 40 s recording at 100 Hz (seed
// 11) with injected non-finite values (skipped and reported, or rejected on request), repeated times
// (first kept), unsorted times (rejected naming both samples), the same through the CSV reader,
// dropped samples, a silent magnetometer or accelerometer (zero triads: no term), a gap with no
// samples at all, and 100× noise outliers on 1 % of the accelerometer and magnetometer samples, for
// the batch estimator (estimate_orientation) and the Madgwick filter. The effect of the bad data is
// measured as the shift: the RMS angle between the estimate and the clean run's estimate at the kept
// samples (the estimators' own error against the truth, ~0.4°, is mostly the simulated field
// inhomogeneity and would hide it).
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/imu/csv.hpp"
#include "ctopt/imu/estimator.hpp"
#include "ctopt/imu/filter_baseline.hpp"
#include "ctopt/imu/simulation.hpp"
#include "test_support.hpp"

namespace ctopt::imu {
namespace {

// The same 40 s in every build: the bounds below were measured on it (on 20 s, as the sanitizer
// build once ran, the outlier test's shift is 0.21 deg against its 0.08 deg bound).
constexpr double kDuration = 40.0;

const SimulatedRecording& sim() {
  static const SimulatedRecording s = simulate_recording(test::standard_recording(false, kDuration));
  return s;
}

/// RMS angle, deg, between `attitude` at the samples kept in `rec` and `reference` at the same times
/// (one entry per sample of the clean simulated recording); fails on a non-finite attitude.
double rms_angle(const ImuRecording& rec, const std::vector<S3>& attitude, const std::vector<S3>& reference,
                 const std::string& what) {
  EXPECT_EQ(attitude.size(), rec.size()) << what;
  double sum = 0.0;
  std::size_t j = 0;
  const auto& all = sim().recording.samples;
  for (std::size_t k = 0; k < rec.size() && k < attitude.size(); ++k) {
    if (!attitude[k].coeffs().allFinite()) {
      ADD_FAILURE() << what << ": non-finite attitude at sample " << k;
      return 1e9;
    }
    while (j < all.size() && all[j].t < rec.samples[k].t - 1e-9) ++j;
    const double e = test::angle_deg(attitude[k], reference[j]);
    sum += e * e;
  }
  return std::sqrt(sum / static_cast<double>(rec.size()));
}

std::vector<S3> batch(const ImuRecording& rec, const ImuSettings& s = ImuSettings::consumer_mems()) {
  const OrientationEstimate e = estimate_orientation(rec, s);
  EXPECT_TRUE(e.converged);
  return e.attitude;
}
std::vector<S3> filter(const ImuRecording& rec) { return madgwick_filter(rec, MadgwickSettings{}).attitude; }

const std::vector<S3>& clean_batch() {
  static const std::vector<S3> q = batch(sim().recording);
  return q;
}
const std::vector<S3>& clean_filter() {
  static const std::vector<S3> q = filter(sim().recording);
  return q;
}

/// The RMS error against the truth of the filter on `rec`, deg.
double filter_error(const ImuRecording& rec) { return rms_angle(rec, filter(rec), sim().truth, "madgwick"); }
/// How far the bad data moved the batch estimate (filter estimate) from the clean run's: RMS angle
/// between the two at the kept samples, deg. This isolates the effect of the bad data from the
/// estimator's own error (dominated by the simulated field inhomogeneity, about 0.4°).
double batch_shift(const ImuRecording& rec, const ImuSettings& s = ImuSettings::consumer_mems()) {
  return rms_angle(rec, batch(rec, s), clean_batch(), "batch");
}
double filter_shift(const ImuRecording& rec) { return rms_angle(rec, filter(rec), clean_filter(), "madgwick"); }

template <class F>
std::string thrown(F f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception";
  return "";
}

// --- non-finite values, repeated and unsorted times ---

ImuRecording with_non_finite() {
  ImuRecording r = sim().recording;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.samples[500].gyro.y() = nan;                                     // dropped
  r.samples[700].accel.x() = nan;                                    // no accelerometer term
  r.samples[900].mag.z() = std::numeric_limits<double>::infinity();  // no magnetometer term
  r.samples[1100].t = nan;                                           // dropped
  return r;
}

TEST(ImuBadData, NonFiniteReadingsAreSkippedAndReported) {
  const ImuRecording bad = with_non_finite();
  const auto t = [&](std::size_t k) { return format_double(sim().recording.samples[k].t); };
  const std::string summary = "4 bad readings: 1 time (sample dropped), 1 gyro (sample dropped), 1 accel (no term), "
                              "1 mag (no term); first: sample 500 (t = " + t(500) + " s) gyro, sample 700 (t = " +
                              t(700) + " s) accel, sample 900 (t = " + t(900) + " s) mag, sample 1100 (t = nan s) time";
  const ScreenedRecording screened(bad, BadDataPolicy::kSkip);
  const ImuRecording& kept = screened.recording();
  ASSERT_EQ(kept.size(), bad.size() - 2);
  EXPECT_EQ(screened.report.dropped, (std::vector<std::size_t>{500, 1100}));
  EXPECT_EQ(kept.samples[699].accel, Eigen::Vector3d::Zero());  // input sample 700
  const OrientationEstimate b = estimate_orientation(bad, ImuSettings::consumer_mems());
  EXPECT_EQ(b.data.summary(), summary);
  EXPECT_EQ(b.attitude.size(), kept.size());
  const MadgwickEstimate f = madgwick_filter(bad, MadgwickSettings{});
  EXPECT_EQ(f.data.summary(), summary);
  // Measured (40 s): the estimates move by 0.030° (batch) and 0.005° (Madgwick) from the clean run's.
  EXPECT_LT(rms_angle(kept, b.attitude, clean_batch(), "batch"), 0.05);
  EXPECT_LT(rms_angle(kept, f.attitude, clean_filter(), "madgwick"), 0.02);
}

TEST(ImuBadData, NonFiniteReadingsRejectedOnRequest) {
  const ImuRecording bad = with_non_finite();
  ImuSettings s = ImuSettings::consumer_mems();
  s.bad_samples = BadDataPolicy::kReject;
  MadgwickSettings m;
  m.bad_samples = BadDataPolicy::kReject;
  const std::string expected = "IMU recording: sample 500 (t = " + format_double(bad.samples[500].t) +
                               " s) has gyro = " + format_values(bad.samples[500].gyro) +
                               ", expected finite values (bad samples = reject)";
  EXPECT_EQ(thrown([&] { estimate_orientation(bad, s); }), expected);
  EXPECT_EQ(thrown([&] { madgwick_filter(bad, m); }), expected);
  ImuRecording mag = sim().recording;
  mag.samples[3].mag.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(thrown([&] { estimate_orientation(mag, s); }),
            "IMU recording: sample 3 (t = " + format_double(mag.samples[3].t) + " s) has mag = " +
                format_values(mag.samples[3].mag) + ", expected finite values (bad samples = reject)");
  ImuRecording time = sim().recording;
  time.samples[3].t = std::numeric_limits<double>::infinity();
  EXPECT_EQ(thrown([&] { madgwick_filter(time, m); }),
            "IMU recording: sample 3 has t = inf, expected a finite time (bad samples = reject)");
}

TEST(ImuBadData, AllSamplesBadLeavesTooFewSamples) {
  ImuRecording r = sim().recording;
  for (ImuSample& x : r.samples) x.gyro.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(thrown([&] { estimate_orientation(r, ImuSettings::consumer_mems()); }),
            "IMU recording: 0 sample(s), expected at least two");
  EXPECT_EQ(thrown([&] { madgwick_filter(r, MadgwickSettings{}); }), "IMU recording: 0 sample(s), expected at least two");
}

TEST(ImuBadData, CsvNanFieldIsABadReadingOrABadLine) {
  const std::string text = std::string(kImuCsvHeader) +
                           "\n0,0,0,0,0,0,9.8,20,0,-40\n0.01,nan,0,0,0,0,9.8,20,0,-40\n0.01,0,0,0,0,0,9.8,20,0,-40\n"
                           "0.02,0,0,0,0,0,1e999,20,0,-40\n";
  {
    std::istringstream in(text);
    EXPECT_EQ(thrown([&] { read_imu_csv(in, "x.csv"); }),
              "x.csv: 3 bad lines of 4 rows, expected rows of 10 finite numbers " + std::string(kImuCsvHeader) +
                  " (s, rad/s, m/s^2, any unit) with strictly increasing t:\n  line 3: column gx 'nan' is not "
                  "finite, expected a finite number\n  line 4: time t = 0.01 s is not after t = 0.01 s of line 3, "
                  "expected strictly increasing times\n  line 5: column az '1e999' is not finite, expected a finite "
                  "number");
  }
  std::istringstream in(text);
  const ImuRecording r = read_imu_csv(in, "x.csv", BadDataPolicy::kSkip);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_TRUE(std::isnan(r.samples[1].gyro.x()));
  EXPECT_EQ(r.samples[2].t, 0.01);
  EXPECT_FALSE(std::isfinite(r.samples[3].accel.z()));
  const ScreenedRecording screened(r, BadDataPolicy::kSkip);
  // Sample 1 (gyro) is dropped; sample 2 then follows the kept t = 0 and stays; sample 3's az is zeroed.
  EXPECT_EQ(screened.recording().size(), 3u);
  EXPECT_EQ(screened.report.summary(), "2 bad readings: 1 gyro (sample dropped), 1 accel (no term); first: sample 1 "
                                       "(t = 0.01 s) gyro, sample 3 (t = 0.02 s) accel");
  std::istringstream backwards(std::string(kImuCsvHeader) + "\n0,0,0,0,0,0,9.8,20,0,-40\n-1,0,0,0,0,0,9.8,20,0,-40\n");
  EXPECT_NE(thrown([&] { read_imu_csv(backwards, "x.csv", BadDataPolicy::kSkip); })
                .find("line 3: time t = -1 s is before t = 0 s of line 2, expected non-decreasing times"),
            std::string::npos);
}

ImuRecording with_repeats() {
  ImuRecording r = sim().recording;
  r.samples.insert(r.samples.begin() + 101, r.samples[100]);  // a repeated row
  ImuSample other = r.samples[201];                            // another sample at t of sample 201
  other.gyro *= 1.01;
  r.samples.insert(r.samples.begin() + 202, other);
  return r;
}

TEST(ImuBadData, RepeatedTimesKeepTheFirstSample) {
  const ImuRecording bad = with_repeats();
  const OrientationEstimate b = estimate_orientation(bad, ImuSettings::consumer_mems());
  const MadgwickEstimate f = madgwick_filter(bad, MadgwickSettings{});  // Δt = 0 never reaches the filter
  EXPECT_EQ(b.data.repeated, 2);
  EXPECT_EQ(b.data.dropped, (std::vector<std::size_t>{101, 202}));
  EXPECT_EQ(f.data.dropped, (std::vector<std::size_t>{101, 202}));
  // What is kept is exactly the clean recording: the same estimates.
  const OrientationEstimate cb = estimate_orientation(sim().recording, ImuSettings::consumer_mems());
  const MadgwickEstimate cf = madgwick_filter(sim().recording, MadgwickSettings{});
  ASSERT_EQ(b.attitude.size(), cb.attitude.size());
  ASSERT_EQ(f.attitude.size(), cf.attitude.size());
  for (std::size_t k = 0; k < cb.attitude.size(); k += 97) {
    EXPECT_EQ(b.attitude[k].coeffs(), cb.attitude[k].coeffs()) << k;
    EXPECT_EQ(f.attitude[k].coeffs(), cf.attitude[k].coeffs()) << k;
  }
  ImuSettings s = ImuSettings::consumer_mems();
  s.bad_samples = BadDataPolicy::kReject;
  const std::string t = format_double(bad.samples[100].t);
  EXPECT_EQ(thrown([&] { estimate_orientation(bad, s); }),
            "IMU recording: sample 101 (t = " + t + " s) repeats the time of sample 100, expected strictly increasing "
            "times (bad samples = reject)");
}

TEST(ImuBadData, UnsortedTimesAreRejected) {
  ImuRecording r = sim().recording;
  std::swap(r.samples[200], r.samples[201]);
  const std::string expected = "IMU recording: sample 201 (t = " + format_double(r.samples[201].t) +
                               " s) is before t = " + format_double(r.samples[200].t) +
                               " s of sample 200, expected increasing times";
  EXPECT_EQ(thrown([&] { estimate_orientation(r, ImuSettings::consumer_mems()); }), expected);
  EXPECT_EQ(thrown([&] { madgwick_filter(r, MadgwickSettings{}); }), expected);
}

// --- handled: missing samples and silent sensors ---

TEST(ImuBadData, DroppedSamples) {
  ImuRecording r;
  std::mt19937_64 rng(5);
  std::bernoulli_distribution drop(0.08);
  for (const ImuSample& s : sim().recording.samples)
    if (!drop(rng) || r.samples.empty()) r.samples.push_back(s);
  // Measured (40 s): shifts 0.063° (batch; 0.42° before a step across a dropped sample was bridged by
  // the mean of its neighbours, step_rate) and 0.046° (filter); the batch error against the truth
  // 1.11× the clean run's.
  const std::vector<S3> q = batch(r);  // one solve for both the shift and the error
  EXPECT_LT(rms_angle(r, q, clean_batch(), "batch"), 0.1);
  EXPECT_LT(filter_shift(r), 0.08);
  EXPECT_LT(rms_angle(r, q, sim().truth, "batch"), 1.2 * rms_angle(sim().recording, clean_batch(), sim().truth, "batch"));
}

ImuRecording silenced(bool accel, bool mag, double t0, double t1) {
  ImuRecording r = sim().recording;
  for (ImuSample& s : r.samples) {
    if (s.t < t0 || s.t > t1) continue;
    if (accel) s.accel.setZero();
    if (mag) s.mag.setZero();
  }
  return r;
}

TEST(ImuBadData, SilentSensors) {
  for (const auto& [accel, mag] : {std::pair{false, true}, std::pair{true, false}, std::pair{true, true}}) {
    const ImuRecording r = silenced(accel, mag, 10.0, 18.0);
    // 8 s silent (mag, accel, both). The batch estimator bridges them on the gyro and its bias spline
    // (measured shifts 0.17°, 0.02°, 0.19°: the heading, which the field-heading walk leaves looser than
    // a constant field did, to its posterior σ of about 0.5°); the filter integrates the uncompensated gyro bias meanwhile
    // (0.9°, 1.5°, 1.7°; up to 2.5° on the 20 s run, whose stretch is closer to the end).
    EXPECT_LT(batch_shift(r), 0.3) << accel << mag;
    EXPECT_LT(filter_shift(r), 3.5) << accel << mag;
  }
}

TEST(ImuBadData, GapWithNoSamples) {
  ImuRecording r = sim().recording;
  std::erase_if(r.samples, [](const ImuSample& s) { return s.t > 10.0 && s.t < 16.0; });
  // Batch: no increment is integrated across the gap; the attitude after it is tied to the one before
  // by the attitude spline's smoothness and the bias random walk alone (measured shift 0.44°). Madgwick restarts after the gap (kMadgwickRestartGap; shift 0.02°;
  // without the restart its RMS error was 57× the clean run's, from one propagation step over 6 s).
  EXPECT_LT(batch_shift(r), 0.7);
  EXPECT_LT(filter_shift(r), 0.15);
  EXPECT_LT(filter_error(r), 1.2 * filter_error(sim().recording));
}

TEST(ImuBadData, Outliers) {
  ImuRecording r = sim().recording;
  std::mt19937_64 rng(9);
  std::bernoulli_distribution pick(0.01);
  std::normal_distribution<double> n(0.0, 1.0);
  const SimulationSettings ss = test::standard_recording(false, kDuration);
  for (ImuSample& s : r.samples) {
    if (pick(rng)) s.accel += 100.0 * ss.accel_noise * Eigen::Vector3d(n(rng), n(rng), n(rng));
    if (pick(rng)) s.mag += 100.0 * ss.mag_noise * ss.field_strength * Eigen::Vector3d(n(rng), n(rng), n(rng));
  }
  ImuSettings plain = ImuSettings::consumer_mems();
  plain.loss = RobustLoss::kNone;
  const std::vector<S3> clean_plain = batch(sim().recording, plain);
  // The disturbance detection and the default Cauchy loss all but ignore them (measured shift 0.047°);
  // least squares follows them (0.085°, 0.52° on the 20 s run, before the detection); Madgwick's normalized gradient step bounds any one sample's
  // influence to β Δt (0.026°).
  EXPECT_LT(batch_shift(r), 0.08);
#if !defined(CTOPT_SANITIZED)
  // The contrast with least squares, as measured in the Release build (g++ -O3: 0.085°). The clang
  // sanitizer build (-O0 tests, -O1 libraries) ends the non-robust solve elsewhere (0.043°): the
  // contrast is a property of that build's arithmetic, not of memory or undefined behaviour.
  EXPECT_GT(rms_angle(r, batch(r, plain), clean_plain, "none"), 0.05);
#endif
  EXPECT_LT(filter_shift(r), 0.05);
}

}  // namespace
}  // namespace ctopt::imu
