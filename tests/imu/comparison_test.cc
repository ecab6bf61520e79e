// The batch estimate against the filter baseline (Madgwick, ctopt/imu/filter_baseline.hpp) on the
// same synthetic recordings as accuracy_test.cc: the Riemannian orientation error during motion of
// estimate_orientation with its defaults, and of the filter at its default gain and at the best of a
// sweep of gains chosen with the truth (the most favourable filter a user could tune). The numbers
// printed here are the ones docs/IMU.md records ("Against a filter"): the full 3-min recording of the
// Release build. The sanitizer build (CTOPT_SANITIZED) runs the same comparison with the same bounds
// on the 40 s variant of accuracy_test.cc (test::kStandardDuration, a 5 s disturbance), which costs a
// fifth of the 3-min run's 25 s + 49 s there: the memory and undefined-behaviour checks need the code
// paths, the figures of IMU.md are the Release build's.
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "ctopt/imu/filter_baseline.hpp"
#include "test_support.hpp"

namespace ctopt::imu {
namespace {

test::ErrorStats filter_errors(const SimulatedRecording& sim, double beta) {
  MadgwickSettings m;
  m.beta = beta;
  const MadgwickEstimate f = madgwick_filter(sim.recording, m);
  OrientationEstimate as_estimate;
  as_estimate.attitude = f.attitude;
  return test::motion_errors(sim, as_estimate, test::angle_deg);
}

void compare(bool disturbed) {
#if defined(CTOPT_SANITIZED)
  const SimulatedRecording sim = simulate_recording(test::standard_recording(disturbed));
#else
  const SimulatedRecording sim = simulate_recording(test::standard_recording(disturbed, 180.0, 20.0));
#endif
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
  // Measured: 0.65× undisturbed (0.356° against 0.547°; the field-heading walk, which the real
  // recordings need, leaves the heading looser than a homogeneous synthetic field would allow), 0.12×
  // disturbed.
  EXPECT_LT(batch.rms, 0.7 * filter_best.rms);
  EXPECT_LT(batch.max, filter_best.max);
}

TEST(ImuAgainstFilter, BatchBeatsTheBestTunedMadgwickFilterUndisturbed) { compare(false); }

TEST(ImuAgainstFilter, BatchBeatsTheBestTunedMadgwickFilterWithDisturbances) { compare(true); }

}  // namespace
}  // namespace ctopt::imu
