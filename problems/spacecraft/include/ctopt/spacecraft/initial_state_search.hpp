/// \file
/// ctopt/spacecraft/initial_state_search.hpp — where the batch estimators start when a single
/// bearing sensor leaves the attitude undetermined at every time: a multi-start continuation search
/// over the initial state of the rigid-body model.
///
///     const InitialStateSearch s = search_initial_state(readings, settings, T);
///     s.sequence;          // the best minimum's attitude at the bearing times: the rough fit's input
///     s.minima;            // the distinct minima over [0, T], best first
///
/// The problem. With one bearing sensor (sun or TAM), a reading fixes the attitude only up to the
/// rotation ψ about the measured direction; what carries the attitude from one reading to the next
/// is the gyroscope (gyro form) or Euler's equation (dynamics form). From a constant start at the
/// prior mean the batch solve of Section IV ends in a wrong local minimum on a third of the seeds of
/// Fig. 8, tens of degrees off, with a cost 50 to 20000 times the right one's (docs/SPACECRAFT.md).
/// Without its process noise (the torque noise Q_d, the bias random walk Q_b: both small over the
/// intervals of Section V), the model's trajectory is determined by its state at t = 0,
///
///     x₀ = (q(0), r),   r = ω_b(0) (dynamics form)   or   r = b, the constant gyro bias (gyro form),
///
/// and the search minimizes the spline problem's objective without its process-noise terms over x₀:
///
///     J(x₀) = ½ Σ_k |(y_k − C(q(t_k; x₀)) b_I,k) / σ_k|²  +  ½ |e_A / σ_A|²  (+ ½ |(b − μ_b) / σ_b|², gyro)
///
/// (Eq. 44, 45 and the priors of Section IV.E; the bearings of every used sensor, σ_k its σ). The
/// trajectory q(t; x₀) and its transition matrix Φ(t) = ∂(δθ(t), δr)/∂(δθ₀, δr₀) come from the MEKF's
/// models (ctopt/spacecraft/mekf_model.hpp): the dynamics form integrates Euler's equation (Eq. 52,
/// known torque) with RK4 substeps of at most kMaxSubstep; the gyro form holds the mean of
/// neighbouring gyro readings minus b over each step between readings (exact for a constant rate,
/// as integrate_gyro). Each start is refined by Levenberg–Marquardt on the 6-dimensional error state
/// (δθ₀ in the left chart, δr₀), with the Gauss–Newton Jacobian of a bearing
/// [S_k C(q̂_k) b_I,k]^× Φ_θ(t_k) (the MEKF's H, with the sign of e = y − h).
///
/// Starts (multi-start over what one bearing does not observe). From the first bearing reading
/// (body direction ŷ₀ of the measurement, inertial b̂₀ of its reference) the smallest rotation q_a
/// with C(q_a) b̂₀ = ŷ₀; then q(0) = Exp(ψ_i ŷ₀) q_a for ψ_i = 2π i / attitude_starts, and the rate
/// component along ŷ₀ on the grid r∥ = j Δ, |j Δ| ≤ 3 σ_r, with Δ = 1 / w₁ rad/s (the rate whose
/// rotation over the first window w₁ is one radian), σ_r the prior σ of r (the dynamics form's
/// initial-rate prior EstimatorSettings::prior_rate_sigma, the gyro form's bias prior σ_b; a grid of
/// one point when 3 σ_r < Δ). The other components of r start at their prior mean (0, μ_b).
///
/// Continuation (growing windows). The windows are w₁ = max(first_window, 8 sensor periods), 2 w₁,
/// 4 w₁, …, T. On each window every surviving start is refined (at most iterations_per_window LM
/// iterations) on the readings of the window; while the window is shorter than T, each start also
/// carries an anchor, a prior N(its start, (π / attitude_starts)² 1) on q(0) and N(its start's r,
/// (Δ / 2)² 1) on r (only where the grid has more than one point): the cell of the grid it stands
/// for, so that a start cannot wander along the directions a short window does not observe yet and
/// the starts keep covering the grid until the data tell the cells apart. On the last window the
/// anchors are dropped (the objective is J itself). After each window, starts that converged to the
/// same point (q(0) within 1e-3 rad, r within 1e-5 rad/s) are merged and every start whose cost
/// exceeds the best by more than prune_threshold (25, in units of J, i.e. χ² = 50: far beyond the
/// 6-dimensional likelihood-ratio quantiles) is dropped.
///
/// Measured (docs/SPACECRAFT.md, "Initialization"): on Fig. 8 (TAM only, dynamics form, T = 0.2 h)
/// 100 seeds at each of 0, 90, 180° prior error, T = 0.1, 0.5 and 2 h and a noise factor 10: every
/// best minimum within the sensor accuracy of the truth, 0.08 … 0.2 s per search; the anchors are
/// what keeps the truth's cell at high noise (without them 1 of 40 seeds at F = 10 is lost).
///
/// Everything is dense fixed-size Eigen (6 × 6); the search allocates only its lists of starts and
/// readings. Deterministic: no randomness, a fixed order of starts.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "ctopt/lie/s3.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/initial_state_search_options.hpp"
#include "ctopt/spacecraft/initialization.hpp"
#include "ctopt/spacecraft/readings.hpp"

namespace ctopt::spacecraft {

/// The state of the rigid-body model at t = 0.
struct RigidBodyState {
  S3 attitude;                                      ///< q_BI(0)
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();   ///< ω_b(0) (dynamics form) or the gyro bias b (gyro form), rad/s
};

/// One minimum of J found by the search.
struct InitialStateMinimum {
  RigidBodyState state;  ///< x₀ at the minimum
  double cost = 0.0;     ///< J(x₀) over [0, T]
};

/// What search_initial_state found.
struct InitialStateSearch {
  /// The distinct minima over [0, T] after the last window, by increasing cost (never empty).
  std::vector<InitialStateMinimum> minima;
  /// The best minimum's attitude at every bearing time in [0, T] (and at t = 0).
  AttitudeSequence sequence;
  int starts = 0;               ///< starts of the grid
  std::vector<int> survivors;   ///< starts left after each window
  std::vector<double> windows;  ///< the windows, s
};

/// Throws ctopt::InvalidArgument naming the member ("search.attitude_starts = 0, expected an
/// integer >= 1") for tuning out of its range (initial_state_search_options.hpp).
void check_search_options(const InitialStateSearchOptions& options);

/// The model's attitude at every bearing time in [0, t_end] (and at t = 0) from `state` (see
/// header; gyro form iff settings.sensors.gyro).
AttitudeSequence rigid_body_sequence(const SensorReadings& readings, const EstimatorSettings& settings,
                                     const RigidBodyState& state, double t_end);

/// J of the header at `state` over [0, t_end].
double rigid_body_cost(const SensorReadings& readings, const EstimatorSettings& settings,
                       const RigidBodyState& state, double t_end);

/// The search of the header over [0, t_end] (t_end > 0, at least one used bearing reading in it;
/// the used sensors' σ > 0: validate_spline_problem checks all of this first). Throws
/// ctopt::InvalidArgument naming the value otherwise.
InitialStateSearch search_initial_state(const SensorReadings& readings, const EstimatorSettings& settings,
                                        double t_end, const InitialStateSearchOptions& options);

}  // namespace ctopt::spacecraft
