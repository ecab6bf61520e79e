// Tests of the Madgwick filter baseline (ctopt/imu/filter_baseline.hpp) on noise-free synthetic
// motion (tests/imu/motion_test_support.hpp): the start, tracking, convergence from a wrong start,
// the IMU-only form, the bias term, the gradient against finite differences, and the error paths.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/imu/filter_baseline.hpp"
#include "imu/motion_test_support.hpp"

namespace ctopt::imu {
namespace {

using test_motion::tilt_error;
using test_motion::tumbling_motion;
constexpr double kDeg = M_PI / 180.0;

S3 some_attitude(double a, double b, double c) { return S3::exp(Eigen::Vector3d(a, b, c)); }

double max_error(const std::vector<S3>& estimate, const std::vector<S3>& truth, std::size_t from = 0) {
  double worst = 0.0;
  for (std::size_t k = from; k < truth.size(); ++k) worst = std::max(worst, rotation_angle_between(estimate[k], truth[k]));
  return worst;
}

TEST(MadgwickFilter, StartsAtTheExactTiltAndHeadingOfTheFirstSample) {
  for (const S3& q : {S3::identity(), some_attitude(0.3, -0.2, 0.9), some_attitude(-1.2, 0.4, 0.1),
                      some_attitude(1.5, 0.0, 0.0) /* nearly upside down */}) {
    const ImuSample s = test_motion::exact_sample(0.0, q, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    EXPECT_LT(rotation_angle_between(attitude_from_gravity_and_field(s.accel, s.mag, true), q), 1e-12) << q;
    // Without the magnetometer only the tilt is determined.
    EXPECT_LT(tilt_error(attitude_from_gravity_and_field(s.accel, s.mag, false), q), 1e-12) << q;
  }
  // Upside down exactly (the shortest tilt is a half turn).
  const S3 flipped = S3::exp(Eigen::Vector3d(M_PI / 2, 0.0, 0.0));
  EXPECT_LT(tilt_error(attitude_from_gravity_and_field(flipped.act(Eigen::Vector3d::UnitZ()), Eigen::Vector3d::Zero(), false),
                       flipped),
            1e-12);
}

TEST(MadgwickFilter, StaticRecordingStaysAtTheExactAttitude) {
  const S3 q0 = some_attitude(0.4, -0.7, 1.1);
  const auto m = tumbling_motion(5.0, 100.0, q0, Eigen::Vector3d::Zero(), /*still=*/true);
  for (const bool mag : {true, false}) {
    MadgwickSettings s;
    s.use_magnetometer = mag;
    s.zeta = 0.01;
    const MadgwickEstimate f = madgwick_filter(m.recording, s);
    ASSERT_EQ(f.attitude.size(), m.recording.size());
    ASSERT_EQ(f.gyro_bias.size(), m.recording.size());
    if (mag) {
      EXPECT_LT(max_error(f.attitude, m.truth), 1e-9);
      EXPECT_NEAR(f.dip_angle, test_motion::kDip, 1e-9);
    } else {
      for (std::size_t k = 0; k < m.truth.size(); ++k) EXPECT_LT(tilt_error(f.attitude[k], m.truth[k]), 1e-9);
      EXPECT_EQ(f.dip_angle, 0.0);
    }
    EXPECT_LT(f.gyro_bias.back().norm(), 1e-9);
  }
}

TEST(MadgwickFilter, TracksNoiseFreeTumblingMotion) {
  const auto m = tumbling_motion(30.0, 100.0, some_attitude(0.2, 0.5, -0.3));
  const MadgwickEstimate f = madgwick_filter(m.recording, MadgwickSettings{});
  ASSERT_EQ(f.attitude.size(), m.recording.size());
  // The normalized gradient step moves the estimate by up to 2 β Δt = 0.05 deg per sample.
  EXPECT_LT(max_error(f.attitude, m.truth), 0.1 * kDeg);
  EXPECT_NEAR(f.dip_angle, test_motion::kDip, 0.1 * kDeg);
  // The gyro alone (β = 0) integrates without error here too: the step is exact up to O(Δt³).
  MadgwickSettings gyro_only;
  gyro_only.beta = 0.0;
  EXPECT_LT(max_error(madgwick_filter(m.recording, gyro_only).attitude, m.truth), 0.01 * kDeg);
}

TEST(MadgwickFilter, ConvergesFromAWrongStart) {
  const auto m = tumbling_motion(20.0, 100.0, some_attitude(-0.4, 0.1, 0.8));
  MadgwickSettings s;
  s.beta = 0.1;
  s.initial_attitude = S3::exp(Eigen::Vector3d(0.2, -0.15, 0.1)) * m.truth[0];  // about 30 deg off
  ASSERT_GT(rotation_angle_between(*s.initial_attitude, m.truth[0]), 25.0 * kDeg);
  const MadgwickEstimate f = madgwick_filter(m.recording, s);
  // The correction turns at 2 β = 11.5 deg/s at most: converged after 10 s.
  EXPECT_LT(max_error(f.attitude, m.truth, 1000), 0.1 * kDeg);
  // Without the field only the tilt converges; the heading error stays.
  s.use_magnetometer = false;
  const MadgwickEstimate g = madgwick_filter(m.recording, s);
  double worst_tilt = 0.0;
  for (std::size_t k = 1000; k < m.truth.size(); ++k) worst_tilt = std::max(worst_tilt, tilt_error(g.attitude[k], m.truth[k]));
  EXPECT_LT(worst_tilt, 0.1 * kDeg);
  EXPECT_GT(rotation_angle_between(g.attitude.back(), m.truth.back()), 5.0 * kDeg);
}

TEST(MadgwickFilter, ImuOnlyGetsTheTiltRight) {
  const auto m = tumbling_motion(30.0, 100.0, some_attitude(0.9, -0.3, 0.2));
  MadgwickSettings s;
  s.use_magnetometer = false;
  const MadgwickEstimate f = madgwick_filter(m.recording, s);
  for (std::size_t k = 0; k < m.truth.size(); ++k) ASSERT_LT(tilt_error(f.attitude[k], m.truth[k]), 0.1 * kDeg) << k;
  EXPECT_EQ(f.dip_angle, 0.0);
  // The magnetometer's readings are not used: garbage there changes nothing.
  ImuRecording garbage = m.recording;
  for (ImuSample& x : garbage.samples) x.mag = Eigen::Vector3d(1e6, -3.0, 0.5);
  const MadgwickEstimate g = madgwick_filter(garbage, s);
  for (std::size_t k = 0; k < m.truth.size(); k += 100) EXPECT_EQ(g.attitude[k].coeffs(), f.attitude[k].coeffs());
}

TEST(MadgwickFilter, BiasTermReducesTheErrorOfABiasedGyro) {
  const Eigen::Vector3d bias(0.02, -0.015, 0.01);  // rad/s
  const auto m = tumbling_motion(60.0, 100.0, some_attitude(0.1, 0.2, 0.3), bias);
  MadgwickSettings plain;
  MadgwickSettings compensated;
  compensated.zeta = 0.05;
  const MadgwickEstimate a = madgwick_filter(m.recording, plain);
  const MadgwickEstimate b = madgwick_filter(m.recording, compensated);
  const std::size_t last_half = m.truth.size() / 2;
  EXPECT_LT(max_error(b.attitude, m.truth, last_half), 0.5 * max_error(a.attitude, m.truth, last_half));
  EXPECT_LT((b.gyro_bias.back() - bias).norm(), 0.3 * bias.norm());
  for (const Eigen::Vector3d& x : a.gyro_bias) EXPECT_EQ(x, Eigen::Vector3d::Zero());
}

TEST(MadgwickFilter, GradientIsTheAmbientGradientOfTheHalfSquaredResidual) {
  const S3 q = some_attitude(0.3, -0.8, 0.5);
  const Eigen::Vector3d d = Eigen::Vector3d(0.1, 0.6, -0.8).normalized();
  const Eigen::Vector3d s = Eigen::Vector3d(-0.5, 0.2, 0.7).normalized();
  const auto cost = [&](const Eigen::Vector4d& x) {
    const Eigen::Vector4d p(d(0), d(1), d(2), 0.0);
    const Eigen::Vector4d xbar(-x(0), -x(1), -x(2), x(3));
    return 0.5 * (S3::algebra_product(S3::algebra_product(x, p), xbar).head<3>() - s).squaredNorm();
  };
  const Eigen::Vector4d g = madgwick_gradient(q, d, s);
  constexpr double h = 1e-6;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector4d e = Eigen::Vector4d::Zero();
    e(i) = h;
    EXPECT_NEAR(g(i), (cost(q.coeffs() + e) - cost(q.coeffs() - e)) / (2 * h), 1e-8) << i;
  }
  // Zero where the prediction matches the measurement.
  EXPECT_LT(madgwick_gradient(q, d, q.act(d)).norm(), 1e-15);
}

TEST(MadgwickFilter, ErrorPaths) {
  const auto m = tumbling_motion(1.0, 50.0, S3::identity());
  MadgwickSettings s;
  s.beta = -1.0;
  ctopt::test_support::expect_invalid([&] { madgwick_filter(m.recording, s); }, "MadgwickSettings: beta = -1, expected a finite gain >= 0");
  s.beta = 0.1;
  s.zeta = std::numeric_limits<double>::quiet_NaN();
  ctopt::test_support::expect_invalid([&] { madgwick_filter(m.recording, s); }, "MadgwickSettings: zeta = nan, expected a finite gain >= 0");
  s.zeta = 0.0;
  ImuRecording free_fall = m.recording;
  free_fall.samples[0].accel.setZero();
  ctopt::test_support::expect_throw_with<InvalidArgument>(
      [&] { madgwick_filter(free_fall, s); },
      {"madgwick_filter: cannot start at sample 0 (t = 0 s)", "accelerometer reading [0, 0, 0] has no direction"});
  // With a given start a zero reading only skips that sample's correction.
  s.initial_attitude = S3::identity();
  EXPECT_EQ(madgwick_filter(free_fall, s).attitude.size(), free_fall.size());
  s.initial_attitude.reset();
  ctopt::test_support::expect_invalid(
      [] { attitude_from_gravity_and_field(Eigen::Vector3d(0, 0, 9.8), Eigen::Vector3d(0, std::nan(""), 1), true); },
      "magnetometer reading [0, nan, 1] is not finite");
  // The recording is checked by validate_recording (its message is that function's).
  ImuRecording one;
  one.samples.push_back(m.recording.samples[0]);
  EXPECT_THROW(madgwick_filter(one, s), InvalidArgument);
  ImuRecording backwards = m.recording;
  backwards.samples[3].t = backwards.samples[1].t;
  EXPECT_THROW(madgwick_filter(backwards, s), InvalidArgument);
  // A repeated time is skipped by default (tests/imu/bad_data_test.cc), rejected on request.
  ImuRecording repeated = m.recording;
  repeated.samples[3].t = repeated.samples[2].t;
  EXPECT_EQ(madgwick_filter(repeated, s).data.repeated, 1);
  s.bad_samples = BadDataPolicy::kReject;
  EXPECT_THROW(madgwick_filter(repeated, s), InvalidArgument);
}

}  // namespace
}  // namespace ctopt::imu
