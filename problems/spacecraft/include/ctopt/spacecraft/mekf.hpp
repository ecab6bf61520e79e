/// \file
/// ctopt/spacecraft/mekf.hpp — the multiplicative extended Kalman filter "MEKF", the baseline of the
/// seed paper's Section V (Lefferts, Markley & Shuster 1982; Crassidis & Markley, "Optimal
/// Estimation of Dynamic Systems", Table 7.1), as an Estimator (ctopt/spacecraft/estimator.hpp).
///
///     const EstimateResult r = make_estimator("MEKF")->estimate(data.readings, settings);
///     if (r.converged) made(data.truth, *r.trajectory, T, 100.0);   // at the filter's own times
///
/// Forms (as for the splines, the dynamics model is used if and only if the gyro is not):
///
///     gyro form      (settings.sensors.gyro)   error state [δθ; Δb], reference attitude q̂ and bias b̂;
///                    propagated with ω̂ = ϖ_k − b̂ held over [t_k, t_{k+1}], ϖ_k the gyro reading at
///                    the start of the step (the latest one at or before t_k; the first one before
///                    the first reading), the standard discrete MEKF (GyroHold::kStartReading);
///     dynamics form  (!settings.sensors.gyro)  error state [δθ; δω], reference attitude q̂ and body
///                    rate ω̂; propagated with Euler's equation (Eq. 52) and the known torque
///                    settings.model.torque(t), RK4 substeps of at most 0.1 s, process noise Q_d.
///
/// The chart (q = Exp(δθ) q̂, δθ the rotation vector in the left chart), F, G, H, Φ and Q of both
/// forms are in ctopt/spacecraft/mekf_model.hpp. Gyro noise: σ_v² = noise.gyro_rate² ·
/// readings.gyro_period_or_common() (the per-reading σ at the gyro's period as a rate-noise density),
/// σ_u = noise.gyro_bias_walk.
///
/// Filter times: the union of the times of all readings of the used sensors in [0, T] (all sensors
/// share the grid k · sensor_period, so normally every k; a reading missing at some time just
/// contributes nothing there; telemetry with sensors at different rates propagates to every gyro
/// time and updates wherever a bearing reading is). The filter starts at t = 0 with the priors of the splines,
///
///     q̂(0) = prior_attitude_mean, P_δθ = prior_attitude_sigma² 1,
///     gyro form:     b̂(0) = prior_bias_mean, P_Δb = prior_bias_sigma² 1,
///     dynamics form: ω̂(0) = 0, P_δω = prior_rate_sigma² 1 = (1 deg/s)² 1 per axis by default (the truth has
///                    |ω(0)| = 0.5 deg/s in a random direction),
///
/// and at each filter time propagates to it, then processes the readings at that time one vector at a
/// time, sun before TAM, each with the 3 × 3 covariance R = σ² 1 (noise.sun, noise.tam in nT; the
/// readings are not renormalized): K = P Hᵀ (H P Hᵀ + R)⁻¹, δx = K (y − C(q̂) r), Joseph form
/// P ← (1 − K H) P (1 − K H)ᵀ + K R Kᵀ, symmetrized, then the reset q̂ ← Exp(δθ) q̂, b̂ ← b̂ + Δb
/// (or ω̂ ← ω̂ + δω), δx ← 0 (the reset's effect on P is neglected, as usual).
///
/// Gyro hold. Holding the reading at the start of the step is a zero-order hold of a rate that
/// changes: the body rate of the default configuration changes by |ω̇| ≈ 1.2e-5 rad/s² (Euler's
/// equation at 0.5 deg/s, torque-free), so the attitude is propagated with an error of about
/// ½ |ω̇| Δt² ≈ 6e-6 rad per 1 s step, a rate error of about 1 deg/h that the bias state follows only
/// slowly. The standard filter keeps it (it is the paper's baseline; its Fig. 6 and 7 show thruster
/// power and a longer sensor period hurting the MEKF most). GyroHold::kMeanReading holds the mean of
/// the readings at both ends of the step instead (second order); it is not in make_estimator's
/// registry and exists to measure what the hold costs. Measured, default configuration but a prior
/// only 5° off, seeds 0-9, mean MADE(100 s): sensor period 1 s: standard 0.0275°, mean hold 0.0126°
/// (spl4: 0.0115°); 5 s: 0.171° against 0.022°; 10 s: 0.362° against 0.021°.
///
/// Large prior errors. The updates linearize the bearings at q̂; from the default prior 120° off, the
/// first updates collapse P_δθ to the sensor level while the error is still tens of degrees, after
/// which the filter trusts itself and the error falls only like 1/t (default configuration, seed 0:
/// 138° after the updates at t = 0, 16° at 100 s, 2.2° at 720 s; MADE(100 s) over seeds 0-9 0.72°
/// against the splines' 0.0115°). This is the standard filter's behaviour the paper reports (Fig. 3,
/// 4, 8); nothing here re-initializes or inflates P.
///
/// Output: the a-posteriori q̂ at every filter time, as a SampledTrajectory
/// (ctopt/spacecraft/sampled_trajectory.hpp); MADE(ΔT) (metric.hpp) is then the mean over the
/// filter times in ]T − ΔT, T] that are ground-truth times (with the default 1 s sensors and 10 Hz
/// truth: every sensor time), not over all 10 Hz truth times as for the splines.
///
/// Result fields: converged = true if the filter ran to T with a finite state and a positive-definite
/// covariance (Cholesky of P after every filter time, and of every H P Hᵀ + R); otherwise false with
/// the time and the reason in the message, and the trajectory holds the estimates before that time
/// (null if there are none). iterations = 1 (one pass over the data; a filter has no solver
/// iterations). final_cost = 0 (a filter minimizes no objective). solve_seconds = wall time.
/// With settings.uncertainty_window > 0, attitude_covariance holds the a-posteriori P_δθ (the
/// rotation-vector chart above) at the filter times that are sample times of the window
/// (ctopt/spacecraft/attitude_covariance.hpp), if the filter ran to T.
///
/// Settings used: sensors, noise, model (dynamics form), the prior means and σ's, the
/// uncertainty window and samples (a negative or non-finite window, or samples < 1, is a
/// configuration error). Ignored (they make
/// no sense for a filter): knot_spacing, accel_penalty, init_subbatch, max_iterations, log.
/// Configuration errors throw ctopt::InvalidArgument before any work: a non-positive or non-finite
/// duration, no bearing sensor, a used sensor without readings in [0, T], a non-positive sensor
/// period (gyro form), non-positive σ's of the used sensors, of the priors and of Q_d (dynamics
/// form), a non-finite prior bias mean, and an inertia that is not symmetric positive definite or a
/// non-finite thruster factor (dynamics form). Run time (Release, one core): about 1 ms for the
/// default 0.2 h run in the gyro form, about 15 ms in the dynamics form (10 RK4 substeps per step).
#pragma once

