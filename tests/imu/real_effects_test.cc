// What the real recordings taught (docs/IMU.md, "Real recordings"), as simulated recordings: fast
// motion at BROAD's rates, a gyro with scale errors, a magnetometer that lags, tapping and vibration,
// a magnet passing and a field that turns where the sensor moves. Each test states the bound and
// prints the error (the table in docs/IMU.md); fixed seeds.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "ctopt/imu/estimator.hpp"
#include "ctopt/imu/simulation.hpp"
#include "imu/test_support.hpp"

namespace ctopt::imu {
namespace {

/// Heading error (rotation about the earth's vertical) of est against truth, degrees.
double heading_deg(const S3& est, const S3& truth) {
  // q_est = q_true ⊗ d with d in the earth frame; the heading is d's rotation about z.
  const S3 d = truth.inverse() * est;
  return 2.0 * std::atan(std::abs(d.coeffs()(2) / d.coeffs()(3))) * 180.0 / std::numbers::pi;
}

/// A BROAD-like recording: 286 Hz, rest at the start and the end, motion in between: 90 s (10 s of
/// rest, 35 s stretches of motion) in the Release build; in the sanitizer build (CTOPT_SANITIZED) the
/// same tests with the same bounds on half of it, 45 s (5 s of rest, 17.5 s stretches), which
/// halves their 83 s there.
SimulationSettings broad_like(std::uint64_t seed) {
  SimulationSettings s;
#if defined(CTOPT_SANITIZED)
  s.duration = 45.0;
  s.rest_duration = 5.0;
  s.motion_duration = 17.5;
#else
  s.duration = 90.0;
  s.rest_duration = 10.0;
  s.motion_duration = 35.0;
#endif
  s.rate = 286.0;
  s.seed = seed;
  return s;
}

struct Errors {
  double total = 0.0, tilt = 0.0, heading = 0.0;
};

Errors run(const SimulationSettings& cfg, const char* name) {
  const SimulatedRecording sim = simulate_recording(cfg);
  const OrientationEstimate est = estimate_orientation(sim.recording, ImuSettings::consumer_mems());
  Errors e;
  e.total = test::motion_errors(sim, est, test::angle_deg).rms;
  e.tilt = test::motion_errors(sim, est, test::tilt_deg).rms;
  e.heading = test::motion_errors(sim, est, heading_deg).rms;
  std::printf("%-40s total %.3f deg, tilt %.3f deg, heading %.3f deg (RMS in motion); converged %s\n", name, e.total,
              e.tilt, e.heading, est.converged ? "yes" : "no");
  EXPECT_TRUE(est.converged) << name;
  return e;
}

TEST(ImuRealEffects, FastRotationAtTheBenchmarksRatesIsFollowed) {
  // Peaks of 10–20 rad/s with reversals at up to 3 Hz, and a gyro whose scale is off by ~0.3 %.
  SimulationSettings cfg = broad_like(31);
  cfg.max_rate = 5.0;
  cfg.max_frequency = 3.0;
  cfg.gyro_scale_error = 0.003;
  const Errors e = run(cfg, "fast rotation, gyro scale error");
  EXPECT_LT(e.total, 1.0);
  EXPECT_LT(e.tilt, 0.5);
}

TEST(ImuRealEffects, ALaggingMagnetometerDoesNotTurnTheHeading) {
  SimulationSettings cfg = broad_like(32);
  cfg.max_rate = 3.0;
  cfg.max_frequency = 2.0;
  cfg.mag_delay = 0.0105;  // 3 samples at 286 Hz
  const Errors e = run(cfg, "magnetometer 10.5 ms late");
  EXPECT_LT(e.heading, 1.0);
}

TEST(ImuRealEffects, TappingAndVibrationDoNotTiltTheEstimate) {
  SimulationSettings cfg = broad_like(33);
  cfg.max_rate = 2.0;
  cfg.tapping = true;
  cfg.vibration = true;
  cfg.acceleration_bursts = true;
  cfg.burst_acceleration = 5.0;
  const Errors e = run(cfg, "tapping, vibration, 5 m/s^2 bursts");
  EXPECT_LT(e.tilt, 0.5);
  EXPECT_LT(e.total, 1.0);
}

TEST(ImuRealEffects, APassingMagnetDoesNotPullTheHeading) {
  SimulationSettings cfg = broad_like(34);
  cfg.max_rate = 2.0;
  cfg.magnet_passes = 3;
  cfg.magnet_strength = 1.5;
  const Errors e = run(cfg, "three passing magnets (1.5 x the field)");
  EXPECT_LT(e.heading, 1.0);
}

// A documented limitation (docs/IMU.md, "Limitations"), tested as one: the field of the volume the
// sensor moves in is turned by 3° against the field where it rests (north). A filter that follows the
// field is 3° off in heading while moving; the field-heading walk (0.1°/√s while moving) is too stiff
// to take the whole turn at the start of the motion and too loose to refuse it, so the estimate ends
// between: measured 2.8° heading RMS. The test holds what the estimator does achieve — a heading
// error below the turn itself (better than following the field), the tilt untouched — so that a
// change that makes the turn worse fails; a fix of the limitation should tighten the heading bound.
TEST(ImuRealEffects, AFieldTurnedWhereTheSensorMovesCostsLessThanTheTurnInHeading) {
  SimulationSettings cfg = broad_like(35);
  cfg.max_rate = 2.0;
  const double turn_deg = 3.0;
  cfg.motion_field_rotation = turn_deg * std::numbers::pi / 180.0;
  const Errors e = run(cfg, "field turned by 3 deg where it moves");
  EXPECT_LT(e.heading, turn_deg);
  EXPECT_LT(e.tilt, 0.5);
}

}  // namespace
}  // namespace ctopt::imu
