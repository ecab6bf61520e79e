/// \file
/// ctopt/spacecraft/uncertainty.hpp — what an estimate's posterior attitude covariance
/// (ctopt/spacecraft/attitude_covariance.hpp) says over the MADE window, and whether the error
/// agrees with it.
///
///     σ        = (1/n) Σ_i √(tr Σ_i)                      deg, the RMS rotation angle Σ_i predicts
///     Σ_I      = (1/n) Σ_i R̂_iᵀ Σ_i R̂_i                    the mean covariance in the inertial frame
///                                                         (R̂_i = R(q̂(t_i)), body ← inertial)
///     worst    = √λ_max(Σ_I) and its unit eigenvector      the least determined inertial axis
///     NEES     = (1/m) Σ_i e_iᵀ Σ_i⁻¹ e_i,  Exp(e_i) = q(t_i) q̂(t_i)⁻¹   (3 if consistent;
///                                                         e_i the rotation vector, |e_i| ≤ π)
///
/// over the n samples (for NEES the m of them at a ground-truth time, matched within 1e-6 s as
/// MADE's). The √(tr Σ) is comparable with MADE: for an isotropic Gaussian error of σ_a per axis
/// the mean rotation angle is √(8/π) σ_a ≈ 0.92 √(tr Σ). A direction that the sensors do not
/// determine over T (the rotation about the sun line with gyro + sun alone, measured: σ about it
/// of tens of degrees, the prior's 180° only partly reduced) shows as a worst axis far above the
/// others; the inertial frame is where such a direction is fixed.
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

#include "ctopt/spacecraft/attitude_covariance.hpp"
#include "ctopt/spacecraft/simulation.hpp"
#include "ctopt/spacecraft/trajectory.hpp"

namespace ctopt::spacecraft {

/// The summary of the posterior attitude covariance over a window (see header).
struct AttitudeUncertainty {
  double sigma_deg = 0.0;             ///< mean √(tr Σ_i), deg
  double worst_axis_sigma_deg = 0.0;  ///< √λ_max of the mean inertial-frame covariance, deg
  Eigen::Vector3d worst_axis = Eigen::Vector3d::UnitX();  ///< its unit eigenvector, inertial frame
};

/// The summary of `samples` for the estimate `estimate` (see header). Throws
/// ctopt::InvalidArgument if there is no sample or a covariance is not finite, and ctopt::DomainError
/// if the estimate is not finite at a sample time.
AttitudeUncertainty summarize_attitude_uncertainty(std::span<const AttitudeCovarianceSample> samples,
                                                   const AttitudeTrajectory& estimate);

/// NEES of the estimate against the truth over the samples at ground-truth times (see header);
/// nullopt if no sample is at a truth time or a Σ_i is not positive definite.
std::optional<double> attitude_nees(std::span<const TruthSample> truth, const AttitudeTrajectory& estimate,
                                    std::span<const AttitudeCovarianceSample> samples);

}  // namespace ctopt::spacecraft
