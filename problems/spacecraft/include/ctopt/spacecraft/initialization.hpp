/// \file
/// ctopt/spacecraft/initialization.hpp — the attitude sequences that initialize the spline
/// estimators (Section IV.E), before the rough fit of Section III.G.
///
///   1. both bearing sensors used:  Davenport's q-method at every time with a sun and a TAM reading
///                                  (weights 1/σ² of each direction: σ_s, and σ_B/|B_I| for the TAM);
///   2. otherwise, gyro used:       integrate the gyro from the prior mean (integrate_gyro), in
///                                  sub-batches of about 10 min, each followed by a full estimate over
///                                  the data so far (done by the estimator, ctopt/spacecraft/spline_estimator.hpp);
///   3. otherwise:                  the prior mean at every bearing-reading time.
///
/// Gyro integration: between consecutive readings at t_k and t_{k+1} the body rate is taken as the
/// mean ω̄ = ½(ϖ_k + ϖ_{k+1}) − b, constant over the step, so that (q̇ = −½ (V ω) q, Eq. 36)
///
///     q(t_{k+1}) = exp(−½ ω̄ (t_{k+1} − t_k)) q(t_k)     (S3 exp, half-angle convention),
///
/// exact for a constant rate. The bias b is the prior mean for the first sub-batch and the estimate
/// at the start of later ones.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "ctopt/lie/s3.hpp"
#include "ctopt/spacecraft/readings.hpp"

namespace ctopt::spacecraft {

/// The three strategies of Section IV.E, and the initial-state search that replaces the last two by
/// default (ctopt/spacecraft/initial_state_search.hpp; EstimatorSettings::initial_guess).
enum class InitializationStrategy { kQMethod, kGyroIntegration, kConstant, kInitialStateSearch };

/// The strategy of Section IV.E for a sensor set: q-method with sun and TAM, gyro integration with
/// the gyro and one bearing sensor, constant otherwise.
InitializationStrategy initialization_strategy(const SensorSet& sensors);

/// "q-method", "gyro integration", "constant", "initial-state search".
const char* to_string(InitializationStrategy strategy);

/// A time-stamped attitude sequence (sorted times).
struct AttitudeSequence {
  std::vector<double> times;  ///< t_k, s, ascending
  std::vector<S3> attitudes;  ///< q_BI(t_k)
};

/// Strategy 1: the q-method attitude at every time in [0, t_end] with both a sun and a TAM reading
/// (times matched within 1e-9 s). Throws ctopt::InvalidArgument if there is no such time or a
/// q-method fails (naming the time).
AttitudeSequence qmethod_sequence(const SensorReadings& readings, const SensorNoise& noise, double t_end);

/// Strategy 2 for one sub-batch: the gyro readings with t in [t_begin, t_end] integrated from
/// q(t_begin) = start with bias b (see header); the first element is (t_begin, start) even if no
/// reading falls exactly on t_begin (the first step then uses the first reading's rate). Throws
/// ctopt::InvalidArgument if no reading lies in the interval.
AttitudeSequence integrate_gyro(const std::vector<GyroReading>& gyro, double t_begin, double t_end, const S3& start,
                                const Eigen::Vector3d& bias);

/// Strategy 3: `attitude` at each of `times`.
AttitudeSequence constant_sequence(const std::vector<double>& times, const S3& attitude);

/// The times of the used bearing readings in [0, t_end], sorted and without duplicates.
std::vector<double> bearing_times(const SensorReadings& readings, const SensorSet& sensors, double t_end);

}  // namespace ctopt::spacecraft
