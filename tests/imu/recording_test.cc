// ctopt/imu/recording.hpp: validate_recording names the sample, the value and what was expected.
#include "ctopt/imu/recording.hpp"

#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "imu/recording_fixture.hpp"

namespace ctopt::imu {
namespace {

using test::small_recording;
using test_support::expect_invalid;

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

}  // namespace
}  // namespace ctopt::imu
