// ctopt/spacecraft/model.hpp: the thruster torque of Eq. (61) and Euler's equation.
#include "ctopt/spacecraft/model.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

namespace ctopt::spacecraft {
namespace {


TEST(SpacecraftModel, ThrusterTorqueIsEq61) {
  SpacecraftModel model;
  EXPECT_EQ(model.torque(12.3), Eigen::Vector3d::Zero());  // thruster off by default
  model.thruster_factor = 1.0;
  const Eigen::Vector3d tau0 = model.torque(0.0);
  EXPECT_NEAR(tau0.x(), 0.005, 1e-17);
  EXPECT_NEAR(tau0.y(), 0.0005 - 0.005, 1e-17);
  EXPECT_NEAR(tau0.z(), -0.00075 * std::sqrt(0.5), 1e-17);
  const double t = 37.0;
  const Eigen::Vector3d expected(0.001 * std::sin(0.1 * t) + 0.005, 0.0005 * std::sin(0.05 * t + std::numbers::pi / 2) - 0.005,
                                 0.00075 * std::sin(0.075 * t - std::numbers::pi / 4));
  EXPECT_LT((model.torque(t) - expected).norm(), 1e-17);
  model.thruster_factor = 0.4;
  EXPECT_LT((model.torque(t) - 0.4 * expected).norm(), 1e-17);
}

TEST(SpacecraftModel, AngularAccelerationIsEulersEquation) {
  const SpacecraftModel model;
  const Eigen::Vector3d omega(0.01, -0.02, 0.005), tau(1e-3, 2e-3, -5e-4);
  const Eigen::Vector3d alpha = model.angular_acceleration(omega, tau);
  const Eigen::Matrix3d inertia = Eigen::Vector3d(27.0, 17.0, 25.0).asDiagonal();
  EXPECT_LT((inertia * alpha + omega.cross(inertia * omega) - tau).norm(), 1e-18);  // Eq. (52)
}

}  // namespace
}  // namespace ctopt::spacecraft
