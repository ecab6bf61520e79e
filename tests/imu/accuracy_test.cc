// The must-show accuracy of estimate_orientation on synthetic recordings with consumer-MEMS noise
// and bias (ctopt/imu/simulation.hpp): the Riemannian orientation error (angle of q_est q_true⁻¹)
// during motion, undisturbed and with a 30° magnetic disturbance for 20 s plus 2 m/s²
// linear-acceleration bursts. 3 min at 100 Hz (40 s under ASan, with a 5 s disturbance).
#include <cstdio>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace ctopt::imu {
namespace {

TEST(ImuAccuracy, BelowOneDegreeDuringMotionUndisturbed) {
  const SimulatedRecording sim = simulate_recording(test::standard_recording(false));
  const OrientationEstimate est = estimate_orientation(sim.recording, ImuSettings::consumer_mems());
  const test::ErrorStats e = test::motion_errors(sim, est, test::angle_deg);
  std::printf("undisturbed: RMS %.3f deg, max %.3f deg over %d samples in motion, %d windows, %d iterations\n", e.rms,
              e.max, e.count, est.windows, est.iterations);
  EXPECT_GT(e.count, 1000);
  EXPECT_LT(e.max, 1.0);
  EXPECT_LT(e.rms, 0.5);
  EXPECT_TRUE(est.converged);
  EXPECT_NEAR(est.dip_angle, test::standard_recording(false).dip, 0.01);
  for (std::size_t k = 0; k < sim.bias.size(); ++k) EXPECT_LT((est.gyro_bias[k] - sim.bias[k]).norm(), 0.003) << k;
  // Nothing to downweight without disturbances (a few noise tails at most).
  EXPECT_LT(est.downweighted_accel, 10);
  EXPECT_LT(est.downweighted_mag, 10);
}

TEST(ImuAccuracy, BelowTwoDegreesWithMagneticDisturbanceAndAccelerationBursts) {
  const SimulatedRecording sim = simulate_recording(test::standard_recording(true));
  const OrientationEstimate est = estimate_orientation(sim.recording, ImuSettings::consumer_mems());
  const test::ErrorStats e = test::motion_errors(sim, est, test::angle_deg);
  std::printf("disturbed: RMS %.3f deg, max %.3f deg; field disturbed %.1f %% of the samples; %d velocity and %d "
              "heading terms downweighted\n",
              e.rms, e.max, 100.0 * est.mag_disturbed_fraction, est.downweighted_accel, est.downweighted_mag);
  EXPECT_LT(e.max, 2.0);
  EXPECT_LT(e.rms, 1.0);
  // The disturbance detection (detect_magnetic_disturbance) leaves the disturbed field out: it lasts
  // kStandardDisturbance s (plus its 0.5 s ramps and the detector's 0.5 s margins), and little else is.
  const double share = test::kStandardDisturbance / sim.recording.duration();
  EXPECT_GT(est.mag_disturbed_fraction, 0.8 * share);
  EXPECT_LT(est.mag_disturbed_fraction, share + 4.0 / sim.recording.duration());

  // Without the detection (tolerances out of reach) the heading follows the disturbed field: the
  // detection, not the robust loss, is what keeps the error small (measured: max 1.95° with the
  // Cauchy loss and without, 0.88° with the detection).
  ImuSettings blind = ImuSettings::consumer_mems();
  blind.mag_norm_tolerance = 1e3;
  blind.mag_dip_tolerance = 1e3;
  const OrientationEstimate ls = estimate_orientation(sim.recording, blind);
  const test::ErrorStats f = test::motion_errors(sim, ls, test::angle_deg);
  std::printf("disturbed, no disturbance detection: RMS %.3f deg, max %.3f deg\n", f.rms, f.max);
  EXPECT_GT(f.max, 2.0 * e.max);
}

}  // namespace
}  // namespace ctopt::imu
