/// \file
/// ctopt/spacecraft/metric.hpp — the error metric of Section V: MADE(ΔT), Eq. (64).
///
///     MADE(ΔT) = (1/|U|) Σ_{t ∈ U} d_angle(q̂(t), q(t)),
///
/// d_angle the Riemannian distance of the two rotations in degrees (the rotation angle of
/// q̂ q⁻¹, 2 atan2(|ε|, |η|) for its quaternion, invariant under q → −q), U the ground-truth times
/// (10 Hz) in ]T − ΔT, T]; for a discrete estimator U is restricted to its sample_times() (matched
/// within 1e-6 s).
#pragma once

#include <span>

#include "ctopt/lie/s3.hpp"
#include "ctopt/spacecraft/simulation.hpp"
#include "ctopt/spacecraft/trajectory.hpp"

namespace ctopt::spacecraft {

/// Rotation angle between the rotations of a and b, degrees, in [0, 180].
double angular_distance_deg(const S3& a, const S3& b);

/// MADE(ΔT) of Eq. (64) over the truth samples in ]T − ΔT, T] (see header), degrees. Throws
/// ctopt::InvalidArgument naming T and ΔT if ΔT is not positive or finite or U is empty, and
/// ctopt::DomainError if the estimate is not finite at a time of U.
double made(std::span<const TruthSample> truth, const AttitudeTrajectory& estimate, double T, double window);

}  // namespace ctopt::spacecraft
