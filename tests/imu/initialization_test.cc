// ctopt/imu/initialization.hpp: the TRIAD attitude from one accelerometer and magnetometer vector
// (with its error paths) and the gyro integration of the start.
#include "ctopt/imu/initialization.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/imu/residuals.hpp"

namespace ctopt::imu {
namespace {

using test_support::expect_invalid;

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
