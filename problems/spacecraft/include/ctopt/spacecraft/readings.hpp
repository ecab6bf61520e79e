/// \file
/// ctopt/spacecraft/readings.hpp — time-stamped sensor readings and their noise model.
///
/// Plain data, produced by the simulator (ctopt/spacecraft/simulation.hpp) or read from elsewhere,
/// consumed by the estimators (ctopt/spacecraft/estimator.hpp); nothing here knows either side.
/// Times in seconds from the start of the observation interval [0, T]; rates in rad/s; the sun
/// direction is a (noisy) unit vector; the magnetic field is in nT. The sensor frames coincide with
/// the body frame (C_SB = 1 in Eq. 43).
///
/// Measurement models (Eq. 43, 46):
///
///     gyro:  ϖ = ω_b(t) + b(t) + n,   n ~ N(0, σ_g² 1),   ḃ = w_b,  w_b ~ GP(0, δ σ_u² 1)
///     sun:   y = C(q_BI(t)) s_I(t) + n,   n ~ N(0, σ_s² 1)    (not renormalized)
///     TAM:   y = C(q_BI(t)) B_I(t) + n,   n ~ N(0, σ_B² 1)    (nT)
///
/// The noise factor F multiplies every sensor σ and the bias random-walk σ_u (Section IV.C); the
/// values for F = 1 are those of Crassidis & Markley 2003 with the misprint of the paper's Q_b
/// corrected (../shared/NOTES.md): σ_g = √10·1e-7 rad/s per reading at 1 Hz, σ_u = √10·1e-10 rad/s^{3/2},
/// σ_s = 5 mrad, σ_B = 50 nT. A longer sensor period subsamples the same sensors: σ per reading stays.
///
/// Readings from elsewhere may be bad: the estimators skip non-finite readings and repeated times
/// (and report them) and reject unsorted lists (ctopt/spacecraft/screening.hpp); missing readings
/// need nothing.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ctopt::spacecraft {

/// Which sensors an estimator uses.
struct SensorSet {
  bool gyro = false;  ///< the gyroscope
  bool sun = false;   ///< the sun sensor
  bool tam = false;   ///< the three-axis magnetometer (TAM)
  /// Number of bearing sensors used (sun, TAM).
  int num_bearing() const { return int(sun) + int(tam); }
};

/// Standard deviations of the sensor noise (see header).
struct SensorNoise {
  double gyro_rate = 0.0;        ///< σ_g, rad/s per reading
  double gyro_bias_walk = 0.0;   ///< σ_u, rad/s^{3/2}
  double sun = 0.0;              ///< σ_s, per component of the unit direction (rad)
  double tam = 0.0;              ///< σ_B, nT per component
  /// The paper's values times the noise factor F (see header); throws ctopt::InvalidArgument
  /// naming F unless it is finite and > 0.
  static SensorNoise paper(double noise_factor = 1.0);
};

/// One gyroscope reading ϖ at time t (rad/s, body frame).
struct GyroReading {
  double t = 0.0;                                  ///< time, s
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();  ///< measured rate ϖ, rad/s, body frame
};

/// One bearing-sensor reading: the measured vector in the body frame and the known reference
/// vector b_I (Eq. 43) in the inertial frame at the same time.
struct BearingReading {
  double t = 0.0;                                       ///< time, s
  Eigen::Vector3d measured = Eigen::Vector3d::Zero();   ///< measured y, body frame (sun: direction; TAM: nT)
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  ///< b_I, inertial frame (sun: s_I; TAM: B_I, nT)
};

/// Everything a sensor suite delivered over [0, duration]; readings are sorted by time.
///
/// Rates. The simulator reads every sensor every sensor_period s and leaves the per-sensor
/// periods at 0 ("the common period"). Telemetry read from files (ctopt/spacecraft/readings_file.hpp)
/// has one period per sensor (its median reading interval) and sets sensor_period to the reference
/// period the estimators scale with: the default knot spacing (Section IV.E: one or two sensor
/// periods), the initialization's gap threshold, the first window of the initial-state search.
/// What belongs to one sensor uses that sensor's period: the MEKF's gyro noise density
/// σ_v² = σ_g² · gyro period and splVan's knots at the gyro readings.
struct SensorReadings {
  double duration = 0.0;        ///< T, seconds
  double sensor_period = 1.0;   ///< reference period, s (the common period of all sensors when simulated)
  double gyro_period = 0.0;     ///< s between gyro readings; 0 = sensor_period
  double sun_period = 0.0;      ///< s between sun readings; 0 = sensor_period
  double tam_period = 0.0;      ///< s between TAM readings; 0 = sensor_period
  /// gyro_period, or sensor_period if it is 0 (the same for sun and tam below).
  double gyro_period_or_common() const { return gyro_period > 0.0 ? gyro_period : sensor_period; }
  double sun_period_or_common() const { return sun_period > 0.0 ? sun_period : sensor_period; }  ///< see gyro
  double tam_period_or_common() const { return tam_period > 0.0 ? tam_period : sensor_period; }  ///< see gyro
  std::vector<GyroReading> gyro;    ///< gyroscope readings, in time order
  std::vector<BearingReading> sun;  ///< sun-sensor readings, in time order
  std::vector<BearingReading> tam;  ///< magnetometer readings, in time order
};

}  // namespace ctopt::spacecraft
