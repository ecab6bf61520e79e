/// \file
/// ctopt/spacecraft/vandersteen_estimator.hpp — the "splVan" baseline of Section IV.D (item 3): a
/// linear spline whose angular velocity comes from the symplectic integration scheme of Vandersteen
/// et al. 2013 ("Spacecraft Attitude Estimation and Sensor Calibration Using Moving Horizon
/// Estimation", JGCD 36(3)), as an Estimator (ctopt/spacecraft/estimator.hpp).
///
///     const EstimateResult r = make_estimator("splVan")->estimate(readings, settings);
///
/// Vandersteen et al.'s discrete-time batch estimator has one attitude state per measurement time and
/// ties neighbouring states by a discrete kinematic step driven by the gyro. splVan is that estimator
/// written as a spline problem:
///   * states: a linear (order-2) S3 spline q(t) with knots AT the sensor times t_k = k h (h = the
///     sensor period; spl2 instead shifts its knots by −h/2 so that the readings fall mid-interval).
///     Control vertex k is then the attitude q(t_k); between the readings the estimate is the
///     geodesic between neighbouring states (the spline itself), and at a reading the spline's
///     derivative is undefined, which is why the gyro does not enter through ω_b(t);
///   * kinematics: for every step [t_k, t_{k+1}] between consecutive gyro readings, the error
///         e_k = ½(ϖ_k + ϖ_{k+1}) − b(t_{k+½}) − ω_{k+½},   ω_{k+½} = −(2/h) log(q(t_{k+1}) q(t_k)⁻¹)
///     (vandersteen_step_error, ctopt/spacecraft/residuals.hpp): ω_{k+½} is the constant body rate
///     that carries q_k to q_{k+1} in time h (q̇ = −½ (V ω) q, Eq. 36, with the S3 exp whose rotation
///     angle is 2|φ|), i.e. the kinematics discretized by the Lie-group midpoint rule, a symplectic
///     one-step scheme, with the rate at the step's midpoint measured by the trapezoidal mean of the
///     two gyro readings; it replaces J_ω with weight R = σ_g² 1 per step (σ_g = settings.noise.gyro_rate:
///     one reading's information per step, σ_g² = σ_v²/h, the angle random walk of the step);
///   * unchanged from spl2: the gyro-bias spline b(t) (order 2, the same knots) with J_b and its
///     prior, the bearing terms J_y, the attitude prior, the initialization (Section IV.E, the same
///     strategy selection and sub-batches), the rough fit and the solver (spline_estimator.hpp).
/// The readings are expected at t_k = k h, as the simulator makes them; readings off that grid still
/// give a well-defined step between the spline's values at the reading times, but the vertices are
/// then no longer the states at the readings. The scheme is exact for a constant body rate; for a rotation about a fixed axis with angle θ(t)
/// the step error is the trapezoidal rule's, (h²/12) θ⃛ per step, which is why fast or jerky motion
/// (the thruster, Fig. 6) and long sensor periods (Fig. 7) hurt splVan more than the splines whose
/// rates are exact.
///
/// splVan needs the gyroscope: a linear spline's angular acceleration is zero or undefined, so the
/// dynamics model cannot be used with it (Section V.B). Its knot spacing is always the sensor period.
/// Configuration errors throw ctopt::InvalidArgument before any work: no gyro among settings.sensors,
/// a settings.knot_spacing other than 0 (the default) or the sensor period, and everything
/// SplineEstimator rejects. Numerical failures come back as converged = false.
#pragma once

#include <string>

#include "ctopt/spacecraft/estimator.hpp"

namespace ctopt::spacecraft {

/// The splVan estimator (see header).
class VandersteenEstimator final : public Estimator {
 public:
  /// The name under which make_estimator knows it.
  static constexpr const char* kName = "splVan";
  /// "splVan".
  std::string name() const override { return kName; }
  /// check_configuration, then the spline pipeline of spline_estimator.hpp at order 2 with the knots
  /// at the sensor times and the Vandersteen step instead of J_ω.
  EstimateResult estimate(const SensorReadings& readings, const EstimatorSettings& settings) const override;
  /// Throws ctopt::InvalidArgument (naming splVan and the value) without the gyro among
  /// settings.sensors, or with a settings.knot_spacing > 0 that differs from `sensor_period` by more
  /// than 1e-9 of it.
  void check_configuration(const EstimatorSettings& settings, double sensor_period) const override;
  /// The knot spacing used: always `sensor_period` (knots at the sensor times; estimate() passes
  /// the readings' gyro period, SensorReadings::gyro_period_or_common; check_configuration
  /// rejects any other settings.knot_spacing).
  std::optional<double> knot_spacing(const EstimatorSettings& settings, double sensor_period) const override;
};

}  // namespace ctopt::spacecraft
