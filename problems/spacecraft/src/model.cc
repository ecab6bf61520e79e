// The spacecraft model of Section IV.B/C: thruster torque (Eq. 57-61) and Euler's equation (Eq. 52).
#include "ctopt/spacecraft/model.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace ctopt::spacecraft {
namespace {

// Eq. (57)-(60).
const Eigen::Vector3d kAmplitude(0.001, 0.0005, 0.00075);                 // a_τ, N m
const Eigen::Vector3d kFrequency(0.1, 0.05, 0.075);                        // ω_τ, rad/s
const Eigen::Vector3d kPhase(0.0, 1.57079632679489661923, -0.78539816339744830962);  // φ_τ, rad
const Eigen::Vector3d kOffset(0.005, -0.005, 0.0);                         // τ_0, N m

}  // namespace

Eigen::Vector3d SpacecraftModel::torque(double t) const {
  if (thruster_factor == 0.0) return Eigen::Vector3d::Zero();
  Eigen::Vector3d tau;
  for (int i = 0; i < 3; ++i) tau(i) = kAmplitude(i) * std::sin(t * kFrequency(i) + kPhase(i)) + kOffset(i);
  return thruster_factor * tau;  // Eq. (61)
}

Eigen::Vector3d SpacecraftModel::angular_acceleration(const Eigen::Vector3d& omega,
                                                      const Eigen::Vector3d& torque) const {
  // Eq. (52) solved for ω̇.
  return inertia.inverse() * (torque - omega.cross(inertia * omega));
}

}  // namespace ctopt::spacecraft
