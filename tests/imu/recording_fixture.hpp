// tests/imu/recording_fixture.hpp — the smallest valid recording: three samples over 0.02 s, at
// rest, level, heading north (field (0, 20, −40): dip atan2(40, 20)).
#pragma once

#include <Eigen/Core>

#include "ctopt/imu/recording.hpp"

namespace ctopt::imu::test {

/// Three samples at t = 0, 0.01, 0.02 s: gyro 0, accel (0, 0, 9.81), mag (0, 20, −40).
inline ImuRecording small_recording() {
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

}  // namespace ctopt::imu::test
