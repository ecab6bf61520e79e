// estimate_orientation without the magnetometer (use_magnetometer = false, `--no-mag`): the tilt
// (the up axis in sensor coordinates, heading-free) stays accurate, the heading is only the gyro's.
#include <cstdio>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace ctopt::imu {
namespace {

#if defined(CTOPT_SANITIZED)
constexpr double kDuration = 40.0;
#else
constexpr double kDuration = 180.0;
#endif

TEST(ImuNoMag, TiltStaysBelowHalfADegree) {
  SimulationSettings cfg;
  cfg.duration = kDuration;
  cfg.seed = 12;
  cfg.acceleration_bursts = true;
  const SimulatedRecording sim = simulate_recording(cfg);
  ImuSettings s = ImuSettings::consumer_mems();
  s.use_magnetometer = false;
  const OrientationEstimate est = estimate_orientation(sim.recording, s);
  const test::ErrorStats tilt = test::motion_errors(sim, est, test::tilt_deg);
  std::printf("no magnetometer: tilt RMS %.3f deg, max %.3f deg\n", tilt.rms, tilt.max);
  EXPECT_LT(tilt.max, 0.5);
  EXPECT_LT(tilt.rms, 0.2);
  EXPECT_EQ(est.dip_angle, 0.0);
  EXPECT_EQ(est.downweighted_mag, 0);
  // The heading drifts only as the integrated bias error: with the initial heading offset (an earth
  // rotation about up, q_est = q_true q_offset) removed, the full error stays within a few degrees.
  const S3 offset = sim.truth.front().inverse() * est.attitude.front();
  double worst = 0.0;
  for (std::size_t k = 0; k < sim.truth.size(); ++k) {
    worst = std::max(worst, test::angle_deg(est.attitude[k] * offset.inverse(), sim.truth[k]));
  }
  std::printf("no magnetometer: orientation error relative to the start %.3f deg at most\n", worst);
  EXPECT_LT(worst, 3.0);
}

}  // namespace
}  // namespace ctopt::imu
