// Windowed processing (settings.window_length, window_overlap): a recording longer than one window
// gives a continuous estimate (no jump at the joins) as accurate as one window over the whole
// recording; the progress callback; determinism across thread counts.
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace ctopt::imu {
namespace {

// 150 s in 60 s windows in the Release build. The sanitizer build (CTOPT_SANITIZED) runs the same
// checks with the same bounds on 100 s in 40 s windows (three windows, as in Release; measured there:
// windowed RMS 0.15° against the single window's 0.21°). Shorter is too short: the windowed RMS is
// 1.8x the single window's on 75 s in 30 s windows and 2.3x on 40 s in 16 s windows, not within 1.3x.
#if defined(CTOPT_SANITIZED)
constexpr double kDuration = 100.0;
constexpr double kWindow = 40.0;
#else
constexpr double kDuration = 150.0;
constexpr double kWindow = 60.0;
#endif

/// Largest angle (deg) between the estimate's and the truth's rotation from sample k to k + 1: a
/// jump of the estimate shows up here.
double max_step_error(const SimulatedRecording& sim, const OrientationEstimate& est) {
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < sim.truth.size(); ++k) {
    const S3 de = est.attitude[k + 1] * est.attitude[k].inverse();
    const S3 dt = sim.truth[k + 1] * sim.truth[k].inverse();
    worst = std::max(worst, test::angle_deg(de, dt));
  }
  return worst;
}

TEST(ImuWindowing, JoinsAreContinuousAndAsAccurateAsOneWindow) {
  SimulationSettings cfg;
  cfg.duration = kDuration;
  cfg.seed = 21;
  const SimulatedRecording sim = simulate_recording(cfg);
  ImuSettings s = ImuSettings::consumer_mems();
  s.window_length = kWindow;
  s.window_overlap = 5.0;
  std::vector<std::pair<int, int>> calls;
  const OrientationEstimate windowed =
      estimate_orientation(sim.recording, s, [&](int done, int total) { calls.emplace_back(done, total); });
  ImuSettings single = s;
  single.window_length = kDuration + 1.0;
  const OrientationEstimate whole = estimate_orientation(sim.recording, single);
  ASSERT_GE(windowed.windows, 3);
  EXPECT_EQ(whole.windows, 1);
  ASSERT_EQ(calls.size(), static_cast<std::size_t>(windowed.windows));
  for (std::size_t i = 0; i < calls.size(); ++i) {
    EXPECT_EQ(calls[i], std::make_pair(static_cast<int>(i) + 1, windowed.windows));
  }

  const test::ErrorStats ew = test::motion_errors(sim, windowed, test::angle_deg);
  const test::ErrorStats e1 = test::motion_errors(sim, whole, test::angle_deg);
  const double step_w = max_step_error(sim, windowed), step_1 = max_step_error(sim, whole);
  std::printf("windowed (%d windows): RMS %.3f max %.3f deg, max step error %.4f deg; one window: RMS %.3f max %.3f "
              "deg, max step error %.4f deg\n",
              windowed.windows, ew.rms, ew.max, step_w, e1.rms, e1.max, step_1);
  EXPECT_LT(ew.rms, 1.3 * e1.rms + 0.03);
  EXPECT_LT(ew.max, 1.0);
  // No jump: the sample-to-sample rotation matches the truth's as closely as in one window.
  EXPECT_LT(step_w, 2.0 * step_1 + 0.01);
  // The two estimates agree everywhere, the joins included, within the heading's own uncertainty: the
  // field heading may drift where the sensor moves (ImuSettings::field_heading_walk), so the heading
  // is determined to the posterior σ the estimate reports (0.5–0.7° here; measured largest difference
  // 0.65°).
  double diff = 0.0;
  for (std::size_t k = 0; k < sim.truth.size(); ++k) {
    diff = std::max(diff, test::angle_deg(windowed.attitude[k], whole.attitude[k]));
  }
  ASSERT_TRUE(whole.sigma_available) << whole.sigma_failure;
  const double sigma_deg = whole.max_heading_sigma * 180.0 / std::numbers::pi;
  std::printf("largest difference windowed - one window %.3f deg; largest posterior heading sigma %.3f deg\n", diff,
              sigma_deg);
  EXPECT_LT(diff, 1.5 * sigma_deg);
}

TEST(ImuWindowing, ResultDoesNotDependOnThreads) {
  SimulationSettings cfg;
  cfg.duration = 30.0;
  cfg.seed = 22;
  const SimulatedRecording sim = simulate_recording(cfg);
  ImuSettings s = ImuSettings::consumer_mems();
  s.window_length = 14.0;
  s.window_overlap = 3.0;
  const OrientationEstimate one = estimate_orientation(sim.recording, s);
  s.threads = 2;
  const OrientationEstimate two = estimate_orientation(sim.recording, s);
  ASSERT_EQ(one.attitude.size(), two.attitude.size());
  for (std::size_t k = 0; k < one.attitude.size(); ++k) {
    ASSERT_EQ(one.attitude[k].coeffs(), two.attitude[k].coeffs()) << k;
    ASSERT_EQ(one.gyro_bias[k], two.gyro_bias[k]) << k;
  }
  EXPECT_EQ(one.dip_angle, two.dip_angle);
  EXPECT_EQ(one.iterations, two.iterations);
}

}  // namespace
}  // namespace ctopt::imu