#include "ctopt/spacecraft/estimator.hpp"

namespace ctopt::spacecraft {

/// The gyro rate held over a propagation step [t_k, t_{k+1}] of the gyro form (see header).
enum class GyroHold {
  kStartReading,  ///< ϖ_k, the reading at the start (Table 7.1; the "MEKF" of make_estimator)
  kMeanReading,   ///< ½ (ϖ_k + ϖ_{k+1}) if there is a reading at t_{k+1}, else ϖ_k
};

/// The multiplicative extended Kalman filter (see header).
class MekfEstimator final : public Estimator {
 public:
  /// The default σ of the dynamics form's initial body rate ω(0) ~ N(0, σ² 1) per axis, rad/s
  /// (1 deg/s; EstimatorSettings::prior_rate_sigma sets it).
  static constexpr double kInitialRateSigma = 1.0 * kDegree;

  /// The filter with the given gyro hold (the standard one by default).
  explicit MekfEstimator(GyroHold hold = GyroHold::kStartReading) : hold_(hold) {}
  /// The gyro hold of the gyro form.
  GyroHold gyro_hold() const { return hold_; }

  /// "MEKF".
  std::string name() const override { return "MEKF"; }
  /// Runs the filter over the readings (see header).
  EstimateResult estimate(const SensorReadings& readings, const EstimatorSettings& settings) const override;
  /// True: the filter estimates at its filter times, the sensor times, only.
  bool estimates_only_at_sensor_times() const override { return true; }

 private:
  GyroHold hold_;
};

}  // namespace ctopt::spacecraft
