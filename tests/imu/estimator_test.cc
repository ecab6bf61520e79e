// ctopt/imu/estimator.hpp: estimate_orientation's input checks and the shortest recording it takes.
#include "ctopt/imu/estimator.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "imu/recording_fixture.hpp"

namespace ctopt::imu {
namespace {

using test::small_recording;
using test_support::expect_invalid;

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

}  // namespace
}  // namespace ctopt::imu
