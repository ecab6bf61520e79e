// The batch estimate against the filter baseline (Madgwick, ctopt/imu/filter_baseline.hpp) on the
// same synthetic recordings as accuracy_test.cc: the Riemannian orientation error during motion of
// estimate_orientation with its defaults, and of the filter at its default gain and at the best of a
// sweep of gains chosen with the truth (the most favourable filter a user could tune). The numbers
// printed here are the ones docs/IMU.md records ("Against a filter").
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "ctopt/imu/filter_baseline.hpp"
#include "test_support.hpp"

namespace ctopt::imu {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr double kDuration = 40.0;
constexpr double kDisturbance = 5.0;
#else
constexpr double kDuration = 180.0;
constexpr double kDisturbance = 20.0;
#endif

SimulationSettings recording_settings(bool disturbed) {
  SimulationSettings s;
  s.duration = kDuration;
  s.rate = 100.0;
  s.seed = 11;
  s.magnetic_disturbance = disturbed;
  s.acceleration_bursts = disturbed;
  s.disturbance_duration = kDisturbance;
  return s;
}

test::ErrorStats filter_errors(const SimulatedRecording& sim, double beta) {
  MadgwickSettings m;
  m.beta = beta;
  const MadgwickEstimate f = madgwick_filter(sim.recording, m);
  OrientationEstimate as_estimate;
  as_estimate.attitude = f.attitude;
  return test::motion_errors(sim, as_estimate, test::angle_deg);
}

void compare(bool disturbed) {
  const SimulatedRecording sim = simulate_recording(recording_settings(disturbed));
  const test::ErrorStats batch =
      test::motion_errors(sim, estimate_orientation(sim.recording, ImuSettings::consumer_mems()), test::angle_deg);
  const test::ErrorStats filter_default = filter_errors(sim, MadgwickSettings{}.beta);
  test::ErrorStats filter_best{std::numeric_limits<double>::infinity(), 0.0, 0};
  double best_beta = 0.0;
  for (const double beta : {0.005, 0.01, 0.02, 0.041, 0.1, 0.2, 0.5}) {
    const test::ErrorStats e = filter_errors(sim, beta);
    std::printf("  %s: madgwick beta %.3g: RMS %.3f deg, max %.3f deg\n", disturbed ? "disturbed" : "undisturbed", beta,
                e.rms, e.max);
    if (e.rms < filter_best.rms) filter_best = e, best_beta = beta;
  }
  std::printf("%s: batch RMS %.3f deg (max %.3f); madgwick default beta: RMS %.3f (max %.3f); best beta %.3g: RMS "
              "%.3f (max %.3f)\n",
              disturbed ? "disturbed" : "undisturbed", batch.rms, batch.max, filter_default.rms, filter_default.max,
              best_beta, filter_best.rms, filter_best.max);
  // The batch estimate sees the whole recording: it must clearly beat even the best-tuned filter.
  EXPECT_LT(batch.rms, 0.6 * filter_best.rms);
  EXPECT_LT(batch.max, filter_best.max);
}

TEST(ImuAgainstFilter, BatchBeatsTheBestTunedMadgwickFilterUndisturbed) { compare(false); }

TEST(ImuAgainstFilter, BatchBeatsTheBestTunedMadgwickFilterWithDisturbances) { compare(true); }

}  // namespace
}  // namespace ctopt::imu
