// The splVan estimator (ctopt/spacecraft/vandersteen_estimator.hpp): its own checks, then the shared
// spline pipeline (src/spline_pipeline.hpp) with GyroTerm::kVandersteenStep at order 2.
#include "ctopt/spacecraft/vandersteen_estimator.hpp"

#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "spline_pipeline.hpp"

namespace ctopt::spacecraft {

void VandersteenEstimator::check_configuration(const EstimatorSettings& settings, double sensor_period) const {
  if (!settings.sensors.gyro) {
    throw InvalidArgument(std::string(kName) +
                          " needs the gyroscope, expected gyro among the sensors (its attitude states are tied by "
                          "the gyro's kinematic steps; a linear spline's angular acceleration is zero or "
                          "undefined, so it cannot use the dynamics model)");
  }
  const double s = settings.knot_spacing;
  if (s > 0.0 && !(std::abs(s - sensor_period) <= 1e-9 * sensor_period)) {
    throw InvalidArgument(std::string(kName) + ": knot spacing " + format_double(s) +
                          " s, expected the sensor period " + format_double(sensor_period) + " s (" + kName +
                          "'s knots are the sensor times; leave the knot spacing at its default)");
  }
}

std::optional<double> VandersteenEstimator::knot_spacing(const EstimatorSettings& /*settings*/,
                                                         double sensor_period) const {
  return sensor_period;
}

EstimateResult VandersteenEstimator::estimate(const SensorReadings& readings, const EstimatorSettings& settings) const {
  // Knots at the gyro readings: the gyro's own period (the common one for simulated readings).
  const double spacing = readings.gyro_period_or_common();
  check_configuration(settings, spacing);
  return detail::estimate_with_spline(2, spacing, GyroTerm::kVandersteenStep, readings, settings);
}

}  // namespace ctopt::spacecraft
