/// \file
/// ctopt/spacecraft/attitude_covariance.hpp — the posterior covariance of an attitude estimate at
/// a few times (EstimateResult::attitude_covariance) and where it is sampled.
///
/// Chart: the covariance of δθ in q = Exp(δθ) q̂(t), Exp(δθ) = S3::exp(δθ / 2), the left chart of
/// q_BI (δθ a rotation vector in the body frame, |δθ| the rotation angle), rad², the chart of the
/// MEKF's P_δθ (ctopt/spacecraft/mekf_model.hpp). For a spline estimate it is 4 A H⁻¹ Aᵀ with H the
/// Gauss–Newton Hessian at the estimate and A the Jacobian of q(t) in S3's chart φ = δθ / 2 with
/// respect to the active control vertices (LieSpline::J_value_phi, Eq. 18–24;
/// ctopt/solver/covariance.hpp): the Laplace approximation of
/// the posterior, exact up to linearization when the assumed noise is the true one. For the MEKF it
/// is the a-posteriori P_δθ at that filter time.
///
/// Times (uncertainty_sample_times): the times of the used bearing readings in ]T − w, T] (the
/// MADE window, metric.hpp; sensor times are ground-truth times in the simulations, so NEES needs
/// no interpolation of the truth), thinned evenly to at most `max_count` (first and last kept).
/// The summaries over a window (σ, the worst axis, NEES) are in ctopt/spacecraft/uncertainty.hpp.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "ctopt/spacecraft/readings.hpp"

namespace ctopt::spacecraft {

/// The posterior covariance of the attitude at one time (see header).
struct AttitudeCovarianceSample {
  double t = 0.0;                                         ///< time, s
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();   ///< of δθ, q = Exp(δθ) q̂(t), body frame, rad²
};

/// The times of the bearing readings of `sensors` in ]T − window, T], sorted, without duplicates,
/// thinned evenly to at most max_count (see header). Throws ctopt::InvalidArgument naming the value
/// for a window that is not finite and > 0 or max_count < 1. May be empty (no reading in the window).
std::vector<double> uncertainty_sample_times(const SensorReadings& readings, const SensorSet& sensors, double T,
                                             double window, int max_count);

}  // namespace ctopt::spacecraft
