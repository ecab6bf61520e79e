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
  std::printf("disturbed: RMS %.3f deg, max %.3f deg; %d accelerometer and %d magnetometer samples downweighted\n",
              e.rms, e.max, est.downweighted_accel, est.downweighted_mag);
  EXPECT_LT(e.max, 2.0);
  EXPECT_LT(e.rms, 1.0);
  // The robust losses find the disturbed samples: the disturbance lasts kStandardDisturbance s at 25 Hz.
  EXPECT_GT(est.downweighted_mag, static_cast<int>(0.8 * 25.0 * test::kStandardDisturbance));
  EXPECT_GT(est.downweighted_accel, 0);

  // Plain least squares is visibly worse: the robust loss is what keeps the error small.
  ImuSettings plain = ImuSettings::consumer_mems();
  plain.loss = RobustLoss::kNone;
  const OrientationEstimate ls = estimate_orientation(sim.recording, plain);
  const test::ErrorStats f = test::motion_errors(sim, ls, test::angle_deg);
  std::printf("disturbed, least squares: RMS %.3f deg, max %.3f deg\n", f.rms, f.max);
  EXPECT_GT(f.max, 2.0 * e.max);
}

}  // namespace
}  // namespace ctopt::imu
