/// \file
/// ctopt/spacecraft/simulation.hpp — the simulated spacecraft: true attitude and sensor readings.
///
/// simulate(config, seed) integrates Euler's equation (Eq. 52) together with the attitude
/// kinematics q̇ = −½ (V ω) q (ctopt/spacecraft/model.hpp) over [0, T] with the classical RK4 on
/// (q, ω), renormalizing q after each step, with steps of at most config.max_step (0.01 s) that land
/// exactly on every truth and sensor time. The process noise w of Eq. (53) is a torque held constant
/// over each step and drawn N(0, Q_d / h) for a step of length h (the exact discretization of white
/// noise of density Q_d for a piecewise-constant input); the gyro bias follows its random walk
/// b ← b + σ_u √h ξ on the same steps. The initial attitude is uniformly random on SO(3), the
/// initial body rate has norm config.initial_rate (0.5 deg/s) in a uniformly random direction, the
/// initial bias is config.initial_bias on each axis.
///
/// Sensors read at t_k = k · sensor_period, k = 0, 1, … while t_k ≤ T (see readings.hpp for the
/// models); the truth is kept at t = k · truth_period (10 Hz). Every time is the product k · period
/// (never a running sum). A k · period above T by at most 1e-9 · period (round-off of a T that is a
/// multiple of the period, e.g. 3 · 0.1 = 0.30000000000000004 for T = 0.3) still belongs to the grid
/// and is stored as T. All three sensors read at every sensor time; sensor and truth time stamps are
/// the exact grid values.
///
/// Step grid: the truth and sensor times are merged in increasing order into event times (a truth
/// and a sensor time closer than 1e-9 · min(truth_period, sensor_period) are one event, integrated to
/// the earlier of the two, and both record that state). Between consecutive events the interval is
/// cut into the fewest equal steps of length ≤ max_step, n = ⌈Δ / max_step⌉ (up to a relative 1e-12
/// of round-off), with step ends t + j Δ/n and the last one exactly the event time. The known torque
/// is evaluated at the RK4 stage times t, t + h/2, t + h; the noise torque and the bias step are drawn
/// once per step (so they depend on the step grid, i.e. on the truth and sensor periods too).
/// Everything is stored in vectors reserved up front: no heap allocation in the step loop.
///
/// Randomness: one seed fixes every draw. Each random quantity has its own stream derived from
/// (seed, stream id) by splitmix64 (ctopt::spacecraft::RandomStream), each a xoshiro256** generator
/// with 53-bit uniforms and normal variates by the Marsaglia polar method (ctopt/spacecraft/random.hpp,
/// no `<random>` distributions), so the same seed gives bit-identical data with any standard library
/// and thread count (given the same math library for log/sin/cos), and the noise of one sensor does
/// not depend on the others. Draw order: kInitialState: the quaternion q_BI(0), then the direction of
/// ω(0); kProcessNoise and kBiasWalk: three normals (x, y, z) per integration step; kGyroNoise,
/// kSunNoise, kTamNoise: three normals per reading; kPriorMeanAxis: one unit vector.
///
/// The prior attitude mean of Section IV.E is also drawn here: μ_A = exp(a · e/2) q_BI(0) with a
/// uniformly random unit axis a and the configured error angle e (the S3 exp has half-angle
/// convention), so that d_angle(μ_A, q_BI(0)) = e.
///
/// Errors: ctopt::InvalidArgument "SimulationConfig.<field> = <value>, expected <range>" for a
/// non-positive or non-finite duration, sensor period, truth period, max step or noise factor, a
/// non-finite initial bias or thruster factor, a negative or non-finite initial rate or torque noise
/// density, a prior error outside [0, π] rad (0° … 180°), an inertia that is not finite, symmetric and
/// positive definite, a non-finite epoch or inclination, a non-positive altitude, a truth or sensor
/// period giving more than 1e8 samples, or a max step giving more than 1e10 steps over the duration.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ctopt/lie/s3.hpp"
#include "ctopt/spacecraft/environment.hpp"
#include "ctopt/spacecraft/model.hpp"
#include "ctopt/spacecraft/readings.hpp"

namespace ctopt::spacecraft {

/// Everything that defines one simulated run besides the seed.
struct SimulationConfig {
  double duration = 720.0;         ///< T, s (0.2 h)
  double sensor_period = 1.0;      ///< s, all sensors
  double truth_period = 0.1;       ///< s (10 Hz ground truth)
  double max_step = 0.01;          ///< s, largest integration step
  double noise_factor = 1.0;       ///< F: scales every sensor σ and σ_u
  double initial_bias = 0.0;       ///< rad/s on each axis (finite)
  double initial_rate = 0.5 * 3.14159265358979323846 / 180.0;  ///< |ω(0)|, rad/s (≥ 0)
  double prior_error = 120.0 * 3.14159265358979323846 / 180.0; ///< angle of μ_A from q_BI(0), rad
  SpacecraftModel model;           ///< inertia, thruster factor, Q_d
  Environment environment;         ///< orbit, field, sun, epoch
};

/// One ground-truth sample.
struct TruthSample {
  double t = 0.0;                                      ///< time, s
  S3 attitude;                                         ///< q_BI
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();     ///< ω_b, rad/s
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();      ///< gyro bias b, rad/s
};

/// The output of simulate().
struct SimulatedData {
  SimulationConfig config;           ///< the configuration simulated
  std::uint64_t seed = 0;            ///< the seed of the run
  SensorNoise noise;                 ///< the σ used (SensorNoise::paper(config.noise_factor))
  std::vector<TruthSample> truth;    ///< at k · truth_period, k = 0 … while ≤ T (see header)
  SensorReadings readings;           ///< gyro, sun and TAM, all at the sensor period
  S3 prior_attitude_mean;            ///< μ_A (see header)
};

/// Checks a configuration as simulate() does, without simulating (see header for the errors).
void validate_simulation_config(const SimulationConfig& config);

/// Simulates one run (see header). Throws ctopt::InvalidArgument for a bad configuration.
SimulatedData simulate(const SimulationConfig& config, std::uint64_t seed);

}  // namespace ctopt::spacecraft
