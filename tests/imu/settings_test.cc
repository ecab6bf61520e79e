// ImuSettings (defaults, validation messages), the robust-loss names, validate_recording and the
// TRIAD initialization (ctopt/imu/settings.hpp, recording.hpp, initialization.hpp).
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "ctopt/imu/estimator.hpp"
#include "ctopt/imu/initialization.hpp"
#include "ctopt/imu/residuals.hpp"

namespace ctopt::imu {
namespace {

/// Expects f() to throw ctopt::InvalidArgument whose message contains every one of `parts`.
template <class F>
void expect_invalid(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const InvalidArgument& e) {
    const std::string m = e.what();
    for (const std::string& p : parts) EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' not in: " << m;
  }
}

TEST(ImuSettings, DefaultsAreValid) {
  const ImuSettings s = ImuSettings::consumer_mems();
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.order, 4);
  EXPECT_EQ(s.loss, RobustLoss::kCauchy);
  EXPECT_TRUE(s.use_magnetometer);
  for (int o = ImuSettings::kMinOrder; o <= ImuSettings::kMaxOrder; ++o) {
    ImuSettings t = s;
    t.order = o;
    EXPECT_NO_THROW(t.validate()) << o;
  }
}

TEST(ImuSettings, ValidationNamesFieldValueAndRange) {
  const ImuSettings d = ImuSettings::consumer_mems();
  const auto with = [&](auto change) {
    ImuSettings s = d;
    change(s);
    return s;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { with([](ImuSettings& s) { s.gyro_noise_density = 0.0; }).validate(); },
                 {"gyro_noise_density = 0", "> 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.gyro_bias_walk = -1.0; }).validate(); }, {"gyro_bias_walk = -1"});
  expect_invalid([&] { with([&](ImuSettings& s) { s.accel_noise_density = nan; }).validate(); },
                 {"accel_noise_density = nan"});
  expect_invalid([&] { with([](ImuSettings& s) { s.mag_heading_noise = 0.0; }).validate(); }, {"mag_heading_noise"});
  expect_invalid([&] { with([](ImuSettings& s) { s.initial_bias_sigma = 0.0; }).validate(); }, {"initial_bias_sigma"});
  expect_invalid([&] { with([](ImuSettings& s) { s.gyro_scale_sigma = -0.1; }).validate(); },
                 {"gyro_scale_sigma = -0.1", ">= 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.gyro_timing = static_cast<GyroTiming>(7); }).validate(); },
                 {"gyro_timing = 7", "interval, instant or following"});
  expect_invalid([&] { with([](ImuSettings& s) { s.velocity_sigma = 0.0; }).validate(); }, {"velocity_sigma = 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.rest_velocity_sigma = -1.0; }).validate(); },
                 {"rest_velocity_sigma = -1"});
  expect_invalid([&] { with([](ImuSettings& s) { s.velocity_prior_spacing = 0.0; }).validate(); },
                 {"velocity_prior_spacing = 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.field_heading_walk = 0.0; }).validate(); }, {"field_heading_walk = 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.field_heading_walk_rest = 0.0; }).validate(); },
                 {"field_heading_walk_rest = 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.mag_delay = 2.0; }).validate(); },
                 {"mag_delay = 2", "[0, 1] s, or a negative value"});
  expect_invalid([&] { with([&](ImuSettings& s) { s.mag_delay = nan; }).validate(); }, {"mag_delay = nan"});
  expect_invalid([&] { with([](ImuSettings& s) { s.mag_norm_tolerance = 0.0; }).validate(); }, {"mag_norm_tolerance = 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.mag_dip_tolerance = 0.0; }).validate(); }, {"mag_dip_tolerance = 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.order = 2; }).validate(); }, {"order = 2", "3 ... 6"});
  expect_invalid([&] { with([](ImuSettings& s) { s.order = 7; }).validate(); }, {"order = 7", "3 ... 6"});
  expect_invalid([&] { with([](ImuSettings& s) { s.knot_spacing = 0.0; }).validate(); }, {"knot_spacing = 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.knot_spacing = 1000.0; }).validate(); },
                 {"knot_spacing = 1000", "window_length = 600"});
  expect_invalid([&] { with([](ImuSettings& s) { s.bias_knot_spacing = 0.0; }).validate(); }, {"bias_knot_spacing"});
  expect_invalid([&] { with([](ImuSettings& s) { s.bias_knot_spacing = 601.0; }).validate(); },
                 {"bias_knot_spacing = 601", "below window_length"});
  expect_invalid([&] { with([](ImuSettings& s) { s.field_knot_spacing = 0.0; }).validate(); }, {"field_knot_spacing = 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.loss = static_cast<RobustLoss>(9); }).validate(); },
                 {"loss = 9", "none, huber or cauchy"});
  expect_invalid([&] { with([](ImuSettings& s) { s.velocity_loss_scale = 0.0; }).validate(); }, {"velocity_loss_scale"});
  expect_invalid([&] { with([](ImuSettings& s) { s.mag_loss_scale = -2.0; }).validate(); }, {"mag_loss_scale = -2"});
  expect_invalid([&] { with([](ImuSettings& s) { s.initial_loss_scale = 0.0; }).validate(); }, {"initial_loss_scale = 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.window_length = 0.0; }).validate(); }, {"window_length = 0"});
  expect_invalid([&] { with([](ImuSettings& s) { s.window_overlap = 600.0; }).validate(); },
                 {"window_overlap = 600", "[0, window_length = 600)"});
  expect_invalid([&] { with([](ImuSettings& s) { s.window_overlap = -1.0; }).validate(); }, {"window_overlap = -1"});
  expect_invalid([&] { with([](ImuSettings& s) { s.max_iterations = 0; }).validate(); },
                 {"max_iterations = 0", "at least 1"});
  expect_invalid([&] { with([](ImuSettings& s) { s.threads = 0; }).validate(); }, {"threads = 0", "at least 1"});
}

TEST(ImuSettings, GyroTimingNamesRoundTrip) {
  for (GyroTiming t : {GyroTiming::kPrecedingInterval, GyroTiming::kInstantaneous, GyroTiming::kFollowingInterval}) {
    EXPECT_EQ(parse_gyro_timing(to_string(t)), t);
  }
  expect_invalid([] { parse_gyro_timing("midpoint"); }, {"'midpoint'", "expected interval, instant or following"});
}

TEST(ImuSettings, RobustLossNamesRoundTrip) {
  for (RobustLoss l : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    EXPECT_EQ(parse_robust_loss(to_string(l)), l);
  }
  EXPECT_EQ(to_string(RobustLoss::kCauchy), "cauchy");
  expect_invalid([] { parse_robust_loss("tukey"); }, {"'tukey'", "expected none, huber or cauchy"});
}

ImuRecording small_recording() {
  ImuRecording r;
  for (int k = 0; k < 3; ++k) {
    ImuSample x;
    x.t = 0.01 * k;
    x.accel = Eigen::Vector3d(0.0, 0.0, 9.81);
    x.mag = Eigen::Vector3d(0.0, 20.0, -40.0);
    r.samples.push_back(x);
  }
  return r;
}

TEST(ImuRecording, ValidationNamesTheSample) {
  EXPECT_NO_THROW(validate_recording(small_recording()));
  expect_invalid([] { validate_recording(ImuRecording{}); }, {"0 sample(s)", "at least two"});
  ImuRecording r = small_recording();
  r.samples[1].t = 0.0;
  expect_invalid([&] { validate_recording(r); }, {"sample 1", "t = 0", "strictly increasing"});
  r = small_recording();
  r.samples[2].t = std::numeric_limits<double>::infinity();
  expect_invalid([&] { validate_recording(r); }, {"sample 2", "t = inf", "finite time"});
  r = small_recording();
  r.samples[1].gyro(0) = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { validate_recording(r); }, {"sample 1", "gyro = [nan", "finite values"});
  r = small_recording();
  r.samples[2].accel(2) = std::numeric_limits<double>::infinity();
  expect_invalid([&] { validate_recording(r); }, {"sample 2", "accel", "finite values"});
  r = small_recording();
  r.samples[0].mag(1) = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { validate_recording(r); }, {"sample 0", "mag", "finite values"});
}

TEST(ImuEstimator, RejectsBadInput) {
  expect_invalid([] { estimate_orientation(ImuRecording{}, ImuSettings::consumer_mems()); }, {"at least two"});
  ImuSettings s = ImuSettings::consumer_mems();
  s.order = 8;
  expect_invalid([&] { estimate_orientation(small_recording(), s); }, {"order = 8"});
}

TEST(ImuEstimator, ARecordingShorterThanOneKnotIntervalStillGivesTheStaticAttitude) {
  // Three samples over 0.02 s (less than one knot spacing), at rest, level, heading north.
  const ImuRecording r = small_recording();
  const OrientationEstimate est = estimate_orientation(r, ImuSettings::consumer_mems());
  ASSERT_EQ(est.attitude.size(), 3u);
  EXPECT_EQ(est.windows, 1);
  for (const S3& q : est.attitude) EXPECT_LT(q.rotation_angle(), 1e-6) << q.coeffs().transpose();
  EXPECT_NEAR(est.dip_angle, std::atan2(40.0, 20.0), 1e-6);
}

TEST(ImuInitialization, TriadRecoversTheAttitude) {
  const S3 truth = S3::exp(Eigen::Vector3d(0.2, -0.5, 0.7));
  const Eigen::Matrix3d c = truth.rotation_matrix();
  const double dip = 1.1;
  const Eigen::Vector3d a = 9.81 * (c * earth_up()), m = 48.0 * (c * earth_field_direction(dip));
  EXPECT_LT((triad_attitude(a, m, true) * truth.inverse()).rotation_angle(), 1e-9);
  EXPECT_NEAR(dip_angle(a, m), dip, 1e-12);
  // Tilt only: the up axis is right, whatever the heading.
  const S3 tilt = triad_attitude(a, m, false);
  EXPECT_LT((tilt.rotation_matrix() * earth_up() - c * earth_up()).norm(), 1e-12);
  expect_invalid([] { triad_attitude(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), true); },
                 {"accelerometer vector", "non-zero"});
  expect_invalid([] { triad_attitude(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), true); },
                 {"magnetometer vector", "parallel"});
}

TEST(ImuInitialization, IntegrationFollowsAConstantRate) {
  // ω = (0, 0, 1) rad/s for 1 s: q(t) = exp(−½ ω t) q0 (Eq. 36); no correction (gain 0).
  std::vector<ImuSample> x(101);
  for (int k = 0; k <= 100; ++k) {
    x[static_cast<std::size_t>(k)].t = 0.01 * k;
    x[static_cast<std::size_t>(k)].gyro = Eigen::Vector3d(0.0, 0.0, 1.0) + Eigen::Vector3d(0.01, 0.0, 0.0);
  }
  const std::vector<S3> q = integrate_attitude(x, S3::identity(), Eigen::Vector3d(0.01, 0.0, 0.0), 0.0, true, 0.0);
  ASSERT_EQ(q.size(), 101u);
  EXPECT_LT((q.back() * S3::exp(Eigen::Vector3d(0.0, 0.0, -0.5)).inverse()).rotation_angle(), 1e-12);
}

}  // namespace
}  // namespace ctopt::imu
