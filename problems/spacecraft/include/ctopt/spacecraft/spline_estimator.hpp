/// \file
/// ctopt/spacecraft/spline_estimator.hpp — the spline estimators "splO" of Section IV.D: the
/// gyro-based (Section IV.A) or dynamics-based (Section IV.B) batch estimate with an S3 attitude
/// spline of order O, as an Estimator (ctopt/spacecraft/estimator.hpp).
///
/// estimate() runs the pipeline of Section IV.E:
///   1. the initial attitude sequence (ctopt/spacecraft/initialization.hpp): the q-method with both
///      bearing sensors; with the gyro and one bearing sensor, gyro integration from the prior mean
///      in n = max(1, round(T / settings.init_subbatch)) equal sub-batches [t_k, t_{k+1}], where
///      after each sub-batch but the last the full problem over [0, t_{k+1}] (all sensors) is solved
///      from the sequence so far, the sequence is replaced by that estimate at its times, and the
///      next sub-batch is integrated from its final attitude with its final bias; otherwise the
///      prior mean at every bearing-reading time; with settings.initial_guess = kConstantAtPrior
///      always the prior mean at every bearing-reading time (the bad start of Fig. 14);
///   2. the rough fit of Section III.G (sign association, additive fit with settings.accel_penalty,
///      projection) of that sequence onto the knots;
///   3. the full batch solve of SplineAttitudeProblem<O>: Levenberg–Marquardt with identity damping
///      (Levenberg's; see estimator.cc for the measured reason; settings.damping), initial λ 1e-4,
///      at most settings.max_iterations iterations, settings' function, parameter and gradient
///      tolerances (Ceres' defaults), CHOLMOD;
///   4. with settings.uncertainty_window > 0, the posterior attitude covariance 4 A H⁻¹ Aᵀ at the
///      sample times of the window (ctopt/spacecraft/attitude_covariance.hpp) from the final
///      solve's problem; a Hessian that is not positive definite leaves EstimateResult::
///      attitude_covariance empty with the reason in covariance_message (the estimate stands).
/// The result carries the wall time of every iteration of the final solve (iteration_seconds,
/// Fig. 13) and, with settings.record_iterates, the estimate after every one of its iterations
/// (iterates, Fig. 14); the sub-batch solves of step 1 are not part of either.
/// Knot spacing: settings.knot_spacing, or by default the sensor period for O = 2 and twice the
/// sensor period otherwise (Section IV.E).
///
/// The result is converged when the final solve ends on one of the solver's convergence criteria
/// with a finite cost; numerical failures anywhere in the pipeline (a DomainError or an
/// InvalidArgument from the fit or the solver) come back as converged = false with the reason.
/// Configuration errors (no bearing sensor, a knot spacing longer than T, bad σ's, …) throw
/// ctopt::InvalidArgument before any work. A linear spline (O = 2) cannot use the dynamics model:
/// its angular acceleration is zero inside a segment and undefined at the knots, so Euler's
/// equation (Eq. 54) has nothing to act on and the dynamics-based problem is not a model of the
/// motion (Section V.B; measured before this check: 100 iterations without convergence on every
/// seed tried); spl2 without the gyro is therefore a configuration error, like splVan without it. The splVan baseline (vandersteen_estimator.hpp) runs the
/// same pipeline at order 2 with its own gyro term (src/spline_pipeline.hpp).
#pragma once

#include "ctopt/spacecraft/estimator.hpp"

namespace ctopt::spacecraft {

/// The spline estimator of order O ∈ 2 … 16 (see header).
class SplineEstimator final : public Estimator {
 public:
  /// Throws ctopt::InvalidArgument for an order outside 2 … 16.
  explicit SplineEstimator(int order);
  /// "spl<O>".
  std::string name() const override;
  /// The pipeline of the header comment (check_configuration first).
  EstimateResult estimate(const SensorReadings& readings, const EstimatorSettings& settings) const override;
  /// Throws ctopt::InvalidArgument naming the estimator for O = 2 without the gyro among
  /// settings.sensors (the dynamics model needs an angular acceleration; see header).
  void check_configuration(const EstimatorSettings& settings, double sensor_period) const override;
  /// The spline order O.
  int order() const { return order_; }
  /// The knot spacing used on readings every `sensor_period` s: settings.knot_spacing if > 0, else
  /// the default of Section IV.E (the sensor period for O = 2, twice it otherwise).
  std::optional<double> knot_spacing(const EstimatorSettings& settings, double sensor_period) const override;

 private:
  int order_;
};

}  // namespace ctopt::spacecraft
